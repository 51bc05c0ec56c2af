// glTF 2.0 / GLB import: File > Import and `kinevo-cli import`.
//
// What becomes what:
//   - Characters. The joints of every skin, plus every node that an
//     animation moves (rotation / translation), become joints; joints in one
//     node tree form one character (overlapping skins merge), named after its
//     skin. A joint's parent is its nearest ancestor that is also a joint;
//     when a tree has several top joints their lowest common ancestor node
//     joins as the root. Rest transforms reproduce the nodes' model-space
//     rest transforms exactly (intermediate nodes and ancestors are folded
//     in; scale is folded into translations).
//   - DOFs. Every joint gets three rotational DOFs in options.order on top of
//     its rest rotation (so the rest pose is all zeros); the root also gets
//     three translational DOFs, and so does any other joint whose translation
//     an animation really moves. Files written by Kinevo carry the exact
//     skeleton (Euler order, DOFs, limits) in extras, which is used instead.
//   - Clips. One clip per glTF animation and character, named after the
//     animation. Samplers are evaluated exactly (STEP, LINEAR with slerp,
//     CUBICSPLINE Hermite) at the union of the key times and the frame grid;
//     quaternions become Euler DOFs with QuatToEulerNear, so curves are
//     continuous (unwrapped). The frame rate is the one recorded by Kinevo,
//     else the smallest common rate on which every key lies (24, 25, 30, 48,
//     50, 60, 90, 100, 120, 240), else options.frame_rate. Joints whose
//     samplers are all STEP get constant keys at the key times.
//   - Not representable, skipped with a warning (or refused when
//     options.strict): morph-target weight animation, scale animation (beyond
//     0.1%), channels of unknown paths. A file whose animations are all
//     unsupported is refused with a message naming what it holds.
//   - Meshes, materials, textures, cameras are not read.
//
// Bad input never crashes, hangs or allocates beyond options.limits: see
// gltf_source.h for the checks made before tinygltf runs; after it, every
// index, accessor range, count and number is checked. Messages name the file
// and the JSON path.
#pragma once

#include <string>
#include <string_view>

#include "core/base/status.h"
#include "core/io/gltf/gltf_source.h"
#include "core/io/retarget/imported_motion.h"
#include "core/math/euler.h"

namespace kinevo::core {

struct GltfImportOptions {
  // Euler order of the joints of files without Kinevo extras.
  RotationOrder order = RotationOrder::kXYZ;
  // Frame rate when the file records none and its key times fit no common rate.
  float frame_rate = 30.0f;
  // Rebuild the exact skeleton and clip settings from Kinevo's extras.
  bool use_kinevo_extras = true;
  // Refuse (instead of warn and skip) anything that cannot be represented.
  bool strict = false;
  // A non-root joint whose translation moves more than this (metres) in some
  // animation gets translational DOFs; less is treated as rest.
  float translation_threshold = 1e-4f;
  GltfLimits limits;
};

// Imports a .gltf or .glb file (detected by content, not by extension).
Expected<ImportResult> ImportGltf(const std::string& path, const GltfImportOptions& options = {});
// The same from bytes already in memory; `name` is used in messages. External
// buffers cannot be read this way (they are reported as unavailable).
Expected<ImportResult> ImportGltfFromMemory(std::string_view bytes, const std::string& name,
                                            const GltfImportOptions& options = {});

}  // namespace kinevo::core
