#include "evolve/fitness/terms.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/runtime/simd.h"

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
  using core::simd::F4;
  const int joints = c.JointCount();
  const std::vector<core::Joint>& js = c.skeleton->Joints();
  const glm::vec3 lo = box_.center - 0.5f * box_.size;
  const glm::vec3 hi = box_.center + 0.5f * box_.size;
  const glm::vec3 half = 0.5f * box_.size;
  // The joint origins four at a time (SSE2, core/runtime/simd.h): their
  // penetration (the same float operations as Box::Penetration, so the same
  // values) and an outcode per joint (Cohen-Sutherland: a bit per box face
  // the origin lies strictly beyond; here bit 4 * face + lane of the
  // movemasks, shifted down to the lane). A bone's bounding box misses the
  // box exactly when both ends lie beyond the same face (their max below lo
  // or their min above hi on one axis), so every sample on it misses too:
  // one AND per bone instead of its bounding box.
  const F4 cx = core::simd::Splat(box_.center.x), cy = core::simd::Splat(box_.center.y),
           cz = core::simd::Splat(box_.center.z);
  const F4 hx = core::simd::Splat(half.x), hy = core::simd::Splat(half.y),
           hz = core::simd::Splat(half.z);
  const F4 lx = core::simd::Splat(lo.x), ly = core::simd::Splat(lo.y), lz = core::simd::Splat(lo.z);
  const F4 ux = core::simd::Splat(hi.x), uy = core::simd::Splat(hi.y), uz = core::simd::Splat(hi.z);
  const F4 zero = core::simd::Zero();
  // Small: the humanoid has 28 joints; larger skeletons allocate once.
  constexpr int kInline = 64;
  int codes_inline[kInline];
  std::vector<int> codes_heap;
  int* codes = codes_inline;
  if (joints > kInline) {
    codes_heap.resize(static_cast<size_t>(joints));
    codes = codes_heap.data();
  }
  double sum = 0.0;
  for (int f = 0; f < c.FrameCount(); ++f) {
    F4 deepest4 = zero;
    for (int j0 = 0; j0 < joints; j0 += 4) {
      // Lanes past the last joint repeat the group's first joint: its
      // penetration again, which leaves the maximum unchanged.
      F4 p[4];
      for (int lane = 0; lane < 4; ++lane) {
        const int j = j0 + lane < joints ? j0 + lane : j0;
        p[lane] = core::simd::Load(&c.Global(f, j)[3][0]);
      }
      core::simd::Transpose(p[0], p[1], p[2], p[3]);  // p[0] = x of the 4 joints, ...
      const F4 rx = hx - core::simd::Abs(p[0] - cx);
      const F4 ry = hy - core::simd::Abs(p[1] - cy);
      const F4 rz = hz - core::simd::Abs(p[2] - cz);
      const F4 depth = core::simd::Min(rx, core::simd::Min(ry, rz));
      deepest4 =
          core::simd::Max(deepest4, core::simd::Select(core::simd::Less(zero, depth), zero, depth));
      const int m = core::simd::MoveMask(core::simd::Less(p[0], lx)) |
                    core::simd::MoveMask(core::simd::Less(ux, p[0])) << 4 |
                    core::simd::MoveMask(core::simd::Less(p[1], ly)) << 8 |
                    core::simd::MoveMask(core::simd::Less(uy, p[1])) << 12 |
                    core::simd::MoveMask(core::simd::Less(p[2], lz)) << 16 |
                    core::simd::MoveMask(core::simd::Less(uz, p[2])) << 20;
      for (int lane = 0; lane < 4 && j0 + lane < joints; ++lane) {
        codes[j0 + lane] = (m >> lane) & 0x111111;
      }
    }
    alignas(16) float lanes[4];
    core::simd::Store(lanes, deepest4);
    float deepest = std::max(std::max(lanes[0], lanes[1]), std::max(lanes[2], lanes[3]));
    if (bone_samples_ > 0) {
      for (int j = 0; j < joints; ++j) {
        const int parent = js[static_cast<size_t>(j)].parent;
        if (parent < 0 || (codes[j] & codes[parent]) != 0) continue;
        const glm::vec3 pj = c.Position(f, j);
        const glm::vec3 q = c.Position(f, parent);
        for (int s = 1; s <= bone_samples_; ++s) {
          const float w = static_cast<float>(s) / static_cast<float>(bone_samples_ + 1);
          deepest = std::max(deepest, PenetrationDepth(box_.center, half, q + w * (pj - q)));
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
  if (dofs_.empty()) {
    // Every DOF: a frame's values are contiguous, so four at a time are
    // tested against their limits and only a group with one outside is
    // added up, in the same order as below (the same sum to the bit).
    std::vector<float> lo(static_cast<size_t>(count)), hi(lo.size());
    for (int d = 0; d < count; ++d) {
      lo[static_cast<size_t>(d)] = dofs[static_cast<size_t>(d)].min;
      hi[static_cast<size_t>(d)] = dofs[static_cast<size_t>(d)].max;
    }
    for (int f = 0; f < n; ++f) {
      const float* q = c.motion->Pose(f).data();
      for (int d0 = 0; d0 < count; d0 += 4) {
        if (d0 + 4 <= count) {
          const core::simd::F4 v = core::simd::Load(q + d0);
          const int outside = core::simd::MoveMask(core::simd::Less(core::simd::Load(&hi[d0]), v)) |
                              core::simd::MoveMask(core::simd::Less(v, core::simd::Load(&lo[d0])));
          if (outside == 0) continue;
        }
        for (int d = d0; d < d0 + 4 && d < count; ++d) {
          const float v = q[d];
          if (v > hi[static_cast<size_t>(d)]) excess += v - hi[static_cast<size_t>(d)];
          if (v < lo[static_cast<size_t>(d)]) excess += lo[static_cast<size_t>(d)] - v;
        }
      }
    }
    return -excess / n;
  }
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
