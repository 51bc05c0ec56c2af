// A small hand-checkable skeleton for the evolve tests: a hip (translating
// along Z and Y, rotating about X) 1 m above the floor, a knee 0.5 m below
// it, an ankle 0.5 m below the knee. With hip angle a and knee angle 0 the
// ankle is at (0, ty + 1 - cos a, tz - sin a): a = -pi/2 swings it forward
// (+Z) to hip height.
#pragma once

#include <cmath>
#include <vector>

#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"
#include "evolve/fitness/candidate.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::evolve::testing {

inline constexpr float kPi = 3.14159265358979f;

struct Leg {
  core::Skeleton skeleton;
  int hip = 0, knee = 1, ankle = 2;                 // joints
  int tz = -1, ty = -1, hip_rx = -1, knee_rx = -1;  // DOFs
};

inline Leg MakeLeg() {
  Leg leg;
  core::SkeletonBuilder s;
  const glm::quat id(1.0f, 0.0f, 0.0f, 0.0f);
  s.AddJoint("hip", -1, {0.0f, 1.0f, 0.0f}, id, core::RotationOrder::kXYZ,
             {{core::DofKind::kTranslateZ, -5.0f, 5.0f, 0.0f},
              {core::DofKind::kTranslateY, -1.0f, 2.0f, 0.0f},
              {core::DofKind::kRotateX, -2.0f, 2.0f, 0.0f}});
  s.AddJoint("knee", 0, {0.0f, -0.5f, 0.0f}, id, core::RotationOrder::kXYZ,
             {{core::DofKind::kRotateX, 0.0f, 2.5f, 0.0f}});
  s.AddJoint("ankle", 1, {0.0f, -0.5f, 0.0f}, id, core::RotationOrder::kXYZ, {});
  leg.skeleton = s.Build().value();
  leg.tz = leg.skeleton.FindDof("hip.tz");
  leg.ty = leg.skeleton.FindDof("hip.ty");
  leg.hip_rx = leg.skeleton.FindDof("hip.rx");
  leg.knee_rx = leg.skeleton.FindDof("knee.rx");
  return leg;
}

// A Candidate over explicit per-frame poses (no curves), for testing terms
// on hand-computed motions.
struct ManualCandidate {
  core::BakedClip motion;
  std::vector<glm::mat4> globals;
  Candidate candidate;
  const Genome* genome = nullptr;

  ManualCandidate(const core::Skeleton& skeleton, const std::vector<std::vector<float>>& poses,
                  float frame_rate) {
    std::vector<float> values;
    for (const std::vector<float>& q : poses) values.insert(values.end(), q.begin(), q.end());
    motion =
        core::BakedClip::FromFrames(frame_rate, skeleton.DofCount(), {}, std::move(values)).value();
    const size_t j = static_cast<size_t>(skeleton.JointCount());
    globals.resize(poses.size() * j);
    for (size_t f = 0; f < poses.size(); ++f) {
      skeleton.Forward(motion.Pose(static_cast<int>(f)),
                       std::span<glm::mat4>(globals.data() + f * j, j));
    }
    candidate.skeleton = &skeleton;
    candidate.motion = &motion;
    candidate.globals = globals;
    candidate.duration = static_cast<float>(poses.size() - 1) / frame_rate;
  }
  ManualCandidate(const ManualCandidate&) = delete;
};

// Poses of the leg from per-frame values of one DOF (others at 0).
inline std::vector<std::vector<float>> PosesOf(const Leg& leg, int dof,
                                               const std::vector<float>& values) {
  std::vector<std::vector<float>> poses;
  for (float v : values) {
    std::vector<float> q = leg.skeleton.DefaultPose();
    q[static_cast<size_t>(dof)] = v;
    poses.push_back(q);
  }
  return poses;
}

}  // namespace kinevo::evolve::testing
