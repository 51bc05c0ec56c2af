#include "evolve/fitness/terms.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace kinevo::evolve {

namespace {

core::Status CheckJoint(const core::Skeleton& skeleton, int joint, const char* role) {
  if (joint < 0 || joint >= skeleton.JointCount()) {
    return core::Status::Error(std::string(role) + " joint index " + std::to_string(joint) +
                               " is not a joint of the skeleton (" +
                               std::to_string(skeleton.JointCount()) + " joints)");
  }
  return core::Status::Ok();
}

core::Status CheckDofs(const core::Skeleton& skeleton, const std::vector<int>& dofs) {
  for (int d : dofs) {
    if (d < 0 || d >= skeleton.DofCount()) {
      return core::Status::Error("DOF index " + std::to_string(d) +
                                 " is not a DOF of the skeleton (" +
                                 std::to_string(skeleton.DofCount()) + " DOFs)");
    }
  }
  return core::Status::Ok();
}

// How deep p lies inside the box (center, half extents): the distance to
// its nearest face, 0 outside. Here rather than only in Box::Penetration so
// that BoxAvoidanceTerm's inner loop inlines it.
inline float PenetrationDepth(const glm::vec3& center, const glm::vec3& half, const glm::vec3& p) {
  const glm::vec3 room = half - glm::abs(p - center);
  const float depth = std::min(room.x, std::min(room.y, room.z));
  return depth > 0.0f ? depth : 0.0f;
}

std::string JointName(int joint) {
  return "joint " + std::to_string(joint);
}

}  // namespace

bool Box::Contains(const glm::vec3& p) const {
  const glm::vec3 d = glm::abs(p - center);
  const glm::vec3 h = 0.5f * size;
  return d.x <= h.x && d.y <= h.y && d.z <= h.z;
}

float Box::Penetration(const glm::vec3& p) const {
  return PenetrationDepth(center, 0.5f * size, p);
}

// --- MaxHeightTerm ---------------------------------------------------------

MaxHeightTerm::MaxHeightTerm(EffectorPoint effector, glm::vec3 up)
    : effector_(effector), up_(glm::normalize(up)) {}

std::string MaxHeightTerm::Name() const {
  return "max height of " + JointName(effector_.joint);
}

core::Status MaxHeightTerm::Validate(const core::Skeleton& skeleton) const {
  return CheckJoint(skeleton, effector_.joint, "effector");
}

std::vector<int> MaxHeightTerm::JointsRead(const core::Skeleton&) const {
  return {effector_.joint};
}

double MaxHeightTerm::Evaluate(const Candidate& c) const {
  double best = -std::numeric_limits<double>::infinity();
  for (int f = 0; f < c.FrameCount(); ++f) {
    best = std::max(
        best, static_cast<double>(glm::dot(c.Point(f, effector_.joint, effector_.offset), up_)));
  }
  return best;
}

// --- TargetDistanceTerm ----------------------------------------------------

TargetDistanceTerm::TargetDistanceTerm(EffectorPoint effector, glm::vec3 target,
                                       Aggregate aggregate)
    : effector_(effector), target_(target), aggregate_(aggregate) {}

std::string TargetDistanceTerm::Name() const {
  return "distance of " + JointName(effector_.joint) + " to the target";
}

core::Status TargetDistanceTerm::Validate(const core::Skeleton& skeleton) const {
  return CheckJoint(skeleton, effector_.joint, "effector");
}

std::vector<int> TargetDistanceTerm::JointsRead(const core::Skeleton&) const {
  return {effector_.joint};
}

double TargetDistanceTerm::Evaluate(const Candidate& c) const {
  const int n = c.FrameCount();
  if (n == 0) return 0.0;
  auto distance = [&](int f) {
    return static_cast<double>(
        glm::length(c.Point(f, effector_.joint, effector_.offset) - target_));
  };
  switch (aggregate_) {
    case Aggregate::kFinal:
      return -distance(n - 1);
    case Aggregate::kMin: {
      double best = std::numeric_limits<double>::infinity();
      for (int f = 0; f < n; ++f) best = std::min(best, distance(f));
      return -best;
    }
    case Aggregate::kMean:
    default: {
      double sum = 0.0;
      for (int f = 0; f < n; ++f) sum += distance(f);
      return -sum / n;
    }
  }
}

// --- BoxHitsTerm -----------------------------------------------------------

BoxHitsTerm::BoxHitsTerm(std::vector<EffectorPoint> foot, Box box)
    : foot_(std::move(foot)), box_(box) {}

std::string BoxHitsTerm::Name() const {
  return "box hits by " + (foot_.empty() ? std::string("nothing") : JointName(foot_.front().joint));
}

core::Status BoxHitsTerm::Validate(const core::Skeleton& skeleton) const {
  if (foot_.empty()) return core::Status::Error("the foot has no points to test against the box");
  for (const EffectorPoint& p : foot_) {
    if (core::Status s = CheckJoint(skeleton, p.joint, "foot"); !s.ok()) return s;
  }
  return core::Status::Ok();
}

std::vector<int> BoxHitsTerm::JointsRead(const core::Skeleton&) const {
  std::vector<int> joints;
  for (const EffectorPoint& p : foot_) joints.push_back(p.joint);
  return joints;
}

double BoxHitsTerm::Evaluate(const Candidate& c) const {
  int hits = 0;
  bool was_inside = false;
  for (int f = 0; f < c.FrameCount(); ++f) {
    bool inside = false;
    for (const EffectorPoint& p : foot_) {
      if (box_.Contains(c.Point(f, p.joint, p.offset))) {
        inside = true;
        break;
      }
    }
    if (inside && !was_inside) ++hits;
    was_inside = inside;
  }
  return hits;
}

// --- BoxAvoidanceTerm ------------------------------------------------------

BoxAvoidanceTerm::BoxAvoidanceTerm(Box box, int bone_samples)
    : box_(box), bone_samples_(std::max(0, bone_samples)) {}

std::string BoxAvoidanceTerm::Name() const {
  return "no contact with the box";
}

double BoxAvoidanceTerm::Evaluate(const Candidate& c) const {
  const int joints = c.JointCount();
  const std::vector<core::Joint>& js = c.skeleton->Joints();
  const glm::vec3 lo = box_.center - 0.5f * box_.size;
  const glm::vec3 hi = box_.center + 0.5f * box_.size;
  const glm::vec3 half = 0.5f * box_.size;
  // Per joint and frame, an outcode (Cohen-Sutherland): one bit per box face
  // the origin lies strictly beyond. A bone's bounding box misses the box
  // exactly when both ends lie beyond the same face (the ends' max below lo
  // or their min above hi on one axis), so every sample on it misses too:
  // one AND per bone instead of its bounding box, and each joint's position
  // is read and classified once per frame rather than once per bone end.
  // Small: the humanoid has 28 joints; larger skeletons allocate once.
  constexpr int kInline = 64;
  uint8_t codes_inline[kInline];
  std::vector<uint8_t> codes_heap;
  uint8_t* codes = codes_inline;
  if (joints > kInline) {
    codes_heap.resize(static_cast<size_t>(joints));
    codes = codes_heap.data();
  }
  double sum = 0.0;
  for (int f = 0; f < c.FrameCount(); ++f) {
    float deepest = 0.0f;
    for (int j = 0; j < joints; ++j) {
      const glm::vec3 p = c.Position(f, j);
      deepest = std::max(deepest, PenetrationDepth(box_.center, half, p));
      codes[j] = static_cast<uint8_t>((p.x < lo.x) | (p.x > hi.x) << 1 | (p.y < lo.y) << 2 |
                                      (p.y > hi.y) << 3 | (p.z < lo.z) << 4 | (p.z > hi.z) << 5);
    }
    if (bone_samples_ > 0) {
      for (int j = 0; j < joints; ++j) {
        const int parent = js[static_cast<size_t>(j)].parent;
        if (parent < 0 || (codes[j] & codes[parent]) != 0) continue;
        const glm::vec3 p = c.Position(f, j);
        const glm::vec3 q = c.Position(f, parent);
        for (int s = 1; s <= bone_samples_; ++s) {
          const float w = static_cast<float>(s) / static_cast<float>(bone_samples_ + 1);
          deepest = std::max(deepest, PenetrationDepth(box_.center, half, q + w * (p - q)));
        }
      }
    }
    sum += deepest;
  }
  return -sum / c.FrameRate();
}

// --- KickDurationTerm ------------------------------------------------------

KickDurationTerm::KickDurationTerm(EffectorPoint effector, float height, glm::vec3 up)
    : effector_(effector), height_(height), up_(glm::normalize(up)) {}

std::string KickDurationTerm::Name() const {
  return "time " + JointName(effector_.joint) + " spends above " + std::to_string(height_) + " m";
}

core::Status KickDurationTerm::Validate(const core::Skeleton& skeleton) const {
  return CheckJoint(skeleton, effector_.joint, "effector");
}

std::vector<int> KickDurationTerm::JointsRead(const core::Skeleton&) const {
  return {effector_.joint};
}

double KickDurationTerm::Evaluate(const Candidate& c) const {
  const int n = c.FrameCount();
  double total = 0.0;
  auto height = [&](int f) {
    return static_cast<double>(glm::dot(c.Point(f, effector_.joint, effector_.offset), up_)) -
           height_;
  };
  if (n == 0) return 0.0;
  double h0 = height(0);
  for (int f = 0; f + 1 < n; ++f) {
    const double h1 = height(f + 1);
    const double dt = static_cast<double>(c.FrameTime(f + 1)) - c.FrameTime(f);
    if (h0 > 0.0 && h1 > 0.0) {
      total += dt;
    } else if (h0 > 0.0 || h1 > 0.0) {
      // Exactly one end is above: the linear crossing splits the step.
      const double above = h0 > 0.0 ? h0 : h1;
      const double below = h0 > 0.0 ? h1 : h0;
      total += dt * above / (above - below);
    }
    h0 = h1;
  }
  return total;
}

// --- JointLimitTerm --------------------------------------------------------

JointLimitTerm::JointLimitTerm(std::vector<int> dofs) : dofs_(std::move(dofs)) {}

std::string JointLimitTerm::Name() const {
  return "joint-limit penalty";
}

core::Status JointLimitTerm::Validate(const core::Skeleton& skeleton) const {
  return CheckDofs(skeleton, dofs_);
}

// DOF values only.
std::vector<int> JointLimitTerm::JointsRead(const core::Skeleton&) const {
  return {};
}

double JointLimitTerm::Evaluate(const Candidate& c) const {
  const int n = c.FrameCount();
  if (n == 0) return 0.0;
  const std::vector<core::Dof>& dofs = c.skeleton->Dofs();
  const int count = dofs_.empty() ? c.skeleton->DofCount() : static_cast<int>(dofs_.size());
  double excess = 0.0;
  for (int f = 0; f < n; ++f) {
    for (int k = 0; k < count; ++k) {
      const int d = dofs_.empty() ? k : dofs_[static_cast<size_t>(k)];
      const float q = c.Dof(f, d);
      const core::Dof& dof = dofs[static_cast<size_t>(d)];
      if (q > dof.max) excess += q - dof.max;
      if (q < dof.min) excess += dof.min - q;
    }
  }
  return -excess / n;
}

// --- JerkTerm --------------------------------------------------------------

JerkTerm::JerkTerm(std::vector<int> dofs) : dofs_(std::move(dofs)) {}

std::string JerkTerm::Name() const {
  return "jerk penalty";
}

core::Status JerkTerm::Validate(const core::Skeleton& skeleton) const {
  return CheckDofs(skeleton, dofs_);
}

// DOF values only.
std::vector<int> JerkTerm::JointsRead(const core::Skeleton&) const {
  return {};
}

double JerkTerm::Evaluate(const Candidate& c) const {
  const int n = c.FrameCount();
  if (n < 4) return 0.0;
  const bool from_genome = dofs_.empty();
  const int count =
      from_genome ? (c.genome ? c.genome->GeneCount() : 0) : static_cast<int>(dofs_.size());
  if (count == 0) return 0.0;
  const double rate = c.FrameRate();
  const double scale = rate * rate * rate;
  double sum2 = 0.0;
  for (int k = 0; k < count; ++k) {
    const int d =
        from_genome ? c.genome->genes[static_cast<size_t>(k)].dof : dofs_[static_cast<size_t>(k)];
    for (int f = 0; f + 3 < n; ++f) {
      const double j = (static_cast<double>(c.Dof(f + 3, d)) - 3.0 * c.Dof(f + 2, d) +
                        3.0 * c.Dof(f + 1, d) - c.Dof(f, d)) *
                       scale;
      sum2 += j * j;
    }
  }
  return -std::sqrt(sum2 / (static_cast<double>(count) * (n - 3)));
}

}  // namespace kinevo::evolve
