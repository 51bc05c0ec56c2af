// Retargeting: moving a clip from the skeleton it was captured on (a BVH or
// glTF import) onto another skeleton (the bundled humanoid), by a map of
// joint names.
//
// Method (per frame, per mapped target joint j with source joint s(j)):
//   0. Up: the source's up axis is its spine direction at rest (the source of
//      the target's highest mapped joint minus that of its lowest, snapped to
//      a signed axis), so Z-up captures come in standing; U turns it to +Y.
//   1. Facing: C is U followed by the turn about +Y that takes the source's
//      left direction at rest (its left thigh minus its right thigh, in the
//      ground plane) to the target's; the whole source motion is seen
//      through C.
//   2. Rest alignment: A_j is the shortest rotation taking the target bone
//      (j to its first mapped descendant) onto the source bone at rest, so a
//      T-pose capture drives an arms-down character correctly.
//   3. World-space rotation transfer: the target joint's model rotation is
//        G_t(j) = C R_s(t) R_s(rest)^-1 C^-1 * A_j * G_t(j, rest)
//      i.e. the source joint's rotation away from its rest, applied to the
//      aligned target joint. Unmapped target joints keep their rest.
//   4. DOFs: the joint's local rotation (relative to its parent as actually
//      reached) is expressed in its Euler order nearest to the previous frame
//      (continuous), locked axes are dropped and values clamped to the limits.
//   5. The root moves as the source hips do from their first frame (through
//      C), scaled by the ratio of the leg lengths (thigh to knee to ankle,
//      where l_thigh / l_knee / l_ankle and the r_ side are mapped; else the
//      roots' rest heights above their lowest joints): the first frame is
//      taken to stand at the target's rest height (captures' rest poses
//      often float at the origin). Units cancel in the ratio, so cm, m and
//      inch captures give the same motion.
// The target is taken as Y up; foot contact is not enforced (no IK).
#pragma once

#include <map>
#include <string>
#include <string_view>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

// Target joint name -> source joint name.
using JointMap = std::map<std::string, std::string>;

// The automatic map (core/io/retarget/rig_map.h, AutoMap) without its
// confidences; empty when AutoMap refuses the rig (RetargetClip then says
// the map maps no joint). Callers that report or may refuse call AutoMap.
JointMap DefaultJointMap(const Skeleton& source, const Skeleton& target);

// A user map: a JSON object {"target joint": "source joint", ...}. Errors name
// the file and the JSON path.
Expected<JointMap> ParseJointMap(std::string_view json, const std::string& name);
Expected<JointMap> LoadJointMap(const std::string& path);

struct RetargetOptions {
  bool align_facing = true;       // step 1
  bool align_rest = true;         // step 2
  bool clamp_to_limits = true;    // step 4
  bool scale_root_motion = true;  // step 5's height ratio (else 1)
};

// `source_clip` animates `source`; the result animates `target` and is
// attributed to `target_character`, with the source's name, duration and
// frame rate and a key per source frame on every rotational DOF of a mapped
// joint and on the root's translations. Fails when the map names joints that
// do not exist or maps no joint at all.
Expected<Clip> RetargetClip(const Clip& source_clip, const Skeleton& source, const Skeleton& target,
                            const std::string& target_character, const JointMap& map,
                            const RetargetOptions& options = {});

}  // namespace kinevo::core
