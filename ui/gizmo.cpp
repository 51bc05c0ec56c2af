#include "ui/gizmo.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

namespace kinevo::ui {
namespace {

constexpr float kPi = 3.14159265358979f;

glm::vec3 UnitAxis(int axis) {
  glm::vec3 e(0.0f);
  e[axis] = 1.0f;
  return e;
}

glm::quat AxisQuat(int axis, float angle) {
  return glm::angleAxis(angle, UnitAxis(axis));
}

float SegmentDistance(const glm::vec2& p, const glm::vec2& a, const glm::vec2& b) {
  const glm::vec2 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0.0f ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
  return glm::length(p - (a + t * ab));
}

bool Contains(std::string_view name, std::string_view part) {
  return name.find(part) != std::string_view::npos;
}

int NonLeafChildren(const core::Skeleton& skeleton, int joint) {
  int n = 0;
  for (int c : skeleton.Children(joint)) n += skeleton.Children(c).empty() ? 0 : 1;
  return n;
}

bool HasRotation(const core::Joint& joint) {
  for (int d : joint.rotation_dof) {
    if (d >= 0) return true;
  }
  return false;
}

}  // namespace

glm::vec3 DofWorldAxis(const core::Skeleton& skeleton, const glm::mat4& character_world, int dof,
                       std::span<const float> q) {
  const core::Dof& d = skeleton.dof(dof);
  const core::Joint& joint = skeleton.joint(d.joint);
  glm::quat frame = joint.rest_rotation;
  glm::mat3 parent(1.0f);
  if (joint.parent >= 0) {
    // Only the parent's rotation matters; FK of the ancestors (cheap next to a frame).
    std::vector<glm::mat4> global = skeleton.Forward(q);
    parent = glm::mat3(global[joint.parent]);
  }
  const int wanted = core::DofAxis(d.kind);
  const std::array<int, 3> order = core::RotationOrderAxes(joint.order);
  glm::vec3 local = UnitAxis(wanted);
  // Outermost step first: each step's axis is turned by the steps outside it.
  for (int step = 2; step >= 0; --step) {
    const int axis = order[step];
    if (axis == wanted) {
      local = frame * UnitAxis(axis);
      break;
    }
    const int other = joint.rotation_dof[axis];
    if (other >= 0) frame = frame * AxisQuat(axis, q[other]);
  }
  const glm::vec3 world = glm::mat3(character_world) * (parent * local);
  const float n = glm::length(world);
  return n > 0.0f ? world / n : UnitAxis(wanted);
}

std::vector<GizmoRing> JointRings(const core::Skeleton& skeleton, const glm::mat4& character_world,
                                  int joint, std::span<const float> q) {
  std::vector<GizmoRing> rings;
  const core::Joint& j = skeleton.joint(joint);
  if (!HasRotation(j)) return rings;
  const std::vector<glm::mat4> global = skeleton.Forward(q);
  const glm::vec3 center(character_world * global[joint][3]);
  for (int axis = 0; axis < 3; ++axis) {
    const int d = j.rotation_dof[axis];
    if (d < 0) continue;
    rings.push_back({d, axis, center, DofWorldAxis(skeleton, character_world, d, q)});
  }
  return rings;
}

ScreenRing ProjectRing(const GizmoRing& ring, float radius, const glm::vec3& eye,
                       const glm::mat4& view_proj, const glm::vec2& origin, const glm::vec2& size,
                       int segments) {
  ScreenRing out;
  const glm::vec3 n = ring.normal;
  const glm::vec3 helper = std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 u = glm::normalize(glm::cross(n, helper));
  const glm::vec3 v = glm::cross(n, u);
  const glm::vec3 to_eye = eye - ring.center;
  const float eye_distance = glm::length(to_eye);
  const glm::vec3 view = eye_distance > 0.0f ? to_eye / eye_distance : glm::vec3(0, 0, 1);
  for (int i = 0; i <= segments; ++i) {
    const float a = 2.0f * kPi * static_cast<float>(i) / static_cast<float>(segments);
    const glm::vec3 p = ring.center + radius * (std::cos(a) * u + std::sin(a) * v);
    const glm::vec4 clip = view_proj * glm::vec4(p, 1.0f);
    if (clip.w <= 1e-6f) continue;
    const glm::vec2 ndc(clip.x / clip.w, clip.y / clip.w);
    out.points.push_back(origin + (ndc * 0.5f + 0.5f) * size);
    // A little past the silhouette still counts as front, so a ring seen
    // edge-on stays grabbable along its whole length.
    out.front.push_back(glm::dot(p - ring.center, view) >= -0.1f * radius);
  }
  return out;
}

float RingDistance(const ScreenRing& ring, const glm::vec2& p) {
  float best = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i + 1 < ring.points.size(); ++i) {
    if (!ring.front[i] && !ring.front[i + 1]) continue;
    best = std::min(best, SegmentDistance(p, ring.points[i], ring.points[i + 1]));
  }
  return best;
}

int HitRing(std::span<const ScreenRing> rings, const glm::vec2& p, float tolerance) {
  int hit = -1;
  float best = tolerance;
  for (size_t i = 0; i < rings.size(); ++i) {
    const float d = RingDistance(rings[i], p);
    if (d <= best) {
      best = d;
      hit = static_cast<int>(i);
    }
  }
  return hit;
}

float ScreenConstantRadius(const glm::vec3& center, const glm::vec3& eye, float fov_y,
                           float viewport_height, float pixels) {
  const float metres_per_pixel =
      2.0f * glm::length(center - eye) * std::tan(0.5f * fov_y) / std::max(viewport_height, 1.0f);
  return 0.5f * pixels * metres_per_pixel;
}

float ScreenAngle(const glm::vec2& center, const glm::vec2& a, const glm::vec2& b) {
  // Flip y so that counter-clockwise on the screen is the positive sense.
  const glm::vec2 va(a.x - center.x, center.y - a.y);
  const glm::vec2 vb(b.x - center.x, center.y - b.y);
  if (glm::dot(va, va) < 1e-12f || glm::dot(vb, vb) < 1e-12f) return 0.0f;
  return std::atan2(va.x * vb.y - va.y * vb.x, glm::dot(va, vb));
}

float RingDirection(const GizmoRing& ring, const glm::vec3& eye) {
  return glm::dot(ring.normal, eye - ring.center) >= 0.0f ? 1.0f : -1.0f;
}

float RingDragValue(const core::Dof& dof, float start_value, float swept, float direction) {
  return dof.Clamp(start_value + direction * swept);
}

bool IsEndEffector(const core::Skeleton& skeleton, int joint) {
  if (skeleton.joint(joint).parent < 0) return false;
  if (skeleton.Children(joint).empty()) return true;
  const std::string& name = skeleton.joint(joint).name;
  return Contains(name, "wrist") || Contains(name, "ankle") || Contains(name, "hand") ||
         Contains(name, "foot");
}

std::vector<int> EffectorChain(const core::Skeleton& skeleton, int effector) {
  const core::Joint& e = skeleton.joint(effector);
  int base = effector;
  if (HasRotation(e) && e.parent >= 0 && skeleton.joint(e.parent).parent >= 0) {
    base = skeleton.joint(e.parent).parent;
  } else {
    for (int climbed = 0; climbed < 3; ++climbed) {
      const int parent = skeleton.joint(base).parent;
      if (parent < 0) break;
      // Stop below a branching joint: the chain moves one limb.
      if (base != effector && NonLeafChildren(skeleton, parent) > 1) break;
      base = parent;
      if (NonLeafChildren(skeleton, base) > 1) {
        // The parent itself branches (the effector hangs off the chest): it is
        // the only joint that can move the effector.
        break;
      }
    }
  }
  core::Expected<std::vector<int>> chain = core::IkChain(skeleton, base, effector);
  return chain ? std::move(chain).value() : std::vector<int>{effector};
}

bool IsTwoBoneChain(const core::Skeleton& skeleton, std::span<const int> chain) {
  return chain.size() == 3 && HasRotation(skeleton.joint(chain[2]));
}

std::vector<int> ChainDofs(const core::Skeleton& skeleton, std::span<const int> chain) {
  std::vector<int> dofs;
  for (size_t m = 0; m + 1 < chain.size(); ++m) {
    for (int d : skeleton.joint(chain[m]).rotation_dof) {
      if (d >= 0) dofs.push_back(d);
    }
  }
  return dofs;
}

core::IkResult SolveIkDrag(const core::Skeleton& skeleton, const glm::mat4& character_world,
                           std::span<const int> chain, const glm::vec3& world_target,
                           std::span<float> q) {
  if (chain.size() < 2 || ChainDofs(skeleton, chain).empty()) {
    core::IkResult none;
    none.error = std::numeric_limits<float>::infinity();
    return none;
  }
  const glm::vec3 target(glm::inverse(character_world) * glm::vec4(world_target, 1.0f));
  core::IkOptions options;
  // A drag continues from the last frame's pose: random restarts would make
  // the limb jump between equally good solutions while the cursor moves.
  options.restarts = 0;
  options.max_iterations = 32;
  if (IsTwoBoneChain(skeleton, chain)) {
    // The pole is the current elbow / knee, so the limb keeps bending the way it does.
    const std::vector<glm::mat4> global = skeleton.Forward(q);
    const glm::vec3 pole(global[chain[1]][3]);
    return core::SolveTwoBone(skeleton, chain, target, pole, q, options);
  }
  return core::SolveCcd(skeleton, chain, target, q, options);
}

bool ViewPlanePoint(const glm::mat4& view_proj, const glm::vec2& origin, const glm::vec2& size,
                    const glm::vec2& pixel, const glm::vec3& plane_point,
                    const glm::vec3& plane_normal, glm::vec3* out) {
  const glm::vec2 ndc = (pixel - origin) / glm::max(size, glm::vec2(1.0f)) * 2.0f - 1.0f;
  const glm::mat4 inv = glm::inverse(view_proj);
  // Vulkan depth runs 0 (near) to 1 (far).
  glm::vec4 n = inv * glm::vec4(ndc, 0.0f, 1.0f);
  glm::vec4 f = inv * glm::vec4(ndc, 1.0f, 1.0f);
  if (std::abs(n.w) < 1e-12f || std::abs(f.w) < 1e-12f) return false;
  const glm::vec3 a = glm::vec3(n) / n.w, b = glm::vec3(f) / f.w;
  const glm::vec3 dir = b - a;
  const float denom = glm::dot(dir, plane_normal);
  if (std::abs(denom) < 1e-9f) return false;
  const float t = glm::dot(plane_point - a, plane_normal) / denom;
  if (t < 0.0f) return false;
  *out = a + t * dir;
  return true;
}

}  // namespace kinevo::ui
