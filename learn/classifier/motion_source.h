// Where the classifier's motions come from besides project clips: motion
// captures (BVH) and glTF files retargeted onto the character a classifier
// reads, windows cut out of a long take, and the left/right mirror map of a
// skeleton from its DOF names. Shared by the dataset reader and
// `kinevo-cli classify`, so a capture is turned into features the same way
// for training and for recognition.
#pragma once

#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/io/retarget/retarget.h"
#include "core/skeleton/skeleton.h"
#include "learn/classifier/augment.h"

namespace kinevo::learn {

// A baked motion and the name it came under (the clip's or the file's).
struct NamedMotion {
  std::string name;
  core::BakedClip clip;
};

// core::DefaultJointMap(source, target) plus every joint whose name both
// skeletons share (Kinevo's own characters: the walker's "l_thigh" drives
// the humanoid's "l_thigh"; the default map only knows capture names).
core::JointMap JointMapByName(const core::Skeleton& source, const core::Skeleton& target);

// Reads any file core::ImportMotionFile reads (BVH, glTF / GLB, FBX,
// Collada, ...) and retargets every clip onto `target` (core/io/retarget)
// by `map`, or by JointMapByName when `map` is empty, then bakes it
// against `target`. Errors name the file (and its line or JSON path, from
// the importer).
core::Expected<std::vector<NamedMotion>> LoadCaptureMotions(const std::string& path,
                                                            const core::Skeleton& target,
                                                            const std::string& target_name,
                                                            const core::JointMap& map = {});

// Frames round(start * rate) .. round(end * rate) of `clip`, both ends
// included; end < 0 means the last frame. Fails (naming the times and the
// clip's duration) when the window is empty or lies outside the clip.
core::Expected<core::BakedClip> CutWindow(const core::BakedClip& clip, double start, double end);

// The sagittal mirror of a skeleton by its DOF names: "l_<joint>.<dof>"
// trades places with "r_<joint>.<dof>" (also "left"/"right" prefixes and
// "_l"/"_r" suffixes on the joint name); rotations about Y and Z and
// translations along X change sign (mirroring across the X = 0 plane keeps a
// flexion, reverses a twist, a sideways lean and a sideways step). A DOF
// without a partner maps to itself. section_pairs holds left_<s> <->
// right_<s> for the given section names.
MirrorMap MirrorMapFromNames(const core::Skeleton& skeleton,
                             const std::vector<std::string>& section_names = {});

}  // namespace kinevo::learn
