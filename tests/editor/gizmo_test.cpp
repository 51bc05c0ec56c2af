// The viewport's posing math (ui/gizmo.h) and Frame all (ui/camera_framing.h):
// ring axes from FK, screen angle -> DOF value with clamping, ring picking,
// IK drags within limits, and framing that keeps a jumping character in view.
#include "ui/gizmo.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "core/clip/clip.h"
#include "ui/camera_framing.h"
#include "ui/scene_mesh.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::ui {
namespace {

using core::DofKind;
using core::DofSpec;
using core::RotationOrder;

constexpr float kPi = 3.14159265f;

// A shoulder with three Euler DOFs (ZYX, tilted rest), an elbow hinge and a
// wrist with two DOFs, a hand tip; plus a second arm so the chest branches.
core::Skeleton Arm() {
  core::SkeletonBuilder s_builder;
  const int chest =
      s_builder.AddJoint("chest", -1, {0, 1.4f, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
                         {DofSpec{DofKind::kRotateY, -1.0f, 1.0f, 0.0f}});
  for (const char* side : {"l_", "r_"}) {
    const float x = side[0] == 'l' ? 1.0f : -1.0f;
    const int shoulder = s_builder.AddJoint(
        std::string(side) + "upper_arm", chest, {x * 0.2f, 0, 0},
        glm::angleAxis(0.3f, glm::normalize(glm::vec3(1, 0.5f, 0.2f))), RotationOrder::kZYX,
        {DofSpec{DofKind::kRotateX, -2.0f, 2.0f, 0.0f},
         DofSpec{DofKind::kRotateY, -1.5f, 1.5f, 0.0f},
         DofSpec{DofKind::kRotateZ, -2.5f, 2.5f, 0.0f}});
    const int elbow = s_builder.AddJoint(std::string(side) + "elbow", shoulder, {0, -0.3f, 0},
                                         glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
                                         {DofSpec{DofKind::kRotateX, -2.4f, 0.0f, 0.0f}});
    const int wrist = s_builder.AddJoint(std::string(side) + "wrist", elbow, {0, -0.26f, 0},
                                         glm::quat(1, 0, 0, 0), RotationOrder::kYXZ,
                                         {DofSpec{DofKind::kRotateX, -1.0f, 1.0f, 0.0f},
                                          DofSpec{DofKind::kRotateZ, -0.5f, 0.5f, 0.0f}});
    s_builder.AddJoint(std::string(side) + "hand_tip", wrist, {0, -0.18f, 0}, glm::quat(1, 0, 0, 0),
                       RotationOrder::kXYZ, {});
  }
  core::Skeleton s = s_builder.Build().value();
  EXPECT_TRUE(s.Validate());
  return s;
}

glm::mat4 Placement() {
  return glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(2.0f, 0.0f, -1.0f)), 0.7f,
                     glm::vec3(0, 1, 0));
}

glm::vec3 JointWorld(const core::Skeleton& s, const glm::mat4& world, std::span<const float> q,
                     int joint) {
  return glm::vec3(world * s.Forward(q)[joint][3]);
}

// A camera on the ring's axis looking at its centre, eye on the +axis side.
glm::mat4 AxisCamera(const GizmoRing& ring, float side, glm::vec3* eye) {
  *eye = ring.center + side * 2.0f * ring.normal;
  const glm::vec3 up = std::abs(ring.normal.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  glm::mat4 p = glm::perspectiveRH_ZO(0.8f, 1.0f, 0.05f, 100.0f);
  p[1][1] *= -1.0f;
  return p * glm::lookAt(*eye, ring.center, up);
}

TEST(GizmoRing, AxisIsTheWorldAxisTheDofTurnsTheSubtreeAbout) {
  const core::Skeleton s = Arm();
  const glm::mat4 world = Placement();
  const int shoulder = s.FindJoint("l_upper_arm"), tip = s.FindJoint("l_hand_tip");
  std::vector<float> q = s.DefaultPose();
  q[s.FindDof("chest.ry")] = 0.4f;
  q[s.FindDof("l_upper_arm.rx")] = 0.5f;
  q[s.FindDof("l_upper_arm.ry")] = -0.7f;
  q[s.FindDof("l_upper_arm.rz")] = 0.9f;
  q[s.FindDof("l_elbow.rx")] = -0.8f;
  const std::vector<GizmoRing> rings = JointRings(s, world, shoulder, q);
  ASSERT_EQ(rings.size(), 3u);
  const glm::vec3 pivot = JointWorld(s, world, q, shoulder);
  const glm::vec3 before = JointWorld(s, world, q, tip);
  for (const GizmoRing& ring : rings) {
    EXPECT_NEAR(glm::length(ring.normal), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::distance(ring.center, pivot), 0.0f, 1e-5f);
    // Turning the DOF by 0.3 rad turns the hand tip about the ring's axis
    // through the joint by exactly 0.3 rad: the ring is the DOF's rotation.
    std::vector<float> turned = q;
    turned[ring.dof] += 0.3f;
    const glm::vec3 expected = pivot + glm::angleAxis(0.3f, ring.normal) * (before - pivot);
    const glm::vec3 after = JointWorld(s, world, turned, tip);
    EXPECT_NEAR(glm::distance(after, expected), 0.0f, 1e-4f) << s.dof(ring.dof).name;
  }
  // The three axes differ (a ZYX joint with every DOF non-zero).
  EXPECT_LT(std::abs(glm::dot(rings[0].normal, rings[2].normal)), 0.999f);
}

TEST(GizmoRing, JointWithoutRotationHasNoRings) {
  const core::Skeleton s = Arm();
  EXPECT_TRUE(JointRings(s, Placement(), s.FindJoint("l_hand_tip"), s.DefaultPose()).empty());
  // The elbow hinge: one ring, about its X.
  const auto rings = JointRings(s, glm::mat4(1.0f), s.FindJoint("l_elbow"), s.DefaultPose());
  ASSERT_EQ(rings.size(), 1u);
  EXPECT_EQ(rings[0].axis, 0);
  EXPECT_EQ(rings[0].dof, s.FindDof("l_elbow.rx"));
}

TEST(GizmoScreen, AngleIsCounterClockwiseAsSeenWithPixelYDown) {
  const glm::vec2 c(100, 100);
  // Right -> up (smaller y) is a quarter turn counter-clockwise.
  EXPECT_NEAR(ScreenAngle(c, {150, 100}, {100, 50}), 0.5f * kPi, 1e-5f);
  EXPECT_NEAR(ScreenAngle(c, {150, 100}, {100, 150}), -0.5f * kPi, 1e-5f);
  EXPECT_NEAR(ScreenAngle(c, {150, 100}, {150, 100}), 0.0f, 1e-6f);
  EXPECT_FLOAT_EQ(ScreenAngle(c, c, {150, 100}), 0.0f);  // at the centre: no angle
}

// Dragging along the path a point of the limb takes when the DOF turns by
// `delta` changes the DOF by delta, whichever side the camera looks from.
float DragFollowingTheLimb(float side, float delta) {
  const core::Skeleton s = Arm();
  const glm::mat4 world = Placement();
  const int shoulder = s.FindJoint("l_upper_arm"), elbow = s.FindJoint("l_elbow");
  std::vector<float> q = s.DefaultPose();
  q[s.FindDof("l_upper_arm.ry")] = 0.2f;
  const std::vector<GizmoRing> rings = JointRings(s, world, shoulder, q);
  const GizmoRing& ring = rings[2];  // Z
  glm::vec3 eye;
  const glm::mat4 vp = AxisCamera(ring, side, &eye);
  const glm::vec2 origin(0, 0), size(800, 800);
  glm::vec2 center;
  EXPECT_TRUE(ProjectToViewport(vp, ring.center, origin, size, &center));
  float swept = 0.0f;
  glm::vec2 last;
  EXPECT_TRUE(ProjectToViewport(vp, JointWorld(s, world, q, elbow), origin, size, &last));
  const int steps = 20;
  for (int i = 1; i <= steps; ++i) {
    std::vector<float> turned = q;
    turned[ring.dof] += delta * static_cast<float>(i) / steps;
    glm::vec2 p;
    EXPECT_TRUE(ProjectToViewport(vp, JointWorld(s, world, turned, elbow), origin, size, &p));
    swept += ScreenAngle(center, last, p);
    last = p;
  }
  const core::Dof& dof = s.dof(ring.dof);
  return RingDragValue(dof, q[ring.dof], swept, RingDirection(ring, eye)) - q[ring.dof];
}

TEST(GizmoScreen, SweptAngleBecomesTheDofDeltaFromEitherSide) {
  EXPECT_NEAR(DragFollowingTheLimb(+1.0f, 0.6f), 0.6f, 2e-3f);
  EXPECT_NEAR(DragFollowingTheLimb(-1.0f, 0.6f), 0.6f, 2e-3f);
  EXPECT_NEAR(DragFollowingTheLimb(+1.0f, -0.45f), -0.45f, 2e-3f);
  // More than half a turn, summed frame by frame, is not wrapped.
  EXPECT_NEAR(DragFollowingTheLimb(-1.0f, 2.2f), 2.2f, 4e-3f);
}

TEST(GizmoScreen, DragValueIsClampedToTheLimits) {
  core::Dof dof;
  dof.min = -0.5f;
  dof.max = 1.0f;
  EXPECT_FLOAT_EQ(RingDragValue(dof, 0.2f, 0.3f, 1.0f), 0.5f);
  EXPECT_FLOAT_EQ(RingDragValue(dof, 0.2f, 0.3f, -1.0f), -0.1f);
  EXPECT_FLOAT_EQ(RingDragValue(dof, 0.2f, 5.0f, 1.0f), 1.0f);
  EXPECT_FLOAT_EQ(RingDragValue(dof, 0.2f, 5.0f, -1.0f), -0.5f);
  EXPECT_FLOAT_EQ(RingDragValue(dof, 0.2f, -9.0f, 1.0f), -0.5f);
}

TEST(GizmoScreen, RingUnderTheCursorIsHitAndItsBackHalfIsNot) {
  GizmoRing ring;
  ring.center = {0, 0, 0};
  ring.normal = {1, 0, 0};  // a ring in the y-z plane
  OrbitCamera cam;
  cam.target = {0, 0, 0};
  cam.yaw = 0.6f;
  cam.pitch = 0.3f;
  cam.distance = 4.0f;
  const glm::mat4 vp = cam.Projection(1.0f) * cam.View();
  const glm::vec2 origin(0, 0), size(600, 600);
  const float r = ScreenConstantRadius(ring.center, cam.Eye(), cam.fov_y, size.y, 120.0f);
  const ScreenRing sr = ProjectRing(ring, r, cam.Eye(), vp, origin, size);
  ASSERT_EQ(sr.points.size(), 73u);
  // About 60 px from the centre on screen.
  glm::vec2 c;
  ASSERT_TRUE(ProjectToViewport(vp, ring.center, origin, size, &c));
  float far_px = 0.0f;
  for (const glm::vec2& p : sr.points) far_px = std::max(far_px, glm::distance(p, c));
  EXPECT_NEAR(far_px, 60.0f, 6.0f);
  int front = -1, back = -1;
  for (size_t i = 0; i < sr.points.size(); ++i) {
    // Well inside each half (the front half extends a little past the silhouette).
    const glm::vec3 w = ring.center + r * glm::vec3(0, std::cos(2 * kPi * i / 72.0f),
                                                    std::sin(2 * kPi * i / 72.0f));
    const float facing =
        glm::dot(glm::normalize(w - ring.center), glm::normalize(cam.Eye() - ring.center));
    if (facing > 0.5f && front < 0 && sr.front[i]) front = static_cast<int>(i);
    if (facing < -0.5f && back < 0) back = static_cast<int>(i);
  }
  ASSERT_GE(front, 0);
  ASSERT_GE(back, 0);
  EXPECT_FALSE(sr.front[back]);
  const std::vector<ScreenRing> rings = {sr};
  EXPECT_EQ(HitRing(rings, sr.points[front] + glm::vec2(3, -2), 7.0f), 0);
  EXPECT_EQ(HitRing(rings, c + glm::vec2(200, 200), 7.0f), -1);
  EXPECT_GT(RingDistance(sr, sr.points[back]), 0.0f);
}

TEST(IkDrag, EffectorsAndTheirChains) {
  const core::Skeleton s = Arm();
  EXPECT_TRUE(IsEndEffector(s, s.FindJoint("l_hand_tip")));
  EXPECT_TRUE(IsEndEffector(s, s.FindJoint("l_wrist")));
  EXPECT_FALSE(IsEndEffector(s, s.FindJoint("l_elbow")));
  EXPECT_FALSE(IsEndEffector(s, s.FindJoint("chest")));
  // A wrist: upper arm, elbow, wrist, solved two-bone.
  const std::vector<int> wrist = EffectorChain(s, s.FindJoint("l_wrist"));
  ASSERT_EQ(wrist.size(), 3u);
  EXPECT_EQ(wrist[0], s.FindJoint("l_upper_arm"));
  EXPECT_TRUE(IsTwoBoneChain(s, wrist));
  // A hand tip climbs three joints and stops below the branching chest.
  const std::vector<int> tip = EffectorChain(s, s.FindJoint("l_hand_tip"));
  ASSERT_EQ(tip.size(), 4u);
  EXPECT_EQ(tip[0], s.FindJoint("l_upper_arm"));
  EXPECT_FALSE(IsTwoBoneChain(s, tip));
  // The effector's own DOFs cannot move it, so only the joints above it.
  EXPECT_EQ(ChainDofs(s, wrist).size(), 4u);
  EXPECT_EQ(ChainDofs(s, tip).size(), 6u);
}

TEST(IkDrag, ReachesAReachableTargetWithinLimitsTouchingOnlyTheChain) {
  const core::Skeleton s = Arm();
  const glm::mat4 world = Placement();
  std::mt19937 rng(7);
  for (const char* name : {"l_wrist", "l_hand_tip"}) {
    const int effector = s.FindJoint(name);
    const std::vector<int> chain = EffectorChain(s, effector);
    const std::vector<int> dofs = ChainDofs(s, chain);
    for (int trial = 0; trial < 5; ++trial) {
      // The target is where the effector is in another in-limit pose: reachable.
      std::vector<float> goal = s.DefaultPose();
      for (int d : dofs) {
        std::uniform_real_distribution<float> u(s.dof(d).min, s.dof(d).max);
        goal[d] = u(rng);
      }
      const glm::vec3 target = JointWorld(s, world, goal, effector);
      std::vector<float> q = s.DefaultPose();
      q[s.FindDof("l_elbow.rx")] = -0.3f;  // a slight bend, as an animator starts from
      const std::vector<float> before = q;
      // A drag: the target moves there over a few frames from where the hand is.
      const glm::vec3 start = JointWorld(s, world, q, effector);
      core::IkResult r;
      for (int f = 1; f <= 8; ++f) {
        r = SolveIkDrag(s, world, chain, glm::mix(start, target, f / 8.0f), q);
      }
      EXPECT_LT(glm::distance(JointWorld(s, world, q, effector), target), 0.01f)
          << name << " trial " << trial;
      EXPECT_LT(r.error, 0.01f);
      for (int d = 0; d < s.DofCount(); ++d) {
        const bool in_chain = std::find(dofs.begin(), dofs.end(), d) != dofs.end();
        if (in_chain) {
          EXPECT_GE(q[d], s.dof(d).min);
          EXPECT_LE(q[d], s.dof(d).max);
        } else {
          EXPECT_EQ(q[d], before[d]) << s.dof(d).name << " is not in the chain";
        }
      }
    }
  }
}

TEST(IkDrag, UnreachableTargetStretchesTowardItWithinLimits) {
  const core::Skeleton s = Arm();
  const int wrist = s.FindJoint("l_wrist");
  const std::vector<int> chain = EffectorChain(s, wrist);
  std::vector<float> q = s.DefaultPose();
  const glm::vec3 shoulder = JointWorld(s, glm::mat4(1.0f), q, chain[0]);
  const glm::vec3 target = shoulder + glm::vec3(3.0f, 0.0f, 0.0f);
  const core::IkResult r = SolveIkDrag(s, glm::mat4(1.0f), chain, target, q);
  EXPECT_FALSE(r.reached);
  // The arm (0.56 m) points at the target as far as it goes.
  EXPECT_NEAR(r.error, 3.0f - 0.56f, 0.02f);
  for (int d : ChainDofs(s, chain)) {
    EXPECT_GE(q[d], s.dof(d).min);
    EXPECT_LE(q[d], s.dof(d).max);
  }
}

TEST(IkDrag, ViewPlanePointUnprojectsTheCursor) {
  OrbitCamera cam;
  cam.target = {0.5f, 1.0f, 0.0f};
  const float aspect = 1.5f;
  const glm::mat4 vp = cam.Projection(aspect) * cam.View();
  const glm::vec2 origin(40, 20), size(900, 600);
  const glm::vec3 normal = glm::normalize(cam.target - cam.Eye());
  const glm::vec3 world(0.9f, 1.3f, 0.1f);
  // A point on the plane through the target projects and unprojects to itself.
  const glm::vec3 on_plane = world - glm::dot(world - cam.target, normal) * normal;
  glm::vec2 px;
  ASSERT_TRUE(ProjectToViewport(vp, on_plane, origin, size, &px));
  glm::vec3 back;
  ASSERT_TRUE(ViewPlanePoint(vp, origin, size, px, cam.target, normal, &back));
  EXPECT_NEAR(glm::distance(back, on_plane), 0.0f, 1e-3f);
  // The viewport centre hits the target.
  ASSERT_TRUE(ViewPlanePoint(vp, origin, size, origin + 0.5f * size, cam.target, normal, &back));
  EXPECT_NEAR(glm::distance(back, cam.target), 0.0f, 1e-3f);
}

TEST(FrameAll, KeepsAJumpingCharacterInViewOverTheWholeClip) {
  core::Project p;
  core::SkeletonBuilder sk_builder;
  const int hips =
      sk_builder.AddJoint("hips", -1, {0, 1.0f, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
                          {DofSpec{DofKind::kTranslateY, -1.0f, 3.0f, 0.0f}});
  sk_builder.AddJoint("head", hips, {0, 0.7f, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ, {});
  sk_builder.AddJoint("foot", hips, {0, -0.95f, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ, {});
  core::Skeleton sk = sk_builder.Build().value();
  p.scene.AddCharacter("jumper", std::move(sk));
  core::Clip clip;
  clip.name = "jump";
  clip.character = "jumper";
  clip.duration = 2.0f;
  clip.frame_rate = 30.0f;
  core::Curve curve;
  curve.InsertKey(core::MakeKey(0.0f, 0.0f));
  curve.InsertKey(core::MakeKey(1.0f, 1.6f));  // the head reaches 3.3 m at t = 1
  curve.InsertKey(core::MakeKey(2.0f, 0.0f));
  clip.channels.push_back({"hips.ty", core::ChannelKind::kDof, curve});
  p.clips.push_back(clip);

  glm::vec3 lo, hi;
  SceneBounds(p, 0, 0.0f, 2.0f, kFrameAllSamples, &lo, &hi);
  EXPECT_GT(hi.y, 3.3f);
  EXPECT_LT(lo.y, 0.1f);
  const float aspect = 16.0f / 9.0f;
  const OrbitCamera cam = FrameBox(lo, hi, aspect, OrbitCamera{}, 0.5f);
  const glm::mat4 vp = cam.Projection(aspect) * cam.View();
  const core::Skeleton& s = p.scene.characters[0].skeleton;
  const std::vector<int> map = core::ResolveDofChannels(p.clips[0], s);
  for (int f = 0; f <= 60; ++f) {
    std::vector<float> q = s.DefaultPose();
    core::SamplePose(p.clips[0], map, s, f / 30.0f, q);
    for (const glm::mat4& g : s.Forward(q)) {
      glm::vec2 px;
      ASSERT_TRUE(ProjectToViewport(vp, glm::vec3(g[3]), {0, 0}, {1600, 900}, &px));
      EXPECT_GE(px.x, 0.0f);
      EXPECT_LE(px.x, 1600.0f);
      EXPECT_GE(px.y, 0.0f) << "frame " << f;
      EXPECT_LE(px.y, 900.0f) << "frame " << f;
    }
  }
  // The camera keeps its direction: only target and distance change.
  EXPECT_FLOAT_EQ(cam.yaw, OrbitCamera{}.yaw);
  EXPECT_FLOAT_EQ(cam.pitch, OrbitCamera{}.pitch);
}

TEST(FrameAll, EmptySceneKeepsTheCamera) {
  core::Project p;
  glm::vec3 lo, hi;
  SceneBounds(p, -1, 0.0f, 1.0f, 8, &lo, &hi);
  EXPECT_GT(lo.x, hi.x);
  OrbitCamera base;
  base.distance = 7.0f;
  EXPECT_FLOAT_EQ(FrameBox(lo, hi, 1.0f, base).distance, 7.0f);
}

}  // namespace
}  // namespace kinevo::ui
