// One entry point for every file Kinevo imports motion from, chosen by the
// extension (any case): .bvh (core/io/bvh), .gltf / .glb (core/io/gltf) and
// the formats Assimp reads (.fbx, .dae, .x, ...; core/io/assimp). The
// editor's Import dialog, `kinevo-cli import` and the classifier's capture
// reader all go through it, so a format added here is everywhere at once.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/base/status.h"
#include "core/io/retarget/imported_motion.h"

namespace kinevo::core {

// The extensions ImportMotionFile reads, lower case with the dot (".fbx").
const std::vector<std::string>& MotionFileExtensions();

// Fails naming the file when the extension is none of MotionFileExtensions.
// Assimp's formats are read by the import worker when one is set (an FBX
// that crashes Assimp then ends only the worker: core/io/import_worker.h),
// else in this process; BVH and glTF are read here (Kinevo's own readers,
// fuzzed, never abort).
Expected<ImportResult> ImportMotionFile(const std::string& path);

// ImportMotionFile without the worker: what the worker itself runs.
Expected<ImportResult> ImportMotionFileInProcess(const std::string& path);

// The kinevo-import executable that reads Assimp's formats in a child
// process, for the whole process; "" (the default) reads them in this
// process, as the tests and fuzzers do. The editor and kinevo-cli set the
// kinevo-import beside them when they start (core::ExecutableBeside).
void SetImportWorker(std::string path);
std::string ImportWorker();

}  // namespace kinevo::core
