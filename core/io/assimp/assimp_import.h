// FBX, Collada and the other skeletal formats Assimp reads (DirectX .x,
// Valve .smd, Doom 3 .md5mesh, .b3d, .ms3d): File > Import and
// `kinevo-cli import FILE.fbx [--retarget CHARACTER]`.
//
// Skeleton: the nodes that the meshes' bones and the animation's channels
// name (channels on nodes that carry a mesh count only when the file has no
// bones: a rigid-object animation), joined up to their lowest common ancestor,
// plus the mesh-less leaves under them (Blender's "Bone_end"). Joints keep
// the file's node names and order (depth first). Every ancestor of the
// skeleton root, including the scene root, is folded into the root's rest,
// so a Blender armature's 100x scale or a Collada Z_UP root comes in placed.
// Rest translations and rotations are taken from the global rest matrices
// with their scale removed, so a scaled ancestor stretches positions but
// never skews rotations.
//
// Units and up axis: FBX metadata UnitScaleFactor (centimetres per unit)
// gives metres per unit; without it the rest height is guessed as for BVH
// (GuessBvhScale). FBX UpAxis / UpAxisSign / FrontAxis / CoordAxis turn the
// file's axes into Kinevo's Y up (Collada's up axis Assimp applies itself, in
// the scene root's transform). The retargeter finds the up axis from the
// spine again, so even a wrong header comes in standing.
//
// Animation: the first one with channels (the others are listed in the
// warnings). The clip's rate is ticks-per-second over the smallest key step
// (snapped to an integer within 0.1 %, clamped to 1..240 Hz): 24 fps for a
// Blender FBX, 30 fps for a DirectX file at 4800 ticks/s and keys every 160;
// keys sparser than 24 a second are sampled at the smallest multiple of
// their rate that reaches 24 (keys at 0, 0.5 and 1 s: 24 fps).
// Every channel is resampled at every frame (linear positions, slerped
// rotations, as Assimp's own evaluator does), giving one linear key per frame
// on each DOF: three rotations on every animated joint (XYZ order, made
// continuous frame to frame) and three translations on the root. Translation
// channels of other joints are dropped with a warning when they move more
// than 1 mm: Kinevo's joints rotate.
//
// Skins: Kinevo draws its characters as generated figures (core/io/gltf/
// figure_mesh.h), not skinned meshes, so the meshes and their weights are
// not imported; a warning says how many skinned meshes were left out.
//
// Errors name the file and the place (node or channel), and include
// Assimp's own text when Assimp refuses the file:
//   "bad.dae: Assimp could not read it: Collada: ... "
//   "walk.fbx animation 'Take 001' channel 'Hips': rotation key 3 is not finite"
#pragma once

#include <string>
#include <string_view>

#include "core/base/status.h"
#include "core/io/retarget/imported_motion.h"

namespace kinevo::core {

struct AssimpImportOptions {
  // Metres per file unit; 0 reads the file's unit (FBX) or guesses it.
  float scale = 0.0f;
  size_t max_file_bytes = size_t{512} << 20;
  int max_joints = 1024;
  long long max_values = 200'000'000;  // frames x DOFs of the resampled clip
  // The resampled clip's frame count is bounded by duration x rate; this
  // bounds the duration (seconds) of an animation (an hour by default).
  double max_duration = 3600.0;
};

// Whether Kinevo hands `path` to Assimp (by its extension, any case).
bool IsAssimpFile(std::string_view path);

// Reads a file; the character and clip are named after the file's stem.
Expected<ImportResult> ImportAssimp(const std::string& path,
                                    const AssimpImportOptions& options = {});
// The same from bytes in memory; `name`'s extension tells Assimp the format
// (it also sniffs the content) and `name` is used in messages and naming.
Expected<ImportResult> ImportAssimpFromMemory(std::string_view bytes, const std::string& name,
                                              const AssimpImportOptions& options = {});

}  // namespace kinevo::core
