// The outliner's rows: every scene node as a tree in pre-order (characters
// onto their joints, props, cameras, groups), labels, tooltips and anchors,
// selection of joints and nodes, the ancestors opened to reveal a row, and
// the signature that tells the panel when to rebuild.
#include "ui/outliner_rows.h"
#include "core/skeleton/skeleton_builder.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace kinevo::ui {
namespace {

// hips -> spine -> head, hips -> leg: four joints, 5 DOFs on hips+spine+leg.
core::Skeleton SmallSkeleton() {
  core::SkeletonBuilder sk_builder;
  const glm::quat id(1, 0, 0, 0);
  const int hips =
      sk_builder.AddJoint("hips", -1, glm::vec3(0, 1, 0), id, core::RotationOrder::kXYZ,
                          {{core::DofKind::kTranslateY, -1.0f, 1.0f, 0.0f},
                           {core::DofKind::kRotateY, -3.0f, 3.0f, 0.0f}});
  const int spine = sk_builder.AddJoint(
      "spine", hips, glm::vec3(0, 0.2f, 0), id, core::RotationOrder::kXYZ,
      {{core::DofKind::kRotateX, -1.0f, 1.0f, 0.0f}, {core::DofKind::kRotateZ, -1.0f, 1.0f, 0.0f}});
  sk_builder.AddJoint("head", spine, glm::vec3(0, 0.4f, 0), id, core::RotationOrder::kXYZ, {});
  sk_builder.AddJoint("leg", hips, glm::vec3(0.1f, -0.1f, 0), id, core::RotationOrder::kXYZ,
                      {{core::DofKind::kRotateX, -2.0f, 2.0f, 0.0f}});
  core::Skeleton sk = sk_builder.Build().value();
  return sk;
}

// Nodes: 0 hero (character), 1 box (prop), 2 group "set", 3 target under the
// group, 4 camera.
core::Scene SmallScene() {
  core::Scene scene;
  scene.AddCharacter("hero", SmallSkeleton());
  scene.AddProp("box", core::PropKind::kBox, glm::vec3(1, 0.2f, 0), glm::vec3(0.4f, 0.3f, 0.5f));
  core::Node group;
  group.name = "set";
  const int set = scene.AddNode(group);
  const int target =
      scene.AddProp("goal", core::PropKind::kTarget, glm::vec3(0, 1, 1), glm::vec3(0.1f));
  scene.nodes[scene.props[target].node].parent = set;
  scene.AddCamera("cam", glm::vec3(0, 1.5f, 5), glm::quat(1, 0, 0, 0));
  return scene;
}

std::vector<std::string> Labels(const core::Scene& scene, const std::vector<OutlinerRow>& rows) {
  std::vector<std::string> out;
  for (const OutlinerRow& r : rows) {
    out.push_back(std::string(r.depth * 2, ' ') + OutlinerLabel(scene, r));
  }
  return out;
}

TEST(OutlinerRows, AnEmptySceneHasNoRows) {
  EXPECT_TRUE(BuildOutlinerRows(core::Scene{}).empty());
}

TEST(OutlinerRows, ListEveryNodeAsATreeWithTheCharactersJoints) {
  const core::Scene scene = SmallScene();
  ASSERT_TRUE(scene.Validate().ok()) << scene.Validate().message();
  const std::vector<OutlinerRow> rows = BuildOutlinerRows(scene);
  const std::vector<std::string> expected = {"hero", "  hips", "    spine", "      head", "    leg",
                                             "box",  "set",    "  goal",    "cam"};
  EXPECT_EQ(Labels(scene, rows), expected);
  EXPECT_EQ(rows[0].kind, OutlinerRowKind::kCharacter);
  EXPECT_EQ(rows[0].character, 0);
  EXPECT_EQ(rows[1].kind, OutlinerRowKind::kJoint);
  EXPECT_EQ(rows[1].node, -1);
  EXPECT_EQ(rows[5].kind, OutlinerRowKind::kProp);
  EXPECT_EQ(rows[5].payload, 0);
  EXPECT_EQ(rows[6].kind, OutlinerRowKind::kGroup);
  EXPECT_EQ(rows[7].kind, OutlinerRowKind::kProp);
  EXPECT_EQ(rows[7].payload, 1);
  EXPECT_EQ(rows[8].kind, OutlinerRowKind::kCamera);
}

TEST(OutlinerRows, EachRowsEndIsOnePastItsSubtree) {
  const core::Scene scene = SmallScene();
  const std::vector<OutlinerRow> rows = BuildOutlinerRows(scene);
  const std::vector<int> ends = {5, 5, 4, 4, 5, 6, 8, 8, 9};
  std::vector<int> actual;
  for (const OutlinerRow& r : rows) actual.push_back(r.end);
  EXPECT_EQ(actual, ends);
}

TEST(OutlinerRows, ANodeWithABadParentIsListedAtTheTop) {
  core::Scene scene = SmallScene();
  scene.nodes[3].parent = 4;  // after itself: not a valid parent
  const std::vector<OutlinerRow> rows = BuildOutlinerRows(scene);
  ASSERT_EQ(rows.size(), 9u);
  // Top-level nodes in index order: goal (3) now sits between set and cam.
  EXPECT_EQ(Labels(scene, rows)[7], "goal");
  EXPECT_EQ(rows[7].depth, 0);
  EXPECT_EQ(rows[6].end, 7);  // set has no children left
}

TEST(OutlinerRows, ACharacterWithoutANodeIsStillListed) {
  core::Scene scene;
  core::Character c;
  c.name = "ghost";
  c.skeleton = SmallSkeleton();
  scene.characters.push_back(c);
  const std::vector<OutlinerRow> rows = BuildOutlinerRows(scene);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(OutlinerLabel(scene, rows[0]), "ghost");
  EXPECT_EQ(rows[0].node, -1);
  EXPECT_EQ(rows[0].end, 5);
}

TEST(OutlinerRows, TooltipsNameTheKind) {
  core::Scene scene = SmallScene();
  const std::vector<OutlinerRow> rows = BuildOutlinerRows(scene);
  EXPECT_EQ(OutlinerTooltip(scene, rows[0]), "Character: 4 joints, 5 DOFs");
  EXPECT_EQ(OutlinerTooltip(scene, rows[1]), "Joint of hero: 2 DOFs (ty, ry)");
  EXPECT_EQ(OutlinerTooltip(scene, rows[3]), "Joint of hero: no DOFs (fixed)");
  EXPECT_EQ(OutlinerTooltip(scene, rows[5]), "Prop: box, 0.40 x 0.30 x 0.50 m");
  EXPECT_EQ(OutlinerTooltip(scene, rows[6]), "Group node: 1 child node");
  EXPECT_EQ(OutlinerTooltip(scene, rows[7]), "Prop: target, radius 0.10 m");
  EXPECT_EQ(OutlinerTooltip(scene, rows[8]), "Camera: vertical field of view 46 deg");
  scene.nodes[1].visible = false;
  EXPECT_EQ(OutlinerTooltip(scene, rows[5]), "Prop: box, 0.40 x 0.30 x 0.50 m (hidden)");
}

TEST(OutlinerRows, AnchorsNameNodesAndCharacterJoints) {
  const core::Scene scene = SmallScene();
  const std::vector<OutlinerRow> rows = BuildOutlinerRows(scene);
  EXPECT_EQ(OutlinerAnchor(scene, rows[0]), "outliner:hero");
  EXPECT_EQ(OutlinerAnchor(scene, rows[2]), "outliner:hero/spine");
  EXPECT_EQ(OutlinerAnchor(scene, rows[5]), "outliner:box");
}

TEST(OutlinerSelection, AJointRowSelectsTheJointAndDropsTheNode) {
  EditorState s;
  s.project.scene = SmallScene();
  const std::vector<OutlinerRow> rows = BuildOutlinerRows(s.project.scene);
  s.selected_node = 1;
  SelectOutlinerRow(s, rows[2]);
  EXPECT_EQ(s.selection, (Selection{0, 1}));
  EXPECT_EQ(s.selected_node, -1);
  EXPECT_TRUE(OutlinerRowSelected(s, rows[2]));
  EXPECT_FALSE(OutlinerRowSelected(s, rows[5]));
  EXPECT_EQ(SelectedOutlinerRow(s, rows), 2);
}

TEST(OutlinerSelection, APropRowSelectsItsNodeAndDropsTheJoint) {
  EditorState s;
  s.project.scene = SmallScene();
  const std::vector<OutlinerRow> rows = BuildOutlinerRows(s.project.scene);
  s.selection = {0, 2};
  SelectOutlinerRow(s, rows[7]);
  EXPECT_EQ(s.selection, Selection{});
  EXPECT_EQ(s.selected_node, s.project.scene.props[1].node);
  EXPECT_EQ(SelectedOutlinerRow(s, rows), 7);
  EXPECT_FALSE(OutlinerRowSelected(s, rows[3]));
}

TEST(OutlinerSelection, AJointWinsOverANodeLeftSelected) {
  // As in the inspector: with both set, the joint is what is selected.
  EditorState s;
  s.project.scene = SmallScene();
  const std::vector<OutlinerRow> rows = BuildOutlinerRows(s.project.scene);
  s.selection = {0, 3};
  s.selected_node = 1;
  EXPECT_EQ(SelectedOutlinerRow(s, rows), 4);
  EXPECT_FALSE(OutlinerRowSelected(s, rows[5]));
}

TEST(OutlinerSelection, NothingSelectedIsNoRow) {
  EditorState s;
  s.project.scene = SmallScene();
  EXPECT_EQ(SelectedOutlinerRow(s, BuildOutlinerRows(s.project.scene)), -1);
}

TEST(OutlinerAncestors, AreTheRowsHoldingARowOutermostFirst) {
  const std::vector<OutlinerRow> rows = BuildOutlinerRows(SmallScene());
  EXPECT_EQ(OutlinerAncestors(rows, 3), (std::vector<int>{0, 1, 2}));  // head
  EXPECT_EQ(OutlinerAncestors(rows, 4), (std::vector<int>{0, 1}));     // leg
  EXPECT_EQ(OutlinerAncestors(rows, 7), (std::vector<int>{6}));        // goal under set
  EXPECT_TRUE(OutlinerAncestors(rows, 5).empty());                     // box at the top
}

TEST(OutlinerSignature, ChangesWithTheTreeNotWithTransforms) {
  core::Scene scene = SmallScene();
  const uint64_t before = OutlinerSignature(scene);
  scene.nodes[1].position = glm::vec3(3, 0, 0);
  scene.nodes[1].name = "crate";  // labels are read live: no rebuild needed
  EXPECT_EQ(OutlinerSignature(scene), before);
  scene.nodes[3].parent = -1;
  EXPECT_NE(OutlinerSignature(scene), before);
  scene.nodes[3].parent = 2;
  EXPECT_EQ(OutlinerSignature(scene), before);
  scene.AddProp("wall", core::PropKind::kBarrier, glm::vec3(0), glm::vec3(1));
  EXPECT_NE(OutlinerSignature(scene), before);
}

TEST(OutlinerSignature, ChangesWhenACharactersJointsChange) {
  core::Scene scene = SmallScene();
  const uint64_t before = OutlinerSignature(scene);
  core::SkeletonBuilder builder(scene.characters[0].skeleton);
  builder.AddJoint("tail", 0, glm::vec3(0), glm::quat(1, 0, 0, 0), core::RotationOrder::kXYZ, {});
  scene.characters[0].skeleton = builder.Build().value();
  EXPECT_NE(OutlinerSignature(scene), before);
}

}  // namespace
}  // namespace kinevo::ui
