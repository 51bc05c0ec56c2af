// The pose pipeline (ui/pose/pose_pipeline.h): invalid settings first, then
// each stage winning over the one before, the hold completer, the fixed step
// and the bounded history. Links core and the headless editor code only.
#include "ui/pose/pose_pipeline.h"

#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "core/project/project_io.h"
#include "core/secondary/secondary_commands.h"
#include "core/secondary/spring_chain.h"
#include "core/skeleton/skeleton_builder.h"
#include "core/timeline/timeline.h"
#include "ui/editor_state.h"
#include "ui/pose/live_springs.h"

namespace kinevo::ui {
namespace {

constexpr double kStep = 0.1;  // a step the tests can count in

// A character "arm": root (tx, rz) and elbow (ry, rz). The one place these
// tests build a skeleton.
core::Skeleton Arm() {
  core::SkeletonBuilder sk;
  const int root = sk.AddJoint("root", -1, {0, 1, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
                               {core::DofSpec{core::DofKind::kTranslateX, -5.0f, 5.0f, 0.25f},
                                core::DofSpec{core::DofKind::kRotateZ, -3.0f, 3.0f, 0.0f}});
  sk.AddJoint("elbow", root, {1, 0, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
              {core::DofSpec{core::DofKind::kRotateY, -3.0f, 3.0f, 0.1f},
               core::DofSpec{core::DofKind::kRotateZ, -3.0f, 3.0f, 0.0f}});
  core::Expected<core::Skeleton> built = sk.Build();
  EXPECT_TRUE(built.ok()) << built.message();
  return built.ok() ? std::move(built).value() : core::Skeleton();
}

// Animates root.rz and elbow.ry; root.tx and elbow.rz stay at their defaults.
core::Clip Wave() {
  core::Clip clip;
  clip.name = "wave";
  clip.character = "arm";
  clip.duration = 2.0f;
  clip.frame_rate = 30.0f;
  clip.channels.push_back({"root.rz", core::ChannelKind::kDof,
                           core::Curve({core::MakeKey(0.0f, 0.0f), core::MakeKey(1.0f, 1.0f),
                                        core::MakeKey(2.0f, 0.5f)})});
  clip.channels.push_back({"elbow.ry", core::ChannelKind::kDof,
                           core::Curve({core::MakeKey(0.0f, 0.2f), core::MakeKey(2.0f, -0.2f)})});
  return clip;
}

PoseSource Playing(const core::Clip& clip) {
  PoseSource source;
  source.clip = &clip;
  return source;
}

PosePipeline Pipeline(int history = 64) {
  core::Expected<PosePipeline> p = PosePipeline::Create({kStep, history});
  EXPECT_TRUE(p.ok()) << p.message();
  return std::move(p).value();
}

int Dof(const core::Skeleton& sk, const char* name) {
  const int d = sk.FindDof(name);
  EXPECT_GE(d, 0) << name;
  return d;
}

TEST(PosePipeline, RejectsAStepThatIsNotAPositiveNumber) {
  for (double step : {0.0, -0.1, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    const core::Expected<PosePipeline> p = PosePipeline::Create({step, 8});
    ASSERT_FALSE(p.ok()) << step;
  }
  EXPECT_EQ(PosePipeline::Create({0.0, 8}).message(),
            "Pose pipeline: the step 0 s must be a number > 0");
}

TEST(PosePipeline, RejectsAnEmptyHistory) {
  const core::Expected<PosePipeline> p = PosePipeline::Create({kStep, 0});
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.message(), "Pose pipeline: the history must keep at least 1 step (got 0)");
}

TEST(PosePipeline, IgnoresDofsOutsideTheSkeleton) {
  const core::Skeleton sk = Arm();
  PosePipeline p = Pipeline();
  PoseInputs in;
  in.overrides = {{-1, 9.0f}, {sk.DofCount(), 9.0f}};
  in.driven = {{sk.DofCount() + 3, 9.0f}};
  const PoseResult& r = p.Evaluate(sk, PoseSource{}, in, 0.0f);
  EXPECT_EQ(r.pose, sk.DefaultPose());
  for (PoseStage st : r.stage) EXPECT_EQ(st, PoseStage::kDefault);
}

TEST(PosePipeline, MatchesSamplePoseForAClip) {
  const core::Skeleton sk = Arm();
  const core::Clip clip = Wave();
  const std::vector<int> map = core::ResolveDofChannels(clip, sk);
  PosePipeline p = Pipeline();
  const PoseSource source = Playing(clip);
  // Between steps and on them, forwards and back: always today's evaluation.
  for (float t : {0.0f, 0.37f, 0.5f, 1.0f, 1.93f, 0.2f, 2.0f}) {
    std::vector<float> expected = sk.DefaultPose();
    core::SamplePose(clip, map, sk, t, expected);
    const PoseResult& r = p.Evaluate(sk, source, {}, t);
    ASSERT_EQ(r.pose, expected) << "t = " << t;
  }
  const PoseResult& r = p.Evaluate(sk, source, {}, 0.5f);
  EXPECT_EQ(r.stage[Dof(sk, "root.rz")], PoseStage::kSource);
  EXPECT_EQ(r.stage[Dof(sk, "elbow.ry")], PoseStage::kSource);
  EXPECT_EQ(r.stage[Dof(sk, "root.tx")], PoseStage::kDefault);
  EXPECT_EQ(r.pose[Dof(sk, "root.tx")], 0.25f);
}

// The pipeline keeps the clip's channel map between calls; editing the clip
// in place (a channel retargeted, one added, then undone) or changing the
// skeleton's DOF names must show at once, never a stale map.
TEST(PosePipeline, AnEditedClipOrSkeletonIsNeverServedAStaleChannelMap) {
  const core::Skeleton sk = Arm();
  core::Clip clip = Wave();
  const core::Clip original = clip;
  PosePipeline p = Pipeline();
  const PoseSource source = Playing(clip);  // the same address throughout
  auto expect_sampling = [&](const core::Skeleton& skeleton, const char* what) {
    std::vector<float> expected = skeleton.DefaultPose();
    core::SamplePose(clip, core::ResolveDofChannels(clip, skeleton), skeleton, 0.5f, expected);
    const PoseResult& r = p.Evaluate(skeleton, source, {}, 0.5f);
    EXPECT_EQ(r.pose, expected) << what;
  };
  expect_sampling(sk, "first call");
  const float elbow_ry = p.Evaluate(sk, source, {}, 0.5f).pose[Dof(sk, "elbow.ry")];
  clip.channels[1].target = "elbow.rz";  // the edit
  expect_sampling(sk, "retargeted");
  EXPECT_EQ(p.Evaluate(sk, source, {}, 0.5f).pose[Dof(sk, "elbow.ry")], 0.1f);  // default again
  EXPECT_EQ(p.Evaluate(sk, source, {}, 0.5f).pose[Dof(sk, "elbow.rz")], elbow_ry);
  EXPECT_EQ(p.Evaluate(sk, source, {}, 0.5f).stage[Dof(sk, "elbow.rz")], PoseStage::kSource);
  clip.channels.push_back({"root.tx", core::ChannelKind::kDof,
                           core::Curve({core::MakeKey(0.0f, 2.0f), core::MakeKey(1.0f, 2.0f)})});
  expect_sampling(sk, "a channel added");
  EXPECT_EQ(p.Evaluate(sk, source, {}, 0.5f).pose[Dof(sk, "root.tx")], 2.0f);
  clip = original;  // the undo
  expect_sampling(sk, "undone");
  EXPECT_EQ(p.Evaluate(sk, source, {}, 0.5f).pose[Dof(sk, "elbow.ry")], elbow_ry);
  // Another skeleton with the same DOF count whose names differ: elbow.ry
  // is not one of its DOFs, so that channel animates nothing.
  core::SkeletonBuilder other;
  const int root = other.AddJoint("root", -1, {0, 1, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
                                  {core::DofSpec{core::DofKind::kTranslateX, -5.0f, 5.0f, 0.25f},
                                   core::DofSpec{core::DofKind::kRotateZ, -3.0f, 3.0f, 0.0f}});
  other.AddJoint("wrist", root, {1, 0, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
                 {core::DofSpec{core::DofKind::kRotateY, -3.0f, 3.0f, 0.1f},
                  core::DofSpec{core::DofKind::kRotateZ, -3.0f, 3.0f, 0.0f}});
  const core::Skeleton renamed = other.Build().value();
  ASSERT_EQ(renamed.DofCount(), sk.DofCount());
  expect_sampling(renamed, "renamed DOFs");
  EXPECT_EQ(p.Evaluate(renamed, source, {}, 0.5f).pose[Dof(renamed, "wrist.ry")], 0.1f);
}

TEST(PosePipeline, MatchesTheTimelineWithoutAClip) {
  const core::Skeleton sk = Arm();
  const std::vector<core::Clip> clips = {Wave()};
  core::Timeline timeline;
  core::Track track;
  track.name = "arm";
  track.character = "arm";
  core::ClipStrip strip;
  strip.clip = "wave";
  strip.start = 1.0f;
  strip.length = 2.0f;
  track.strips.push_back(strip);
  timeline.tracks.push_back(track);
  PoseSource source;
  source.timeline = &timeline;
  source.clips = clips;
  source.character = "arm";
  PosePipeline p = Pipeline();
  for (float t : {0.5f, 1.25f, 2.9f}) {
    std::vector<float> expected = sk.DefaultPose();
    core::EvaluateTimeline(timeline, clips, "arm", sk, t, expected);
    const PoseResult& r = p.Evaluate(sk, source, {}, t);
    ASSERT_EQ(r.pose, expected) << "t = " << t;
    // Before the strip nothing plays: the defaults set every DOF.
    EXPECT_EQ(r.stage[Dof(sk, "root.rz")], t < 1.0f ? PoseStage::kDefault : PoseStage::kSource);
  }
}

TEST(PosePipeline, AnOverrideWinsOverTheClip) {
  const core::Skeleton sk = Arm();
  const core::Clip clip = Wave();
  const PoseSource source = Playing(clip);
  PosePipeline p = Pipeline();
  const int rz = Dof(sk, "root.rz");
  PoseInputs in;
  in.overrides = {{rz, -0.75f}};
  const PoseResult& r = p.Evaluate(sk, source, in, 1.0f);
  EXPECT_EQ(r.pose[rz], -0.75f);
  EXPECT_EQ(r.stage[rz], PoseStage::kOverride);
  EXPECT_EQ(r.stage[Dof(sk, "elbow.ry")], PoseStage::kSource);
}

TEST(PosePipeline, ADrivenDofWinsOverAnOverride) {
  const core::Skeleton sk = Arm();
  const core::Clip clip = Wave();
  const PoseSource source = Playing(clip);
  PosePipeline p = Pipeline();
  const int rz = Dof(sk, "root.rz");
  PoseInputs in;
  in.overrides = {{rz, -0.75f}};
  in.driven = {{rz, 0.6f}};
  const PoseResult& r = p.Evaluate(sk, source, in, 1.0f);
  EXPECT_EQ(r.pose[rz], 0.6f);
  EXPECT_EQ(r.stage[rz], PoseStage::kDriven);
  EXPECT_EQ(r.stage[Dof(sk, "elbow.ry")], PoseStage::kSource);
  EXPECT_STREQ(PoseStageName(r.stage[rz]), "driven");
}

TEST(PosePipeline, TheHoldCompleterKeepsAReleasedDofAtItsLastDrivenValue) {
  const core::Skeleton sk = Arm();
  const core::Clip clip = Wave();
  const PoseSource source = Playing(clip);
  PosePipeline p = Pipeline();
  const int rz = Dof(sk, "root.rz");
  PoseInputs driving;
  for (int i = 0; i <= 10; ++i) {
    const float t = static_cast<float>(i) * 0.05f;
    driving.driven = {{rz, 0.1f + t}};
    p.Evaluate(sk, source, driving, t);
  }
  const float last = driving.driven[0].second;
  // Released: the clip would say 0.55 at t = 0.55 and 0.9 at 0.9.
  for (float t : {0.55f, 0.62f, 0.9f, 1.3f}) {
    const PoseResult& r = p.Evaluate(sk, source, {}, t);
    EXPECT_FLOAT_EQ(r.pose[rz], last) << "t = " << t;
    EXPECT_EQ(r.stage[rz], PoseStage::kCompleted);
    EXPECT_EQ(r.stage[Dof(sk, "elbow.ry")], PoseStage::kSource);
  }
  EXPECT_EQ(p.released()[rz], 1);
  // Driving it again takes it back from the completer.
  driving.driven = {{rz, -0.3f}};
  const PoseResult& again = p.Evaluate(sk, source, driving, 1.4f);
  EXPECT_EQ(again.pose[rz], -0.3f);
  EXPECT_EQ(again.stage[rz], PoseStage::kDriven);
  // A scrub back restarts the history: nothing is released any more.
  const PoseResult& back = p.Evaluate(sk, source, {}, 0.2f);
  EXPECT_EQ(back.stage[rz], PoseStage::kSource);
}

// The editor's poses go through the pipeline (EditorState::EvaluatePoses);
// with nothing driven they must be exactly what sampling the clip, or
// evaluating the timeline, then applying the overrides gives.
TEST(PosePipeline, TheEditorsPosesEqualSamplingOnTheDemoProject) {
  core::Expected<core::Project> project =
      core::LoadProject(std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo");
  ASSERT_TRUE(project.ok()) << project.message();
  EditorState s;
  s.SetProject(std::move(project).value(), "");
  const auto& chars = s.project.scene.characters;
  ASSERT_FALSE(chars.empty());
  ASSERT_FALSE(s.project.clips.empty());
  int compared = 0;
  // The timeline, then each clip; an override on DOF 1 of character 0 half the time.
  for (int clip = -1; clip < static_cast<int>(s.project.clips.size()); ++clip) {
    s.current_clip = clip;
    for (int i = 0; i < 12; ++i) {
      s.time = s.TimeStart() + (s.TimeEnd() - s.TimeStart()) * static_cast<float>(i) / 11.0f;
      s.overrides.clear();
      if (i % 2 == 1) s.overrides[{0, 1}] = 0.3f;
      s.EvaluatePoses();
      for (size_t c = 0; c < chars.size(); ++c) {
        const core::Skeleton& sk = chars[c].skeleton;
        std::vector<float> want = sk.DefaultPose();
        const core::Clip* current = s.CurrentClip();
        if (current != nullptr && current->character == chars[c].name) {
          core::SamplePose(*current, core::ResolveDofChannels(*current, sk), sk, s.time, want);
        } else {
          core::EvaluateTimeline(s.project.timeline, s.project.clips, chars[c].name, sk, s.time,
                                 want);
        }
        if (c == 0 && i % 2 == 1) want[1] = 0.3f;
        ASSERT_EQ(s.poses[c], want) << "clip " << clip << " t " << s.time << " character " << c;
        ASSERT_EQ(s.pose_stages[c].size(), want.size());
        if (c == 0 && i % 2 == 1) EXPECT_EQ(s.pose_stages[c][1], PoseStage::kOverride);
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 12);
}

// Sets every released DOF to its step's time, so interpolation shows.
class StepTimeCompleter final : public PoseCompleter {
 public:
  void Complete(std::span<const PoseStep>, std::span<const uint8_t>,
                std::span<const uint8_t> released, double time,
                std::span<float> pose) const override {
    for (size_t d = 0; d < released.size(); ++d) {
      if (released[d]) pose[d] = static_cast<float>(time);
    }
  }
};

TEST(PosePipeline, BetweenStepsACompletedDofInterpolatesLinearly) {
  const core::Skeleton sk = Arm();
  PosePipeline p = Pipeline();
  p.set_completer(std::make_shared<StepTimeCompleter>());
  const int rz = Dof(sk, "root.rz");
  PoseInputs driving;
  driving.driven = {{rz, 5.0f}};
  p.Evaluate(sk, PoseSource{}, driving, 0.0f);
  p.Evaluate(sk, PoseSource{}, driving, 0.1f);
  // Released from step 2 (t = 0.2) on; between steps 3 and 4 the value runs
  // linearly from 0.3 to 0.4.
  for (float t : {0.3f, 0.325f, 0.35f, 0.39f}) {
    const PoseResult& r = p.Evaluate(sk, PoseSource{}, {}, t);
    EXPECT_NEAR(r.pose[rz], t, 1e-5f) << "t = " << t;
    EXPECT_EQ(r.stage[rz], PoseStage::kCompleted);
  }
  // The committed steps hold the completer's values at the step times.
  ASSERT_GE(p.history().size(), 2u);
  EXPECT_NEAR(p.history().back().time, 0.3, 1e-9);
  EXPECT_NEAR(p.history().back().pose[rz], 0.3f, 1e-6f);
}

TEST(PosePipeline, TheHistoryIsABoundedRingOfTheLatestSteps) {
  const core::Skeleton sk = Arm();
  PosePipeline p = Pipeline(/*history=*/5);
  for (int i = 0; i <= 40; ++i) {
    p.Evaluate(sk, PoseSource{}, {}, static_cast<float>(i * 0.05));
    ASSERT_LE(p.history().size(), 5u);
  }
  ASSERT_EQ(p.history().size(), 5u);
  // t = 2.0 is step 20: the ring holds steps 16..20, a step apart.
  for (size_t i = 0; i < 5; ++i) EXPECT_NEAR(p.history()[i].time, 1.6 + 0.1 * i, 1e-9);
}

TEST(PosePipeline, TheSameCallsGiveTheSamePoses) {
  const core::Skeleton sk = Arm();
  const core::Clip clip = Wave();
  const PoseSource source = Playing(clip);
  auto run = [&](uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> dt(0.0f, 0.25f), value(-1.0f, 1.0f);
    PosePipeline p = Pipeline(8);
    std::vector<float> out;
    float t = 0.0f;
    for (int i = 0; i < 200; ++i) {
      t += dt(rng);
      PoseInputs in;
      if (rng() % 3 == 0) in.driven = {{static_cast<int>(rng() % 4), value(rng)}};
      const PoseResult& r = p.Evaluate(sk, source, in, std::fmod(t, 2.0f));
      out.insert(out.end(), r.pose.begin(), r.pose.end());
    }
    return out;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

}  // namespace
}  // namespace kinevo::ui

namespace kinevo::ui {
namespace {

// ---- live spring chains (ui/pose/live_springs.h) ------------------------------

// The arm with a 4-link spring tail hanging from the elbow, and the wave.
core::Project TailProject(bool loop) {
  core::Project project;
  project.name = "tail.kinevo";
  project.scene.characters.push_back({"arm", -1, Arm()});
  core::Clip wave = Wave();
  wave.loop = loop;
  project.clips.push_back(wave);
  core::secondary::SpringTail tail;
  tail.parent = "elbow";
  tail.links = 4;
  tail.length = 0.4f;
  auto add = core::secondary::MakeAddSpringTail(project, tail);
  EXPECT_TRUE(add.ok()) << add.message();
  if (add.ok()) EXPECT_TRUE((*add)->Apply(project).ok());
  return project;
}

// What you see while playing is what Bake gives: the editor's pose after N
// frames of playback against the baked clip sampled at the same frames.
void ExpectLivePlaybackEqualsTheBake(bool loop) {
  EditorState s;
  s.SetProject(TailProject(loop), "");
  s.current_clip = 0;
  const core::Skeleton& sk = s.project.scene.characters[0].skeleton;
  auto doc = core::secondary::ProjectSecondary(s.project, "tail.kinevo");
  ASSERT_TRUE(doc.ok()) << doc.message();
  ASSERT_EQ(doc->chains.size(), 1u);
  auto baked = core::secondary::BakeChain(s.project.clips[0], sk, doc->chains[0]);
  ASSERT_TRUE(baked.ok()) << baked.message();
  const std::vector<int> map = core::ResolveDofChannels(*baked, sk);
  std::vector<float> want(sk.DofCount());
  const int swing = sk.FindDof("tail_1.rz");
  ASSERT_GE(swing, 0);
  float moved = 0.0f;
  const int frames = 60;  // 2 s at 30 fps
  for (int f = 0; f <= frames; ++f) {
    s.time = f / 30.0f;
    s.EvaluatePoses();
    core::SamplePose(*baked, map, sk, s.time, want);
    for (int d = 0; d < sk.DofCount(); ++d)
      ASSERT_NEAR(s.poses[0][d], want[d], 1e-4f) << sk.dof(d).name << " frame " << f;
    moved = std::max(moved, std::abs(s.poses[0][swing]));
  }
  // The tail really swings (the comparison is not of two rest poses).
  EXPECT_GT(moved, 0.05f);
  // A jump back simulates again from 0 s: the same pose as the first time.
  s.time = 0.5f;
  s.EvaluatePoses();
  core::SamplePose(*baked, map, sk, 0.5f, want);
  EXPECT_NEAR(s.poses[0][swing], want[swing], 1e-4f);
}

TEST(LiveSprings, PlaybackEqualsTheBakedClip) {
  ExpectLivePlaybackEqualsTheBake(false);
}

TEST(LiveSprings, ALoopsFirstCycleEqualsTheBakedLoop) {
  ExpectLivePlaybackEqualsTheBake(true);
}

TEST(LiveSprings, AfterTheBakeItShowsTheKeysAndUndoBringsItBack) {
  EditorState s;
  s.SetProject(TailProject(false), "");
  s.current_clip = 0;
  const core::Skeleton& sk = s.project.scene.characters[0].skeleton;
  const int swing = sk.FindDof("tail_1.rz");
  auto bake = core::secondary::MakeBakeChains(s.project, 0);
  ASSERT_TRUE(bake.ok()) << bake.message();
  const core::Clip before = s.project.clips[0];
  for (int f = 0; f <= 37; ++f) {
    s.time = f / 30.0f;
    s.EvaluatePoses();
  }
  const float live = s.poses[0][swing];
  ASSERT_TRUE(s.Execute(std::move(bake).value()));
  s.EvaluatePoses();
  const core::Clip& baked = s.project.clips[0];
  std::vector<float> want(sk.DofCount());
  core::SamplePose(baked, core::ResolveDofChannels(baked, sk), sk, s.time, want);
  EXPECT_NEAR(live, want[swing], 1e-4f);
  // Baked: the keys are shown as they are, not simulated again on top.
  EXPECT_EQ(s.poses[0][swing], want[swing]);
  EXPECT_EQ(s.live_springs[0].Apply(s.project, 0, SourceFor(s.project, &baked, 0),
                                    {s.undo.revision(), s.project_serial, 0}, s.time, s.poses[0],
                                    s.pose_stages[0]),
            0);
  // Undo brings the live chain back; an override on its DOF still wins.
  s.Undo();
  s.overrides[{0, swing}] = 0.7f;
  s.EvaluatePoses();
  EXPECT_EQ(s.poses[0][swing], 0.7f);
  EXPECT_EQ(before, s.project.clips[0]);
}

}  // namespace
}  // namespace kinevo::ui
