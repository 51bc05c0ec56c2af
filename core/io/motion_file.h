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
Expected<ImportResult> ImportMotionFile(const std::string& path);

}  // namespace kinevo::core
