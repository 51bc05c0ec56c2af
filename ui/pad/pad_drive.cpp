#include "ui/pad/pad_drive.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "core/io/retarget/rig_map.h"
#include "core/skeleton/ik.h"

namespace kinevo::ui {

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr std::array<PadTarget, 4> kTargets = {PadTarget::kNone, PadTarget::kRightHand,
                                               PadTarget::kLeftHand, PadTarget::kHips};

int RoleJoint(const core::RigRoles& roles, const char* role) {
  const core::RigRole* r = roles.Find(role);
  return r == nullptr ? -1 : r->joint;
}

float WrapPi(float a) {
  while (a > kPi) a -= 2.0f * kPi;
  while (a < -kPi) a += 2.0f * kPi;
  return a;
}

glm::vec3 Origin(const glm::mat4& m) {
  return glm::vec3(m[3]);
}

}  // namespace

const char* PadTargetName(PadTarget target) {
  switch (target) {
    case PadTarget::kNone:
      return "none";
    case PadTarget::kRightHand:
      return "right hand";
    case PadTarget::kLeftHand:
      return "left hand";
    case PadTarget::kHips:
      return "hips path";
  }
  return "none";
}

std::span<const PadTarget> PadTargets() {
  return kTargets;
}

core::Status PadDrive::SetTarget(PadTarget target, int character, const core::Skeleton& skeleton) {
  *this = PadDrive();
  if (target == PadTarget::kNone) return core::Status::Ok();
  auto roles = core::FindRigRoles(skeleton);
  if (!roles) {
    return core::Status::Error(std::string("the pad cannot drive the ") + PadTargetName(target) +
                               ": " + roles.message());
  }
  std::vector<int> dofs;
  if (target == PadTarget::kHips) {
    hips_ = roles->hips;
    const core::Joint& j = skeleton.joint(hips_);
    tx_ = j.translation_dof[0];
    tz_ = j.translation_dof[2];
    ry_ = j.rotation_dof[1];
    if (tx_ < 0 || tz_ < 0) {
      return core::Status::Error("the pad cannot drive the hips path: the hips joint '" + j.name +
                                 "' has no x / z translation to move");
    }
    dofs = {tx_, tz_};
    if (ry_ >= 0) dofs.push_back(ry_);
  } else {
    const bool right = target == PadTarget::kRightHand;
    const char* side = right ? "r_" : "l_";
    const int upper = RoleJoint(*roles, (std::string(side) + "upper_arm").c_str());
    const int fore = RoleJoint(*roles, (std::string(side) + "forearm").c_str());
    const int hand = RoleJoint(*roles, (std::string(side) + "hand").c_str());
    chest_ = roles->chest;
    if (upper < 0 || fore < 0 || hand < 0 || chest_ < 0) {
      return core::Status::Error(std::string("the pad cannot drive the ") + PadTargetName(target) +
                                 ": the rig has no " + (right ? "right" : "left") +
                                 " upper arm, forearm and hand under a chest");
    }
    auto chain = core::IkChain(skeleton, upper, hand);
    if (!chain) {
      return core::Status::Error(std::string("the pad cannot drive the ") + PadTargetName(target) +
                                 ": " + chain.message());
    }
    chain_ = *chain;
    side_ = right ? 1.0f : -1.0f;
    for (size_t k = 1; k < chain_.size(); ++k) {
      reach_ += glm::length(skeleton.joint(chain_[k]).rest_translation);
    }
    if (!(reach_ > 1e-3f)) {
      return core::Status::Error(std::string("the pad cannot drive the ") + PadTargetName(target) +
                                 ": the arm has no length at rest");
    }
    for (size_t k = 0; k + 1 < chain_.size(); ++k) {
      for (int d : skeleton.joint(chain_[k]).rotation_dof) {
        if (d >= 0) dofs.push_back(d);
      }
    }
    if (dofs.empty()) {
      return core::Status::Error(std::string("the pad cannot drive the ") + PadTargetName(target) +
                                 ": the arm's joints have no rotation to solve");
    }
    (void)fore;
  }
  feet_[0] = RoleJoint(*roles, "l_foot");
  feet_[1] = RoleJoint(*roles, "l_toe");
  feet_[2] = RoleJoint(*roles, "r_foot");
  feet_[3] = RoleJoint(*roles, "r_toe");
  target_ = target;
  character_ = character;
  dof_count_ = skeleton.DofCount();
  dofs_ = std::move(dofs);
  return core::Status::Ok();
}

void PadDrive::Apply(const core::Skeleton& skeleton, std::span<const float> pose, glm::vec2 p,
                     float dt, bool moving, std::vector<DofValue>& out) {
  out.clear();
  if (target_ == PadTarget::kNone || skeleton.DofCount() != dof_count_ ||
      static_cast<int>(pose.size()) != dof_count_) {
    return;
  }
  p = glm::clamp(p, glm::vec2(0.0f), glm::vec2(1.0f));
  dt = std::isfinite(dt) ? std::clamp(dt, 0.0f, 0.25f) : 0.0f;

  if (target_ == PadTarget::kHips) {
    const glm::vec2 ground((p.x - 0.5f) * kGroundSize, (p.y - 0.5f) * kGroundSize);
    if (!have_last_) {
      heading_ = ry_ >= 0 ? pose[static_cast<size_t>(ry_)] : 0.0f;
      last_ground_ = ground;
      have_last_ = true;
    }
    const glm::vec2 step = ground - last_ground_;
    const float distance = glm::length(step);
    if (moving && dt > 0.0f && distance > kTurnSpeed * dt) {
      // ry turns +z toward +x: the heading of direction (x, z) is atan2(x, z).
      const float want = std::atan2(step.x, step.y);
      const float turn = std::clamp(WrapPi(want - heading_), -kTurnRate * dt, kTurnRate * dt);
      heading_ = WrapPi(heading_ + turn);
    }
    last_ground_ = ground;
    out.push_back({tx_, skeleton.dof(tx_).Clamp(ground.x)});
    out.push_back({tz_, skeleton.dof(tz_).Clamp(ground.y)});
    if (ry_ >= 0) out.push_back({ry_, skeleton.dof(ry_).Clamp(heading_)});
    return;
  }

  // A hand: the frontal plane in front of the chest of the pose shown now.
  const std::vector<glm::mat4> model = skeleton.Forward(pose);
  const glm::vec3 up(0.0f, 1.0f, 0.0f);
  glm::vec3 forward(0.0f);
  for (int side = 0; side < 2; ++side) {
    const int foot = feet_[2 * side], toe = feet_[2 * side + 1];
    if (foot >= 0 && toe >= 0) {
      forward += Origin(model[static_cast<size_t>(toe)]) - Origin(model[static_cast<size_t>(foot)]);
    }
  }
  forward.y = 0.0f;
  forward = glm::length(forward) > 1e-4f ? glm::normalize(forward) : glm::vec3(0.0f, 0.0f, 1.0f);
  const glm::vec3 left = glm::cross(up, forward);  // +x for a character facing +z
  const glm::vec3 chest = Origin(model[static_cast<size_t>(chest_)]);
  // Seen from in front: the canvas's right is the character's left.
  const float l = reach_;
  const glm::vec3 target = chest + forward * (kPlaneAhead * l) +
                           left * ((p.x - 0.5f) * kPlaneWidth * l) +
                           up * ((kPlaneTop - p.y * kPlaneHeight) * l);
  const glm::vec3 shoulder = Origin(model[static_cast<size_t>(chain_.front())]);
  const glm::vec3 outward = -left * side_;
  const glm::vec3 pole = shoulder - up * 0.6f - forward * 0.4f + outward * 0.3f;
  q_.assign(pose.begin(), pose.end());
  core::IkOptions options;
  options.restarts = 0;  // live: the previous frame's solution is the start
  const core::IkResult r = core::SolveTwoBone(skeleton, chain_, target, pole, q_, options);
  last_target_ = target;
  last_error_ = r.error;
  for (int d : dofs_) out.push_back({d, q_[static_cast<size_t>(d)]});
  (void)moving;
}

}  // namespace kinevo::ui
