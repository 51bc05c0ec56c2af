// BVH (Biovision hierarchy) motion-capture import: File > Import and
// `kinevo-cli import FILE.bvh`.
//
// HIERARCHY: one ROOT, JOINTs and End Sites, each with an OFFSET; CHANNELS per
// joint in any order and any subset (real files mix orders between joints).
// MOTION: "Frames:", "Frame Time:", then one line of channel values per frame.
// LF and CRLF line endings (also mixed) are accepted; names may contain spaces.
//
// Result: one character (named after the file) whose joints are the BVH joints
// in file order, End Sites included as joints without DOFs (named
// "<parent>_end"). Rest rotations are the identity and rest translations the
// OFFSETs, so the BVH's zero pose is Kinevo's rest pose. A joint's rotation
// channels "Zrotation Yrotation Xrotation" mean R = Rz * Ry * Rx, i.e. X is
// applied first: Kinevo's order XYZ (the listed order reversed). Position
// channels become translational DOFs added to the OFFSET.
//
// One clip (named after the file) with a linear key per frame on every
// channel, at t = f / frame_rate where frame_rate = 1 / Frame Time (snapped to
// the nearest integer when within 0.1%, so .0083333 plays at exactly 120 fps).
// Angles become radians; 2*pi wraps and Euler flips between frames are
// removed (each frame's rotation is re-expressed nearest to the previous one),
// so curves are continuous.
//
// Errors name the file and line: "walk.bvh line 212: expected 57 channel
// values, got 56".
#pragma once

#include <string>
#include <string_view>

#include "core/base/status.h"
#include "core/io/retarget/imported_motion.h"

namespace kinevo::core {

struct BvhImportOptions {
  // Metres per file unit; 0 guesses from the skeleton's rest height h (file
  // units): h < 3 metres, h < 60 CMU units (0.0254 / 0.45 m, the CMU
  // database's), h < 600 centimetres, else millimetres.
  float scale = 0.0f;
  size_t max_file_bytes = size_t{512} << 20;
  int max_joints = 1024;
  long long max_values = 200'000'000;  // frames x channels
};

// Reads a BVH file; the character and clip are named after the file's stem.
Expected<ImportResult> ImportBvh(const std::string& path, const BvhImportOptions& options = {});
// The same from text in memory; `name` is used in messages and for naming.
Expected<ImportResult> ImportBvhFromText(std::string_view text, const std::string& name,
                                         const BvhImportOptions& options = {});

// The unit guess of BvhImportOptions::scale for a rest height in file units.
float GuessBvhScale(float rest_height);

}  // namespace kinevo::core
