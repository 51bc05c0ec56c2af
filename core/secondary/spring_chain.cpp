#include "core/secondary/spring_chain.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/quaternion.hpp>

#include "core/clip/key_reduction.h"
#include "core/math/euler.h"

namespace kinevo::core::secondary {

namespace {

std::string Num(float v) {
  return SettingNumber(v);
}

glm::vec3 Position(const glm::mat4& m) {
  return glm::vec3(m[3]);
}
glm::quat Rotation(const glm::mat4& m) {
  return glm::normalize(glm::quat_cast(glm::mat3(m)));
}
glm::mat4 ToMatrix(const Transform& t) {
  glm::mat4 m = glm::mat4_cast(t.rotation);
  m[3] = glm::vec4(t.translation, 1.0f);
  return m;
}

}  // namespace

std::string SettingNumber(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string RangeProblem(const char* what, float v, float lo, float hi) {
  if (std::isfinite(v) && v >= lo && v <= hi) return "";
  return std::string(what) + " " + SettingNumber(v) + " is outside [" + SettingNumber(lo) + ", " +
         SettingNumber(hi) + "]";
}

std::string ChainProblem(const SpringChain& chain) {
  std::string p;
  if (!(p = RangeProblem("stiffness", chain.stiffness, 0.0f, 10000.0f)).empty()) return p;
  if (!(p = RangeProblem("damping", chain.damping, 0.0f, 1000.0f)).empty()) return p;
  if (!(p = RangeProblem("gravity", chain.gravity, 0.0f, 100.0f)).empty()) return p;
  if (!(p = RangeProblem("mass", chain.mass, 0.001f, 100.0f)).empty()) return p;
  // The stiffest mode of a chain of equal links is about 2 omega
  // (omega = sqrt(k / m)); h * 2 omega <= 1 keeps the explicit spring well
  // inside its stability limit (2) at the fixed substep, and h * c / m <= 1
  // the damper.
  const float omega_max = 0.5f / kSubstep;
  if (chain.stiffness / chain.mass > omega_max * omega_max)
    return "stiffness / mass " + Num(chain.stiffness / chain.mass) + " is above " +
           Num(omega_max * omega_max) + " (the chain would ring faster than the 240 Hz substep)";
  const float damping_max = 1.0f / kSubstep;
  if (chain.damping / chain.mass > damping_max)
    return "damping / mass " + Num(chain.damping / chain.mass) + " is above " + Num(damping_max) +
           " (the damper would overshoot within one 240 Hz substep)";
  if (chain.joints.size() < 2 || chain.joints.size() > size_t(kMaxChainLinks) + 1)
    return "expected 2 to " + std::to_string(kMaxChainLinks + 1) + " joints, got " +
           std::to_string(chain.joints.size());
  return "";
}

Expected<ResolvedChain> ResolveChain(const SpringChain& chain, const Skeleton& skeleton) {
  const std::string where = "spring chain '" + chain.name + "': ";
  if (std::string p = ChainProblem(chain); !p.empty()) return Status::Error(where + p);
  ResolvedChain r;
  for (size_t i = 0; i < chain.joints.size(); ++i) {
    const int j = skeleton.FindJoint(chain.joints[i]);
    if (j < 0)
      return Status::Error(where + "character '" + chain.character + "' has no joint '" +
                           chain.joints[i] + "'");
    if (i > 0 && skeleton.joint(j).parent != r.joints.back())
      return Status::Error(where + "joint '" + chain.joints[i] + "' is not a child of '" +
                           chain.joints[i - 1] + "'");
    r.joints.push_back(j);
  }
  for (size_t i = 0; i + 1 < r.joints.size(); ++i) {
    const Joint& turning = skeleton.joint(r.joints[i]);
    if (turning.rotation_dof[0] < 0 && turning.rotation_dof[1] < 0 && turning.rotation_dof[2] < 0)
      return Status::Error(where + "joint '" + turning.name + "' has no rotation DOF to turn");
    const float length = glm::length(skeleton.joint(r.joints[i + 1]).rest_translation);
    if (!(length > 1e-3f))
      return Status::Error(where + "the link from '" + turning.name + "' to '" +
                           chain.joints[i + 1] + "' is shorter than 1 mm");
    r.lengths.push_back(length);
  }
  r.anchor_parent = skeleton.joint(r.joints[0]).parent;
  return r;
}

double ChainEnergy(const SpringChain& chain, const ChainDrive& drive, const ChainState& state) {
  double e = 0.0;
  const size_t n = state.x.size();
  for (size_t i = 1; i < n; ++i) {
    const glm::vec3 goal = state.x[i - 1] + drive.offsets[i];
    const glm::vec3 stretch = goal - state.x[i];
    e += 0.5 * chain.mass * glm::dot(state.v[i], state.v[i]);
    e += 0.5 * chain.stiffness * glm::dot(stretch, stretch);
    e += chain.mass * chain.gravity * state.x[i].y;
  }
  return e;
}

void StepChain(const SpringChain& chain, std::span<const float> lengths, const ChainDrive& drive,
               float h, ChainState& state) {
  const size_t n = state.x.size();
  const float inv_m = 1.0f / chain.mass;
  const glm::vec3 weight(0.0f, -chain.gravity * chain.mass, 0.0f);
  state.x[0] = drive.anchor;
  state.v[0] = drive.anchor_velocity;
  // Forces: each link's spring acts on both its ends (equal and opposite), so
  // the springs only store energy; the damper acts on each point's velocity
  // relative to the animation's, so it only removes energy of the motion
  // the simulation adds to the animation.
  for (size_t i = 1; i < n; ++i) state.f[i] = weight;
  for (size_t i = 1; i < n; ++i) {
    const glm::vec3 f = chain.stiffness * (state.x[i - 1] + drive.offsets[i] - state.x[i]);
    state.f[i] += f - chain.damping * (state.v[i] - drive.velocities[i]);
    if (i >= 2) state.f[i - 1] -= f;
  }
  for (size_t i = 1; i < n; ++i) {
    state.v[i] += (h * inv_m) * state.f[i];
    state.f[i] = state.x[i];  // the old position, for the velocity below
    state.x[i] += h * state.v[i];
  }
  // Link lengths: symmetric projection (each end moves half; the anchor is
  // animated, so its link's free end takes all of it), Gauss-Seidel passes.
  for (int pass = 0; pass < kConstraintPasses; ++pass)
    for (size_t i = 1; i < n; ++i) {
      const glm::vec3 d = state.x[i] - state.x[i - 1];
      const float len = glm::length(d);
      if (len < 1e-9f) continue;
      const glm::vec3 corr = ((len - lengths[i - 1]) / len) * d;
      if (i == 1) {
        state.x[i] -= corr;
      } else {
        state.x[i] -= 0.5f * corr;
        state.x[i - 1] += 0.5f * corr;
      }
    }
  const float inv_h = 1.0f / h;
  for (size_t i = 1; i < n; ++i) state.v[i] = (state.x[i] - state.f[i]) * inv_h;
}

ChainRig::ChainRig(const Skeleton& skeleton, SpringChain chain, ResolvedChain resolved)
    : skeleton_(&skeleton), chain_(std::move(chain)), resolved_(std::move(resolved)) {
  const size_t n = resolved_.joints.size();
  state_.x.assign(n, glm::vec3(0.0f));
  state_.v.assign(n, glm::vec3(0.0f));
  state_.f.assign(n, glm::vec3(0.0f));
  drive_.offsets.assign(n, glm::vec3(0.0f));
  drive_.velocities.assign(n, glm::vec3(0.0f));
  animated_.assign(n, glm::vec3(0.0f));
  animated_previous_.assign(n, glm::vec3(0.0f));
  global_.resize(skeleton.JointCount());
  if (resolved_.anchor_parent >= 0) {
    const std::vector<float> rest = skeleton.DefaultPose();
    skeleton.Forward(rest, global_);
    parent_rest_inverse_ = glm::transpose(glm::mat3(global_[resolved_.anchor_parent]));
  }
}

void ChainRig::ComputeDrive(std::span<const float> q, ChainDrive& out) {
  skeleton_->Forward(q, global_);
  const std::vector<int>& j = resolved_.joints;
  out.anchor = Position(global_[j[0]]);
  for (size_t i = 0; i < j.size(); ++i) animated_[i] = Position(global_[j[i]]);
  // Link i's spring carries the weight of points i..N: the preload that
  // makes the animated pose the hanging one.
  glm::vec3 unit_preload(0.0f);
  if (chain_.stiffness > 0.0f) {
    const glm::mat3 turn = resolved_.anchor_parent >= 0
                               ? glm::mat3(global_[resolved_.anchor_parent]) * parent_rest_inverse_
                               : glm::mat3(1.0f);
    unit_preload = turn * glm::vec3(0.0f, chain_.mass * chain_.gravity / chain_.stiffness, 0.0f);
  }
  const size_t n = j.size();
  for (size_t i = 1; i < n; ++i)
    out.offsets[i] =
        Position(global_[j[i]]) - Position(global_[j[i - 1]]) + float(n - i) * unit_preload;
}

void ChainRig::Reset(std::span<const float> q, std::span<const float> q_next) {
  ComputeDrive(q_next, drive_);
  const std::vector<glm::vec3> next = animated_;
  ComputeDrive(q, drive_);
  for (size_t i = 0; i < next.size(); ++i) {
    state_.x[i] = animated_[i];
    state_.v[i] = drive_.velocities[i] = (next[i] - animated_[i]) / kSubstep;
  }
  drive_.anchor_velocity = drive_.velocities[0];
}

void ChainRig::Step(std::span<const float> q) {
  animated_previous_ = animated_;
  ComputeDrive(q, drive_);
  for (size_t i = 0; i < animated_.size(); ++i)
    drive_.velocities[i] = (animated_[i] - animated_previous_[i]) / kSubstep;
  drive_.anchor_velocity = drive_.velocities[0];
  StepChain(chain_, resolved_.lengths, drive_, kSubstep, state_);
}

void ChainRig::Translate(const glm::vec3& delta) {
  for (glm::vec3& x : state_.x) x += delta;
  for (glm::vec3& x : animated_) x += delta;
  drive_.anchor += delta;
}

void ChainRig::WritePose(std::span<float> q) {
  skeleton_->Forward(q, global_);
  const std::vector<int>& j = resolved_.joints;
  glm::mat4 parent =
      resolved_.anchor_parent >= 0 ? global_[resolved_.anchor_parent] : glm::mat4(1.0f);
  for (size_t i = 0; i + 1 < j.size(); ++i) {
    const Joint& joint = skeleton_->joint(j[i]);
    glm::mat4 g = parent * ToMatrix(skeleton_->LocalTransform(j[i], q));
    const glm::vec3 child_local = skeleton_->LocalTransform(j[i + 1], q).translation;
    const glm::vec3 w = glm::mat3(g) * child_local;
    const glm::vec3 u = state_.x[i + 1] - Position(g);
    if (glm::length(w) > 1e-9f && glm::length(u) > 1e-9f) {
      const glm::quat swing = glm::rotation(glm::normalize(w), glm::normalize(u));
      const glm::quat global_rot = swing * Rotation(g);
      const glm::quat local = glm::inverse(Rotation(parent)) * global_rot;
      const glm::quat dof_rot = glm::inverse(joint.rest_rotation) * local;
      glm::vec3 previous(0.0f);
      for (int axis = 0; axis < 3; ++axis)
        if (joint.rotation_dof[axis] >= 0) previous[axis] = q[joint.rotation_dof[axis]];
      const glm::vec3 angles = QuatToEulerNear(joint.order, dof_rot, previous);
      for (int axis = 0; axis < 3; ++axis) {
        const int d = joint.rotation_dof[axis];
        if (d >= 0) q[d] = skeleton_->dof(d).Clamp(angles[axis]);
      }
      g = parent * ToMatrix(skeleton_->LocalTransform(j[i], q));
    }
    parent = g;
  }
}

Expected<Clip> BakeChain(const Clip& clip, const Skeleton& skeleton, const SpringChain& chain) {
  auto resolved = ResolveChain(chain, skeleton);
  if (!resolved.ok()) return resolved.status();
  ChainRig rig(skeleton, chain, *resolved);
  const std::vector<int> dof_channel = ResolveDofChannels(clip, skeleton);
  const int dofs = skeleton.DofCount();
  std::vector<float> q(dofs), q_next(dofs);
  auto sample = [&](float t, std::vector<float>& out) {
    SamplePose(clip, dof_channel, skeleton, std::min(t, clip.duration), out);
  };
  // The turning joints' rotation DOFs: what the bake writes.
  std::vector<int> written;
  for (size_t i = 0; i + 1 < resolved->joints.size(); ++i)
    for (int d : skeleton.joint(resolved->joints[i]).rotation_dof)
      if (d >= 0) written.push_back(d);

  const int substeps = std::max(1, static_cast<int>(std::ceil(clip.duration / kSubstep - 1e-4f)));
  sample(0.0f, q);
  sample(kSubstep, q_next);
  rig.Reset(q, q_next);
  if (clip.loop) {
    // One cycle of pre-roll; at the wrap the animation's root may jump back
    // (a walk moves forward), so the points jump with the anchor.
    for (int s = 1; s <= substeps; ++s) {
      sample(s * kSubstep, q);
      rig.Step(q);
    }
    const glm::vec3 end_anchor = rig.drive().anchor;
    sample(0.0f, q);
    ChainRig probe(skeleton, chain, *resolved);
    probe.Reset(q, q);
    rig.Translate(probe.drive().anchor - end_anchor);
    rig.Step(q);
  }
  // Written DOF values at every substep 0..substeps.
  std::vector<float> values(static_cast<size_t>(substeps + 1) * written.size());
  auto record = [&](int s) {
    std::vector<float> pose = q;
    rig.WritePose(pose);
    for (size_t k = 0; k < written.size(); ++k) values[s * written.size() + k] = pose[written[k]];
  };
  record(0);
  for (int s = 1; s <= substeps; ++s) {
    sample(s * kSubstep, q);
    rig.Step(q);
    record(s);
  }

  Clip out = clip;
  Clip baked;  // the written channels alone, for key reduction
  baked.duration = clip.duration;
  baked.frame_rate = clip.frame_rate;
  const int frames = clip.FrameCount();
  for (size_t k = 0; k < written.size(); ++k) {
    std::vector<Key> keys;
    keys.reserve(frames);
    for (int f = 0; f < frames; ++f) {
      const float t = std::min(f / clip.frame_rate, clip.duration);
      float u = t / kSubstep;
      const float nearest = std::round(u);
      if (std::abs(u - nearest) < 1e-3f) u = nearest;  // frame times on a substep
      const int s0 = std::min(substeps, static_cast<int>(std::floor(u)));
      const int s1 = std::min(substeps, s0 + 1);
      const float a = std::clamp(u - s0, 0.0f, 1.0f);
      const float v =
          values[s0 * written.size() + k] * (1.0f - a) + values[s1 * written.size() + k] * a;
      if (!keys.empty() && t <= keys.back().time) continue;
      keys.push_back(MakeKey(t, v, Interpolation::kLinear));
    }
    Channel& channel = baked.GetOrAddChannel(skeleton.dof(written[k]).name);
    channel.curve = Curve(std::move(keys));
  }
  ReduceClipKeys(baked, skeleton, {1e-4f, 1e-4f});
  for (Channel& c : baked.channels) {
    Channel& target = out.GetOrAddChannel(c.target);
    target.curve = std::move(c.curve);
    target.modifiers.clear();
  }
  return out;
}

}  // namespace kinevo::core::secondary
