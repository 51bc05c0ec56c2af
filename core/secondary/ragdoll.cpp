#include "core/secondary/ragdoll.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/quaternion.hpp>

#include "core/clip/key_reduction.h"
#include "core/clip/modifier_bake.h"
#include "core/math/euler.h"
#include "core/secondary/spring_chain.h"

namespace kinevo::core::secondary {

namespace {

std::string Num(float v) {
  return SettingNumber(v);
}

// The body as particles at the joints, and the pose fit back from them.
class Body {
 public:
  explicit Body(const Skeleton& skeleton) : skeleton_(skeleton) {
    const int n = skeleton.JointCount();
    children_.resize(n);
    for (int j = 0; j < n; ++j)
      if (int p = skeleton.joint(j).parent; p >= 0) children_[p].push_back(j);
    length_.resize(n, 0.0f);
    for (int j = 0; j < n; ++j) length_[j] = glm::length(skeleton.joint(j).rest_translation);
    global_.resize(n);
  }

  void Positions(std::span<const float> q, std::vector<glm::vec3>& x) {
    skeleton_.Forward(q, global_);
    x.resize(global_.size());
    for (size_t j = 0; j < x.size(); ++j) x[j] = glm::vec3(global_[j][3]);
  }

  // Restores bone lengths (equal masses: each end moves half) and the
  // ground contact.
  void Constrain(std::vector<glm::vec3>& x, std::vector<glm::vec3>& x_prev, float contact,
                 float friction) const {
    const int n = skeleton_.JointCount();
    for (int j = 0; j < n; ++j) {
      const int p = skeleton_.joint(j).parent;
      if (p < 0 || length_[j] < 1e-4f) continue;
      const glm::vec3 d = x[j] - x[p];
      const float len = glm::length(d);
      if (len < 1e-9f) continue;
      const glm::vec3 corr = (0.5f * (len - length_[j]) / len) * d;
      x[j] -= corr;
      x[p] += corr;
    }
    for (int j = 0; j < n; ++j) {
      if (x[j].y >= contact) continue;
      x[j].y = contact;
      // Friction: the sliding part of this substep's move shrinks.
      x_prev[j].x += (x[j].x - x_prev[j].x) * friction;
      x_prev[j].z += (x[j].z - x_prev[j].z) * friction;
    }
  }

  // Fits q (starting from its current values) to the positions x: the root's
  // translation DOFs put the root at x[root]; each joint with children turns
  // toward them (the mean of the swings, twice); every DOF clamped. Then x
  // becomes the FK of the fitted pose.
  void Fit(std::vector<glm::vec3>& x, std::span<float> q) {
    const int n = skeleton_.JointCount();
    for (int j = 0; j < n; ++j) {
      const Joint& joint = skeleton_.joint(j);
      const int p = joint.parent;
      const glm::quat parent_rot =
          p >= 0 ? glm::quat_cast(glm::mat3(global_[p])) : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
      const glm::vec3 parent_pos = p >= 0 ? glm::vec3(global_[p][3]) : glm::vec3(0.0f);
      if (p < 0) {
        const glm::vec3 want = x[j] - joint.rest_translation;
        for (int axis = 0; axis < 3; ++axis)
          if (int d = joint.translation_dof[axis]; d >= 0)
            q[d] = skeleton_.dof(d).Clamp(want[axis]);
      }
      Transform local = skeleton_.LocalTransform(j, q);
      const glm::vec3 pos = parent_pos + parent_rot * local.translation;
      glm::quat rot = parent_rot * local.rotation;
      bool turned = false;
      for (int pass = 0; pass < 2 && !children_[j].empty(); ++pass) {
        glm::vec3 sum(0.0f);
        int count = 0;
        for (int c : children_[j]) {
          if (length_[c] < 1e-4f) continue;
          const glm::vec3 w = rot * skeleton_.joint(c).rest_translation;
          const glm::vec3 u = x[c] - pos;
          if (glm::length(u) < 1e-9f) continue;
          const glm::quat s = glm::rotation(glm::normalize(w), glm::normalize(u));
          sum += glm::angle(s) * glm::axis(s);
          ++count;
        }
        if (count == 0) break;
        const glm::vec3 mean = sum / float(count);
        const float angle = glm::length(mean);
        if (angle > 1e-7f) rot = glm::normalize(glm::angleAxis(angle, mean / angle) * rot);
        turned = true;
      }
      if (turned && (joint.rotation_dof[0] >= 0 || joint.rotation_dof[1] >= 0 ||
                     joint.rotation_dof[2] >= 0)) {
        const glm::quat dof_rot =
            glm::inverse(joint.rest_rotation) * glm::inverse(parent_rot) * rot;
        glm::vec3 previous(0.0f);
        for (int axis = 0; axis < 3; ++axis)
          if (joint.rotation_dof[axis] >= 0) previous[axis] = q[joint.rotation_dof[axis]];
        const glm::vec3 angles = QuatToEulerNear(joint.order, dof_rot, previous);
        for (int axis = 0; axis < 3; ++axis)
          if (int d = joint.rotation_dof[axis]; d >= 0) q[d] = skeleton_.dof(d).Clamp(angles[axis]);
        local = skeleton_.LocalTransform(j, q);
      }
      // This joint's model transform from the fitted values, for its children.
      glm::mat4 m = glm::mat4_cast(parent_rot * local.rotation);
      m[3] = glm::vec4(parent_pos + parent_rot * local.translation, 1.0f);
      global_[j] = m;
      x[j] = glm::vec3(m[3]);
    }
  }

 private:
  const Skeleton& skeleton_;
  std::vector<std::vector<int>> children_;
  std::vector<float> length_;
  std::vector<glm::mat4> global_;
};

}  // namespace

std::string RagdollProblem(const RagdollSettings& s) {
  std::string p;
  if (!(p = RangeProblem("duration", s.duration, 0.1f, 30.0f)).empty()) return p;
  if (!(p = RangeProblem("radius", s.radius, 0.0f, 1.0f)).empty()) return p;
  if (!(p = RangeProblem("friction", s.friction, 0.0f, 1.0f)).empty()) return p;
  if (!(p = RangeProblem("gravity", s.gravity, 0.0f, 100.0f)).empty()) return p;
  if (!(p = RangeProblem("drag", s.drag, 0.0f, 100.0f)).empty()) return p;
  if (!(p = RangeProblem("ground", s.ground, -100.0f, 100.0f)).empty()) return p;
  if (s.iterations < 1 || s.iterations > 32)
    return "iterations " + std::to_string(s.iterations) + " is outside [1, 32]";
  return "";
}

Expected<RagdollFall> BakeRagdoll(const Clip& input, const Skeleton& skeleton, float start,
                                  const RagdollSettings& settings) {
  if (std::string p = RagdollProblem(settings); !p.empty()) return Status::Error("ragdoll: " + p);
  if (Status s = ValidateClip(input, skeleton); !s.ok()) return s;
  if (!(start >= 0.0f && start <= input.duration))
    return Status::Error("ragdoll: start " + Num(start) + " s is outside clip '" + input.name +
                         "' (0 to " + Num(input.duration) + " s)");
  const Clip clip = WithModifiersBaked(input);
  const std::vector<int> dof_channel = ResolveDofChannels(clip, skeleton);
  const int dofs = skeleton.DofCount();
  std::vector<float> q(dofs), q_prev(dofs);
  SamplePose(clip, dof_channel, skeleton, start, q);
  SamplePose(clip, dof_channel, skeleton, std::max(0.0f, start - kSubstep), q_prev);

  Body body(skeleton);
  std::vector<glm::vec3> x, x_prev;
  body.Positions(q_prev, x_prev);
  body.Positions(q, x);
  if (start < kSubstep) x_prev = x;  // no earlier motion to inherit

  RagdollFall fall;
  float contact = settings.ground + settings.radius;
  for (const glm::vec3& p : x) contact = std::min(contact, p.y);
  fall.contact_height = contact;
  fall.lowest = contact;

  const int substeps = static_cast<int>(std::ceil(settings.duration / kSubstep - 1e-4f));
  const float h2 = kSubstep * kSubstep;
  const int lift_dof = skeleton.joint(0).translation_dof[1];
  const float keep = 1.0f / (1.0f + kSubstep * settings.drag);
  const glm::vec3 gravity(0.0f, -settings.gravity, 0.0f);
  std::vector<float> poses(static_cast<size_t>(substeps + 1) * dofs);
  std::copy(q.begin(), q.end(), poses.begin());
  float lowest = 1e30f;
  for (int s = 1; s <= substeps; ++s) {
    for (size_t j = 0; j < x.size(); ++j) {
      const glm::vec3 v = (x[j] - x_prev[j]) * keep;
      x_prev[j] = x[j];
      x[j] += v + gravity * h2;
    }
    for (int it = 0; it < settings.iterations; ++it)
      body.Constrain(x, x_prev, contact, settings.friction);
    body.Fit(x, q);
    // The fitted pose may dip a joint under the ground where the limits
    // would not let the body follow the contact: lift the whole body.
    float low = 1e30f;
    for (const glm::vec3& p : x) low = std::min(low, p.y);
    if (low < contact && lift_dof >= 0) {
      const float before = q[lift_dof];
      q[lift_dof] = skeleton.dof(lift_dof).Clamp(before + (contact - low));
      // x_prev moves too: the lift is a correction, not a bounce.
      const float lift = q[lift_dof] - before;
      for (size_t j = 0; j < x.size(); ++j) {
        x[j].y += lift;
        x_prev[j].y += lift;
      }
    }
    std::copy(q.begin(), q.end(), poses.begin() + static_cast<size_t>(s) * dofs);
    for (const glm::vec3& p : x) lowest = std::min(lowest, p.y);
    if (s == substeps) {
      float fastest = 0.0f;
      for (size_t j = 0; j < x.size(); ++j)
        fastest = std::max(fastest, glm::length(x[j] - x_prev[j]) / kSubstep);
      fall.final_speed = fastest;
    }
  }
  fall.lowest = lowest;

  // Keys: the clip's before `start`, linear frame keys up to `start`, the
  // fall's frames after.
  Clip out = clip;
  out.duration = start + settings.duration;
  const float rate = clip.frame_rate;
  Clip tail;  // the fall's keys alone, for key reduction
  tail.duration = out.duration;
  tail.frame_rate = rate;
  const int fall_frames = static_cast<int>(std::floor(settings.duration * rate + 0.5f));
  for (int d = 0; d < dofs; ++d) {
    std::vector<Key> keys;
    for (int f = 0; f <= fall_frames; ++f) {
      const float t = std::min(f / rate, settings.duration);
      float u = t / kSubstep;
      if (std::abs(u - std::round(u)) < 1e-3f) u = std::round(u);
      const int s0 = std::min(substeps, static_cast<int>(std::floor(u)));
      const int s1 = std::min(substeps, s0 + 1);
      const float a = std::clamp(u - s0, 0.0f, 1.0f);
      const float v = poses[size_t(s0) * dofs + d] * (1 - a) + poses[size_t(s1) * dofs + d] * a;
      if (!keys.empty() && start + t <= keys.back().time) continue;
      keys.push_back(MakeKey(start + t, v, Interpolation::kLinear));
    }
    tail.GetOrAddChannel(skeleton.dof(d).name).curve = Curve(std::move(keys));
  }
  ReduceClipKeys(tail, skeleton, {1e-4f, 1e-4f});
  for (Channel& c : tail.channels) {
    Channel& target = out.GetOrAddChannel(c.target);
    const Channel* original = nullptr;
    if (int i = clip.FindChannel(c.target); i >= 0) original = &clip.channels[i];
    std::vector<Key> keys;
    if (original != nullptr) {
      float last = -1.0f;
      for (const Key& k : original->curve.keys())
        if (k.time < start - 1e-6f) {
          keys.push_back(k);
          last = k.time;
        }
      // Frame keys between the last kept key and the start keep the motion
      // the old segment made there.
      if (last >= 0.0f)
        for (int f = 0; f / rate < start - 1e-6f; ++f) {
          const float t = f / rate;
          if (t <= last + 1e-6f) continue;
          keys.push_back(MakeKey(t, original->curve.Evaluate(t), Interpolation::kLinear));
        }
      if (!keys.empty() && keys.back().interpolation != Interpolation::kLinear &&
          keys.back().interpolation != Interpolation::kConstant) {
        // The segment into the fall's first key is a straight line.
        Key k = keys.back();
        k.interpolation = Interpolation::kLinear;
        keys.back() = k;
      }
    }
    for (const Key& k : c.curve.keys()) keys.push_back(k);
    Curve curve(std::move(keys));
    target.curve = std::move(curve);
  }
  fall.clip = std::move(out);
  return fall;
}

}  // namespace kinevo::core::secondary
