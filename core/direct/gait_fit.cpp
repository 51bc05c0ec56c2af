#include "core/direct/gait_fit.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "core/math/euler.h"

namespace kinevo::core::direct {

namespace {

int FindFirst(const Skeleton& s, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (int j = s.FindJoint(n); j >= 0) return j;
  return -1;
}

int RotationDof(const Skeleton& s, int joint, int axis) {
  return joint < 0 ? -1 : s.joint(joint).rotation_dof[axis];
}

}  // namespace

Expected<BipedJoints> BipedJoints::Find(const Skeleton& s, std::string_view character) {
  BipedJoints b;
  b.root = 0;
  b.root_translation = s.joint(0).translation_dof;
  const std::string who = "character '" + std::string(character) + "'";
  if (b.root_translation[0] < 0 || b.root_translation[2] < 0)
    return Status::Error(who + ": the root joint '" + s.joint(0).name +
                         "' has no tx/tz DOFs, so it cannot walk a path");
  const int legs[2][3] = {{FindFirst(s, {"l_thigh", "LeftUpLeg", "LeftHip"}),
                           FindFirst(s, {"l_knee", "LeftLeg", "LeftKnee"}),
                           FindFirst(s, {"l_ankle", "LeftFoot", "LeftAnkle"})},
                          {FindFirst(s, {"r_thigh", "RightUpLeg", "RightHip"}),
                           FindFirst(s, {"r_knee", "RightLeg", "RightKnee"}),
                           FindFirst(s, {"r_ankle", "RightFoot", "RightAnkle"})}};
  for (int side = 0; side < 2; ++side)
    for (int k = 0; k < 3; ++k) {
      if (legs[side][k] < 0)
        return Status::Error(who +
                             ": cannot find its legs (expected joints l_thigh, l_knee, "
                             "l_ankle and r_... or LeftUpLeg, LeftLeg, LeftFoot and "
                             "Right...)");
      b.legs[side][k] = legs[side][k];
    }
  b.right_arm = {FindFirst(s, {"r_upper_arm", "RightArm"}),
                 FindFirst(s, {"r_elbow", "RightForeArm"}), FindFirst(s, {"r_wrist", "RightHand"})};
  if (b.right_arm[0] < 0 || b.right_arm[1] < 0 || b.right_arm[2] < 0) b.right_arm = {-1, -1, -1};
  b.spine_pitch = RotationDof(s, FindFirst(s, {"spine", "Spine", "LowerBack"}), 0);
  b.neck_pitch = RotationDof(s, FindFirst(s, {"neck", "Neck"}), 0);
  const std::vector<glm::mat4> rest = s.Forward(s.DefaultPose());
  float lo = 1e30f, hi = -1e30f;
  for (const glm::mat4& m : rest) lo = std::min(lo, m[3].y), hi = std::max(hi, m[3].y);
  b.height = hi - lo;
  b.hip_height = rest[0][3].y - lo;
  if (!(b.height > 0.1f)) return Status::Error(who + ": its skeleton is flat (height < 10 cm)");
  return b;
}

void GaitCycle::PoseAt(float u, std::span<float> q) const {
  u -= std::floor(u);
  const float x = u * frames;
  const int k = std::min(static_cast<int>(x), frames - 1);
  const float w = x - k;
  const float* a = pose.data() + static_cast<size_t>(k) * dof_count;
  const float* b = a + dof_count;
  for (int d = 0; d < dof_count; ++d) q[d] = a[d] + (b[d] - a[d]) * w;
}

glm::vec2 GaitCycle::TravelAt(float u) const {
  u -= std::floor(u);
  const float x = u * frames;
  const int k = std::min(static_cast<int>(x), frames - 1);
  return glm::mix(travel[k], travel[k + 1], x - k);
}

std::array<bool, 2> GaitCycle::PlantedAt(float u) const {
  u -= std::floor(u);
  const int k = std::min(static_cast<int>(u * frames + 0.5f), frames);
  return planted[k];
}

Expected<GaitCycle> AnalyseGait(const Skeleton& skeleton, const BipedJoints& joints,
                                const Clip& clip, float rate) {
  const std::string where = "clip '" + clip.name + "'";
  const int dofs = skeleton.DofCount();
  const int total = std::max(2, static_cast<int>(std::lround(clip.duration * rate)) + 1);
  if (total > 200000) return Status::Error(where + ": longer than a gait cycle can be (> 3000 s)");
  const std::vector<int> channel_dof = ResolveDofChannels(clip, skeleton);
  std::vector<float> all(static_cast<size_t>(total) * dofs);
  for (int f = 0; f < total; ++f)
    SamplePose(clip, channel_dof, skeleton, std::min(f / rate, clip.duration),
               std::span<float>(all.data() + static_cast<size_t>(f) * dofs, dofs));

  int start = 0, frames = total - 1;
  if (!clip.loop) {
    // The lag whose poses repeat best, over the rotations below the root.
    std::vector<int> rot;
    for (int d = 0; d < dofs; ++d)
      if (skeleton.dof(d).joint != joints.root && IsRotation(skeleton.dof(d).kind))
        rot.push_back(d);
    auto diff = [&](int f, int g) {
      float e = 0.0f;
      for (int d : rot) {
        const float x = all[size_t(f) * dofs + d] - all[size_t(g) * dofs + d];
        e += x * x;
      }
      return e;
    };
    const int lo = static_cast<int>(0.6f * rate), hi = static_cast<int>(2.0f * rate);
    const int min_overlap = static_cast<int>(0.3f * rate);
    float best = 1e30f;
    int best_lag = -1;
    for (int lag = lo; lag <= hi && total - lag >= min_overlap; ++lag) {
      float e = 0.0f;
      for (int f = 0; f + lag < total; ++f) e += diff(f, f + lag);
      e /= static_cast<float>(total - lag);
      if (e < best) best = e, best_lag = lag;
    }
    if (best_lag < 0)
      return Status::Error(where + ": too short to hold a gait cycle (at least 0.9 s needed)");
    frames = best_lag;
    float best_start = 1e30f;
    for (int f = 0; f + best_lag < total; ++f)
      if (const float e = diff(f, f + best_lag); e < best_start) best_start = e, start = f;
  }
  if (frames < 4) return Status::Error(where + ": too short to hold a gait cycle");

  GaitCycle g;
  g.frames = frames;
  g.dof_count = dofs;
  g.period = frames / rate;
  g.pose.assign(all.begin() + static_cast<size_t>(start) * dofs,
                all.begin() + static_cast<size_t>(start + frames + 1) * dofs);
  // Close the loop: spread the end's mismatch over the cycle (root tx/tz are
  // replaced by the path later, so they keep their travel).
  for (int d = 0; d < dofs; ++d) {
    if (d == joints.root_translation[0] || d == joints.root_translation[2]) continue;
    const float miss = g.pose[size_t(frames) * dofs + d] - g.pose[d];
    for (int k = 0; k <= frames; ++k) g.pose[size_t(k) * dofs + d] -= miss * k / frames;
  }

  // Travel against the planted foot: the body moves by the root's motion
  // minus the stance ankle's (an in-place cycle moves its planted foot back,
  // a captured one moves its root forward; both give the same advance).
  std::vector<glm::vec2> root(frames + 1), travel(frames + 1, glm::vec2(0.0f));
  std::vector<std::array<glm::vec3, 2>> ankle(frames + 1), toe(frames + 1);
  // The ball of each foot (the ankle's first child): a rolling foot turns
  // about it after the heel lifts, when the ankle itself moves forward.
  int toe_joint[2];
  for (int side = 0; side < 2; ++side) {
    const std::vector<int> children = skeleton.Children(joints.legs[side][2]);
    toe_joint[side] = children.empty() ? joints.legs[side][2] : children[0];
  }
  std::vector<glm::mat4> global(skeleton.JointCount());
  float min_y[2] = {1e30f, 1e30f};
  for (int k = 0; k <= frames; ++k) {
    skeleton.Forward(std::span<const float>(g.pose.data() + size_t(k) * dofs, dofs), global);
    root[k] = {global[joints.root][3].x, global[joints.root][3].z};
    for (int s = 0; s < 2; ++s) {
      ankle[k][s] = glm::vec3(global[joints.legs[s][2]][3]);
      toe[k][s] = glm::vec3(global[toe_joint[s]][3]);
      min_y[s] = std::min(min_y[s], ankle[k][s].y);
    }
  }
  // Which foot is planted: first guess the lower one, which gives the
  // direction of travel; then take the foot moving backward faster against
  // the root along it (planted feet do, in place or captured), which does
  // not depend on the capture's floor being level.
  // A planted foot's step against the ground: of its ankle and its ball, the
  // one that moved back more along `forward` (heel down: the ankle; heel
  // up: the ball, about which the foot rolls while the ankle rises
  // forward); before the direction is known, the one that moved less.
  auto foot_step = [&](int k, int side, const glm::vec2* forward = nullptr) {
    const glm::vec2 a = glm::vec2(ankle[k + 1][side].x, ankle[k + 1][side].z) -
                        glm::vec2(ankle[k][side].x, ankle[k][side].z);
    const glm::vec2 b = glm::vec2(toe[k + 1][side].x, toe[k + 1][side].z) -
                        glm::vec2(toe[k][side].x, toe[k][side].z);
    if (forward) return glm::dot(a, *forward) <= glm::dot(b, *forward) ? a : b;
    return glm::dot(a, a) <= glm::dot(b, b) ? a : b;
  };
  for (int k = 0; k < frames; ++k) {
    const int stance = ankle[k][0].y <= ankle[k][1].y ? 0 : 1;
    travel[k + 1] = travel[k] + (root[k + 1] - root[k]) - foot_step(k, stance);
  }
  glm::vec2 forward = travel[frames] - travel[0];
  if (glm::length(forward) > 1e-6f) {
    forward = glm::normalize(forward);
    for (int k = 0; k < frames; ++k) {
      const glm::vec2 body = root[k + 1] - root[k];
      const float back0 = glm::dot(foot_step(k, 0, &forward) - body, forward);
      const float back1 = glm::dot(foot_step(k, 1, &forward) - body, forward);
      const int stance = back0 <= back1 ? 0 : 1;
      travel[k + 1] = travel[k] + body - foot_step(k, stance, &forward);
    }
  }
  const glm::vec2 advance = travel[frames] - travel[0];
  g.advance = glm::length(advance);
  if (g.advance < 0.05f)
    return Status::Error(where + ": does not travel (the body moves " + std::to_string(g.advance) +
                         " m per cycle against its planted foot)");
  g.heading = advance / g.advance;
  const glm::vec2 right{-g.heading.y, g.heading.x};
  g.travel.resize(frames + 1);
  for (int k = 0; k <= frames; ++k)
    g.travel[k] = {glm::dot(travel[k], g.heading), glm::dot(travel[k], right)};
  float lowest = 1e30f;
  for (int k = 0; k < frames; ++k) {
    const float both = std::max(ankle[k][0].y - min_y[0], ankle[k][1].y - min_y[1]);
    if (both < lowest) lowest = both, g.stand_phase = static_cast<float>(k) / frames;
  }
  g.planted.resize(frames + 1);
  for (int k = 0; k <= frames; ++k)
    for (int s = 0; s < 2; ++s) {
      const int k1 = std::min(k + 1, frames), k0 = k1 - 1;
      auto ground = [&](int i) {
        return glm::vec2(ankle[i][s].x, ankle[i][s].z) - root[i] + travel[i];
      };
      const float speed = glm::distance(ground(k1), ground(k0)) * rate;
      g.planted[k][s] = ankle[k][s].y < min_y[s] + 0.05f && speed < 0.25f;
    }
  return g;
}

void TurnRoot(const Skeleton& skeleton, int root, float yaw, std::span<float> q,
              glm::vec3* previous) {
  const Joint& j = skeleton.joint(root);
  const glm::quat local = skeleton.LocalTransform(root, q).rotation;
  const glm::quat turned = glm::angleAxis(yaw, glm::vec3(0, 1, 0)) * local;
  const glm::quat euler = glm::inverse(j.rest_rotation) * turned;
  const glm::vec3 angles = QuatToEulerNear(j.order, euler, *previous);
  for (int axis = 0; axis < 3; ++axis)
    if (j.rotation_dof[axis] >= 0) q[j.rotation_dof[axis]] = angles[axis];
  *previous = angles;
}

}  // namespace kinevo::core::direct
