// Clip: channel lookup, frame counts, validation messages, and the baked
// frame-major layout (DOFs in skeleton order with defaults, then environment
// channels in clip order).
#include "core/clip/clip.h"
#include "core/skeleton/skeleton_builder.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

// hips: tx ty tz rx ry rz (DOFs 0-5), l_knee: rx (6), spine: ry (7).
Skeleton TestSkeleton() {
  SkeletonBuilder s_builder;
  const glm::quat identity(1.0f, 0.0f, 0.0f, 0.0f);
  s_builder.AddJoint("hips", -1, {0.0f, 0.9f, 0.0f}, identity, RotationOrder::kXYZ,
                     {{DofKind::kTranslateX, -10, 10, 0.0f},
                      {DofKind::kTranslateY, -10, 10, 0.9f},
                      {DofKind::kTranslateZ, -10, 10, 0.0f},
                      {DofKind::kRotateX, -3, 3, 0.0f},
                      {DofKind::kRotateY, -3, 3, 0.0f},
                      {DofKind::kRotateZ, -3, 3, 0.3f}});
  s_builder.AddJoint("l_knee", 0, {0.1f, -0.45f, 0.0f}, identity, RotationOrder::kXYZ,
                     {{DofKind::kRotateX, -1.0f, 2.0f, 0.1f}});
  s_builder.AddJoint("spine", 0, {0.0f, 0.1f, 0.0f}, identity, RotationOrder::kXYZ,
                     {{DofKind::kRotateY, -1.0f, 1.0f, -0.2f}});
  Skeleton s = s_builder.Build().value();
  return s;
}

Curve Line(float t0, float v0, float t1, float v1) {
  return Curve({MakeKey(t0, v0, Interpolation::kLinear), MakeKey(t1, v1, Interpolation::kLinear)});
}

Clip WalkClip() {
  Clip clip;
  clip.name = "walk";
  clip.character = "humanoid";
  clip.duration = 1.0f;
  clip.frame_rate = 10.0f;
  clip.channels.push_back({"box.height", ChannelKind::kEnvironment, Line(0, 0, 1, 1)});
  clip.channels.push_back({"l_knee.rx", ChannelKind::kDof, Line(0, 0, 1, 1)});
  clip.channels.push_back({"hips.ty",
                           ChannelKind::kDof,
                           Curve({MakeKey(0, 1), MakeKey(0.5f, 0.8f), MakeKey(1, 1)}),
                           {}});
  clip.channels.push_back({"target.x", ChannelKind::kEnvironment, Curve({MakeKey(0, 5)}), {}});
  clip.channels.push_back(
      {"hips.rz", ChannelKind::kDof, Curve(), {}});  // no keys: stays at its default
  return clip;
}

TEST(Clip, FrameCountIncludesBothEnds) {
  Clip c;
  c.duration = 1.0f;
  c.frame_rate = 30.0f;
  EXPECT_EQ(c.FrameCount(), 31);
  c.duration = 0.5f;
  c.frame_rate = 24.0f;
  EXPECT_EQ(c.FrameCount(), 13);
  c.duration = 1.0f / 3.0f;
  c.frame_rate = 30.0f;
  EXPECT_EQ(c.FrameCount(), 11);
  c.duration = 1.06f;
  c.frame_rate = 10.0f;
  EXPECT_EQ(c.FrameCount(), 12);  // 10.6 frames round to 11 intervals
  c.duration = 1.04f;
  EXPECT_EQ(c.FrameCount(), 11);
}

TEST(Clip, FindAndAddChannelsPerKind) {
  Clip clip = WalkClip();
  EXPECT_EQ(clip.FindChannel("l_knee.rx"), 1);
  EXPECT_EQ(clip.FindChannel("box.height", ChannelKind::kEnvironment), 0);
  EXPECT_EQ(clip.FindChannel("box.height"), -1);  // not a DOF channel
  EXPECT_EQ(clip.FindChannel("spine.ry"), -1);
  Channel& existing = clip.GetOrAddChannel("hips.ty");
  EXPECT_EQ(&existing, &clip.channels[2]);
  EXPECT_EQ(clip.channels.size(), 5u);
  Channel& added = clip.GetOrAddChannel("spine.ry");
  EXPECT_EQ(clip.channels.size(), 6u);
  EXPECT_EQ(added.target, "spine.ry");
  EXPECT_EQ(added.kind, ChannelKind::kDof);
  EXPECT_TRUE(added.curve.empty());
  clip.GetOrAddChannel("spine.ry", ChannelKind::kEnvironment);
  EXPECT_EQ(clip.channels.size(), 7u);
}

// ---------------------------------------------------------------------------
// Validation: invalid inputs first, each asserting its message.

TEST(ValidateClip, UnknownDofNamesTheClipChannelAndCharacter) {
  SkeletonBuilder hips_only_builder;
  hips_only_builder.AddJoint("hips", -1, {0, 0, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
                             {{DofKind::kRotateX}});
  Skeleton hips_only = hips_only_builder.Build().value();
  Clip clip;
  clip.name = "walk";
  clip.character = "humanoid";
  clip.channels.push_back({"hips.rx", ChannelKind::kDof, Line(0, 0, 1, 1)});
  clip.channels.push_back({"box.height", ChannelKind::kEnvironment, {}, {}});
  clip.channels.push_back(
      {"l_knee.rx", ChannelKind::kEnvironment, {}, {}});  // fine: an environment name
  clip.channels.push_back({"l_knee.rx", ChannelKind::kDof, Line(0, 0, 1, 1)});
  const Status s = ValidateClip(clip, hips_only);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            "clip \"walk\" channel 3 (\"l_knee.rx\"): no such DOF in skeleton of \"humanoid\"");
}

TEST(ValidateClip, NonPositiveDuration) {
  Clip clip = WalkClip();
  clip.duration = 0.0f;
  EXPECT_EQ(ValidateClip(clip, TestSkeleton()).message(),
            "clip \"walk\": duration must be a positive number of seconds, got 0");
  clip.duration = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(ValidateClip(clip, TestSkeleton()).ok());
}

TEST(ValidateClip, NonPositiveFrameRate) {
  Clip clip = WalkClip();
  clip.frame_rate = -5.0f;
  EXPECT_EQ(ValidateClip(clip, TestSkeleton()).message(),
            "clip \"walk\": frame rate must be a positive number, got -5");
}

TEST(ValidateClip, TooManyFrames) {
  Clip clip = WalkClip();
  clip.duration = 100000.0f;
  clip.frame_rate = 30.0f;
  EXPECT_EQ(ValidateClip(clip, TestSkeleton()).message(),
            "clip \"walk\": 100000 s at 30 fps is more than 1000000 frames; check the duration "
            "and frame rate units");
}

TEST(ValidateClip, DuplicateTarget) {
  Clip clip = WalkClip();
  clip.channels.push_back({"l_knee.rx", ChannelKind::kDof, Line(0, 1, 1, 0)});
  EXPECT_EQ(
      ValidateClip(clip, TestSkeleton()).message(),
      "clip \"walk\" channel 5 (\"l_knee.rx\"): duplicate target; channel 1 already animates it");
}

TEST(ValidateClip, EmptyTarget) {
  Clip clip = WalkClip();
  clip.channels[3].target.clear();
  EXPECT_EQ(ValidateClip(clip, TestSkeleton()).message(),
            "clip \"walk\" channel 3: the target name is empty");
}

TEST(ValidateClip, NonFiniteKey) {
  Clip clip = WalkClip();
  clip.channels[1].curve.InsertKey(MakeKey(0.5f, std::numeric_limits<float>::infinity()));
  EXPECT_EQ(ValidateClip(clip, TestSkeleton()).message(),
            "clip \"walk\" channel 1 (\"l_knee.rx\"): key 1 has a time, value or handle that is "
            "not a finite number");
}

TEST(ValidateClip, AcceptsAValidClip) {
  const Status s = ValidateClip(WalkClip(), TestSkeleton());
  EXPECT_TRUE(s.ok()) << s.message();
}

TEST(Bake, FailsWithTheValidationMessage) {
  Clip clip = WalkClip();
  clip.channels[1].target = "r_knee.rx";
  const auto baked = Bake(clip, TestSkeleton());
  ASSERT_FALSE(baked.ok());
  EXPECT_EQ(baked.message(),
            "clip \"walk\" channel 1 (\"r_knee.rx\"): no such DOF in skeleton of \"humanoid\"");
}

// ---------------------------------------------------------------------------
// Baking

TEST(Bake, LayoutIsFrameMajorDofsThenEnvironment) {
  const Skeleton skeleton = TestSkeleton();
  const Clip clip = WalkClip();
  const auto baked = Bake(clip, skeleton);
  ASSERT_TRUE(baked.ok()) << baked.message();
  EXPECT_EQ(baked->frame_count(), 11);
  EXPECT_EQ(baked->dof_count(), 8);
  EXPECT_EQ(baked->channel_count(), 10);
  EXPECT_EQ(baked->frame_rate(), 10.0f);
  ASSERT_EQ(baked->environment_names().size(), 2u);
  EXPECT_EQ(baked->environment_names()[0], "box.height");
  EXPECT_EQ(baked->environment_names()[1], "target.x");
  ASSERT_EQ(baked->values().size(), 110u);
  const Curve& hips_ty = clip.channels[2].curve;
  for (int f = 0; f < 11; ++f) {
    const float t = f / 10.0f;
    EXPECT_EQ(baked->at(f, 0), 0.0f);                 // hips.tx default
    EXPECT_EQ(baked->at(f, 1), hips_ty.Evaluate(t));  // hips.ty animated
    EXPECT_EQ(baked->at(f, 2), 0.0f);
    EXPECT_EQ(baked->at(f, 5), 0.3f);       // hips.rz: empty curve, default
    EXPECT_NEAR(baked->at(f, 6), t, 1e-6);  // l_knee.rx: linear 0 -> 1
    EXPECT_EQ(baked->at(f, 7), -0.2f);      // spine.ry: not in the clip, default
    EXPECT_NEAR(baked->at(f, 8), t, 1e-6);  // box.height
    EXPECT_EQ(baked->at(f, 9), 5.0f);       // target.x
    // Frame(f) and Pose(f) are views of the same row.
    EXPECT_EQ(baked->Frame(f).size(), 10u);
    EXPECT_EQ(baked->Pose(f).size(), 8u);
    EXPECT_EQ(baked->Frame(f)[8], baked->at(f, 8));
    EXPECT_EQ(&baked->Pose(f)[0], &baked->values()[f * 10]);
  }
  EXPECT_FLOAT_EQ(baked->at(5, 1), 0.8f);  // the hips.ty key at 0.5 s
}

TEST(Bake, LastFrameIsClampedToTheDuration) {
  Clip clip;
  clip.name = "hop";
  clip.duration = 1.06f;
  clip.frame_rate = 10.0f;
  clip.channels.push_back({"l_knee.rx", ChannelKind::kDof, Line(0, 0, 2, 2)});
  const auto baked = Bake(clip, TestSkeleton());
  ASSERT_TRUE(baked.ok()) << baked.message();
  ASSERT_EQ(baked->frame_count(), 12);
  EXPECT_NEAR(baked->at(10, 6), 1.0f, 1e-6);
  EXPECT_NEAR(baked->at(11, 6), 1.06f, 1e-6);  // not 1.1
}

TEST(Bake, ClipWithoutChannelsIsTheRestPose) {
  Clip clip;
  clip.name = "idle";
  const Skeleton skeleton = TestSkeleton();
  const auto baked = Bake(clip, skeleton);
  ASSERT_TRUE(baked.ok());
  EXPECT_EQ(baked->channel_count(), 8);
  const std::vector<float> rest = skeleton.DefaultPose();
  for (int f = 0; f < baked->frame_count(); ++f) {
    for (int d = 0; d < 8; ++d) EXPECT_EQ(baked->at(f, d), rest[d]);
  }
}

TEST(Bake, MatchesEvaluateOnEveryFrameOfDenseBezierCurves) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const Skeleton skeleton = TestSkeleton();
  Clip clip;
  clip.name = "noise";
  clip.duration = 4.0f;
  clip.frame_rate = 60.0f;
  for (const Dof& dof : skeleton.Dofs()) {
    std::vector<Key> keys;
    for (float t = 0.0f; t <= 4.0f; t += 0.05f + unit(rng) * 0.4f)
      keys.push_back(MakeKey(t, unit(rng)));
    clip.channels.push_back({dof.name, ChannelKind::kDof, Curve(keys), {}});
  }
  const auto baked = Bake(clip, skeleton);
  ASSERT_TRUE(baked.ok());
  for (int f = 0; f < baked->frame_count(); ++f) {
    const float t = std::min(static_cast<float>(f / 60.0), 4.0f);
    for (int c = 0; c < 8; ++c) {
      ASSERT_EQ(baked->at(f, c), clip.channels[c].curve.Evaluate(t))
          << "frame " << f << " dof " << c;
    }
  }
}

TEST(SamplePose, ResolvesChannelsOnceAndMatchesTheBakedFrames) {
  const Skeleton skeleton = TestSkeleton();
  Clip clip = WalkClip();
  clip.channels.push_back({"spine.ry", ChannelKind::kDof, Line(0, 0.5f, 1, -0.5f)});
  const std::vector<int> dof_channel = ResolveDofChannels(clip, skeleton);
  const std::vector<int> expected = {-1, 6, 1, -1, 5, 7};
  EXPECT_EQ(dof_channel, expected);
  const auto baked = Bake(clip, skeleton);
  ASSERT_TRUE(baked.ok());
  std::vector<float> q(skeleton.DofCount(), -99.0f);
  for (int f = 0; f < baked->frame_count(); ++f) {
    SamplePose(clip, dof_channel, skeleton, std::min(f / 10.0f, 1.0f), q);
    for (int d = 0; d < skeleton.DofCount(); ++d) EXPECT_EQ(q[d], baked->at(f, d)) << f << " " << d;
  }
  SamplePose(clip, dof_channel, skeleton, 0.25f, q);
  EXPECT_FLOAT_EQ(q[7], 0.25f);  // spine.ry halfway to -0.5 at 0.5 s: 0.5 - 0.25
  EXPECT_EQ(q[5], 0.3f);
}

TEST(ResolveDofChannels, UnknownDofsMapToMinusOne) {
  Clip clip;
  clip.channels.push_back({"nope.rx", ChannelKind::kDof, {}, {}});
  clip.channels.push_back({"spine.ry", ChannelKind::kEnvironment, {}, {}});
  clip.channels.push_back({"spine.ry", ChannelKind::kDof, {}});
  const std::vector<int> expected = {-1, -1, 7};
  EXPECT_EQ(ResolveDofChannels(clip, TestSkeleton()), expected);
}

// --- BakedClip::FromFrames / WithValues / SetChannel: invalid inputs first ---

void ExpectFromFramesError(float rate, int dofs, std::vector<std::string> env,
                           std::vector<float> values, const std::string& message) {
  const Expected<BakedClip> clip =
      BakedClip::FromFrames(rate, dofs, std::move(env), std::move(values));
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.message(), message);
}

TEST(BakedClipFromFrames, NonPositiveFrameRate) {
  ExpectFromFramesError(0.0f, 1, {}, {1.0f}, "baked clip: frame rate 0 must be > 0");
  ExpectFromFramesError(-24.0f, 1, {}, {1.0f}, "baked clip: frame rate -24 must be > 0");
}

TEST(BakedClipFromFrames, NonFiniteFrameRate) {
  ExpectFromFramesError(std::numeric_limits<float>::quiet_NaN(), 1, {}, {1.0f},
                        "baked clip: frame rate nan must be > 0");
  ExpectFromFramesError(std::numeric_limits<float>::infinity(), 1, {}, {1.0f},
                        "baked clip: frame rate inf must be > 0");
}

TEST(BakedClipFromFrames, NegativeDofCount) {
  ExpectFromFramesError(30.0f, -1, {"a", "b"}, {1.0f}, "baked clip: DOF count -1 is negative");
}

TEST(BakedClipFromFrames, NoChannels) {
  ExpectFromFramesError(30.0f, 0, {}, {}, "baked clip: expected at least one channel");
}

TEST(BakedClipFromFrames, NoFrames) {
  ExpectFromFramesError(
      30.0f, 2, {}, {},
      "baked clip: 0 values do not fill a whole number of frames (at least one) of 2 channels");
}

TEST(BakedClipFromFrames, PartialFrame) {
  ExpectFromFramesError(
      30.0f, 2, {"box.height"}, {1, 2, 3, 4, 5, 6, 7},
      "baked clip: 7 values do not fill a whole number of frames (at least one) of 3 channels");
}

TEST(BakedClipFromFrames, NonFiniteValueNamesFrameAndChannel) {
  ExpectFromFramesError(30.0f, 2, {}, {0, 1, 2, std::numeric_limits<float>::infinity()},
                        "baked clip: frame 1 channel 1 is not a finite number");
  ExpectFromFramesError(30.0f, 1, {"e"}, {0, 1, std::numeric_limits<float>::quiet_NaN(), 3},
                        "baked clip: frame 1 channel 0 is not a finite number");
}

TEST(BakedClipFromFrames, HoldsFramesDofsThenEnvironment) {
  const Expected<BakedClip> clip =
      BakedClip::FromFrames(24.0f, 2, {"box.height"}, {0, 1, 2, 10, 11, 12});
  ASSERT_TRUE(clip.ok()) << clip.message();
  EXPECT_EQ(clip->frame_count(), 2);
  EXPECT_EQ(clip->dof_count(), 2);
  EXPECT_EQ(clip->channel_count(), 3);
  EXPECT_EQ(clip->frame_rate(), 24.0f);
  EXPECT_EQ(clip->environment_names(), (std::vector<std::string>{"box.height"}));
  EXPECT_EQ(clip->values(), (std::vector<float>{0, 1, 2, 10, 11, 12}));
  EXPECT_EQ(clip->at(1, 2), 12.0f);
  ASSERT_EQ(clip->Pose(1).size(), 2u);
  EXPECT_EQ(clip->Pose(1)[1], 11.0f);
  EXPECT_EQ(clip->Frame(0).size(), 3u);
}

TEST(BakedClipFromFrames, DefaultIsTheEmptyClip) {
  const BakedClip empty;
  EXPECT_EQ(empty.frame_count(), 0);
  EXPECT_EQ(empty.channel_count(), 0);
  EXPECT_TRUE(empty.values().empty());
}

TEST(BakedClipWithValues, ChecksTheNewSamplesAndKeepsTheShape) {
  const BakedClip clip = BakedClip::FromFrames(10.0f, 1, {"e"}, {0, 1}).value();
  const Expected<BakedClip> bad = clip.WithValues({1, 2, 3});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.message(),
            "baked clip: 3 values do not fill a whole number of frames (at least one) of 2 "
            "channels");
  const Expected<BakedClip> longer = clip.WithValues({5, 6, 7, 8, 9, 10});
  ASSERT_TRUE(longer.ok()) << longer.message();
  EXPECT_EQ(longer->frame_count(), 3);
  EXPECT_EQ(longer->frame_rate(), 10.0f);
  EXPECT_EQ(longer->environment_names(), (std::vector<std::string>{"e"}));
  EXPECT_EQ(longer->at(2, 1), 10.0f);
  EXPECT_EQ(clip.frame_count(), 1);  // the source is untouched
}

TEST(BakedClipSetChannel, RefusesBadInputsAndChangesNothing) {
  BakedClip clip = BakedClip::FromFrames(30.0f, 2, {}, {0, 1, 2, 3, 4, 5}).value();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(clip.SetChannel(2, std::vector<float>{7, 7, 7}).message(),
            "baked clip: channel 2 is not one of its 2 channels");
  EXPECT_EQ(clip.SetChannel(-1, std::vector<float>{7, 7, 7}).message(),
            "baked clip: channel -1 is not one of its 2 channels");
  EXPECT_EQ(clip.SetChannel(1, std::vector<float>{7, 7}).message(),
            "baked clip: expected 3 samples for channel 1, got 2");
  EXPECT_EQ(clip.SetChannel(1, std::vector<float>{7, nan, 7}).message(),
            "baked clip: frame 1 channel 1 is not a finite number");
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(clip.SetChannel(0, std::vector<float>{7, 7, -inf}).message(),
            "baked clip: frame 2 channel 0 is not a finite number");
  EXPECT_EQ(clip.values(), (std::vector<float>{0, 1, 2, 3, 4, 5}));
}

TEST(BakedClipSetChannel, OverwritesOneColumn) {
  BakedClip clip = BakedClip::FromFrames(30.0f, 2, {}, {0, 1, 2, 3, 4, 5}).value();
  ASSERT_TRUE(clip.SetChannel(1, std::vector<float>{-1, -3, -5}).ok());
  EXPECT_EQ(clip.values(), (std::vector<float>{0, -1, 2, -3, 4, -5}));
}

}  // namespace
}  // namespace kinevo::core
