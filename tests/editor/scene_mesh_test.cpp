// The editor's CPU-side scene geometry and camera math (no window needed).
#include "ui/scene_mesh.h"
#include "core/skeleton/skeleton_builder.h"

#include <cmath>

#include <gtest/gtest.h>

namespace kinevo::ui {
namespace {

core::Project TwoJointProject() {
  core::SkeletonBuilder sk_builder;
  int root = sk_builder.AddJoint("root", -1, {0, 1, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
                                 {core::DofSpec{core::DofKind::kRotateZ, -1.0f, 1.0f, 0.0f}});
  sk_builder.AddJoint("tip", root, {1, 0, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ, {});
  core::Skeleton sk = sk_builder.Build().value();
  core::Project p;
  p.scene.AddCharacter("arm", std::move(sk));
  return p;
}

TEST(OrbitCamera, TargetProjectsToViewportCentre) {
  OrbitCamera cam;
  cam.target = {1.0f, 2.0f, 3.0f};
  cam.distance = 4.0f;
  EXPECT_NEAR(glm::length(cam.Eye() - cam.target), 4.0f, 1e-5f);
  glm::mat4 vp = cam.Projection(2.0f) * cam.View();
  glm::vec2 px;
  ASSERT_TRUE(ProjectToViewport(vp, cam.target, {100, 50}, {800, 400}, &px));
  EXPECT_NEAR(px.x, 500.0f, 1e-3f);
  EXPECT_NEAR(px.y, 250.0f, 1e-3f);
  // A point above the target lands above the centre (Vulkan y points down).
  ASSERT_TRUE(
      ProjectToViewport(vp, cam.target + glm::vec3(0, 0.5f, 0), {100, 50}, {800, 400}, &px));
  EXPECT_LT(px.y, 250.0f);
  // Behind the camera there is no projection.
  EXPECT_FALSE(
      ProjectToViewport(vp, cam.Eye() + (cam.Eye() - cam.target), {0, 0}, {800, 400}, &px));
}

TEST(OrbitCamera, ZoomIsGeometricAndClamped) {
  OrbitCamera cam;
  cam.distance = 10.0f;
  cam.Zoom(1.0f);
  EXPECT_NEAR(cam.distance, 8.8f, 1e-4f);
  cam.Zoom(-1.0f);
  EXPECT_NEAR(cam.distance, 10.0f, 1e-4f);
  cam.Zoom(1000.0f);
  EXPECT_FLOAT_EQ(cam.distance, 0.2f);
  cam.Orbit(0.0f, 1e6f);
  EXPECT_FLOAT_EQ(cam.pitch, 1.5f);
}

TEST(SceneGeometry, JointsFollowForwardKinematicsAndSelectionIsOrange) {
  core::Project p = TwoJointProject();
  std::vector<std::vector<float>> poses = {{1.5707964f / 2.0f}};  // root.rz = 45 degrees
  SceneGeometry g = BuildSceneGeometry(p, poses, Selection{0, 1});
  ASSERT_EQ(g.joints.size(), 2u);
  EXPECT_NEAR(g.joints[0].world.y, 1.0f, 1e-5f);
  // tip = root + Rz(45 deg) * (1, 0, 0)
  EXPECT_NEAR(g.joints[1].world.x, std::sqrt(0.5f), 1e-5f);
  EXPECT_NEAR(g.joints[1].world.y, 1.0f + std::sqrt(0.5f), 1e-5f);
  int orange = 0;
  for (const Vertex& v : g.triangles) orange += v.color == kSelectionColor;
  // Exactly one selected sphere: (6 + 1) rings x (10 + 1) segments of shared vertices.
  EXPECT_EQ(orange, 7 * 11);
  // An indexed list: whole triangles, every index names a vertex.
  ASSERT_EQ(g.indices.size() % 3, 0u);
  for (uint32_t i : g.indices) ASSERT_LT(i, g.triangles.size());
  // 41 lines each way, 2 vertices each.
  EXPECT_EQ(g.lines.size(), 41u * 2u * 2u);

  SceneGeometry none = BuildSceneGeometry(p, poses, Selection{});
  orange = 0;
  for (const Vertex& v : none.triangles) orange += v.color == kSelectionColor;
  EXPECT_EQ(orange, 0);
}

TEST(SceneGeometry, PoseOfTheWrongSizeDrawsNoCharacter) {
  core::Project p = TwoJointProject();
  std::vector<std::vector<float>> poses = {{0.0f, 0.0f, 0.0f}};
  SceneGeometry g = BuildSceneGeometry(p, poses, Selection{});
  EXPECT_TRUE(g.joints.empty());
  EXPECT_TRUE(g.triangles.empty());
}

TEST(SceneGeometry, GhostsAreDrawnAtTheirOwnPoseInTheirColourAndNeverPicked) {
  core::Project p = TwoJointProject();
  std::vector<std::vector<float>> poses = {{0.0f}};
  SceneGeometry g = BuildSceneGeometry(p, poses, Selection{});
  const size_t body_vertices = g.triangles.size();
  const size_t grid_lines = g.lines.size();
  ViewportOverlays overlays;
  const glm::vec4 cyan{0.2f, 0.9f, 1.0f, 0.4f};
  overlays.ghosts.push_back({0, {1.5707964f}, cyan});  // root.rz = 90 degrees
  overlays.ghosts.push_back({0, {0.0f, 0.0f}, cyan});  // wrong size: skipped
  overlays.ghosts.push_back({3, {0.0f}, cyan});        // no such character: skipped
  MotionPath path;
  path.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  path.colors = {cyan, cyan, cyan};
  overlays.paths.push_back(path);
  AppendOverlays(p, overlays, &g);
  EXPECT_EQ(g.joints.size(), 1u * 2u);  // only the body's joints can be picked
  // One ghost: a limb and two spheres as the body has (thinner), all in its colour.
  ASSERT_EQ(g.triangles.size(), 2 * body_vertices);
  glm::vec3 highest(0.0f);
  for (size_t i = body_vertices; i < g.triangles.size(); ++i) {
    ASSERT_EQ(g.triangles[i].color, cyan);
    if (g.triangles[i].position.y > highest.y) highest = g.triangles[i].position;
  }
  // At 90 degrees the tip is straight above the root: the ghost reaches y = 2
  // plus its joint sphere's radius (0.02 m).
  EXPECT_NEAR(highest.y, 2.02f, 1e-3f);
  for (uint32_t i : g.indices) ASSERT_LT(i, g.triangles.size());
  // The path: two segments after the grid.
  EXPECT_EQ(g.lines.size(), grid_lines + 4);
  EXPECT_EQ(g.lines.back().position, glm::vec3(1, 1, 0));
}

TEST(SceneGeometry, FaintGhostsHaveNoJointSpheres) {
  core::Project p = TwoJointProject();
  std::vector<std::vector<float>> poses = {{0.0f}};
  SceneGeometry body = BuildSceneGeometry(p, poses, Selection{});
  SceneGeometry g = body;
  ViewportOverlays overlays;
  overlays.ghosts.push_back({0, {0.0f}, {1.0f, 0.3f, 0.3f, 0.1f}});
  AppendOverlays(p, overlays, &g);
  // The limb's tube alone: 10 sides, two rings.
  EXPECT_EQ(g.triangles.size(), body.triangles.size() + 20);
}

TEST(SceneGeometry, MotionPathTicksAreCrossesAndDotsAreOpaqueSpheres) {
  core::Project p = TwoJointProject();
  std::vector<std::vector<float>> poses = {{0.0f}};
  SceneGeometry g = BuildSceneGeometry(p, poses, Selection{});
  const size_t lines = g.lines.size(), vertices = g.triangles.size();
  const glm::vec4 blue{0.3f, 0.5f, 1.0f, 0.5f};
  MotionPath path;
  path.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  path.colors = {blue, blue, blue};
  path.ticks = {0.01f, 0.0f, 0.01f};  // no tick on the middle point
  path.dots = {1, 7};                 // 7 is out of range: skipped
  ViewportOverlays overlays;
  overlays.paths.push_back(path);
  AppendOverlays(p, overlays, &g);
  // Two segments, then two crosses of three axis lines each.
  ASSERT_EQ(g.lines.size(), lines + 2 * (2 + 3 + 3));
  EXPECT_EQ(g.lines[lines + 4].position, glm::vec3(-0.01f, 0, 0));
  EXPECT_EQ(g.lines[lines + 5].position, glm::vec3(0.01f, 0, 0));
  // One dot: a sphere at the middle point in the path's colour, opaque.
  ASSERT_GT(g.triangles.size(), vertices);
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (size_t i = vertices; i < g.triangles.size(); ++i) {
    ASSERT_EQ(g.triangles[i].color, glm::vec4(0.3f, 0.5f, 1.0f, 1.0f));
    lo = glm::min(lo, g.triangles[i].position);
    hi = glm::max(hi, g.triangles[i].position);
  }
  // Its bounds: dot_radius (0.014 m) about the middle point.
  EXPECT_NEAR(hi.y, 0.014f, 1e-5f);
  EXPECT_NEAR(lo.y, -0.014f, 1e-5f);
  EXPECT_NEAR(0.5f * (lo.x + hi.x), 1.0f, 1e-3f);
}

}  // namespace
}  // namespace kinevo::ui
