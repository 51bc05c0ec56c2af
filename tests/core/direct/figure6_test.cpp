// The paper's figure 6 as a scenario (assets/direct/figure6.kinevo): four
// characters, a door, a barrier, a handshake and a head-on meeting.
#include <gtest/gtest.h>

#include <string>

#include "core/command/command.h"
#include "core/direct/solver.h"
#include "core/project/project_io.h"

namespace kinevo::core::direct {
namespace {

const std::string kFigure6 = std::string(KINEVO_SOURCE_DIR) + "/assets/direct/figure6.kinevo";

bool HasMode(const CharacterReport& r, Mode m) {
  for (const ModeSpan& s : r.modes)
    if (s.mode == m) return true;
  return false;
}

class Figure6 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto p = LoadProject(kFigure6);
    ASSERT_TRUE(p.ok()) << p.message();
    project_ = new Project(std::move(*p));
    auto s = SolveProject(*project_, {}, "figure6.kinevo");
    ASSERT_TRUE(s.ok()) << s.message();
    solved_ = new SolveResult(std::move(*s));
  }
  static void TearDownTestSuite() {
    delete solved_;
    delete project_;
  }
  static Project* project_;
  static SolveResult* solved_;
};
Project* Figure6::project_ = nullptr;
SolveResult* Figure6::solved_ = nullptr;

TEST_F(Figure6, EveryCharacterReachesItsEnd) {
  ASSERT_EQ(solved_->report.characters.size(), 4u);
  for (const CharacterReport& c : solved_->report.characters) {
    EXPECT_GT(c.arrival, 0.0f) << c.character;
    const glm::vec2 end = solved_->plan.paths[&c - &solved_->report.characters[0]].points().back();
    const BodyPose& last = solved_->bodies[&c - &solved_->report.characters[0]].back();
    EXPECT_LT(glm::distance(glm::vec2(last.joints[0].x, last.joints[0].z), end), 0.15f)
        << c.character;
  }
}

TEST_F(Figure6, NoInterpenetrationAtAnyFrame) {
  EXPECT_EQ(solved_->report.interpenetrating_frames, 0);
  EXPECT_GT(solved_->report.min_gap, 0.0f);
  // anna and ben, meeting head on, were predicted to collide and ben (the
  // lower priority) stepped aside; every predicted collision was avoided.
  ASSERT_GE(solved_->report.collisions.size(), 1u);
  EXPECT_EQ(solved_->report.collisions[0].a, 0);
  EXPECT_EQ(solved_->report.collisions[0].b, 1);
  EXPECT_EQ(solved_->report.collisions[0].yielder, 1);
  EXPECT_EQ(solved_->report.collisions[0].strategy, Avoidance::kTurn);
  for (const CharacterReport& c : solved_->report.characters)
    EXPECT_EQ(c.collisions_found, c.collisions_avoided) << c.character;
}

TEST_F(Figure6, FeetSlideAtMostOneCentimetreDuringStance) {
  for (const CharacterReport& c : solved_->report.characters) {
    EXPECT_LE(c.foot_slide_max, 0.01f) << c.character;
    EXPECT_GT(c.stance_frames, 200) << c.character;
  }
}

// The space-time pass moves a root only where a stance foot would fall out
// of its leg's reach (ben's sidestep round anna) and then by a few
// centimetres; afterwards every stance frame is within reach.
TEST_F(Figure6, TheSpaceTimePassMovesTheRootsLittleAndLeavesEveryFootWithinReach) {
  int moved = 0;
  for (const CharacterReport& c : solved_->report.characters) {
    EXPECT_LT(c.root_shift_max, 0.06f) << c.character;
    EXPECT_EQ(c.ik_unreached, 0) << c.character;
    if (c.spacetime_active > 0) ++moved;
  }
  EXPECT_GE(moved, 1);
  EXPECT_GT(solved_->report.characters[1].spacetime_active, 0);  // ben
}

TEST_F(Figure6, TheStateMachineChoseTheModesTheSceneAsksFor) {
  const auto& r = solved_->report.characters;
  EXPECT_TRUE(HasMode(r[0], Mode::kDuck));  // anna through the low door
  EXPECT_TRUE(HasMode(r[0], Mode::kSpan));  // ... and over the barrier
  EXPECT_TRUE(HasMode(r[1], Mode::kDuck));  // ben both ways round
  EXPECT_TRUE(HasMode(r[1], Mode::kSpan));
  EXPECT_TRUE(HasMode(r[2], Mode::kHandshake));  // cleo and dan
  EXPECT_TRUE(HasMode(r[3], Mode::kHandshake));
  EXPECT_TRUE(HasMode(r[2], Mode::kSkip));  // happy afterwards
  EXPECT_FALSE(HasMode(r[2], Mode::kDuck));
  // Each span names the constraint that triggered it.
  for (const ModeSpan& m : r[0].modes) {
    if (m.mode == Mode::kDuck) EXPECT_EQ(m.cause, Input::kLowOpening);
    if (m.mode == Mode::kSpan) EXPECT_EQ(m.cause, Input::kBarrier);
  }
  for (const ModeSpan& m : r[2].modes)
    if (m.mode == Mode::kHandshake) EXPECT_EQ(m.cause, Input::kPartner);
}

TEST_F(Figure6, SolveIsOneUndoStepThatAddsAClipPerCharacter) {
  Project p = *project_;
  UndoStack undo;
  const size_t clips = p.clips.size();
  ASSERT_TRUE(undo.Execute(p, SolveCommand(solved_->clips)).ok());
  EXPECT_EQ(p.clips.size(), clips + 4);
  ASSERT_GE(p.FindClip("direct_anna"), 0);
  EXPECT_EQ(p.clips[p.FindClip("direct_anna")].character, "anna");
  EXPECT_EQ(p.timeline.tracks.size(), 4u);
  EXPECT_GE(p.timeline.end, solved_->report.duration);
  EXPECT_TRUE(p.Validate().ok());
  // Solving again replaces the clips rather than adding more.
  ASSERT_TRUE(undo.Execute(p, SolveCommand(solved_->clips)).ok());
  EXPECT_EQ(p.clips.size(), clips + 4);
  ASSERT_TRUE(undo.Undo(p));
  ASSERT_TRUE(undo.Undo(p));
  EXPECT_TRUE(p == *project_);
}

// Issue 15's "changing a path and solving again updates only what changed":
// with a SolveCache, moving dan's last point (after the handshake, away from
// everyone) fits dan again and takes the other three from the cache, byte
// for byte; the result equals a solve without a cache.
TEST_F(Figure6, SolvingAgainFitsOnlyTheCharactersWhoseInputsChanged) {
  SolveCache cache;
  auto first = SolveProject(*project_, {}, "figure6.kinevo", &cache);
  ASSERT_TRUE(first.ok()) << first.message();
  EXPECT_EQ(first->fitted, 4);
  EXPECT_EQ(first->reused, 0);
  EXPECT_EQ(first->clips, solved_->clips);  // a cache changes nothing of a first solve
  EXPECT_EQ(cache.entries.size(), 4u);

  auto same = SolveProject(*project_, {}, "figure6.kinevo", &cache);
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same->fitted, 0);
  EXPECT_EQ(same->reused, 4);
  EXPECT_EQ(same->clips, solved_->clips);

  Project moved = *project_;
  auto scene = ReadDirectScene(moved.extensions.at(kExtensionName), "figure6");
  ASSERT_TRUE(scene.ok());
  const int dan = scene->FindCharacter("dan");
  ASSERT_EQ(dan, 3);
  scene->characters[dan].path.back().xz = {1.5f, -8.0f};
  moved.extensions[kExtensionName] = WriteDirectScene(*scene);
  auto again = SolveProject(moved, {}, "figure6.kinevo", &cache);
  ASSERT_TRUE(again.ok()) << again.message();
  EXPECT_EQ(again->fitted, 1);
  EXPECT_EQ(again->reused, 3);
  for (int i : {0, 1, 2}) EXPECT_TRUE(again->clips[i] == solved_->clips[i]) << i;
  EXPECT_FALSE(again->clips[dan] == solved_->clips[dan]);
  auto full = SolveProject(moved, {}, "figure6.kinevo");
  ASSERT_TRUE(full.ok());
  EXPECT_EQ(full->fitted, 4);
  EXPECT_EQ(again->clips, full->clips);
  EXPECT_EQ(again->report.Text(*scene), full->report.Text(*scene));

  // A moved prop is read by every fit (span heights, duck depths).
  scene->props[1].height = 0.3f;
  moved.extensions[kExtensionName] = WriteDirectScene(*scene);
  auto prop = SolveProject(moved, {}, "figure6.kinevo", &cache);
  ASSERT_TRUE(prop.ok());
  EXPECT_EQ(prop->fitted, 4);
}

TEST_F(Figure6, AMissingCharacterIsRefusedByName) {
  Project p = *project_;
  p.scene.characters[1].name = "bob";
  p.scene.nodes[p.scene.characters[1].node].name = "bob";
  auto s = SolveProject(p, {}, "figure6.kinevo");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "figure6.kinevo: directed character 'ben' is not in the scene");
}

}  // namespace
}  // namespace kinevo::core::direct
