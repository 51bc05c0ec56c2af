// `kinevo-cli export` and `kinevo-cli import`: glTF 2.0 out, glTF / GLB / BVH
// in (core/io). Import is session::BuildImportCommand, the command File >
// Import runs in the editor; these wrappers only parse arguments and report.
#pragma once

#include <span>
#include <string_view>

namespace kinevo::app {

// kinevo-cli export PROJECT (--clip NAME ... | --all) -o FILE.glb|FILE.gltf
int RunExportCommand(std::span<const std::string_view> args);
// kinevo-cli import FILE [--into PROJECT] [--retarget CHARACTER [--map MAP.json]
//                  [--write-map MAP.json]] -o OUT.kinevo
int RunImportCommand(std::span<const std::string_view> args);

}  // namespace kinevo::app
