// The draw-ahead pad (or a gamepad's stick) as a driver of a character
// (issue 12: "the pen's x / y are two DIM dimensions, so the pad can also
// drive a character (a hand's IK target, the hips' path)"). Headless
// (kinevo_editor); docs/PAD.md, "Driving a character".
//
// A 2D point in canvas units ((0, 0) top left, (1, 1) bottom right) becomes
// values of the character's DOFs, which the editor feeds to the pose
// pipeline's stage 3 (EditorState::live_drive: "values the user drives live
// from a channel"), so the viewport, the MoGen mode's Train and Supervise
// and its take-over all see them as the user's input:
//
//   right hand / left hand  the canvas is a frontal plane in front of the
//              character's chest, sized by the arm's reach L (upper arm +
//              forearm at rest): 2 L wide, 1.8 L high, its top 0.6 L above
//              the chest, 0.5 L ahead of it, facing where the feet point, as
//              seen from the front (the canvas's right is the character's
//              left); the point is the hand's IK target, solved two-bone
//              (upper arm, forearm, hand; elbow down and back) from the pose
//              shown now. Writes the arm's rotational DOFs. Most of the
//              plane is in reach; its far corners stretch the arm toward
//              the point.
//   hips path  the canvas is the ground seen from above, 6 m × 6 m about
//              the character's origin (canvas x = +x, canvas y = +z, toward
//              the default camera); the hips' x / z translation follow the
//              point, and their heading turns toward the direction of travel
//              (at most 360°/s, only while the point moves faster than
//              0.25 m/s, so a pause keeps the heading). Writes tx, tz, ry.
//
// The rig's parts come from core::FindRigRoles, so any humanoid naming
// works; a character without the part is refused with a message that says
// what is missing. Deterministic: the same points and dt give the same DOFs.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "core/base/status.h"
#include "core/skeleton/skeleton.h"
#include "ui/pose/pose_pipeline.h"

namespace kinevo::ui {

enum class PadTarget : uint8_t { kNone, kRightHand, kLeftHand, kHips };
// "none", "right hand", "left hand", "hips path".
const char* PadTargetName(PadTarget target);
// The targets in the panel's order.
std::span<const PadTarget> PadTargets();

class PadDrive {
 public:
  // The frontal plane in arm reaches and the ground square in metres (see
  // the file comment).
  static constexpr float kPlaneWidth = 2.0f;
  static constexpr float kPlaneHeight = 1.8f;
  static constexpr float kPlaneTop = 0.6f;    // above the chest
  static constexpr float kPlaneAhead = 0.5f;  // in front of the chest
  static constexpr float kGroundSize = 6.0f;
  static constexpr float kTurnRate = 6.2831853f;  // radians per second
  static constexpr float kTurnSpeed = 0.25f;      // m/s below which the heading holds

  PadTarget target() const { return target_; }
  int character() const { return character_; }
  // Chooses what the point drives (kNone: nothing) on character `character`
  // of `skeleton`; resets the heading. Refused (target stays kNone) with a
  // message when the rig has no such part or no translation to move.
  core::Status SetTarget(PadTarget target, int character, const core::Skeleton& skeleton);

  // The DOF values for point p (canvas units, clamped to [0, 1]) after dt
  // seconds, given the pose the character shows now (`pose`, its DOF count).
  // `moving`: the point is live (pen down, autopilot drawing, stick off
  // centre); a still point keeps the heading. Replaces `out`. With kNone, or
  // a skeleton that no longer matches, `out` is empty.
  void Apply(const core::Skeleton& skeleton, std::span<const float> pose, glm::vec2 p, float dt,
             bool moving, std::vector<DofValue>& out);

  // The last hand target (model space) and the IK's distance from it, metres
  // (hand targets only; 0 before the first Apply). For tests and the panel.
  glm::vec3 last_target() const { return last_target_; }
  float last_error() const { return last_error_; }
  // The DOFs Apply writes, by index.
  const std::vector<int>& dofs() const { return dofs_; }
  // The arm's reach L, metres (hand targets; 0 otherwise).
  float reach() const { return reach_; }

 private:
  PadTarget target_ = PadTarget::kNone;
  int character_ = -1;
  int dof_count_ = 0;
  std::vector<int> chain_;  // upper arm, forearm, hand (hand targets)
  int chest_ = -1, hips_ = -1;
  int feet_[4] = {-1, -1, -1, -1};  // l heel/foot, l toe, r heel/foot, r toe: the facing
  int tx_ = -1, tz_ = -1, ry_ = -1;
  float reach_ = 0.0f;
  float side_ = 1.0f;  // +1 right, -1 left: which way the elbow's pole leans
  std::vector<int> dofs_;
  bool have_last_ = false;
  glm::vec2 last_ground_{0.0f};
  float heading_ = 0.0f;
  glm::vec3 last_target_{0.0f};
  float last_error_ = 0.0f;
  std::vector<float> q_;  // scratch pose
};

}  // namespace kinevo::ui
