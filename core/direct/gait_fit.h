// Motion solving of paper 002 for one character: a captured or keyed gait
// cycle is analysed once (its period, its root advance per cycle measured
// against the planted foot, which foot is planted when), then fitted to a
// planned trajectory by cycle extension (the cycle repeated, each repeat
// shifted by the advance: Q'(t) = Q(t) . (n (q(t+T) - q(t)), ...)) and
// displacement mapping (the root moved onto the path and turned to its
// heading: Q'(t) = Q(t) (+) (U(t), V(t))). The stride is the captured one:
// the cadence follows the speed. Mode overlays (span, duck, nod, skip,
// handshake, wait) edit the fitted pose; feet are then planted by IK.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/direct/collision.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core::direct {

// The joints and DOFs of a biped that solving touches, found by name
// (Kinevo's humanoid and walker: hips, l_thigh/l_knee/l_ankle...; CMU and
// most BVH: Hips, LeftUpLeg/LeftLeg/LeftFoot...).
struct BipedJoints {
  int root = 0;
  std::array<int, 3> root_translation{-1, -1, -1};  // tx, ty, tz DOFs
  std::array<std::array<int, 3>, 2> legs{};         // [left, right] x (hip, knee, ankle)
  std::array<int, 3> right_arm{-1, -1, -1};         // shoulder-side, elbow, wrist; -1 if absent
  int spine_pitch = -1;                             // DOF bending the trunk forward, -1 if absent
  int neck_pitch = -1;                              // DOF nodding the head, -1 if absent
  float height = 1.75f;                             // highest joint at rest above the lowest
  float hip_height = 0.9f;                          // the root's rest height above the feet

  static Expected<BipedJoints> Find(const Skeleton& skeleton, std::string_view character);
};

// A gait cycle read from a baked clip.
struct GaitCycle {
  float period = 1.0f;            // seconds per cycle (two steps)
  float advance = 1.0f;           // metres the body travels per cycle against the planted feet
  glm::vec2 heading{0.0f, 1.0f};  // travel direction of the source in its model space (x, z)
  int frames = 0;                 // samples in the cycle, pose[frames] == pose[0]
  int dof_count = 0;
  std::vector<float> pose;  // (frames + 1) x dof_count source poses
  // Ground-relative root travel at each sample, in the cycle's frame
  // (x = forward along heading, y = to the right), starting at (0, 0).
  std::vector<glm::vec2> travel;
  // Whether each foot is planted at each sample: its ankle within 5 cm of
  // its lowest and moving less than 0.25 m/s against the ground.
  std::vector<std::array<bool, 2>> planted;
  // The phase at which both feet are lowest together: the pose a character
  // settles into when it stops (a paused stride, not the skeleton's rest
  // pose, which for a capture is often a T-pose).
  float stand_phase = 0.0f;

  // The source pose at cycle phase u in [0, 1) (linear between samples).
  void PoseAt(float u, std::span<float> q) const;
  glm::vec2 TravelAt(float u) const;
  std::array<bool, 2> PlantedAt(float u) const;
};

// A looping clip is one cycle; otherwise the cycle is the window whose end
// repeats its start best (lags of 0.6-2.0 s, rotations below the root).
// Fails when the clip is shorter than a cycle or nothing repeats.
// The clip is sampled at `rate` Hz; a window's end is blended into its start
// (the mismatch spread linearly over the cycle) so repeats join smoothly.
Expected<GaitCycle> AnalyseGait(const Skeleton& skeleton, const BipedJoints& joints,
                                const Clip& clip, float rate = 60.0f);

// Writes the root's rotational DOFs so its rotation is `yaw` (radians about
// +Y) applied on top of what q holds, staying near `previous` (Euler angles,
// for continuity).
void TurnRoot(const Skeleton& skeleton, int root, float yaw, std::span<float> q,
              glm::vec3* previous);

}  // namespace kinevo::core::direct
