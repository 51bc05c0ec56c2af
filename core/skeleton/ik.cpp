// Inverse kinematics: analytic two-bone, CCD and FABRIK on a Skeleton's DOFs.
//
// Shared machinery:
// - ChainKinematics computes the model-space transforms of the chain's joints
//   from q. The base's ancestors are not in the chain, so their transform is
//   computed once per solve.
// - A rotational DOF at step s of its joint's Euler order (i, j, k) turns the
//   joint's whole subtree about the world axis (P * rest * q_k * ... ) e_axis
//   through the joint's position, where the product stops before step s. So
//   changing angles innermost-first (i, then j, then k) leaves the axes of the
//   steps not yet visited unchanged, and the end effector can be moved along
//   analytically.
// - The best angle about axis u, moving point e toward target t around pivot
//   p, is closed form: project e - p and t - p onto the plane normal to u and
//   take the signed angle between the projections. The DOF is then set to the
//   representation of that angle within [min, max] (mod 2 pi), or to the limit
//   that comes closest on the circle.
//
// Only the rotational DOFs of chain[0 .. n-2] are touched: the end effector's
// own rotation does not move its position, and translational DOFs are left
// to the caller.
#include "core/skeleton/ik.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

namespace kinevo::core {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kTwoPi = 2.0f * kPi;
constexpr float kTiny = 1e-9f;

glm::vec3 UnitAxis(int axis) {
  glm::vec3 e(0.0f);
  e[axis] = 1.0f;
  return e;
}

glm::quat AxisAngle(const glm::vec3& unit_axis, float angle) {
  const float h = 0.5f * angle;
  const float s = std::sin(h);
  return glm::quat(std::cos(h), unit_axis.x * s, unit_axis.y * s, unit_axis.z * s);
}

glm::vec3 SafeNormalize(const glm::vec3& v, const glm::vec3& fallback) {
  const float n = glm::length(v);
  return n > kTiny ? v / n : fallback;
}

// Shortest-arc rotation taking unit vector `from` onto unit vector `to`.
glm::quat RotationBetween(const glm::vec3& from, const glm::vec3& to) {
  const float d = glm::dot(from, to);
  if (d < -1.0f + 1e-6f) {
    glm::vec3 axis = glm::cross(glm::vec3(1, 0, 0), from);
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(glm::vec3(0, 1, 0), from);
    return AxisAngle(glm::normalize(axis), kPi);
  }
  const glm::vec3 c = glm::cross(from, to);
  const float s = std::sqrt((1.0f + d) * 2.0f);
  return glm::normalize(glm::quat(0.5f * s, c.x / s, c.y / s, c.z / s));
}

// The signed angle (about unit axis u) that rotates v onto w after both are
// projected onto the plane normal to u; 0 when either projection vanishes.
float PlaneAngle(const glm::vec3& u, const glm::vec3& v, const glm::vec3& w) {
  const glm::vec3 pv = v - glm::dot(v, u) * u;
  const glm::vec3 pw = w - glm::dot(w, u) * u;
  if (glm::dot(pv, pv) < kTiny * kTiny || glm::dot(pw, pw) < kTiny * kTiny) return 0.0f;
  return std::atan2(glm::dot(u, glm::cross(pv, pw)), glm::dot(pv, pw));
}

// The value in [dof.min, dof.max] that is the same rotation as `desired`
// (mod 2 pi), preferring the one nearest `current`; when none exists, the
// limit whose rotation comes closest to `desired`.
float ClampAngle(const Dof& dof, float current, float desired) {
  if (!std::isfinite(desired)) return dof.Clamp(current);
  float best = 0.0f;
  bool found = false;
  const float k0 = std::ceil((dof.min - desired) / kTwoPi);
  // Limits wider than 16 pi are not worth scanning: any fitting value will do.
  for (int n = 0; n < 9; ++n) {
    const float v = desired + (k0 + static_cast<float>(n)) * kTwoPi;
    if (v > dof.max) break;
    if (v >= dof.min && (!found || std::abs(v - current) < std::abs(best - current))) {
      best = v;
      found = true;
    }
  }
  if (found) return dof.Clamp(best);
  return std::cos(dof.min - desired) >= std::cos(dof.max - desired) ? dof.min : dof.max;
}

// World-space data of one chain joint's rotational DOFs, in application
// order (step 0 = innermost).
struct JointAxes {
  std::array<int, 3> dof{-1, -1, -1};  // DOF index at each step, -1 when locked
  std::array<glm::vec3, 3> axis{};     // world axis at each step
  glm::vec3 pivot{0.0f};               // joint position, model space
};

class ChainKinematics {
 public:
  ChainKinematics(const Skeleton& skeleton, std::span<const int> chain, std::span<const float> q)
      : skeleton_(skeleton), chain_(chain), global_(chain.size()) {
    // The base's ancestors, root first.
    std::vector<int> ancestors;
    for (int j = skeleton.joint(chain[0]).parent; j >= 0; j = skeleton.joint(j).parent) {
      ancestors.push_back(j);
    }
    for (auto it = ancestors.rbegin(); it != ancestors.rend(); ++it) {
      base_parent_ = Compose(base_parent_, skeleton.LocalTransform(*it, q));
    }
    Update(q);
  }

  void Update(std::span<const float> q) {
    Transform parent = base_parent_;
    for (size_t m = 0; m < chain_.size(); ++m) {
      global_[m] = Compose(parent, skeleton_.LocalTransform(chain_[m], q));
      parent = global_[m];
    }
  }

  size_t size() const { return global_.size(); }
  const Transform& Global(size_t m) const { return global_[m]; }
  const Transform& ParentOf(size_t m) const { return m == 0 ? base_parent_ : global_[m - 1]; }
  glm::vec3 Position(size_t m) const { return global_[m].translation; }
  glm::vec3 End() const { return global_.back().translation; }

  JointAxes Axes(size_t m, std::span<const float> q) const {
    const Joint& joint = skeleton_.joint(chain_[m]);
    const std::array<int, 3> order = RotationOrderAxes(joint.order);
    JointAxes out;
    out.pivot = global_[m].translation;
    glm::quat frame = ParentOf(m).rotation * joint.rest_rotation;
    for (int step = 2; step >= 0; --step) {
      const int axis = order[step];
      const int d = joint.rotation_dof[axis];
      if (d < 0) continue;
      out.dof[step] = d;
      out.axis[step] = glm::normalize(frame * UnitAxis(axis));
      frame = frame * AxisAngle(UnitAxis(axis), q[d]);
    }
    return out;
  }

 private:
  const Skeleton& skeleton_;
  std::span<const int> chain_;
  Transform base_parent_;
  std::vector<Transform> global_;
};

bool ValidChain(const Skeleton& skeleton, std::span<const int> chain, std::span<float> q) {
  if (chain.size() < 2 || q.size() != static_cast<size_t>(skeleton.DofCount())) return false;
  for (size_t m = 0; m < chain.size(); ++m) {
    if (chain[m] < 0 || chain[m] >= skeleton.JointCount()) return false;
    if (m > 0 && skeleton.joint(chain[m]).parent != chain[m - 1]) return false;
  }
  return true;
}

IkResult InvalidChain() {
  assert(false && "IK chain must come from IkChain and q must have DofCount() values");
  IkResult r;
  r.error = std::numeric_limits<float>::infinity();
  return r;
}

// Clamps the DOFs the solvers own (rotations of every chain joint but the end).
void ClampChain(const Skeleton& skeleton, std::span<const int> chain, std::span<float> q) {
  for (size_t m = 0; m + 1 < chain.size(); ++m) {
    for (int d : skeleton.joint(chain[m]).rotation_dof) {
      if (d >= 0) q[d] = skeleton.dof(d).Clamp(q[d]);
    }
  }
}

// Turns joint m's DOFs, innermost first, each to the closed-form best angle
// moving `moving` toward `target`; returns where `moving` ends up.
glm::vec3 AimJoint(const Skeleton& skeleton, const ChainKinematics& kin, size_t m, glm::vec3 moving,
                   const glm::vec3& target, std::span<float> q) {
  const JointAxes axes = kin.Axes(m, q);
  for (int step = 0; step < 3; ++step) {
    const int d = axes.dof[step];
    if (d < 0) continue;
    const glm::vec3& u = axes.axis[step];
    const float delta = PlaneAngle(u, moving - axes.pivot, target - axes.pivot);
    const float value = ClampAngle(skeleton.dof(d), q[d], q[d] + delta);
    const float applied = value - q[d];
    q[d] = value;
    moving = axes.pivot + AxisAngle(u, applied) * (moving - axes.pivot);
  }
  return moving;
}

// One CCD sweep from the joint nearest the end effector down to the base.
void CcdSweep(const Skeleton& skeleton, ChainKinematics& kin, const glm::vec3& target,
              std::span<float> q) {
  kin.Update(q);
  glm::vec3 end = kin.End();
  // The end effector's own rotation does not move it: start at its parent.
  for (size_t m = kin.size() - 1; m-- > 0;) {
    end = AimJoint(skeleton, kin, m, end, target, q);
  }
}

// One Levenberg-Marquardt step on the chain's DOFs toward the target:
// delta = J^T (J J^T + lambda^2 I)^-1 e, with J's column for a DOF about world
// axis u through pivot p being u x (end - p). DOFs at a limit that the step
// would push further out are frozen and the step recomputed (active set);
// the result is clamped. Accepted only if it lowers the error, otherwise
// lambda grows and the step is retried. Returns the new error.
float LmStep(const Skeleton& skeleton, ChainKinematics& kin, const glm::vec3& target,
             std::span<float> q, float& lambda, float error) {
  struct Column {
    int dof;
    glm::vec3 j;
  };
  // The first 16 joints of a longer chain take part (CCD still moves all).
  std::array<Column, 3 * 16> columns;
  size_t count = 0;
  const glm::vec3 end = kin.End();
  for (size_t m = 0; m + 1 < kin.size() && m < 16; ++m) {
    const JointAxes axes = kin.Axes(m, q);
    for (int step = 0; step < 3; ++step) {
      if (axes.dof[step] < 0) continue;
      columns[count++] = {axes.dof[step], glm::cross(axes.axis[step], end - axes.pivot)};
    }
  }
  const glm::vec3 e = target - end;
  std::array<float, 3 * 16> delta{};
  std::array<float, 3 * 16> saved{};
  for (size_t c = 0; c < count; ++c) saved[c] = q[columns[c].dof];
  for (int attempt = 0; attempt < 4; ++attempt) {
    std::array<bool, 3 * 16> frozen{};
    for (int pass = 0; pass < 3; ++pass) {
      glm::mat3 a(lambda * lambda);  // diagonal lambda^2, J J^T added below
      for (size_t c = 0; c < count; ++c) {
        if (!frozen[c]) a += glm::outerProduct(columns[c].j, columns[c].j);
      }
      const glm::vec3 y = glm::inverse(a) * e;
      bool changed = false;
      for (size_t c = 0; c < count; ++c) {
        delta[c] = frozen[c] ? 0.0f : glm::dot(columns[c].j, y);
        const Dof& dof = skeleton.dof(columns[c].dof);
        const bool full_turn = dof.max - dof.min >= kTwoPi - 1e-3f;
        const float v = saved[c];
        if (!frozen[c] && !full_turn &&
            ((v <= dof.min + 1e-6f && delta[c] < 0.0f) ||
             (v >= dof.max - 1e-6f && delta[c] > 0.0f))) {
          frozen[c] = true;
          changed = true;
        }
      }
      if (!changed) break;
    }
    for (size_t c = 0; c < count; ++c) {
      const Dof& dof = skeleton.dof(columns[c].dof);
      q[columns[c].dof] = ClampAngle(dof, saved[c], saved[c] + delta[c]);
    }
    kin.Update(q);
    const float next = glm::distance(kin.End(), target);
    if (next < error) {
      lambda = std::max(lambda * 0.5f, 1e-4f);
      return next;
    }
    lambda *= 4.0f;
  }
  for (size_t c = 0; c < count; ++c) q[columns[c].dof] = saved[c];
  kin.Update(q);
  return error;
}

// Runs CCD sweeps from q until the end effector is within tolerance, the
// budget is spent, or the error stalls (three iterations in a row each gaining
// less than 0.1 %: a local minimum, usually made by joint limits). With
// options.polish each sweep is followed by one Levenberg-Marquardt step,
// which turns CCD's slow linear tail into fast convergence. Returns the
// iterations run.
int RefineCcd(const Skeleton& skeleton, ChainKinematics& kin, const glm::vec3& target,
              std::span<float> q, const IkOptions& options, int max_iterations) {
  kin.Update(q);
  float error = glm::distance(kin.End(), target);
  float lambda = 0.05f;
  int sweeps = 0, stalled = 0;
  // Aim below the tolerance so that a solved pose stays solved when FK is
  // recomputed another way (matrices instead of quaternions).
  const float goal = 0.5f * options.tolerance;
  while (sweeps < max_iterations && error > goal && stalled < 3) {
    CcdSweep(skeleton, kin, target, q);
    kin.Update(q);
    float next = glm::distance(kin.End(), target);
    if (options.polish && next > goal) next = LmStep(skeleton, kin, target, q, lambda, next);
    stalled = error - next < 1e-3f * next ? stalled + 1 : 0;
    error = next;
    ++sweeps;
  }
  return sweeps;
}

// splitmix64: restart poses are the same on every platform for a seed.
class RestartRng {
 public:
  explicit RestartRng(uint32_t seed) : state_(seed) {}
  float Uniform() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<float>(z >> 40) * (1.0f / 16777216.0f);  // [0, 1)
  }

 private:
  uint64_t state_;
};

// Runs `attempt` (solve from the pose it is given, told whether it is the
// first attempt; returns iterations used) on q, then, if that falls short of
// a target within reach, on up to options.restarts pseudo-random in-limit
// chain poses. q ends as the best
// pose; a restart replaces it only when it reaches the target or gains more
// than the tolerance, so results do not flicker between near-equal minima.
template <typename Attempt>
IkResult MultiStart(const Skeleton& skeleton, std::span<const int> chain, ChainKinematics& kin,
                    const glm::vec3& target, std::span<float> q, const IkOptions& options,
                    Attempt&& attempt) {
  IkResult result;
  result.iterations = attempt(q, true);
  kin.Update(q);
  result.error = glm::distance(kin.End(), target);
  float reach = 0.0f;
  for (size_t m = 0; m + 1 < kin.size(); ++m)
    reach += glm::distance(kin.Position(m), kin.Position(m + 1));
  const bool within_reach = glm::distance(kin.Position(0), target) <= reach + options.tolerance;
  if (result.error > options.tolerance && within_reach && options.restarts > 0) {
    std::vector<float> trial(q.begin(), q.end());
    RestartRng rng(options.seed);
    for (int r = 0; r < options.restarts && result.error > options.tolerance; ++r) {
      for (size_t m = 0; m + 1 < chain.size(); ++m) {
        for (int d : skeleton.joint(chain[m]).rotation_dof) {
          if (d < 0) continue;
          const Dof& dof = skeleton.dof(d);
          trial[d] = dof.Clamp(dof.min + (dof.max - dof.min) * rng.Uniform());
        }
      }
      result.iterations += attempt(std::span<float>(trial), false);
      kin.Update(trial);
      const float error = glm::distance(kin.End(), target);
      if (error <= options.tolerance || error < result.error - options.tolerance) {
        std::copy(trial.begin(), trial.end(), q.begin());
        result.error = error;
      }
    }
  }
  result.reached = result.error <= options.tolerance;
  return result;
}

// Sets joint m's DOFs so that its model-space rotation becomes
// delta * (current model-space rotation), as far as its DOFs and limits allow.
void RotateJoint(const Skeleton& skeleton, const ChainKinematics& kin, size_t m, int joint_index,
                 const glm::quat& delta, std::span<float> q) {
  const Joint& joint = skeleton.joint(joint_index);
  const glm::quat parent = kin.ParentOf(m).rotation;
  const glm::quat wanted_global = delta * kin.Global(m).rotation;
  // global = parent * rest * E  =>  E = rest^-1 * parent^-1 * global.
  const glm::quat euler =
      glm::normalize(glm::conjugate(joint.rest_rotation) * glm::conjugate(parent) * wanted_global);
  // Of the two Euler triples of `euler` (QuatToEuler's and its twin
  // (a + pi, pi - b, c + pi)), take the one the limits and locked axes
  // distort least; ties go to the one nearer the current values.
  const std::array<int, 3> order = RotationOrderAxes(joint.order);
  const glm::vec3 canonical = QuatToEuler(joint.order, euler);
  glm::vec3 twin;
  twin[order[0]] = canonical[order[0]] + kPi;
  twin[order[1]] = kPi - canonical[order[1]];
  twin[order[2]] = canonical[order[2]] + kPi;
  float best_violation = std::numeric_limits<float>::infinity();
  float best_motion = std::numeric_limits<float>::infinity();
  std::array<float, 3> best{};
  for (const glm::vec3& angles : {canonical, twin}) {
    std::array<float, 3> values{};
    float violation = 0.0f, motion = 0.0f;
    for (int axis = 0; axis < 3; ++axis) {
      const int d = joint.rotation_dof[axis];
      if (d < 0) {
        violation += std::abs(UnwrapAngle(angles[axis], 0.0f));
        continue;
      }
      values[axis] = ClampAngle(skeleton.dof(d), q[d], angles[axis]);
      violation += std::abs(UnwrapAngle(angles[axis], values[axis]) - values[axis]);
      motion += std::abs(values[axis] - q[d]);
    }
    if (violation < best_violation - 1e-6f ||
        (violation < best_violation + 1e-6f && motion < best_motion)) {
      best_violation = violation;
      best_motion = motion;
      best = values;
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    const int d = joint.rotation_dof[axis];
    if (d >= 0) q[d] = best[axis];
  }
}

// Bends the mid joint of a two-bone chain with the DOF best able to change the
// root-to-end distance, so that |root - end| becomes `distance`.
void BendMid(const Skeleton& skeleton, const ChainKinematics& kin, float distance,
             std::span<float> q) {
  const glm::vec3 a_pos = kin.Position(0), b_pos = kin.Position(1), c_pos = kin.Position(2);
  const glm::vec3 a = a_pos - b_pos, c = c_pos - b_pos;
  // Law of cosines: |a - R c|^2 = |a|^2 + |c|^2 - 2 a.(R c) = distance^2.
  const float wanted_dot = 0.5f * (glm::dot(a, a) + glm::dot(c, c) - distance * distance);
  const JointAxes axes = kin.Axes(1, q);
  int best_step = -1;
  float best_range = 0.0f;
  for (int step = 0; step < 3; ++step) {
    if (axes.dof[step] < 0) continue;
    const glm::vec3& u = axes.axis[step];
    const float range = glm::length(a - glm::dot(a, u) * u) * glm::length(c - glm::dot(c, u) * u);
    if (range > best_range) {
      best_range = range;
      best_step = step;
    }
  }
  if (best_step < 0 || best_range < kTiny) return;
  const glm::vec3& u = axes.axis[best_step];
  const int d = axes.dof[best_step];
  // a.(R_u(phi) c) = (a.u)(c.u) + |a_perp||c_perp| cos(theta - phi), theta the
  // angle from c_perp to a_perp about u.
  const float parallel = glm::dot(a, u) * glm::dot(c, u);
  const float theta = PlaneAngle(u, c, a);
  const float kappa = glm::clamp((wanted_dot - parallel) / best_range, -1.0f, 1.0f);
  const float spread = std::acos(kappa);
  const Dof& dof = skeleton.dof(d);
  float best_value = q[d];
  float best_error = std::numeric_limits<float>::infinity();
  for (float sign : {-1.0f, 1.0f}) {
    const float value = ClampAngle(dof, q[d], q[d] + theta + sign * spread);
    const float phi = value - q[d];
    const float error = std::abs(parallel + best_range * std::cos(theta - phi) - wanted_dot);
    if (error < best_error - 1e-7f ||
        (error < best_error + 1e-7f && std::abs(phi) < std::abs(best_value - q[d]))) {
      best_error = error;
      best_value = value;
    }
  }
  q[d] = best_value;
}

}  // namespace

Expected<std::vector<int>> IkChain(const Skeleton& skeleton, int base, int end_effector) {
  const int n = skeleton.JointCount();
  if (base < 0 || base >= n) {
    return Status::Error("IK chain: base joint index " + std::to_string(base) +
                         " is out of range (skeleton has " + std::to_string(n) + " joints)");
  }
  if (end_effector < 0 || end_effector >= n) {
    return Status::Error("IK chain: end effector joint index " + std::to_string(end_effector) +
                         " is out of range (skeleton has " + std::to_string(n) + " joints)");
  }
  std::vector<int> chain;
  for (int j = end_effector; j >= 0; j = skeleton.joint(j).parent) {
    chain.push_back(j);
    if (j == base) break;
  }
  if (chain.back() != base || base == end_effector) {
    return Status::Error("IK chain: end effector '" + skeleton.joint(end_effector).name +
                         "' is not a descendant of base '" + skeleton.joint(base).name + "'");
  }
  return std::vector<int>(chain.rbegin(), chain.rend());
}

IkResult SolveCcd(const Skeleton& skeleton, std::span<const int> chain, const glm::vec3& target,
                  std::span<float> q, const IkOptions& options) {
  if (!ValidChain(skeleton, chain, q)) return InvalidChain();
  ClampChain(skeleton, chain, q);
  ChainKinematics kin(skeleton, chain, q);
  return MultiStart(skeleton, chain, kin, target, q, options, [&](std::span<float> pose, bool) {
    return RefineCcd(skeleton, kin, target, pose, options, options.max_iterations);
  });
}

IkResult SolveTwoBone(const Skeleton& skeleton, std::span<const int> chain, const glm::vec3& target,
                      const glm::vec3& pole, std::span<float> q, const IkOptions& options) {
  if (!ValidChain(skeleton, chain, q) || chain.size() != 3) return InvalidChain();
  ClampChain(skeleton, chain, q);
  ChainKinematics kin(skeleton, chain, q);
  return MultiStart(
      skeleton, chain, kin, target, q, options, [&](std::span<float> pose, bool first) {
        // The analytic pose hardly depends on the start pose, so restarts (after
        // limits defeated it) go straight to CCD from their random poses.
        if (!first) return RefineCcd(skeleton, kin, target, pose, options, options.max_iterations);
        kin.Update(pose);
        // 1. Bend the mid joint so the root-to-end distance matches the target's.
        const glm::vec3 root = kin.Position(0);
        const float l1 = glm::distance(root, kin.Position(1));
        const float l2 = glm::distance(kin.Position(1), kin.Position(2));
        const float distance = glm::clamp(glm::distance(root, target), std::abs(l1 - l2), l1 + l2);
        BendMid(skeleton, kin, distance, pose);
        kin.Update(pose);

        // 2. Aim the root: swing root->end onto root->target, then twist about
        // that line so the mid joint lies in the half-plane of the pole.
        const glm::vec3 to_target = target - root;
        if (glm::dot(to_target, to_target) > kTiny) {
          const glm::vec3 n = glm::normalize(to_target);
          const glm::quat swing = RotationBetween(SafeNormalize(kin.End() - root, n), n);
          const glm::vec3 mid = swing * (kin.Position(1) - root);
          const glm::vec3 to_pole = pole - root;
          // A (nearly) straight chain, or a pole on the line, defines no plane:
          // then the twist is noise, and only the swing is applied.
          const auto off_line = [&](const glm::vec3& v) {
            return glm::length(v - glm::dot(v, n) * n) > 1e-4f * glm::length(v);
          };
          const float twist =
              off_line(mid) && off_line(to_pole) ? PlaneAngle(n, mid, to_pole) : 0.0f;
          RotateJoint(skeleton, kin, 0, chain[0], AxisAngle(n, twist) * swing, pose);
        }

        // 3. CCD passes absorb what limits and partial DOF sets left over.
        return 1 + RefineCcd(skeleton, kin, target, pose, options, options.max_iterations);
      });
}

IkResult SolveFabrik(const Skeleton& skeleton, std::span<const int> chain, const glm::vec3& target,
                     std::span<float> q, const IkOptions& options) {
  if (!ValidChain(skeleton, chain, q)) return InvalidChain();
  ClampChain(skeleton, chain, q);
  ChainKinematics kin(skeleton, chain, q);
  const size_t n = chain.size();
  std::vector<glm::vec3> p(n);
  std::vector<float> length(n - 1);
  return MultiStart(skeleton, chain, kin, target, q, options, [&](std::span<float> pose, bool) {
    kin.Update(pose);
    float total = 0.0f;
    for (size_t m = 0; m < n; ++m) p[m] = kin.Position(m);
    for (size_t m = 0; m + 1 < n; ++m) {
      length[m] = glm::distance(p[m], p[m + 1]);
      total += length[m];
    }
    const glm::vec3 base = p[0];
    int iterations = 0;
    if (glm::distance(base, target) >= total) {
      // Unreachable: the best the bones can do is a straight line at the target.
      const glm::vec3 dir = SafeNormalize(target - base, glm::vec3(0, 1, 0));
      for (size_t m = 0; m + 1 < n; ++m) p[m + 1] = p[m] + length[m] * dir;
      iterations = 1;
    } else {
      for (; iterations < options.max_iterations; ++iterations) {
        if (glm::distance(p[n - 1], target) <= 0.1f * options.tolerance) break;
        // Backward: pin the end on the target and pull each joint after it.
        p[n - 1] = target;
        for (size_t m = n - 1; m-- > 0;) {
          p[m] = p[m + 1] + length[m] * SafeNormalize(p[m] - p[m + 1], glm::vec3(0, 1, 0));
        }
        // Forward: pin the base back in place.
        p[0] = base;
        for (size_t m = 0; m + 1 < n; ++m) {
          p[m + 1] = p[m] + length[m] * SafeNormalize(p[m + 1] - p[m], glm::vec3(0, 1, 0));
        }
      }
    }
    // Positions -> DOFs: aim each joint, base first, so its child lands on
    // the FABRIK position (two sweeps per joint settle coupled Euler axes).
    for (size_t m = 0; m + 1 < n; ++m) {
      for (int pass = 0; pass < 2; ++pass) {
        kin.Update(pose);
        AimJoint(skeleton, kin, m, kin.Position(m + 1), p[m + 1], pose);
      }
    }
    return iterations + RefineCcd(skeleton, kin, target, pose, options, options.max_iterations);
  });
}

}  // namespace kinevo::core
