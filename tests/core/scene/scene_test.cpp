// Scene graph: local matrices with a pivot, world matrices through the
// hierarchy (checked against hand-computed points), the Add* helpers, lookups
// and validation messages.
#include "core/scene/scene.h"
#include "core/skeleton/skeleton_builder.h"

#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

namespace kinevo::core {
namespace {

constexpr float kHalfPi = 1.57079632679f;
constexpr float kEps = 1e-5f;

glm::vec3 Apply(const glm::mat4& m, const glm::vec3& p) {
  return glm::vec3(m * glm::vec4(p, 1.0f));
}

void ExpectVec(const glm::vec3& actual, const glm::vec3& expected) {
  EXPECT_NEAR(actual.x, expected.x, kEps);
  EXPECT_NEAR(actual.y, expected.y, kEps);
  EXPECT_NEAR(actual.z, expected.z, kEps);
}

Skeleton OneJointSkeleton() {
  SkeletonBuilder s_builder;
  s_builder.AddJoint("root", -1, glm::vec3(0.0f), glm::quat(1.0f, 0.0f, 0.0f, 0.0f),
                     RotationOrder::kXYZ, {DofSpec{DofKind::kRotateX, -1.0f, 1.0f, 0.0f}});
  Skeleton s = s_builder.Build().value();
  return s;
}

TEST(NodeLocalMatrix, IdentityByDefault) {
  const Node n;
  EXPECT_EQ(n.LocalMatrix(), glm::mat4(1.0f));
}

TEST(NodeLocalMatrix, PivotIsAFixedPointOfRotationAndScale) {
  Node n;
  n.position = {1.0f, 2.0f, 3.0f};
  n.pivot = {1.0f, 0.0f, 0.0f};
  n.rotation = glm::angleAxis(kHalfPi, glm::vec3(0.0f, 0.0f, 1.0f));
  n.scale = glm::vec3(2.0f);
  const glm::mat4 m = n.LocalMatrix();
  // The pivot itself only translates: (1,0,0) -> position + pivot.
  ExpectVec(Apply(m, {1.0f, 0.0f, 0.0f}), {2.0f, 2.0f, 3.0f});
  // (2,0,0): 1 m from the pivot along x, scaled to 2 m, turned onto +y.
  ExpectVec(Apply(m, {2.0f, 0.0f, 0.0f}), {2.0f, 4.0f, 3.0f});
  // The local origin: -1 m from the pivot -> -2 m -> onto -y.
  ExpectVec(Apply(m, {0.0f, 0.0f, 0.0f}), {2.0f, 0.0f, 3.0f});
  // (1,0,1): 1 m above the pivot along z (the rotation axis), scaled to 2 m.
  ExpectVec(Apply(m, {1.0f, 0.0f, 1.0f}), {2.0f, 2.0f, 5.0f});
}

TEST(NodeLocalMatrix, NonUniformScaleAboutPivot) {
  Node n;
  n.pivot = {0.0f, 1.0f, 0.0f};
  n.scale = {3.0f, 0.5f, 1.0f};
  const glm::mat4 m = n.LocalMatrix();
  ExpectVec(Apply(m, {1.0f, 3.0f, 2.0f}), {3.0f, 2.0f, 2.0f});  // (1,2,2) from pivot -> (3,1,2)
}

TEST(SceneWorldMatrices, ComposeParentsFirst) {
  Scene scene;
  Node parent;
  parent.name = "parent";
  parent.position = {10.0f, 0.0f, 0.0f};
  parent.rotation = glm::angleAxis(kHalfPi, glm::vec3(0.0f, 1.0f, 0.0f));  // z -> x
  parent.pivot = {0.0f, 0.0f, 1.0f};
  const int p = scene.AddNode(parent);
  Node child;
  child.name = "child";
  child.parent = p;
  child.position = {0.0f, 0.0f, 2.0f};
  child.scale = glm::vec3(0.5f);
  const int c = scene.AddNode(child);
  Node grandchild;
  grandchild.name = "grandchild";
  grandchild.parent = c;
  grandchild.position = {0.0f, 4.0f, 0.0f};
  const int g = scene.AddNode(grandchild);

  const std::vector<glm::mat4> world = scene.WorldMatrices();
  ASSERT_EQ(world.size(), 3u);
  // Parent: a point q maps to (10,0,0) + pivot + Ry(q - pivot).
  // The child's origin is q = (0,0,2): q - pivot = (0,0,1) -> (1,0,0);
  // + pivot (0,0,1) + (10,0,0) = (11, 0, 1).
  ExpectVec(Apply(world[c], {0.0f, 0.0f, 0.0f}), {11.0f, 0.0f, 1.0f});
  // The child scales by 0.5: its local (0,0,2) is the parent's (0,0,3):
  // (0,0,2) from the pivot -> (2,0,0) -> (12, 0, 1).
  ExpectVec(Apply(world[c], {0.0f, 0.0f, 2.0f}), {12.0f, 0.0f, 1.0f});
  // The grandchild's origin: child local (0,4,0) -> parent (0,2,2) ->
  // from pivot (0,2,1) -> (1,2,0) -> (11, 2, 1).
  ExpectVec(Apply(world[g], {0.0f, 0.0f, 0.0f}), {11.0f, 2.0f, 1.0f});
  EXPECT_EQ(world[p], parent.LocalMatrix());
}

TEST(SceneAdd, CharacterPropCameraCreateTheirNodes) {
  Scene scene;
  Node group;
  group.name = "stage";
  const int stage = scene.AddNode(group);
  const int hero = scene.AddCharacter("hero", OneJointSkeleton(), stage);
  const int box = scene.AddProp("box", PropKind::kBox, {1.0f, 0.0f, 2.0f}, {0.5f, 1.0f, 0.5f});
  const int cam = scene.AddCamera("cam", {0.0f, 1.5f, 5.0f}, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  EXPECT_EQ(hero, 0);
  EXPECT_EQ(box, 0);
  EXPECT_EQ(cam, 0);
  ASSERT_EQ(scene.nodes.size(), 4u);

  const Character& ch = scene.characters[hero];
  EXPECT_EQ(ch.name, "hero");
  EXPECT_EQ(ch.node, 1);
  EXPECT_EQ(ch.skeleton.DofCount(), 1);
  EXPECT_EQ(scene.nodes[1].name, "hero");
  EXPECT_EQ(scene.nodes[1].kind, NodeKind::kCharacter);
  EXPECT_EQ(scene.nodes[1].payload, hero);
  EXPECT_EQ(scene.nodes[1].parent, stage);

  const Prop& prop = scene.props[box];
  EXPECT_EQ(prop.node, 2);
  EXPECT_EQ(prop.kind, PropKind::kBox);
  EXPECT_EQ(prop.size, glm::vec3(0.5f, 1.0f, 0.5f));
  EXPECT_EQ(scene.nodes[2].kind, NodeKind::kProp);
  EXPECT_EQ(scene.nodes[2].position, glm::vec3(1.0f, 0.0f, 2.0f));
  EXPECT_EQ(scene.nodes[2].parent, -1);

  EXPECT_EQ(scene.cameras[cam].node, 3);
  EXPECT_EQ(scene.nodes[3].kind, NodeKind::kCamera);
  EXPECT_EQ(scene.nodes[3].position, glm::vec3(0.0f, 1.5f, 5.0f));

  EXPECT_TRUE(scene.Validate().ok()) << scene.Validate().message();
}

TEST(SceneLookup, FindAndChildren) {
  Scene scene;
  Node a;
  a.name = "a";
  scene.AddNode(a);
  scene.AddCharacter("hero", OneJointSkeleton(), 0);
  scene.AddProp("box", PropKind::kBox, glm::vec3(0.0f), glm::vec3(1.0f));
  Node b;
  b.name = "b";
  b.parent = 0;
  scene.AddNode(b);
  EXPECT_EQ(scene.FindNode("a"), 0);
  EXPECT_EQ(scene.FindNode("b"), 3);
  EXPECT_EQ(scene.FindNode("hero"), 1);
  EXPECT_EQ(scene.FindNode("nobody"), -1);
  EXPECT_EQ(scene.FindCharacter("hero"), 0);
  EXPECT_EQ(scene.FindCharacter("box"), -1);
  EXPECT_EQ(scene.Children(0), (std::vector<int>{1, 3}));
  EXPECT_EQ(scene.Children(-1), (std::vector<int>{0, 2}));
  EXPECT_TRUE(scene.Children(2).empty());
}

// ---- Validate: each invalid scene names what is wrong ----

Scene ValidScene() {
  Scene scene;
  scene.AddCharacter("hero", OneJointSkeleton());
  scene.AddProp("box", PropKind::kBox, glm::vec3(0.0f), glm::vec3(1.0f));
  scene.AddCamera("cam", glm::vec3(0.0f, 0.0f, 5.0f), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  return scene;
}

void ExpectError(const Scene& scene, const std::string& fragment) {
  const Status s = scene.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(fragment), std::string::npos) << s.message();
}

TEST(SceneValidate, AcceptsValidScene) {
  EXPECT_TRUE(ValidScene().Validate().ok());
}

TEST(SceneValidate, DuplicateNodeName) {
  Scene scene = ValidScene();
  scene.nodes[1].name = "hero";
  ExpectError(scene, "node 1 'hero': another node has the same name");
}

TEST(SceneValidate, EmptyNodeName) {
  Scene scene = ValidScene();
  scene.nodes[2].name.clear();
  ExpectError(scene, "node 2: empty name");
}

TEST(SceneValidate, ParentAfterChild) {
  Scene scene = ValidScene();
  scene.nodes[0].parent = 2;
  ExpectError(scene, "node 0 'hero': parent 2 must be -1 or an earlier node");
}

TEST(SceneValidate, NonUnitRotation) {
  Scene scene = ValidScene();
  scene.nodes[1].rotation = glm::quat(2.0f, 0.0f, 0.0f, 0.0f);
  ExpectError(scene, "node 1 'box': rotation is not a unit quaternion");
}

TEST(SceneValidate, NonFiniteTransform) {
  Scene scene = ValidScene();
  scene.nodes[2].position.y = std::nanf("");
  ExpectError(scene, "node 2 'cam': transform has a non-finite value");
}

TEST(SceneValidate, PayloadOutOfRange) {
  Scene scene = ValidScene();
  scene.nodes[1].payload = 4;
  ExpectError(scene, "node 1 'box': prop payload 4 out of range (scene has 1)");
}

TEST(SceneValidate, GroupWithPayload) {
  Scene scene = ValidScene();
  Node g;
  g.name = "g";
  g.payload = 0;
  scene.AddNode(g);
  ExpectError(scene, "node 3 'g': a group node has payload 0, expected -1");
}

TEST(SceneValidate, CharacterNodeOfWrongKind) {
  Scene scene = ValidScene();
  scene.characters[0].node = 1;  // the box's node
  ExpectError(scene, "character 0 'hero': its node 1 'box' is a prop");
}

TEST(SceneValidate, DuplicateCharacterName) {
  Scene scene = ValidScene();
  scene.AddCharacter("hero2", OneJointSkeleton());
  scene.characters[1].name = "hero";
  ExpectError(scene, "character 1 'hero': another character has the same name");
}

TEST(SceneValidate, InvalidSkeletonIsNamed) {
  Scene scene = ValidScene();
  // A built skeleton is always valid; the empty default is the one invalid value.
  scene.characters[0].skeleton = Skeleton();
  ExpectError(scene,
              "character 0 'hero' skeleton: skeleton has no joints; add at least a root joint");
}

TEST(SceneValidate, NegativePropSize) {
  Scene scene = ValidScene();
  scene.props[0].size.y = -1.0f;
  ExpectError(scene, "prop 0 'box': size must be finite and >= 0");
}

TEST(SceneValidate, CameraPlanes) {
  Scene scene = ValidScene();
  scene.cameras[0].far_plane = 0.01f;
  ExpectError(scene, "camera 0 'cam': planes must satisfy 0 < near < far (near 0.05, far 0.01)");
  scene = ValidScene();
  scene.cameras[0].fov_y = 0.0f;
  ExpectError(scene, "camera 0 'cam': fov_y 0 must lie in (0, pi)");
}

TEST(SceneValidate, PropNodeOutOfRange) {
  Scene scene = ValidScene();
  scene.props[0].node = 9;
  ExpectError(scene, "prop 0 'box': node index 9 out of range (scene has 3 nodes)");
}

}  // namespace
}  // namespace kinevo::core
