// `kinevo-cli export` and `kinevo-cli import`: glTF 2.0 out, glTF / GLB / BVH
// in (core/io). The editor's File > Import / Export will call the same
// functions in core; these wrappers only parse arguments and report.
#pragma once

#include <span>
#include <string_view>

#include "core/base/status.h"
#include "core/io/retarget/imported_motion.h"
#include "core/project/project.h"

namespace kinevo::app {

// Adds imported characters and clips to a project: each character gets a
// top-level node; names that clash with the project's get " (2)", " (3)", ...
// and the clips follow their character's new name.
void AddImported(core::ImportResult imported, core::Project& project);

// kinevo-cli export PROJECT (--clip NAME ... | --all) -o FILE.glb|FILE.gltf
int RunExportCommand(std::span<const std::string_view> args);
// kinevo-cli import FILE [--into PROJECT] [--retarget CHARACTER [--map MAP.json]] -o OUT.kinevo
int RunImportCommand(std::span<const std::string_view> args);

}  // namespace kinevo::app
