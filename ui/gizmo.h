#pragma once

// The viewport's posing tools as plain math, so they can be tested without a
// window: the rotate gizmo (one ring per rotational DOF of the selected joint,
// each about the world axis that DOF turns at the current pose, dragged by
// the angle swept around the ring's centre on screen) and the IK drag (an end
// effector follows the cursor in the view plane; core IK solves its chain
// within the DOF limits). ui/panels/viewport.cpp draws and drives them.

#include <span>
#include <vector>

#include "core/skeleton/ik.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::ui {

// ---- rotate gizmo -------------------------------------------------------------

// One ring of the rotate gizmo.
struct GizmoRing {
  int dof = -1;               // global DOF index in the skeleton
  int axis = 0;               // 0 = X, 1 = Y, 2 = Z: the joint-local axis (and the colour)
  glm::vec3 center{0.0f};     // the joint's world position
  glm::vec3 normal{0, 1, 0};  // unit world axis the DOF rotates about at this pose
};

// The unit world axis that rotational DOF `dof` turns its joint's subtree
// about at pose q. The DOFs are Euler angles applied innermost-first in the
// joint's rotation order, so the axis of the DOF at step s is the joint's
// parent frame * rest rotation * the rotations of the steps after s, applied
// to the local X, Y or Z; changing the DOF itself does not move its axis.
// `character_world` places the skeleton's model space in the world (the
// character node's world matrix; a rigid transform). `dof` must be a
// rotational DOF of the skeleton.
glm::vec3 DofWorldAxis(const core::Skeleton& skeleton, const glm::mat4& character_world, int dof,
                       std::span<const float> q);

// The rings of `joint`'s rotational DOFs (X, Y, Z order), empty for a joint
// without any. q has DofCount() values.
std::vector<GizmoRing> JointRings(const core::Skeleton& skeleton, const glm::mat4& character_world,
                                  int joint, std::span<const float> q);

// A ring as the viewer sees it: `points` (closed polyline, pixels) and for
// each point whether it lies on the half of the ring facing the camera.
struct ScreenRing {
  std::vector<glm::vec2> points;
  std::vector<bool> front;
};

// Projects the circle of world radius `radius` around ring.center in the
// plane normal to ring.normal. Points behind the camera are dropped.
ScreenRing ProjectRing(const GizmoRing& ring, float radius, const glm::vec3& eye,
                       const glm::mat4& view_proj, const glm::vec2& origin, const glm::vec2& size,
                       int segments = 72);

// Pixel distance from p to the nearest segment of the ring's front half (a
// segment counts as front when either end is); +infinity without one.
float RingDistance(const ScreenRing& ring, const glm::vec2& p);

// The ring within `tolerance` pixels of p that is nearest, or -1.
int HitRing(std::span<const ScreenRing> rings, const glm::vec2& p, float tolerance);

// World radius that makes a ring around `center` about `pixels` tall on a
// viewport `viewport_height` pixels high with vertical field of view fov_y.
float ScreenConstantRadius(const glm::vec3& center, const glm::vec3& eye, float fov_y,
                           float viewport_height, float pixels);

// Signed angle in (-pi, pi] from a to b around `center`, in pixel
// coordinates (y down); positive is counter-clockwise as the viewer sees it.
float ScreenAngle(const glm::vec2& center, const glm::vec2& a, const glm::vec2& b);

// +1 when the ring's axis points towards the eye (a positive rotation then
// looks counter-clockwise), -1 when it points away.
float RingDirection(const GizmoRing& ring, const glm::vec3& eye);

// The DOF value after dragging a ring: the value at the start of the drag
// plus the total angle swept on screen (`swept`, radians, counter-clockwise
// positive, summed frame by frame so it may exceed a turn) in the ring's
// direction, clamped to the DOF's limits (Dof::Clamp).
float RingDragValue(const core::Dof& dof, float start_value, float swept, float direction);

// ---- IK drag ------------------------------------------------------------------

// Joints an animator grabs to pose a limb: leaves (hand, toe and head tips,
// heels) and joints named like wrists, ankles, hands or feet.
bool IsEndEffector(const core::Skeleton& skeleton, int joint);

// The chain (base first, `effector` last) an IK drag of `effector` moves. A
// wrist or ankle (an effector with DOFs whose parent and grandparent exist)
// gets the two-bone chain [grandparent, parent, effector] (upper arm, elbow,
// wrist; thigh, knee, ankle). A tip climbs at most three joints, stopping
// below a branching joint (one with two or more non-leaf children: chest,
// hips), so dragging a hand tip never bends the spine. A root joint alone
// gives a chain of one joint (nothing to solve).
std::vector<int> EffectorChain(const core::Skeleton& skeleton, int effector);

// True when `chain` is solved with the analytic two-bone solver (three joints
// ending in a joint with DOFs); CCD otherwise.
bool IsTwoBoneChain(const core::Skeleton& skeleton, std::span<const int> chain);

// The DOFs an IK solve of `chain` may write: the rotational DOFs of every
// chain joint but the effector (see core/skeleton/ik.h).
std::vector<int> ChainDofs(const core::Skeleton& skeleton, std::span<const int> chain);

// Solves q in place so that the chain's effector moves onto `world_target`,
// with core IK (two-bone with the current bend plane as the pole, or CCD),
// continuing from q so successive drag frames stay continuous (no random
// restarts). Only ChainDofs(chain) change, always within their limits.
core::IkResult SolveIkDrag(const core::Skeleton& skeleton, const glm::mat4& character_world,
                           std::span<const int> chain, const glm::vec3& world_target,
                           std::span<float> q);

// The world point under `pixel` on the plane through `plane_point` with unit
// normal `plane_normal` (the view plane of a drag); false when the ray is
// parallel to the plane or the point lies behind the eye.
bool ViewPlanePoint(const glm::mat4& view_proj, const glm::vec2& origin, const glm::vec2& size,
                    const glm::vec2& pixel, const glm::vec3& plane_point,
                    const glm::vec3& plane_normal, glm::vec3* out);

}  // namespace kinevo::ui
