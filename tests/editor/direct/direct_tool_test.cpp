#include "ui/direct/direct_tool.h"

#include <gtest/gtest.h>

#include <string>

#include "core/project/project_io.h"
#include "ui/editor_state.h"
#include "ui/scene_mesh.h"

namespace kinevo::ui {
namespace {

namespace cd = core::direct;

const std::string kDemo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";

class DirectToolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto p = core::LoadProject(kDemo);
    ASSERT_TRUE(p.ok()) << p.message();
    s_.SetProject(std::move(p).value(), "demo.kinevo");
    s_.selection = {0, 0};  // the humanoid, which plays "walk" first
  }
  std::string Document() const {
    auto it = s_.project.extensions.find(cd::kExtensionName);
    return it == s_.project.extensions.end() ? std::string() : it->second;
  }
  // The document a scene with `paths` for the humanoid would be.
  static std::string Expected(std::vector<glm::vec2> points) {
    cd::DirectScene scene;
    cd::DirectedCharacter c;
    c.character = "humanoid";
    c.clip = "walk";
    for (glm::vec2 p : points) c.path.push_back({p, -1.0f});
    scene.characters.push_back(c);
    return cd::WriteDirectScene(scene);
  }
  EditorState s_;
  DirectTool tool_;
};

TEST_F(DirectToolTest, RefusesWithoutASelectedCharacter) {
  s_.selection = {};
  EXPECT_FALSE(tool_.AddPoint(s_, {1, 1}));
  EXPECT_EQ(s_.undo.size(), 0u);
  EXPECT_EQ(Document(), "");
}

TEST_F(DirectToolTest, TwoClicksMakeAPathOneStepThenEachClickAddsAPoint) {
  EXPECT_FALSE(tool_.AddPoint(s_, {0, 0}));  // held: a path needs two points
  EXPECT_EQ(s_.undo.size(), 0u);
  ASSERT_TRUE(tool_.pending().has_value());
  EXPECT_TRUE(tool_.AddPoint(s_, {2, 0}));
  EXPECT_EQ(s_.undo.size(), 1u);
  EXPECT_EQ(Document(), Expected({{0, 0}, {2, 0}}));
  EXPECT_TRUE(tool_.AddPoint(s_, {3, 1.5f}));
  EXPECT_EQ(s_.undo.size(), 2u);
  EXPECT_EQ(Document(), Expected({{0, 0}, {2, 0}, {3, 1.5f}}));
  EXPECT_EQ(tool_.selected, (DirectPick{DirectPick::Kind::kPoint, 0, 2}));
  // A click on the last point would repeat it: refused, nothing changes.
  EXPECT_FALSE(tool_.AddPoint(s_, {3.01f, 1.5f}));
  EXPECT_EQ(s_.undo.size(), 2u);
  s_.Undo();
  EXPECT_EQ(Document(), Expected({{0, 0}, {2, 0}}));
  s_.Undo();
  EXPECT_EQ(Document(), "");
}

TEST_F(DirectToolTest, ADragIsOneUndoStep) {
  tool_.AddPoint(s_, {0, 0});
  tool_.AddPoint(s_, {2, 0});
  tool_.AddPoint(s_, {4, 0});
  const size_t steps = s_.undo.size();
  // Quarter metres: exact in binary, so the moved point is exactly (2, 2).
  ASSERT_TRUE(tool_.BeginDrag(s_, {DirectPick::Kind::kPoint, 0, 1}, {2.25f, 0.25f}));
  for (int k = 1; k <= 8; ++k) tool_.MoveDrag({2.25f, 0.25f + 0.25f * k});
  // While dragging only the preview moved: the project is untouched.
  EXPECT_EQ(Document(), Expected({{0, 0}, {2, 0}, {4, 0}}));
  EXPECT_EQ(tool_.Shown(s_)->characters[0].path[1].xz, glm::vec2(2.0f, 2.0f));
  EXPECT_TRUE(tool_.EndDrag(s_));
  EXPECT_EQ(s_.undo.size(), steps + 1);
  EXPECT_EQ(Document(), Expected({{0, 0}, {2, 2}, {4, 0}}));
  s_.Undo();
  EXPECT_EQ(Document(), Expected({{0, 0}, {2, 0}, {4, 0}}));
  // A press without a move commits nothing.
  const uint64_t revision = s_.undo.revision();
  ASSERT_TRUE(tool_.BeginDrag(s_, {DirectPick::Kind::kPoint, 0, 1}, {2, 0}));
  EXPECT_FALSE(tool_.EndDrag(s_));
  EXPECT_EQ(s_.undo.revision(), revision);
}

TEST_F(DirectToolTest, DeleteRemovesThePointAndTheLastTwoRemoveThePath) {
  tool_.AddPoint(s_, {0, 0});
  tool_.AddPoint(s_, {2, 0});
  tool_.AddPoint(s_, {4, 0});
  tool_.selected = {DirectPick::Kind::kPoint, 0, 1};
  EXPECT_TRUE(tool_.DeleteSelected(s_));
  EXPECT_EQ(Document(), Expected({{0, 0}, {4, 0}}));
  EXPECT_EQ(s_.undo.UndoLabel(), "Direct: delete a path point of humanoid");
  // One of the last two points: the path goes, and with nothing else
  // directed so does the document.
  tool_.selected = {DirectPick::Kind::kPoint, 0, 0};
  EXPECT_TRUE(tool_.DeleteSelected(s_));
  EXPECT_EQ(Document(), "");
  EXPECT_EQ(s_.project.extensions.count(cd::kExtensionName), 0u);
  s_.Undo();
  EXPECT_EQ(Document(), Expected({{0, 0}, {4, 0}}));
}

TEST_F(DirectToolTest, TimesThatDoNotIncreaseAreRefused) {
  tool_.AddPoint(s_, {0, 0});
  tool_.AddPoint(s_, {2, 0});
  tool_.AddPoint(s_, {4, 0});
  EXPECT_TRUE(tool_.SetPointTime(s_, 0, 2, 3.0f));
  const std::string before = Document();
  const size_t steps = s_.undo.size();
  EXPECT_FALSE(tool_.SetPointTime(s_, 0, 1, 5.0f));
  EXPECT_EQ(Document(), before);
  EXPECT_EQ(s_.undo.size(), steps);
  EXPECT_EQ(tool_.Shown(s_)->characters[0].path[2].time, 3.0f);
}

TEST_F(DirectToolTest, StrategyAndPriorityAreOneStepEach) {
  tool_.AddPoint(s_, {0, 0});
  tool_.AddPoint(s_, {2, 0});
  EXPECT_TRUE(tool_.SetAvoidance(s_, 0, cd::Avoidance::kTurn));
  EXPECT_EQ(s_.undo.UndoLabel(), "Direct: humanoid avoids by turn");
  EXPECT_TRUE(tool_.SetPriority(s_, 0, 3));
  EXPECT_EQ(s_.undo.size(), 3u);
  EXPECT_EQ(tool_.Shown(s_)->characters[0].avoidance, cd::Avoidance::kTurn);
  EXPECT_EQ(tool_.Shown(s_)->characters[0].priority, 3);
  EXPECT_FALSE(tool_.SetPriority(s_, 0, 3));  // no change, no step
  EXPECT_EQ(s_.undo.size(), 3u);
  s_.Undo();
  EXPECT_EQ(tool_.Shown(s_)->characters[0].priority, 0);
}

TEST_F(DirectToolTest, PropsArePlacedMovedAndSizedOneStepEach) {
  tool_.new_prop = cd::PropKind::kBarrier;
  EXPECT_FALSE(tool_.AddProp(s_, {1, 2}));  // no directed character yet: no document
  EXPECT_EQ(Document(), "");
  tool_.AddPoint(s_, {0, 0});
  tool_.AddPoint(s_, {2, 0});
  EXPECT_TRUE(tool_.AddProp(s_, {1, 2}));
  EXPECT_TRUE(tool_.AddProp(s_, {3, 2}));
  auto scene = tool_.Shown(s_);
  ASSERT_EQ(scene->props.size(), 2u);
  EXPECT_EQ(scene->props[1].name, "barrier2");
  ASSERT_TRUE(tool_.BeginDrag(s_, {DirectPick::Kind::kProp, -1, 0}, {1, 2}));
  tool_.MoveDrag({1, 3});
  tool_.MoveDrag({0, 3});
  EXPECT_TRUE(tool_.EndDrag(s_));
  EXPECT_TRUE(tool_.SetPropSize(s_, 0, 2.5f, 0.3f, 0.4f, 0.0f));
  EXPECT_EQ(s_.undo.size(), 5u);  // the path, two props, one drag, one size
  scene = tool_.Shown(s_);
  EXPECT_EQ(scene->props[0].xz, glm::vec2(0, 3));
  EXPECT_EQ(scene->props[0].width, 2.5f);
  s_.Undo();
  s_.Undo();
  EXPECT_EQ(tool_.Shown(s_)->props[0].xz, glm::vec2(1, 2));
}

TEST_F(DirectToolTest, PlanReplacesThePathWithOneAroundTheWall) {
  tool_.AddPoint(s_, {0, -3});
  tool_.AddPoint(s_, {0, 3});
  tool_.new_prop = cd::PropKind::kBarrier;
  tool_.AddProp(s_, {0, 0});
  tool_.SetPropSize(s_, 0, 4.0f, 0.2f, 1.0f, 0.0f);
  const size_t steps = s_.undo.size();
  EXPECT_TRUE(tool_.PlanTo(s_, {0, 3}));
  EXPECT_EQ(s_.undo.size(), steps + 1);
  auto scene = tool_.Shown(s_);
  const auto& path = scene->characters[0].path;
  ASSERT_GE(path.size(), 3u);
  EXPECT_EQ(path.front().xz, glm::vec2(0, -3));
  EXPECT_EQ(path.back().xz, glm::vec2(0, 3));
  for (size_t k = 1; k + 1 < path.size(); ++k) EXPECT_GE(std::abs(path[k].xz.x), 2.3f - 1e-3f);
  // A goal inside the wall is refused and changes nothing.
  EXPECT_FALSE(tool_.PlanTo(s_, {0.5f, 0.0f}));
  EXPECT_EQ(s_.undo.size(), steps + 1);
}

TEST(GroundUnderPixel, InvertsTheProjectionOfAGroundPoint) {
  OrbitCamera cam;
  cam.pitch = 0.6f;
  cam.distance = 8.0f;
  const glm::mat4 vp = cam.Projection(1.5f) * cam.View();
  const glm::vec2 origin(200, 20), size(900, 600);
  for (glm::vec2 g : {glm::vec2(0, 0), glm::vec2(1.5f, -2.0f), glm::vec2(-2.5f, 1.0f)}) {
    glm::vec2 px, back;
    ASSERT_TRUE(ProjectToViewport(vp, glm::vec3(g.x, 0, g.y), origin, size, &px));
    ASSERT_TRUE(GroundUnderPixel(vp, origin, size, px, &back));
    EXPECT_NEAR(back.x, g.x, 1e-3f);
    EXPECT_NEAR(back.y, g.y, 1e-3f);
  }
  // Looking almost level, the top of the view is sky: no ground there.
  cam.pitch = 0.05f;
  const glm::mat4 level = cam.Projection(1.5f) * cam.View();
  glm::vec2 none;
  EXPECT_FALSE(GroundUnderPixel(level, origin, size, origin + glm::vec2(450, 1), &none));
  EXPECT_TRUE(GroundUnderPixel(level, origin, size, origin + glm::vec2(450, 599), &none));
}

TEST_F(DirectToolTest, TheDrawingHighlightsTheSelectedPoint) {
  tool_.AddPoint(s_, {0, 0});
  tool_.AddPoint(s_, {2, 0});
  tool_.AddPoint(s_, {4, 0});
  tool_.selected = {DirectPick::Kind::kPoint, 0, 1};
  const DirectDrawing d = BuildDirectDrawing(*tool_.Shown(s_), tool_, false);
  ASSERT_EQ(d.strokes.size(), 1u);  // the path's line, no strip before a solve
  EXPECT_EQ(d.strokes[0].points.size(), 3u);
  ASSERT_EQ(d.dots.size(), 3u);
  EXPECT_EQ(d.dots[1].color, kSelectionColor);
  EXPECT_GT(d.dots[1].radius, d.dots[2].radius);
  EXPECT_EQ(d.labels.at(0).text, "humanoid");
}

}  // namespace
}  // namespace kinevo::ui

namespace kinevo::ui {
namespace {

TEST(BuildDirectDrawing, AfterASolveDrawsTheModeStripAndTheCollisionCircles) {
  namespace cd = core::direct;
  cd::DirectScene scene;
  for (const char* name : {"anna", "ben"}) {
    cd::DirectedCharacter c;
    c.character = name;
    c.clip = "walk";
    c.path = {{{-2, 0}, -1.0f}, {{2, 0}, -1.0f}};
    scene.characters.push_back(c);
  }
  auto solved = std::make_shared<DirectSolved>();
  solved->plan.paths = {cd::GroundPath(scene.characters[0].path),
                        cd::GroundPath(scene.characters[1].path)};
  cd::AgentState walk, duck;
  duck.s = 1.0f;
  duck.mode = cd::Mode::kDuck;
  solved->plan.states = {{walk, duck}, {walk, walk}};
  solved->plan.frame_count = 2;
  cd::CollisionEvent e;
  e.a = 0;
  e.b = 1;
  e.yielder = 1;
  e.predicted = 2.5f;
  e.where = {0.5f, -0.25f};
  e.strategy = cd::Avoidance::kTurn;
  solved->report.collisions.push_back(e);
  solved->heights = {1.6f, 1.8f};
  DirectTool tool;
  tool.solved = solved;

  // Not current (the document changed since): no strip, no circle.
  EXPECT_EQ(BuildDirectDrawing(scene, tool, false).strokes.size(), 2u);

  const DirectDrawing d = BuildDirectDrawing(scene, tool, true);
  ASSERT_EQ(d.strokes.size(), 5u);  // two strips, one circle, two paths
  // The strip follows the planned roots, coloured by each frame's mode.
  EXPECT_EQ(d.strokes[0].points[1], glm::vec3(-1.0f, 0.005f, 0.0f));
  EXPECT_EQ(d.strokes[0].colors[0], ModeColor(cd::Mode::kWalk));
  EXPECT_EQ(d.strokes[0].colors[1], ModeColor(cd::Mode::kDuck));
  // The circle: d_max / 2 of the taller (1.8 m: d_max 0.9 m) round where.
  const DirectDrawing::Stroke& circle = d.strokes[2];
  EXPECT_TRUE(circle.closed);
  for (const glm::vec3& p : circle.points)
    EXPECT_NEAR(glm::distance(glm::vec2(p.x, p.z), e.where), 0.45f, 1e-5f);
  ASSERT_FALSE(d.labels.empty());
  EXPECT_EQ(d.labels[0].text, "collision at 2.5 s: ben yielded (turn)");
}

bool LastLogContains(const EditorState& s, const std::string& text) {
  return !s.log.empty() && s.log.back().text.find(text) != std::string::npos;
}

TEST_F(DirectToolTest, TableEditsAreOneStepEachRefusalsChangeNothingResetRestoresFigure2) {
  tool_.AddPoint(s_, {0, 0});
  tool_.AddPoint(s_, {2, 0});
  const size_t steps = s_.undo.size();
  const std::string before = Document();
  // Refused first: a handshake without a partner, a hold past a minute.
  EXPECT_FALSE(tool_.SetTableEntry(s_, cd::Mode::kWalk, cd::Input::kMeet, cd::Mode::kHandshake));
  EXPECT_TRUE(LastLogContains(s_,
                              "Direct: when walk sees meet, handshake refused: a handshake "
                              "needs the partner at the meeting point"));
  EXPECT_FALSE(tool_.SetHold(s_, cd::Mode::kSkip, 61.0f));
  EXPECT_TRUE(LastLogContains(s_, "a hold time is 0 to 60 seconds"));
  EXPECT_EQ(Document(), before);
  EXPECT_EQ(s_.undo.size(), steps);

  ASSERT_TRUE(tool_.SetTableEntry(s_, cd::Mode::kWalk, cd::Input::kMeet, cd::Mode::kSkip));
  EXPECT_EQ(s_.undo.size(), steps + 1);
  ASSERT_TRUE(tool_.SetHold(s_, cd::Mode::kSkip, 2.0f));
  EXPECT_EQ(s_.undo.size(), steps + 2);
  auto edited = cd::ReadDirectScene(Document(), "t");
  ASSERT_TRUE(edited.ok());
  EXPECT_EQ(edited->table.Next(cd::Mode::kWalk, cd::Input::kMeet), cd::Mode::kSkip);
  EXPECT_TRUE(edited->table.Overridden(cd::Mode::kWalk, cd::Input::kMeet));
  EXPECT_FLOAT_EQ(edited->table.hold[int(cd::Mode::kSkip)], 2.0f);
  // The document stores only the overrides.
  EXPECT_NE(Document().find(R"("table":{"hold":{"skip":2.0},"walk":{"meet":"skip"}})"),
            std::string::npos)
      << Document();

  ASSERT_TRUE(tool_.ResetTable(s_));
  EXPECT_EQ(Document(), before);       // figure 2 again: no "table" in the document
  EXPECT_FALSE(tool_.ResetTable(s_));  // already the default: no empty undo step
  s_.Undo();
  EXPECT_EQ(cd::ReadDirectScene(Document(), "t")->table, edited->table);
  s_.Undo();
  s_.Undo();
  EXPECT_EQ(Document(), before);
}

TEST_F(DirectToolTest, HandshakesAreAddedMovedEditedAndDeletedOneStepEach) {
  cd::DirectScene scene;
  for (const char* name : {"humanoid", "walker"}) {
    cd::DirectedCharacter c;
    c.character = name;
    c.clip = "walk";
    c.path = {{{0, 0}, -1.0f}, {{4, 0}, -1.0f}};
    scene.characters.push_back(c);
  }
  s_.project.extensions[cd::kExtensionName] = cd::WriteDirectScene(scene);
  const size_t steps = s_.undo.size();
  // Refused: nobody picked, then one character twice.
  EXPECT_FALSE(tool_.AddHandshake(s_, {1, 1}));
  tool_.handshake_a = tool_.handshake_b = "walker";
  EXPECT_FALSE(tool_.AddHandshake(s_, {1, 1}));
  EXPECT_TRUE(LastLogContains(s_, "a handshake needs two different directed characters"));
  EXPECT_EQ(s_.undo.size(), steps);

  tool_.handshake_a = "humanoid";
  ASSERT_TRUE(tool_.AddHandshake(s_, {1.0f, 0.5f}));
  EXPECT_EQ(s_.undo.size(), steps + 1);
  auto read = [&] { return *cd::ReadDirectScene(Document(), "t"); };
  ASSERT_EQ(read().collaborations.size(), 1u);
  EXPECT_EQ(read().collaborations[0].a, "humanoid");
  EXPECT_EQ(read().collaborations[0].b, "walker");
  EXPECT_EQ(read().collaborations[0].xz, glm::vec2(1.0f, 0.5f));
  EXPECT_EQ(tool_.selected, (DirectPick{DirectPick::Kind::kHandshake, -1, 0}));

  // A drag of its marker: one step, the marker where the pointer let go.
  ASSERT_TRUE(tool_.BeginDrag(s_, {DirectPick::Kind::kHandshake, -1, 0}, {1.25f, 0.5f}));
  for (int k = 1; k <= 4; ++k) tool_.MoveDrag({1.25f + 0.25f * k, 0.5f});
  EXPECT_EQ(read().collaborations[0].xz, glm::vec2(1.0f, 0.5f));
  ASSERT_TRUE(tool_.EndDrag(s_));
  EXPECT_EQ(s_.undo.size(), steps + 2);
  EXPECT_EQ(read().collaborations[0].xz, glm::vec2(2.0f, 0.5f));

  cd::Collaboration h = read().collaborations[0];
  h.duration = 2.5f;
  ASSERT_TRUE(tool_.SetHandshake(s_, 0, h));
  EXPECT_FLOAT_EQ(read().collaborations[0].duration, 2.5f);
  ASSERT_TRUE(tool_.DeleteSelected(s_));
  EXPECT_TRUE(read().collaborations.empty());
  EXPECT_EQ(s_.undo.size(), steps + 4);
  s_.Undo();
  EXPECT_FLOAT_EQ(read().collaborations[0].duration, 2.5f);
  s_.Undo();
  s_.Undo();
  s_.Undo();
  EXPECT_EQ(Document(), cd::WriteDirectScene(scene));
}

// The strokes lie on the ground in the scene's depth-tested triangles (a
// character standing on its path hides it), as ribbons facing up.
TEST_F(DirectToolTest, GroundOverlaysAreUpFacingRibbonsInTheScene) {
  tool_.AddPoint(s_, {0, 0});
  tool_.AddPoint(s_, {2, 0});
  tool_.AddPoint(s_, {2, -2});
  s_.direct_tool() = tool_;
  s_.overlays.Clear();
  AddDirectOverlays(s_);
  EXPECT_TRUE(s_.overlays.ground.empty());  // neither the tool nor the window is on
  s_.direct_tool().active = true;
  AddDirectOverlays(s_);
  ASSERT_EQ(s_.overlays.ground.size(), 1u);  // the path
  EXPECT_FLOAT_EQ(s_.overlays.ground[0].width, 0.03f);
  SceneGeometry g;
  AppendOverlays(s_.project, s_.overlays, &g);
  ASSERT_EQ(g.triangles.size(), 8u);  // a quad per segment
  ASSERT_EQ(g.indices.size(), 12u);
  for (size_t t = 0; t < g.indices.size(); t += 3) {
    const glm::vec3 a = g.triangles[g.indices[t]].position;
    const glm::vec3 b = g.triangles[g.indices[t + 1]].position;
    const glm::vec3 c = g.triangles[g.indices[t + 2]].position;
    EXPECT_GT(glm::cross(b - a, c - a).y, 0.0f) << t;  // counter-clockwise from above
    EXPECT_FLOAT_EQ(a.y, 0.02f);
    EXPECT_EQ(g.triangles[g.indices[t]].normal, glm::vec3(0.0f));  // unlit
  }
  // The first segment's ribbon: 3 cm wide, grown 1.5 cm past each end.
  EXPECT_NEAR(g.triangles[0].position.x, -0.015f, 1e-6f);
  EXPECT_NEAR(std::abs(g.triangles[0].position.z - g.triangles[1].position.z), 0.03f, 1e-6f);
}

}  // namespace
}  // namespace kinevo::ui
