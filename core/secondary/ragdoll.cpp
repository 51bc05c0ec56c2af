#include "core/secondary/ragdoll.h"

#include <algorithm>
#include <array>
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

// Mass of a body: a base share plus a line density along its bones, so a
// long thigh outweighs a toe; only the ratios matter to the fall.
constexpr float kBodyMass = 0.5f;      // kg
constexpr float kLineDensity = 10.0f;  // kg/m
// Spacing of a bone's contact spheres along it (ends always included).
constexpr float kSphereSpacing = 0.08f;
// The radius of gyration of a limb about its bone, metres (a thigh's is
// about 5 cm).
constexpr float kFleshRadius = 0.06f;
// Asleep when the kinetic energy per kilogram stays below this (J/kg, a
// mean speed of about 2.4 cm/s) for kSleepSeconds while touching the ground.
constexpr float kSleepEnergyPerKg = 3e-4f;
constexpr float kSleepSeconds = 0.25f;
// Flesh against the ground: a body touching it loses this share of its
// spin per second (a line of spheres alone would roll about its bone for
// free). Limp muscles: each joint loses this share of its relative spin.
constexpr float kRollDamping = 4.0f;   // 1/s
constexpr float kJointDamping = 2.0f;  // 1/s
// How far a joint of the read pose may sit below the contact plane before
// the pose is lifted, metres.
constexpr float kPoseSlack = 5e-4f;

glm::vec3 Rotate(const glm::quat& r, const glm::vec3& v) {
  return r * v;
}

// r += 0.5 [dphi, 0] r, normalized: a small rotation by the vector dphi.
void Turn(glm::quat& r, const glm::vec3& dphi) {
  const glm::quat d(0.0f, dphi.x, dphi.y, dphi.z);
  r = glm::normalize(r + 0.5f * (d * r));
}

// The rotation vector of q (angle times axis), the short way round.
glm::vec3 RotationVector(glm::quat q) {
  if (q.w < 0.0f) q = -q;
  const glm::vec3 v(q.x, q.y, q.z);
  const float s = glm::length(v);
  if (s < 1e-9f) return 2.0f * v;
  return (2.0f * std::atan2(s, q.w) / s) * v;
}

// One rigid body per joint that can turn (and the root); joints that cannot
// turn are welded to their parent's body.
struct RigidBody {
  int joint = 0;
  float inv_mass = 0.0f;
  glm::mat3 inertia{1.0f};  // about the centre of mass, in the body frame
  glm::mat3 inv_inertia{1.0f};
  float reach = 0.0f;   // the farthest sphere centre from the centre of mass
  glm::vec3 com{0.0f};  // centre of mass in the joint's frame
  int first_sphere = 0, sphere_count = 0;
  glm::vec3 x{0.0f}, x_prev{0.0f}, v{0.0f};  // centre of mass, model space
  glm::quat r{1.0f, 0.0f, 0.0f, 0.0f}, r_prev{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 w{0.0f};  // angular velocity, model space
  bool touching = false;

  glm::mat3 InvInertiaWorld() const {
    const glm::mat3 m = glm::mat3_cast(r);
    return m * inv_inertia * glm::transpose(m);
  }
};

// The joint between a body and its parent body: a point both share and the
// child's rotation DOFs, limited.
struct Link {
  int parent = 0, child = 0;  // bodies
  int joint = 0;
  glm::vec3 anchor{0.0f};  // the joint's origin relative to the parent's COM, parent frame
  glm::quat frame{1.0f, 0.0f, 0.0f, 0.0f};  // parent body frame -> the joint's frame at zero DOFs
  glm::vec3 angles{0.0f};                   // last DOF angles read, to stay near
};

class Ragdoll {
 public:
  Ragdoll(const Skeleton& skeleton, float radius, float friction)
      : skeleton_(skeleton), radius_(radius), friction_(friction) {}

  // Builds the bodies from the pose q and their velocities from q_prev, a
  // substep earlier.
  void Build(std::span<const float> q, std::span<const float> q_prev) {
    const int n = skeleton_.JointCount();
    q_.assign(q.begin(), q.end());
    std::vector<glm::mat4> g = skeleton_.Forward(q), gp = skeleton_.Forward(q_prev);
    body_of_.assign(n, -1);
    for (int j = 0; j < n; ++j) {
      const Joint& joint = skeleton_.joint(j);
      const bool turns =
          joint.rotation_dof[0] >= 0 || joint.rotation_dof[1] >= 0 || joint.rotation_dof[2] >= 0;
      if (joint.parent < 0 || turns) {
        body_of_[j] = static_cast<int>(bodies_.size());
        RigidBody b;
        b.joint = j;
        bodies_.push_back(b);
      } else {
        body_of_[j] = body_of_[joint.parent];
      }
    }
    // Spheres along every bone, in the frame of the bone's parent's body.
    std::vector<std::vector<glm::vec3>> spheres(bodies_.size());
    std::vector<std::vector<float>> sphere_mass(bodies_.size());
    for (size_t b = 0; b < bodies_.size(); ++b) {
      const glm::mat4 inv = glm::inverse(g[bodies_[b].joint]);
      bool any_bone = false;
      for (int c = 0; c < n; ++c) {
        const int p = skeleton_.joint(c).parent;
        if (p < 0 || body_of_[p] != static_cast<int>(b)) continue;
        const glm::vec3 a = glm::vec3(inv * g[p][3]), e = glm::vec3(inv * g[c][3]);
        const float len = glm::length(e - a);
        const int count = std::max(2, static_cast<int>(std::ceil(len / kSphereSpacing)) + 1);
        for (int i = 0; i < count; ++i) {
          spheres[b].push_back(a + (e - a) * (float(i) / float(count - 1)));
          sphere_mass[b].push_back(kLineDensity * len / float(count));
        }
        any_bone = true;
      }
      if (!any_bone) {
        spheres[b].push_back(glm::vec3(0.0f));
        sphere_mass[b].push_back(0.0f);
      }
      // A base mass spread over the spheres keeps every body solid.
      for (float& m : sphere_mass[b]) m += kBodyMass / float(sphere_mass[b].size());
    }
    for (size_t b = 0; b < bodies_.size(); ++b) {
      RigidBody& body = bodies_[b];
      float mass = 0.0f;
      glm::vec3 com(0.0f);
      for (size_t i = 0; i < spheres[b].size(); ++i) {
        mass += sphere_mass[b][i];
        com += sphere_mass[b][i] * spheres[b][i];
      }
      com /= mass;
      // Point masses, each a solid ball of the flesh radius: an inertia no
      // axis has zero of (a straight bone still resists twisting as a limb
      // does; a thin rod's twist would spin at the slightest touch).
      const float flesh = std::max(radius_, kFleshRadius);
      const float ball = 0.4f * flesh * flesh;
      glm::mat3 inertia(0.0f);
      for (size_t i = 0; i < spheres[b].size(); ++i) {
        const glm::vec3 d = spheres[b][i] - com;
        const float m = sphere_mass[b][i];
        inertia += m * (glm::dot(d, d) + ball) * glm::mat3(1.0f) - m * glm::outerProduct(d, d);
      }
      body.inv_mass = 1.0f / mass;
      body.inertia = inertia;
      body.inv_inertia = glm::inverse(inertia);
      for (const glm::vec3& p : spheres[b]) body.reach = std::max(body.reach, glm::length(p - com));
      body.com = com;
      body.first_sphere = static_cast<int>(sphere_.size());
      body.sphere_count = static_cast<int>(spheres[b].size());
      for (const glm::vec3& s : spheres[b]) sphere_.push_back(s - com);
      mass_ += mass;
      const glm::mat4& m = g[body.joint];
      const glm::mat4& mp = gp[body.joint];
      body.r = glm::normalize(glm::quat_cast(glm::mat3(m)));
      body.r_prev = glm::normalize(glm::quat_cast(glm::mat3(mp)));
      body.x = glm::vec3(m * glm::vec4(com, 1.0f));
      body.x_prev = glm::vec3(mp * glm::vec4(com, 1.0f));
      body.v = (body.x - body.x_prev) / kSubstep;
      body.w = RotationVector(body.r * glm::inverse(body.r_prev)) / kSubstep;
    }
    lambda_.assign(sphere_.size(), 0.0f);
    for (size_t b = 1; b < bodies_.size(); ++b) {
      const RigidBody& child = bodies_[b];
      const Joint& joint = skeleton_.joint(child.joint);
      Link link;
      link.child = static_cast<int>(b);
      link.parent = body_of_[joint.parent];
      link.joint = child.joint;
      const RigidBody& parent = bodies_[link.parent];
      const glm::mat4 inv = glm::inverse(g[parent.joint]);
      link.anchor = glm::vec3(inv * g[child.joint][3]) - parent.com;
      link.frame =
          glm::normalize(glm::quat_cast(glm::mat3(inv * g[joint.parent]))) * joint.rest_rotation;
      link.angles = DofAngles(child.joint, q);
      links_.push_back(link);
    }
    root_angles_ = DofAngles(0, q);
  }

  float Mass() const { return mass_; }
  bool Asleep() const { return asleep_; }

  // One substep: integrate, `iterations` passes of joints, limits and
  // contacts, velocities from the moves, then the contacts' velocity pass.
  void Step(float gravity, float keep, float contact, int iterations) {
    if (asleep_) return;
    const float h = kSubstep;
    for (RigidBody& b : bodies_) {
      b.v = (b.v + glm::vec3(0.0f, -gravity * h, 0.0f)) * keep;
      b.w *= keep;
      b.x_prev = b.x;
      b.r_prev = b.r;
      b.x += h * b.v;
      Turn(b.r, h * b.w);
    }
    std::fill(lambda_.begin(), lambda_.end(), 0.0f);
    for (int it = 0; it < iterations; ++it) {
      for (RigidBody& b : bodies_) SolveContacts(b, contact);
      for (Link& link : links_) {
        SolvePoint(link);
        SolveLimit(link);
      }
    }
    for (RigidBody& b : bodies_) {
      b.v = (b.x - b.x_prev) / h;
      b.w = RotationVector(b.r * glm::inverse(b.r_prev)) / h;
    }
    // The velocity pass, as many times as the position pass: a body
    // touching at several spheres needs them all to agree.
    bool touching = false;
    for (int it = 0; it < iterations; ++it)
      for (RigidBody& b : bodies_) touching |= ContactVelocities(b, h, it == 0);
    const float roll_keep = 1.0f / (1.0f + h * kRollDamping);
    for (RigidBody& b : bodies_)
      if (b.touching) b.w *= roll_keep;
    const float joint_keep = 1.0f / (1.0f + h * kJointDamping);
    for (const Link& link : links_) DampJoint(link, joint_keep);
    const float energy = KineticEnergy();
    quiet_ = touching && energy < kSleepEnergyPerKg * mass_ ? quiet_ + 1 : 0;
    if (quiet_ >= static_cast<int>(kSleepSeconds / h)) {
      asleep_ = true;
      for (RigidBody& b : bodies_) b.v = b.w = glm::vec3(0.0f);
    }
  }

  float KineticEnergy() const {
    float e = 0.0f;
    for (const RigidBody& b : bodies_) {
      const glm::vec3 w = glm::inverse(b.r) * b.w;  // in the body frame
      e += 0.5f * glm::dot(b.v, b.v) / b.inv_mass + 0.5f * glm::dot(w, b.inertia * w);
    }
    return e;
  }

  float LowestSphere() const {
    float low = 1e30f;
    for (const RigidBody& b : bodies_)
      for (int i = 0; i < b.sphere_count; ++i)
        low = std::min(low, (b.x + Rotate(b.r, sphere_[b.first_sphere + i])).y);
    return low;
  }

  float FastestSphere() const {
    float fast = 0.0f;
    for (const RigidBody& b : bodies_)
      for (int i = 0; i < b.sphere_count; ++i)
        fast = std::max(
            fast, glm::length(b.v + glm::cross(b.w, Rotate(b.r, sphere_[b.first_sphere + i]))));
    return fast;
  }

  // The pose the bodies are in: the root's translation and rotation, each
  // link's DOF angles (clamped; the limit passes keep them near already).
  // Read only: nothing goes back into the bodies.
  void ReadPose(std::span<float> q) {
    std::copy(q_.begin(), q_.end(), q.begin());
    const RigidBody& root = bodies_[0];
    const Joint& rj = skeleton_.joint(0);
    const glm::vec3 origin = root.x - Rotate(root.r, root.com);
    for (int axis = 0; axis < 3; ++axis)
      if (int d = rj.translation_dof[axis]; d >= 0)
        q[d] = skeleton_.dof(d).Clamp(origin[axis] - rj.rest_translation[axis]);
    root_angles_ = WriteAngles(0, glm::inverse(rj.rest_rotation) * root.r, root_angles_, q);
    for (Link& link : links_) {
      const glm::quat d =
          glm::inverse(link.frame) * glm::inverse(bodies_[link.parent].r) * bodies_[link.child].r;
      link.angles = WriteAngles(link.joint, d, link.angles, q);
    }
  }

 private:
  glm::vec3 DofAngles(int j, std::span<const float> q) const {
    glm::vec3 a(0.0f);
    for (int axis = 0; axis < 3; ++axis)
      if (int d = skeleton_.joint(j).rotation_dof[axis]; d >= 0) a[axis] = q[d];
    return a;
  }

  // The joint's DOF angles (from `near`) whose rotation is nearest d: a few
  // damped Gauss-Newton steps on the rotation error, each clamped to the
  // limits; axes without a DOF stay zero. Not an Euler decomposition: that
  // is singular where a middle angle passes pi/2 (an elbow bending past a
  // right angle), and dropping a locked axis there jumps.
  glm::vec3 Limited(int j, const glm::quat& d, const glm::vec3& near, int steps) const {
    const Joint& joint = skeleton_.joint(j);
    const std::array<int, 3> axes = RotationOrderAxes(joint.order);
    glm::vec3 a(0.0f);
    for (int axis = 0; axis < 3; ++axis)
      if (int dof = joint.rotation_dof[axis]; dof >= 0)
        a[axis] = skeleton_.dof(dof).Clamp(near[axis]);
    for (int step = 0; step < steps; ++step) {
      glm::quat f[3];
      for (int k = 0; k < 3; ++k) {
        glm::vec3 u(0.0f);
        u[axes[k]] = 1.0f;
        f[k] = glm::angleAxis(a[axes[k]], u);
      }
      const glm::vec3 e = RotationVector(d * glm::inverse(f[2] * f[1] * f[0]));
      if (glm::dot(e, e) < 1e-12f) break;
      // Column of axes[k]: that axis as the factors to its left turn it.
      glm::mat3 jac(0.0f);
      glm::quat left(1.0f, 0.0f, 0.0f, 0.0f);
      for (int k = 2; k >= 0; --k) {
        glm::vec3 u(0.0f);
        u[axes[k]] = 1.0f;
        if (joint.rotation_dof[axes[k]] >= 0) jac[axes[k]] = left * u;
        left = left * f[k];
      }
      glm::mat3 normal = glm::transpose(jac) * jac;
      for (int axis = 0; axis < 3; ++axis)
        normal[axis][axis] += joint.rotation_dof[axis] >= 0 ? 1e-4f : 1.0f;
      const glm::vec3 delta = glm::inverse(normal) * (glm::transpose(jac) * e);
      for (int axis = 0; axis < 3; ++axis)
        if (int dof = joint.rotation_dof[axis]; dof >= 0)
          a[axis] = skeleton_.dof(dof).Clamp(a[axis] + delta[axis]);
    }
    return a;
  }

  glm::vec3 WriteAngles(int j, const glm::quat& d, const glm::vec3& near,
                        std::span<float> q) const {
    const glm::vec3 a = Limited(j, d, near, 6);
    for (int axis = 0; axis < 3; ++axis)
      if (int dof = skeleton_.joint(j).rotation_dof[axis]; dof >= 0) q[dof] = a[axis];
    return a;
  }

  // A positional correction p applied at offset r (model space) of body b.
  static void Push(RigidBody& b, const glm::mat3& inv_i, const glm::vec3& r, const glm::vec3& p) {
    b.x += p * b.inv_mass;
    Turn(b.r, inv_i * glm::cross(r, p));
  }

  // The relative spin of a joint's two bodies shrinks to `keep` of itself,
  // the angular momentum they share unchanged.
  void DampJoint(const Link& link, float keep) {
    RigidBody& p = bodies_[link.parent];
    RigidBody& c = bodies_[link.child];
    const glm::vec3 rel = c.w - p.w;
    const float m = glm::length(rel);
    if (m < 1e-9f) return;
    const glm::vec3 n = rel / m;
    const glm::mat3 ip = p.InvInertiaWorld(), ic = c.InvInertiaWorld();
    const float w = glm::dot(n, ip * n) + glm::dot(n, ic * n);
    const glm::vec3 impulse = ((1.0f - keep) * m / w) * n;
    c.w -= ic * impulse;
    p.w += ip * impulse;
  }

  // A velocity impulse at offset r.
  static void Apply(RigidBody& b, const glm::mat3& inv_i, const glm::vec3& r, const glm::vec3& p) {
    b.v += p * b.inv_mass;
    b.w += inv_i * glm::cross(r, p);
  }

  static float Weight(const RigidBody& b, const glm::mat3& inv_i, const glm::vec3& r,
                      const glm::vec3& n) {
    const glm::vec3 rn = glm::cross(r, n);
    return b.inv_mass + glm::dot(rn, inv_i * rn);
  }

  // The joint's point: the child's origin onto the parent's anchor.
  void SolvePoint(Link& link) {
    RigidBody& p = bodies_[link.parent];
    RigidBody& c = bodies_[link.child];
    const glm::vec3 rp = Rotate(p.r, link.anchor), rc = Rotate(c.r, -c.com);
    const glm::vec3 delta = (c.x + rc) - (p.x + rp);
    const float len = glm::length(delta);
    if (len < 1e-7f) return;
    const glm::vec3 n = delta / len;
    const glm::mat3 ip = p.InvInertiaWorld(), ic = c.InvInertiaWorld();
    const float w = Weight(p, ip, rp, n) + Weight(c, ic, rc, n);
    const glm::vec3 impulse = (len / w) * n;
    Push(p, ip, rp, impulse);
    Push(c, ic, rc, -impulse);
  }

  // The joint's limits: the child turned (against the parent, by inertia)
  // to the nearest rotation its DOFs allow.
  void SolveLimit(Link& link) {
    RigidBody& p = bodies_[link.parent];
    RigidBody& c = bodies_[link.child];
    const glm::quat base = p.r * link.frame;
    const glm::quat d = glm::inverse(base) * c.r;
    const glm::vec3 a = Limited(link.joint, d, link.angles, 2);
    const glm::quat target = base * EulerToQuat(skeleton_.joint(link.joint).order, a);
    const glm::vec3 theta = RotationVector(target * glm::inverse(c.r));
    const float angle = glm::length(theta);
    if (angle < 1e-6f) return;
    const glm::vec3 n = theta / angle;
    const glm::mat3 ip = p.InvInertiaWorld(), ic = c.InvInertiaWorld();
    const float w = glm::dot(n, ip * n) + glm::dot(n, ic * n);
    const glm::vec3 impulse = (angle / w) * n;
    Turn(c.r, ic * impulse);
    Turn(p.r, -(ip * impulse));
  }

  // Every sphere of b out of the ground (its centre at or above `contact`),
  // and held where it touched while the push allows (static friction).
  void SolveContacts(RigidBody& b, float contact) {
    if (b.x.y - b.reach > contact) return;  // no sphere can touch
    const glm::vec3 up(0.0f, 1.0f, 0.0f);
    glm::mat3 inv_i;
    bool have_inv_i = false;
    for (int i = 0; i < b.sphere_count; ++i) {
      const glm::vec3& local = sphere_[b.first_sphere + i];
      glm::vec3 r = Rotate(b.r, local);
      const float depth = contact - (b.x + r).y;
      if (depth <= 0.0f) continue;
      // One world inertia per body and pass: the pushes turn it little.
      if (!have_inv_i) inv_i = b.InvInertiaWorld();
      have_inv_i = true;
      const float dl = depth / Weight(b, inv_i, r, up);
      Push(b, inv_i, r, dl * up);
      float& lambda = lambda_[b.first_sphere + i];
      lambda += dl;
      r = Rotate(b.r, local);
      const glm::vec3 moved = (b.x + r) - (b.x_prev + Rotate(b.r_prev, local));
      const glm::vec3 slide(moved.x, 0.0f, moved.z);
      const float s = glm::length(slide);
      if (s < 1e-9f) continue;
      const glm::vec3 t = slide / s;
      const float dt = s / Weight(b, inv_i, r, t);
      if (dt <= friction_ * lambda) Push(b, inv_i, r, -dt * t);
    }
  }

  // Restitution 0 and sliding friction at the spheres that touched this
  // substep; true when any did.
  bool ContactVelocities(RigidBody& b, float h, bool friction) {
    bool any = false;
    glm::mat3 inv_i;
    for (int i = 0; i < b.sphere_count; ++i) {
      const float lambda = lambda_[b.first_sphere + i];
      if (lambda <= 0.0f) continue;
      if (!any) inv_i = b.InvInertiaWorld();
      any = true;
      const glm::vec3 r = Rotate(b.r, sphere_[b.first_sphere + i]);
      const glm::vec3 up(0.0f, 1.0f, 0.0f);
      glm::vec3 u = b.v + glm::cross(b.w, r);
      // Normal: the sphere's vertical speed to zero, whichever way (the
      // push out of the ground must not become a bounce).
      Apply(b, inv_i, r, (-u.y / Weight(b, inv_i, r, up)) * up);
      // Tangential: Coulomb, the impulse at most friction times the normal
      // one (lambda / h).
      u = b.v + glm::cross(b.w, r);
      const glm::vec3 slide(u.x, 0.0f, u.z);
      const float s = glm::length(slide);
      if (s < 1e-9f || !friction) continue;
      const glm::vec3 t = slide / s;
      const float stop = s / Weight(b, inv_i, r, t);
      Apply(b, inv_i, r, -std::min(stop, friction_ * lambda / h) * t);
    }
    b.touching = any;
    return any;
  }

  const Skeleton& skeleton_;
  float radius_, friction_;
  std::vector<float> q_;  // the start pose: DOFs no body moves keep their values
  std::vector<int> body_of_;
  std::vector<RigidBody> bodies_;
  std::vector<Link> links_;
  std::vector<glm::vec3> sphere_;  // relative to the body's COM, body frame
  std::vector<float> lambda_;      // each sphere's push this substep
  glm::vec3 root_angles_{0.0f};
  float mass_ = 0.0f;
  int quiet_ = 0;
  bool asleep_ = false;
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

  Ragdoll body(skeleton, settings.radius, settings.friction);
  body.Build(q, start < kSubstep ? std::span<const float>(q) : std::span<const float>(q_prev));

  RagdollFall fall;
  // The spheres' centres rest at ground + radius, or where the start pose
  // already has one lower (no jump at the start).
  const float contact = std::min(settings.ground + settings.radius, body.LowestSphere());
  fall.contact_height = contact;

  const int substeps = static_cast<int>(std::ceil(settings.duration / kSubstep - 1e-4f));
  const float keep = 1.0f / (1.0f + kSubstep * settings.drag);
  std::vector<float> poses(static_cast<size_t>(substeps + 1) * dofs);
  std::copy(q.begin(), q.end(), poses.begin());
  fall.energy.reserve(substeps + 1);
  fall.energy.push_back(body.KineticEnergy());
  float lowest = contact;
  const int lift_dof = skeleton.joint(0).translation_dof[1];
  std::vector<glm::mat4> global(skeleton.JointCount());
  for (int s = 1; s <= substeps; ++s) {
    body.Step(settings.gravity, keep, contact, settings.iterations);
    body.ReadPose(q);
    // The pose chains the joints from the root, so what the solver left of
    // the joints' gaps adds up toward the feet and hands (a few cm at an
    // impact): the pose, not the bodies, is lifted back above the ground.
    skeleton.Forward(q, global);
    float low = 1e30f;
    for (const glm::mat4& m : global) low = std::min(low, m[3].y);
    if (low < contact - kPoseSlack && lift_dof >= 0) {
      const float before = q[lift_dof];
      q[lift_dof] = skeleton.dof(lift_dof).Clamp(before + (contact - kPoseSlack - low));
      low += q[lift_dof] - before;
    }
    std::copy(q.begin(), q.end(), poses.begin() + static_cast<size_t>(s) * dofs);
    lowest = std::min(lowest, low);
    fall.energy.push_back(body.KineticEnergy());
    if (body.Asleep() && fall.rest_time < 0.0f) fall.rest_time = s * kSubstep;
  }
  fall.lowest = lowest;
  fall.final_speed = body.FastestSphere();
  fall.mass = body.Mass();

  // Keys: the clip's before `start`, linear frame keys up to `start`, the
  // fall's frames after.
  Clip out = clip;
  out.duration = start + settings.duration;
  const float rate = clip.frame_rate;
  Clip tail;  // the fall's keys alone, for key reduction
  tail.duration = out.duration;
  tail.frame_rate = rate;
  // Keys at the start, at the clip's frames after it (so a frame shows a
  // simulated pose, not a line between two: an impact turns a body fast)
  // and at the end.
  std::vector<float> times = {0.0f};
  for (int f = static_cast<int>(std::floor(start * rate)) + 1;; ++f) {
    const float t = f / rate - start;
    if (t >= settings.duration - 1e-5f) break;
    if (t > 1e-5f) times.push_back(t);
  }
  times.push_back(settings.duration);
  for (int d = 0; d < dofs; ++d) {
    std::vector<Key> keys;
    keys.reserve(times.size());
    for (const float t : times) {
      float u = t / kSubstep;
      if (std::abs(u - std::round(u)) < 1e-3f) u = std::round(u);
      const int s0 = std::min(substeps, static_cast<int>(std::floor(u)));
      const int s1 = std::min(substeps, s0 + 1);
      const float a = std::clamp(u - s0, 0.0f, 1.0f);
      const float v = poses[size_t(s0) * dofs + d] * (1 - a) + poses[size_t(s1) * dofs + d] * a;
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
