#include "ui/mogen/mogen_workspace.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "core/clip/clip.h"
#include "core/project/project_io.h"
#include "ui/editor_state.h"

namespace kinevo::ui {
namespace {

const std::string kDemo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";
constexpr float kDt = static_cast<float>(MogenWorkspace::kStep);

class MogenWorkspaceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto p = core::LoadProject(kDemo);
    ASSERT_TRUE(p.ok()) << p.message();
    state_.SetProject(std::move(p).value(), "demo.kinevo");
    ASSERT_TRUE(state_.SelectClipByName("walk"));
    state_.time = 0.0f;
    state_.EvaluatePoses();
    ws().Sync(state_);
    ASSERT_EQ(ws().character(), 0);
    walk_ = ClipIndex("walk");
    ASSERT_GE(walk_, 0);
  }

  MogenWorkspace& ws() { return state_.mogen(); }
  const core::Skeleton& skeleton() const { return state_.project.scene.characters[0].skeleton; }
  int ClipIndex(const std::string& name) const {
    for (size_t i = 0; i < state_.project.clips.size(); ++i) {
      if (state_.project.clips[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }
  int Dof(const std::string& name) const { return skeleton().FindDof(name); }
  // The walk's pose at time t (looping).
  std::vector<float> WalkPose(double t) const {
    const core::Clip& walk = state_.project.clips[static_cast<size_t>(walk_)];
    const double d = walk.duration;
    const double u = std::fmod(t, d);
    auto baked = core::Bake(walk, skeleton());
    EXPECT_TRUE(baked.ok());
    // Linear between the baked frames, as the generator's channels see it.
    const double f = u * baked->frame_rate();
    const int f0 = static_cast<int>(std::floor(f));
    const int f1 = std::min(f0 + 1, baked->frame_count() - 1);
    const float w = static_cast<float>(f - f0);
    std::vector<float> pose(static_cast<size_t>(skeleton().DofCount()));
    for (int dof = 0; dof < skeleton().DofCount(); ++dof) {
      const float a = baked->Pose(f0)[static_cast<size_t>(dof)];
      const float b = baked->Pose(f1)[static_cast<size_t>(dof)];
      pose[static_cast<size_t>(dof)] = a + (b - a) * w;
    }
    return pose;
  }
  void Train() { ASSERT_TRUE(ws().TrainOnClip(state_, walk_, 10)) << ws().error(); }

  EditorState state_;
  int walk_ = -1;
};

// ---- invalid inputs and errors first ------------------------------------------

TEST_F(MogenWorkspaceTest, SuperviseWithoutMemoryAsksToTrainFirst) {
  EXPECT_FALSE(ws().Start(state_, MogenMode::kSupervise));
  EXPECT_EQ(ws().error(), "train first: the memory is empty");
  EXPECT_EQ(ws().mode(), MogenMode::kIdle);
}

TEST_F(MogenWorkspaceTest, SuperviseWithEverythingDrivenSaysNothingIsCompleted) {
  Train();
  ASSERT_TRUE(ws().ApplyPreset(state_, "everything"));
  EXPECT_FALSE(ws().Start(state_, MogenMode::kSupervise));
  EXPECT_EQ(ws().error(), "no DOF is completed: release one (uncheck it) to supervise");
}

TEST_F(MogenWorkspaceTest, TrainingOnAnotherCharactersClipIsRefused) {
  const int other = ClipIndex("walker_walk");
  ASSERT_GE(other, 0);
  EXPECT_FALSE(ws().TrainOnClip(state_, other, 2));
  EXPECT_EQ(ws().error(), "MoGen: clip \"walker_walk\" animates \"walker\", not \"humanoid\"");
  EXPECT_FALSE(ws().has_memory());
}

TEST_F(MogenWorkspaceTest, DamagedDrivenSetIsRefusedWithItsPath) {
  state_.project.extensions["mogen"] =
      R"({"format":"kinevo-mogen-mode","version":1,"character":"humanoid",)"
      R"("completer":"mogen","driven":["hips.tx","nope"]})";
  ws().Sync(state_);
  EXPECT_EQ(ws().error(),
            "demo.kinevo /extensions/mogen/driven/1: no DOF \"nope\" on character \"humanoid\"");
  EXPECT_FALSE(ws().has_memory());
}

TEST_F(MogenWorkspaceTest, DamagedMemoryIsRefusedWithItsPath) {
  Train();
  std::string text = state_.project.extensions.at("mogen");
  // The first channel's tolerance becomes a string.
  const size_t at = text.find("\"tolerance\":");
  ASSERT_NE(at, std::string::npos);
  const size_t end = text.find_first_of(",}", at);
  text.replace(at, end - at, "\"tolerance\":\"wide\"");
  state_.project.extensions["mogen"] = text;
  ws().Sync(state_);
  EXPECT_NE(ws().error().find("demo.kinevo /extensions/mogen/memory/channels/0/tolerance: "),
            std::string::npos)
      << ws().error();
  EXPECT_FALSE(ws().has_memory());
}

TEST_F(MogenWorkspaceTest, UnknownCompleterIsRefusedWithItsPath) {
  state_.project.extensions["mogen"] =
      R"({"format":"kinevo-mogen-mode","version":1,"character":"humanoid",)"
      R"("completer":"magic","driven":[]})";
  ws().Sync(state_);
  EXPECT_EQ(ws().error(),
            "demo.kinevo /extensions/mogen/completer: unknown completer \"magic\" (mogen, "
            "mogen-paper, hold, linear, nearest)");
}

// ---- the fixed step ---------------------------------------------------------------

TEST_F(MogenWorkspaceTest, StepsFollowTimeNotTheDisplayRate) {
  Train();
  const std::vector<float> still = WalkPose(0.0);
  ASSERT_TRUE(ws().Start(state_, MogenMode::kSupervise));
  for (int f = 0; f < 120; ++f) ws().Advance(state_, still, 1.0f / 60.0f);  // 2 s at 60 Hz
  EXPECT_EQ(ws().run_steps(), 60);
  std::vector<std::vector<float>> at60;
  for (int k = 0; k < ws().recorded_steps(); ++k) at60.push_back(ws().recorded_pose(k));

  ASSERT_TRUE(ws().Start(state_, MogenMode::kSupervise));
  for (int f = 0; f < 60; ++f) ws().Advance(state_, still, 1.0f / 30.0f);  // 2 s at 30 Hz
  EXPECT_EQ(ws().run_steps(), 60);
  ASSERT_EQ(ws().recorded_steps(), 60);
  // The same input over the same time gives the same steps, bit for bit.
  for (int k = 0; k < 60; ++k) EXPECT_EQ(ws().recorded_pose(k), at60[static_cast<size_t>(k)]);

  ASSERT_TRUE(ws().Start(state_, MogenMode::kSupervise));
  for (int f = 0; f < 288; ++f) ws().Advance(state_, still, 1.0f / 144.0f);  // 2 s at 144 Hz
  EXPECT_NEAR(static_cast<double>(ws().run_steps()), 60.0, 1.0);
}

TEST_F(MogenWorkspaceTest, ALongFrameMakesAtMostTheBoundOfSteps) {
  Train();
  ASSERT_TRUE(ws().Start(state_, MogenMode::kAutopilot));
  ws().Advance(state_, WalkPose(0.0), 1.0f);  // a one-second stall
  EXPECT_EQ(ws().run_steps(), MogenWorkspace::kMaxStepsPerFrame);
  EXPECT_LT(ws().pending_time(), MogenWorkspace::kStep);
}

// ---- supervise: the user's values win -------------------------------------------------

TEST_F(MogenWorkspaceTest, DrivenDofsKeepTheUsersValueExactly) {
  Train();
  ASSERT_TRUE(ws().ApplyPreset(state_, "hips + right arm"));
  ASSERT_TRUE(ws().Start(state_, MogenMode::kSupervise));
  std::vector<std::vector<float>> inputs;
  for (int k = 0; k < 45; ++k) {
    // The hips and arm wave at another speed than the walk: not replayable.
    std::vector<float> in = WalkPose(0.37 * k * MogenWorkspace::kStep);
    in[static_cast<size_t>(Dof("r_elbow.rx"))] = 0.3f * std::sin(0.5f * k);
    inputs.push_back(in);
    state_.poses[0] = in;
    ws().Advance(state_, in, kDt);
    // What the viewport shows: the user's values on driven DOFs.
    for (size_t d = 0; d < in.size(); ++d) {
      if (ws().driven()[d] != 0) {
        ASSERT_EQ(state_.poses[0][d], in[d]) << d;
        EXPECT_EQ(state_.pose_stages[0][d], PoseStage::kDriven);
      } else {
        EXPECT_EQ(state_.pose_stages[0][d], PoseStage::kCompleted);
      }
    }
  }
  ASSERT_EQ(ws().recorded_steps(), 45);
  for (int k = 0; k < 45; ++k) {
    for (size_t d = 0; d < inputs[0].size(); ++d) {
      if (ws().driven()[d] != 0) {
        ASSERT_EQ(ws().recorded_pose(k)[d], inputs[k][d]) << k << " " << d;
      }
    }
  }
}

TEST_F(MogenWorkspaceTest, TouchingACompletedDofTakesItOverAndGivingItBackReleasesIt) {
  Train();
  ASSERT_TRUE(ws().Start(state_, MogenMode::kSupervise));
  const int knee = Dof("l_knee.rx");
  ASSERT_GE(knee, 0);
  ASSERT_EQ(ws().driven()[static_cast<size_t>(knee)], 0);
  const size_t undo_before = state_.undo.size();
  // The gizmo drags the knee: an override appears on it.
  state_.overrides[{0, knee}] = 0.8f;
  state_.EvaluatePoses();
  ws().Update(state_, kDt);
  EXPECT_EQ(ws().driven()[static_cast<size_t>(knee)], 1);
  EXPECT_EQ(state_.undo.size(), undo_before + 1);
  EXPECT_EQ(state_.undo.UndoLabel(), "Take over l_knee.rx");
  EXPECT_EQ(ws().mode(), MogenMode::kSupervise);  // the run goes on
  for (int k = 0; k < 10; ++k) {
    state_.EvaluatePoses();
    ws().Update(state_, kDt);
    EXPECT_EQ(state_.poses[0][static_cast<size_t>(knee)], 0.8f);
  }
  // Give it back: the completer moves it again.
  state_.overrides.clear();
  ASSERT_TRUE(ws().SetDriven(state_, {knee}, false, "Give back l_knee.rx"));
  EXPECT_EQ(ws().driven()[static_cast<size_t>(knee)], 0);
  bool moved = false;
  for (int k = 0; k < 20; ++k) {
    state_.EvaluatePoses();
    ws().Update(state_, kDt);
    if (std::abs(ws().last_pose()[static_cast<size_t>(knee)] - 0.8f) > 0.05f) moved = true;
  }
  EXPECT_TRUE(moved);
  // The take-over is undoable like any edit.
  state_.Undo();
  ws().Sync(state_);
  EXPECT_EQ(ws().driven()[static_cast<size_t>(knee)], 1);
}

// ---- autopilot continues what it learned -------------------------------------------------

// Mean |error| in degrees of the rotational DOFs over 2 s of autopilot
// against the walk itself, for a completer.
double AutopilotError(MogenWorkspaceTest* t, EditorState& state, MogenWorkspace& ws,
                      const std::function<std::vector<float>(double)>& truth,
                      const core::Skeleton& skeleton) {
  EXPECT_TRUE(ws.Start(state, MogenMode::kAutopilot)) << ws.error();
  (void)t;
  double sum = 0.0;
  int n = 0;
  for (int k = 1; k <= 60; ++k) {
    ws.Advance(state, truth(0.0), kDt);
    const std::vector<float> want = truth(k * MogenWorkspace::kStep);
    for (int d = 0; d < skeleton.DofCount(); ++d) {
      if (skeleton.dof(d).name.find(".r") == std::string::npos) continue;
      sum += std::abs(ws.last_pose()[static_cast<size_t>(d)] - want[static_cast<size_t>(d)]);
      ++n;
    }
  }
  return sum / n * 57.29577951308232;
}

TEST_F(MogenWorkspaceTest, AutopilotContinuesTheLearnedWalk) {
  Train();  // 10 cycles of the 1.1 s walk; training ends at its first frame
  auto truth = [this](double t) { return WalkPose(t); };
  const double mogen = AutopilotError(this, state_, ws(), truth, skeleton());
  ASSERT_TRUE(ws().SetCompleter(state_, "hold"));
  const double hold = AutopilotError(this, state_, ws(), truth, skeleton());
  std::printf("autopilot mean error: mogen %.3f deg, hold %.3f deg\n", mogen, hold);
  // Measured: mogen 0.024 degrees, hold 3.3 degrees (the mean over all 50
  // DOFs, the unanimated ones included) over the 2 s.
  EXPECT_LT(mogen, 0.5);
  EXPECT_GT(hold, 2.0);
  EXPECT_LT(mogen, 0.05 * hold);
}

// ---- record ---------------------------------------------------------------------------------

TEST_F(MogenWorkspaceTest, RecordMakesAClipWhoseKeysAreTheSteps) {
  Train();
  ASSERT_TRUE(ws().Start(state_, MogenMode::kAutopilot));
  for (int k = 0; k < 20; ++k) ws().Advance(state_, WalkPose(0.0), kDt);
  ASSERT_EQ(ws().recorded_steps(), 20);
  const size_t clips = state_.project.clips.size();
  const int index = ws().Record(state_);
  ASSERT_EQ(index, static_cast<int>(clips));
  const core::Clip& clip = state_.project.clips[static_cast<size_t>(index)];
  EXPECT_EQ(clip.name, "humanoid_mogen");
  EXPECT_EQ(clip.character, "humanoid");
  ASSERT_EQ(clip.channels.size(), static_cast<size_t>(skeleton().DofCount()));
  for (const core::Channel& ch : clip.channels) {
    const int d = Dof(ch.target);
    ASSERT_GE(d, 0) << ch.target;
    ASSERT_EQ(ch.curve.keys().size(), 20u) << ch.target;
    for (int k = 0; k < 20; ++k) {
      EXPECT_NEAR(ch.curve.keys()[static_cast<size_t>(k)].time, k * MogenWorkspace::kStep, 1e-5);
      EXPECT_EQ(ch.curve.keys()[static_cast<size_t>(k)].value,
                ws().recorded_pose(k)[static_cast<size_t>(d)]);
    }
  }
  // A second recording gets its own name; undo removes it in one step.
  EXPECT_EQ(state_.project.clips[static_cast<size_t>(ws().Record(state_))].name,
            "humanoid_mogen (2)");
  state_.Undo();
  state_.Undo();
  EXPECT_EQ(state_.project.clips.size(), clips);
}

// ---- the document ------------------------------------------------------------------------------

TEST_F(MogenWorkspaceTest, TrainingIsOneUndoStep) {
  const size_t before = state_.undo.size();
  Train();
  EXPECT_EQ(state_.undo.size(), before + 1);
  EXPECT_TRUE(ws().has_memory());
  EXPECT_EQ(ws().trained_steps(), 9 * 33 + 34);
  EXPECT_GT(ws().pattern_count(), 0);
  EXPECT_GT(ws().memory_bytes(), 0u);
  state_.Undo();
  ws().Sync(state_);
  EXPECT_FALSE(ws().has_memory());
  state_.Redo();
  ws().Sync(state_);
  EXPECT_TRUE(ws().has_memory());
}

TEST_F(MogenWorkspaceTest, LiveTrainingWatchesThePlayingClipAndCommitsOnStop) {
  ASSERT_TRUE(ws().Start(state_, MogenMode::kTrain));
  EXPECT_TRUE(state_.playing);
  for (int f = 0; f < 60; ++f) {
    state_.Advance(1.0f / 60.0f);
    state_.EvaluatePoses();
    ws().Update(state_, 1.0f / 60.0f);
  }
  EXPECT_EQ(ws().run_steps(), 30);
  const size_t before = state_.undo.size();
  ws().Stop(state_);
  EXPECT_EQ(state_.undo.size(), before + 1);
  EXPECT_EQ(state_.undo.UndoLabel(), "Train MoGen (30 steps)");
  EXPECT_EQ(ws().trained_steps(), 30);
}

TEST_F(MogenWorkspaceTest, SaveAndReopenKeepTheMemoryBitForBit) {
  Train();
  ASSERT_TRUE(ws().ApplyPreset(state_, "hips + right arm"));
  ASSERT_TRUE(ws().SetCompleter(state_, "mogen-paper"));
  const std::string memory = ws().MemoryText();
  const std::vector<uint8_t> driven = ws().driven();
  ASSERT_FALSE(memory.empty());
  auto reopened = core::ProjectFromJson(core::ProjectToJson(state_.project), "demo.kinevo");
  ASSERT_TRUE(reopened.ok()) << reopened.message();
  EditorState other;
  other.SetProject(std::move(reopened).value(), "demo.kinevo");
  other.mogen().Sync(other);
  EXPECT_EQ(other.mogen().error(), "");
  EXPECT_EQ(other.mogen().MemoryText(), memory);
  EXPECT_EQ(other.mogen().driven(), driven);
  EXPECT_EQ(other.mogen().completer(), "mogen-paper");
}

TEST_F(MogenWorkspaceTest, DrawAheadGhostsAreThePredictedSecond) {
  Train();
  ASSERT_TRUE(ws().Start(state_, MogenMode::kAutopilot));
  ws().Advance(state_, WalkPose(0.0), kDt);
  ws().FinishPrediction();
  ASSERT_EQ(ws().ahead().size(), 5u);  // 0.2, 0.4, ... 1.0 s ahead
  state_.overlays.Clear();
  ws().Advance(state_, WalkPose(0.0), 0.0f);
  // Five ahead, and no trail yet (one step run).
  ASSERT_EQ(state_.overlays.ghosts.size(), 5u);
  for (const Ghost& g : state_.overlays.ghosts) {
    EXPECT_EQ(g.character, 0);
    EXPECT_LT(g.color.a, 1.0f);
  }
  // The ghost 1 s ahead of step 1 is the walk at 1 + 30 steps, within a degree.
  const std::vector<float> want = WalkPose(31 * MogenWorkspace::kStep);
  double sum = 0.0;
  int n = 0;
  for (int d = 0; d < skeleton().DofCount(); ++d) {
    if (skeleton().dof(d).name.find(".r") == std::string::npos) continue;
    sum += std::abs(ws().ahead().back()[static_cast<size_t>(d)] - want[static_cast<size_t>(d)]);
    ++n;
  }
  EXPECT_LT(sum / n * 57.29577951308232, 1.0);
}

TEST_F(MogenWorkspaceTest, AnotherCharacterStartsEmptyAndUndoBringsTheFirstBack) {
  Train();
  ASSERT_TRUE(ws().SetCompleter(state_, "nearest"));
  ASSERT_TRUE(ws().SetCharacter(state_, 1));
  EXPECT_EQ(state_.undo.UndoLabel(), "MoGen character walker");
  EXPECT_FALSE(ws().has_memory());
  EXPECT_EQ(ws().completer(), "nearest");
  const core::Skeleton& walker = state_.project.scene.characters[1].skeleton;
  ASSERT_EQ(ws().driven().size(), static_cast<size_t>(walker.DofCount()));
  for (int d = 0; d < walker.DofCount(); ++d) {
    EXPECT_EQ(ws().driven()[static_cast<size_t>(d)], walker.dof(d).joint == 0 ? 1 : 0);
  }
  state_.Undo();
  ws().Sync(state_);
  EXPECT_EQ(ws().character(), 0);
  EXPECT_TRUE(ws().has_memory());
}

TEST_F(MogenWorkspaceTest, SectionsCoverEveryDofOnce) {
  std::vector<int> seen(static_cast<size_t>(skeleton().DofCount()), 0);
  for (const MogenWorkspace::Section& section : ws().sections()) {
    for (int d : section.dofs) ++seen[static_cast<size_t>(d)];
  }
  for (int d = 0; d < skeleton().DofCount(); ++d) {
    EXPECT_EQ(seen[static_cast<size_t>(d)], 1) << skeleton().dof(d).name;
  }
  EXPECT_EQ(ws().sections().back().name, "other");  // the root's ground-plane DOFs
}

TEST_F(MogenWorkspaceTest, PresetsDriveTheNamedJoints) {
  ASSERT_TRUE(ws().ApplyPreset(state_, "hips + right arm"));
  EXPECT_EQ(ws().driven()[static_cast<size_t>(Dof("hips.tx"))], 1);
  EXPECT_EQ(ws().driven()[static_cast<size_t>(Dof("r_elbow.rx"))], 1);
  EXPECT_EQ(ws().driven()[static_cast<size_t>(Dof("l_elbow.rx"))], 0);
  EXPECT_EQ(ws().driven()[static_cast<size_t>(Dof("l_knee.rx"))], 0);
  EXPECT_EQ(state_.undo.UndoLabel(), "MoGen drives hips + right arm");
  EXPECT_FALSE(ws().ApplyPreset(state_, "tail"));
  EXPECT_EQ(ws().error(), "MoGen: no preset \"tail\"");
}

TEST_F(MogenWorkspaceTest, GhostsStandApartSideways) {
  Train();
  ws().set_ghost_spread(0.5f);
  ASSERT_TRUE(ws().Start(state_, MogenMode::kAutopilot));
  for (int k = 0; k < 20; ++k) ws().Advance(state_, WalkPose(0.0), kDt);
  ws().FinishPrediction();
  state_.overlays.Clear();
  ws().Advance(state_, WalkPose(0.0), 0.0f);
  // Five ahead, then the trail of three (6, 12, 18 steps back).
  ASSERT_EQ(state_.overlays.ghosts.size(), 8u);
  const size_t x = static_cast<size_t>(Dof("hips.tx"));
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_FLOAT_EQ(state_.overlays.ghosts[i].pose[x], ws().ahead()[i][x] + 0.5f * (i + 1));
  }
  const int n = ws().recorded_steps();
  for (size_t i = 0; i < 3; ++i) {
    const std::vector<float>& past = ws().recorded_pose(n - 1 - 6 * static_cast<int>(i + 1));
    EXPECT_FLOAT_EQ(state_.overlays.ghosts[5 + i].pose[x], past[x] - 0.5f * (i + 1));
  }
}

}  // namespace
}  // namespace kinevo::ui
