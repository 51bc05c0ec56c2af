// Automatic joint mapping between humanoid rigs of any naming convention:
// which source joint drives which target joint when a capture is retargeted.
//
// A rig is read the same way on both sides (FindRigRoles): every joint gets
// the body part its name says (normalised tokens: prefixes such as
// "mixamorig:", "CC_Base_", "DEF-", "J_Bip_", "Bip01 ", "RL_" stripped; side
// markers "L_", "_L", ".L", "Left", "l", "Lf", "L " read; part synonyms
// such as thigh / upper leg / up leg), and the hierarchy says which joints
// form the legs (the two long chains leaving the hips), the spine (from the
// hips to the chest, where the arms and the neck leave), the arms and the
// neck. Inside a chain, a joint named for a part takes it; a part no name
// claims is placed by the bone lengths (the thigh and shin are the two
// longest consecutive leg bones, the upper arm and forearm the two longest
// arm bones). Which chain is left comes from the names, else from the rest
// pose (left = up x forward, forward = heel to toe). Twist, share, roll,
// helper, IK, finger, toe-digit, facial and end bones are skipped. A rig
// whose names mean nothing is mapped by the hierarchy alone.
//
// AutoMap pairs the roles of the source with those of the target: hips with
// hips, the limbs part by part, the spine and neck chains end to end (first
// with first, chest with chest, the joints between spread evenly).
//
// Refusals (an Expected error naming what was found and how to give a map):
// no recognisable legs, two hips, a source that shares no role with the
// target.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/base/status.h"
#include "core/io/retarget/retarget.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

// One role of a rig: "hips", "spine.0", "chest", "neck.0", "head",
// "l_clavicle", "l_upper_arm", "l_forearm", "l_hand", "l_thigh", "l_shin",
// "l_foot", "l_toe" and the r_ side.
struct RigRole {
  std::string role;
  int joint = -1;
  // 1 when the name and the hierarchy agree, less when only one of them
  // placed the joint or the side came from the rest pose.
  float confidence = 0.0f;
  std::string reason;  // "name and hierarchy", "hierarchy: 2nd longest leg bone", ...
};

struct RigRoles {
  std::vector<RigRole> roles;  // in the order listed above
  int hips = -1;               // joint index
  std::vector<int> spine;      // hips (exclusive) to chest (exclusive), from the hips
  int chest = -1;
  std::vector<int> neck;  // chest (exclusive) to head (exclusive)
  int head = -1;
  glm::vec3 up{0.0f, 1.0f, 0.0f};  // the rest pose's up axis (a signed unit axis)
  bool sides_from_names = false;   // else from the rest pose
  std::vector<int> skipped;        // twist / finger / facial / end ... joints

  const RigRole* Find(std::string_view role) const {
    for (const RigRole& r : roles) {
      if (r.role == role) return &r;
    }
    return nullptr;
  }
};

// Reads the roles of `skeleton` (rest pose = DefaultPose). Errors: "no
// recognisable legs" (with the chains found) and "two hips".
Expected<RigRoles> FindRigRoles(const Skeleton& skeleton);

struct JointMapEntry {
  std::string target;       // target joint name
  std::string source;       // source joint name
  float confidence = 0.0f;  // the lower of the two sides' role confidences
  std::string reason;       // the source side's reason
};

struct AutoJointMap {
  std::vector<JointMapEntry> entries;        // in target joint order
  std::vector<std::string> unmapped_target;  // target joints with rotation DOFs left at rest
  std::vector<std::string> unmapped_source;  // source joints with DOFs that drive nothing
  std::vector<std::string> skipped_source;   // twist / finger / facial / end joints
  // Sum of the entries' confidences over the number of target joints with
  // rotation DOFs that have a role: 1 = every such joint mapped with
  // agreeing name and hierarchy.
  float confidence = 0.0f;
  glm::vec3 source_up{0.0f, 1.0f, 0.0f};

  JointMap ToJointMap() const;
};

// Maps `source` onto `target`. Fails with a message that says what was
// found (and that a map can be given by hand) when the source has no
// recognisable legs or two hips, or when no role is shared.
Expected<AutoJointMap> AutoMap(const Skeleton& source, const Skeleton& target);

// {"target joint": "source joint", ...}, sorted by target name, indented:
// the --map / "Save map..." file format that ParseJointMap reads back.
std::string JointMapToJson(const JointMap& map);

}  // namespace kinevo::core
