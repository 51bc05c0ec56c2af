// Timeline model: per-key durations <-> absolute times, play modes, strip
// weights and clip times, and the blended evaluation of parallel tracks, all
// against hand-computed values.
#include "core/timeline/timeline.h"
#include "core/skeleton/skeleton_builder.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

// ---- Durations <-> times ----

TEST(DurationsToTimes, AccumulatesFromOrigin) {
  const std::vector<float> durations = {0.5f, 0.25f, 1.0f, 0.125f};
  EXPECT_EQ(DurationsToTimes(durations), (std::vector<float>{0.5f, 0.75f, 1.75f, 1.875f}));
  EXPECT_EQ(DurationsToTimes(durations, 2.0f), (std::vector<float>{2.5f, 2.75f, 3.75f, 3.875f}));
  EXPECT_TRUE(DurationsToTimes({}).empty());
}

TEST(TimesToDurations, DifferencesFromOrigin) {
  const std::vector<float> times = {2.5f, 2.75f, 3.75f, 3.875f};
  EXPECT_EQ(TimesToDurations(times, 2.0f), (std::vector<float>{0.5f, 0.25f, 1.0f, 0.125f}));
  EXPECT_EQ(TimesToDurations(times), (std::vector<float>{2.5f, 0.25f, 1.0f, 0.125f}));
  // A zero duration (two keys at one time) survives both ways.
  EXPECT_EQ(TimesToDurations(std::vector<float>{1.0f, 1.0f}), (std::vector<float>{1.0f, 0.0f}));
}

TEST(DurationsTimes, ExactRoundTripOnFrameSteps) {
  // Frames at 32 fps are dyadic, so both directions are exact.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> frames(0, 64);
  std::vector<float> durations(500);
  for (float& d : durations) d = static_cast<float>(frames(rng)) / 32.0f;
  const std::vector<float> times = DurationsToTimes(durations, -3.0f);
  EXPECT_EQ(TimesToDurations(times, -3.0f), durations);
  EXPECT_EQ(DurationsToTimes(TimesToDurations(times, -3.0f), -3.0f), times);
  // The last time is the sum, with no drift over 500 keys.
  double sum = -3.0;
  for (float d : durations) sum += d;
  EXPECT_EQ(times.back(), static_cast<float>(sum));
}

TEST(DurationsTimes, RoundTripWithinOneRoundingOnArbitraryValues) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.001f, 0.9f);
  std::vector<float> durations(1000);
  for (float& d : durations) d = u(rng);
  const std::vector<float> times = DurationsToTimes(durations, 0.3f);
  // Times are the correctly rounded prefix sums.
  double sum = 0.3f;  // the float origin, widened
  for (size_t i = 0; i < durations.size(); ++i) {
    sum += durations[i];
    ASSERT_EQ(times[i], static_cast<float>(sum)) << i;
  }
  const std::vector<float> back = TimesToDurations(times, 0.3f);
  const std::vector<float> times_again = DurationsToTimes(back, 0.3f);
  for (size_t i = 0; i < durations.size(); ++i) {
    // Each duration is off by at most the rounding of the two times around it
    // (times reach ~450 s, where a float step is 3.1e-5 s).
    ASSERT_NEAR(back[i], durations[i], 6.2e-5f) << i;
    ASSERT_NEAR(times_again[i], times[i], 6.2e-5f) << i;
  }
}

// ---- Play modes: range [1, 3], so the range length is 2 ----

struct PlayCase {
  float clock;
  float once;
  float loop;
  float ping_pong;
};

TEST(MapPlayTime, HandValuesForEveryMode) {
  const PlayCase cases[] = {
      // clock, once, loop, ping-pong
      {-2.5f, 1.0f, 2.5f, 2.5f},     {-2.0f, 1.0f, 1.0f, 3.0f},   {-0.5f, 1.0f, 2.5f, 1.5f},
      {0.0f, 1.0f, 1.0f, 1.0f},      {0.5f, 1.5f, 1.5f, 1.5f},    {1.25f, 2.25f, 2.25f, 2.25f},
      {2.0f, 3.0f, 1.0f, 3.0f},      {2.5f, 3.0f, 1.5f, 2.5f},    {3.5f, 3.0f, 2.5f, 1.5f},
      {4.0f, 3.0f, 1.0f, 1.0f},      {4.75f, 3.0f, 1.75f, 1.75f}, {7.0f, 3.0f, 2.0f, 2.0f},
      {100.25f, 3.0f, 1.25f, 1.25f},
  };
  for (const PlayCase& c : cases) {
    EXPECT_FLOAT_EQ(MapPlayTime(c.clock, 1.0f, 3.0f, PlayMode::kOnce), c.once) << c.clock;
    EXPECT_FLOAT_EQ(MapPlayTime(c.clock, 1.0f, 3.0f, PlayMode::kLoop), c.loop) << c.clock;
    EXPECT_FLOAT_EQ(MapPlayTime(c.clock, 1.0f, 3.0f, PlayMode::kPingPong), c.ping_pong) << c.clock;
  }
}

TEST(MapPlayTime, StaysInRangeOverManyClocks) {
  for (int i = -2000; i <= 2000; ++i) {
    const float clock = static_cast<float>(i) * 0.01337f;
    for (PlayMode mode : {PlayMode::kOnce, PlayMode::kLoop, PlayMode::kPingPong}) {
      const float t = MapPlayTime(clock, -0.5f, 1.5f, mode);
      ASSERT_GE(t, -0.5f);
      ASSERT_LE(t, 1.5f);
    }
    // Loop is periodic and ping-pong mirrors about clock 0.
    EXPECT_NEAR(MapPlayTime(clock, -0.5f, 1.5f, PlayMode::kLoop),
                MapPlayTime(clock + 2.0f, -0.5f, 1.5f, PlayMode::kLoop), 1e-4f);
    EXPECT_NEAR(MapPlayTime(clock, -0.5f, 1.5f, PlayMode::kPingPong),
                MapPlayTime(-clock, -0.5f, 1.5f, PlayMode::kPingPong), 1e-5f);
  }
}

TEST(MapPlayTime, EmptyOrInvertedRangeHoldsStart) {
  for (PlayMode mode : {PlayMode::kOnce, PlayMode::kLoop, PlayMode::kPingPong}) {
    EXPECT_EQ(MapPlayTime(0.7f, 2.0f, 2.0f, mode), 2.0f);
    EXPECT_EQ(MapPlayTime(-5.0f, 2.0f, 2.0f, mode), 2.0f);
    EXPECT_EQ(MapPlayTime(1.0f, 3.0f, 1.0f, mode), 3.0f);
  }
}

// ---- Strips ----

TEST(ClipStripWeight, SmoothstepRamps) {
  ClipStrip s;
  s.start = 1.0f;
  s.length = 4.0f;
  s.blend_in = 1.0f;
  s.blend_out = 2.0f;
  EXPECT_EQ(s.End(), 5.0f);
  EXPECT_EQ(s.Weight(0.5f), 0.0f);
  EXPECT_EQ(s.Weight(1.0f), 0.0f);
  EXPECT_FLOAT_EQ(s.Weight(1.25f), 0.15625f);  // u = 1/4: 3/16 - 2/64
  EXPECT_FLOAT_EQ(s.Weight(1.5f), 0.5f);
  EXPECT_FLOAT_EQ(s.Weight(1.75f), 0.84375f);
  EXPECT_EQ(s.Weight(2.0f), 1.0f);
  EXPECT_EQ(s.Weight(3.0f), 1.0f);
  EXPECT_FLOAT_EQ(s.Weight(4.0f), 0.5f);  // u = (5 - 4) / 2
  EXPECT_FLOAT_EQ(s.Weight(4.5f), 0.15625f);
  EXPECT_EQ(s.Weight(5.0f), 0.0f);
  EXPECT_EQ(s.Weight(6.0f), 0.0f);
}

TEST(ClipStripWeight, HardEdgesIncludeBothEnds) {
  ClipStrip s;
  s.start = 1.0f;
  s.length = 2.0f;
  EXPECT_EQ(s.Weight(0.999f), 0.0f);
  EXPECT_EQ(s.Weight(1.0f), 1.0f);
  EXPECT_EQ(s.Weight(3.0f), 1.0f);
  EXPECT_EQ(s.Weight(3.001f), 0.0f);
}

TEST(ClipStripWeight, OverlappingRampsTakeTheSmaller) {
  ClipStrip s;
  s.length = 1.0f;
  s.blend_in = 1.0f;
  s.blend_out = 1.0f;
  EXPECT_FLOAT_EQ(s.Weight(0.25f), 0.15625f);
  EXPECT_FLOAT_EQ(s.Weight(0.5f), 0.5f);
  EXPECT_FLOAT_EQ(s.Weight(0.75f), 0.15625f);
}

TEST(ClipStripWeight, CrossFadeSumsToOne) {
  ClipStrip a;
  a.length = 2.0f;
  a.blend_out = 1.0f;
  ClipStrip b;
  b.start = 1.0f;
  b.length = 2.0f;
  b.blend_in = 1.0f;
  for (int i = 0; i <= 16; ++i) {
    const float t = 1.0f + static_cast<float>(i) / 16.0f;
    EXPECT_NEAR(a.Weight(t) + b.Weight(t), 1.0f, 1e-6f) << t;
  }
}

TEST(ClipStripClipTime, OffsetAndSpeedThenWrap) {
  ClipStrip s;
  s.start = 2.0f;
  s.offset = 0.5f;
  s.speed = 2.0f;
  s.length = 3.0f;
  const float d = 1.5f;
  EXPECT_EQ(s.ClipTime(2.0f, d), 0.5f);
  EXPECT_EQ(s.ClipTime(2.25f, d), 1.0f);
  EXPECT_EQ(s.ClipTime(2.5f, d), 1.5f);   // the end itself: last frame
  EXPECT_EQ(s.ClipTime(2.75f, d), 0.5f);  // 2.0 wraps to 0.5
  EXPECT_EQ(s.ClipTime(3.25f, d), 1.5f);  // 3.0 = 2 d: last frame again
  EXPECT_EQ(s.ClipTime(3.5f, d), 0.5f);   // 3.5 - 3
  EXPECT_EQ(s.ClipTime(1.5f, d), 1.0f);   // -0.5 wraps to 1.0
}

TEST(ClipStripClipTime, HoldClampsToTheClip) {
  ClipStrip s;
  s.start = 2.0f;
  s.offset = 0.5f;
  s.speed = 2.0f;
  s.loop_clip = false;
  EXPECT_EQ(s.ClipTime(2.25f, 1.5f), 1.0f);
  EXPECT_EQ(s.ClipTime(2.75f, 1.5f), 1.5f);
  EXPECT_EQ(s.ClipTime(9.0f, 1.5f), 1.5f);
  EXPECT_EQ(s.ClipTime(1.5f, 1.5f), 0.0f);
  EXPECT_EQ(s.ClipTime(2.25f, 0.0f), 0.0f);  // a degenerate clip
}

TEST(StripToTimeline, InvertsClipTimeOnTheFirstPass) {
  ClipStrip s;
  s.start = 2.0f;
  s.offset = 0.5f;
  s.speed = 2.0f;
  EXPECT_EQ(StripToTimeline(s, 0.5f), 2.0f);
  EXPECT_EQ(StripToTimeline(s, 1.0f), 2.25f);
  EXPECT_EQ(StripToTimeline(s, 1.5f), 2.5f);
  for (int i = 0; i <= 12; ++i) {
    const float clip_time = 0.5f + static_cast<float>(i) / 12.0f;
    EXPECT_NEAR(s.ClipTime(StripToTimeline(s, clip_time), 1.5f), clip_time, 1e-6f);
  }
}

TEST(ValidateStrip, NamesTheField) {
  ClipStrip s;
  EXPECT_TRUE(ValidateStrip(s).ok());
  s.length = 0.0f;
  EXPECT_EQ(ValidateStrip(s).message(), "length 0 must be > 0");
  s.length = 1.0f;
  s.speed = -1.0f;
  EXPECT_EQ(ValidateStrip(s).message(), "speed -1 must be > 0");
  s.speed = 1.0f;
  s.blend_out = -0.5f;
  EXPECT_EQ(ValidateStrip(s).message(), "blend in / out (0, -0.5) must be >= 0");
  s.blend_out = 0.0f;
  s.start = std::nanf("");
  EXPECT_EQ(ValidateStrip(s).message(), "a strip value is not finite");
}

// ---- EvaluateTimeline ----

// Two DOFs: a.rx (default 0.25) and a.ry (default -1).
Skeleton TwoDofSkeleton() {
  SkeletonBuilder s_builder;
  s_builder.AddJoint("a", -1, glm::vec3(0.0f), glm::quat(1.0f, 0.0f, 0.0f, 0.0f),
                     RotationOrder::kXYZ,
                     {DofSpec{DofKind::kRotateX, -10.0f, 10.0f, 0.25f},
                      DofSpec{DofKind::kRotateY, -10.0f, 10.0f, -1.0f}});
  Skeleton s = s_builder.Build().value();
  return s;
}

// a.rx constant at `rx`; a.ry linear from 0 at t = 0 to `ry_end` at t = 1.
Clip MakeClip(const std::string& name, float rx, float ry_end) {
  Clip clip;
  clip.name = name;
  clip.character = "hero";
  clip.duration = 1.0f;
  clip.GetOrAddChannel("a.rx").curve =
      Curve({MakeKey(0.0f, rx, Interpolation::kLinear), MakeKey(1.0f, rx, Interpolation::kLinear)});
  clip.GetOrAddChannel("a.ry").curve = Curve(
      {MakeKey(0.0f, 0.0f, Interpolation::kLinear), MakeKey(1.0f, ry_end, Interpolation::kLinear)});
  return clip;
}

ClipStrip Strip(const std::string& clip, float start, float length, float blend_in = 0.0f,
                float blend_out = 0.0f) {
  ClipStrip s;
  s.clip = clip;
  s.start = start;
  s.length = length;
  s.blend_in = blend_in;
  s.blend_out = blend_out;
  return s;
}

Track MakeTrack(const std::string& character, std::vector<ClipStrip> strips, float weight = 1.0f) {
  Track t;
  t.name = character + " track";
  t.character = character;
  t.weight = weight;
  t.strips = std::move(strips);
  return t;
}

class EvaluateTimelineTest : public ::testing::Test {
 protected:
  std::vector<float> Eval(float t) {
    std::vector<float> q(2, 99.0f);
    EvaluateTimeline(timeline_, clips_, "hero", skeleton_, t, q);
    return q;
  }

  Skeleton skeleton_ = TwoDofSkeleton();
  std::vector<Clip> clips_ = {MakeClip("one", 1.0f, 2.0f), MakeClip("three", 3.0f, -2.0f)};
  Timeline timeline_;
};

TEST_F(EvaluateTimelineTest, DefaultsWhereNothingPlays) {
  EXPECT_EQ(Eval(0.5f), (std::vector<float>{0.25f, -1.0f}));
  timeline_.tracks.push_back(MakeTrack("hero", {Strip("one", 1.0f, 1.0f)}));
  EXPECT_EQ(Eval(0.5f), (std::vector<float>{0.25f, -1.0f}));
  EXPECT_EQ(Eval(2.5f), (std::vector<float>{0.25f, -1.0f}));
}

TEST_F(EvaluateTimelineTest, SingleStripSamplesItsClip) {
  timeline_.tracks.push_back(MakeTrack("hero", {Strip("one", 1.0f, 1.0f)}));
  const std::vector<float> q = Eval(1.25f);
  EXPECT_FLOAT_EQ(q[0], 1.0f);
  EXPECT_FLOAT_EQ(q[1], 0.5f);  // ry at clip time 0.25: 0.25 * 2
}

TEST_F(EvaluateTimelineTest, TwoTracksHalfwayGiveTheAverage) {
  timeline_.tracks.push_back(MakeTrack("hero", {Strip("one", 0.0f, 1.0f)}));
  timeline_.tracks.push_back(MakeTrack("hero", {Strip("three", 0.0f, 1.0f)}));
  const std::vector<float> q = Eval(0.5f);
  EXPECT_FLOAT_EQ(q[0], 2.0f);  // (1 + 3) / 2
  EXPECT_FLOAT_EQ(q[1], 0.0f);  // (1 + -1) / 2
}

TEST_F(EvaluateTimelineTest, CrossFadeOnOneTrackHalfwayGivesTheAverage) {
  // "one" over [0, 2] fading out over [1, 2]; "three" over [1, 3] fading in
  // over [1, 2]. At 1.5 both weigh smoothstep(1/2) = 1/2.
  timeline_.tracks.push_back(MakeTrack(
      "hero", {Strip("one", 0.0f, 2.0f, 0.0f, 1.0f), Strip("three", 1.0f, 2.0f, 1.0f, 0.0f)}));
  std::vector<float> q = Eval(1.5f);
  // Clip times: "one" at 1.5 -> 0.5 (wrapped); "three" at 0.5.
  EXPECT_FLOAT_EQ(q[0], 2.0f);
  EXPECT_FLOAT_EQ(q[1], 0.5f * 1.0f + 0.5f * -1.0f);
  // A quarter into the fade: weights 0.84375 / 0.15625, clip times 0.25 / 0.25.
  q = Eval(1.25f);
  EXPECT_FLOAT_EQ(q[0], 0.84375f * 1.0f + 0.15625f * 3.0f);
  EXPECT_FLOAT_EQ(q[1], 0.84375f * 0.5f + 0.15625f * -0.5f);
}

TEST_F(EvaluateTimelineTest, FadeInStartsFromDefaults) {
  timeline_.tracks.push_back(MakeTrack("hero", {Strip("three", 0.0f, 1.0f, 0.5f, 0.0f)}));
  const std::vector<float> q = Eval(0.25f);  // weight 1/2
  EXPECT_FLOAT_EQ(q[0], 0.5f * 3.0f + 0.5f * 0.25f);
  EXPECT_FLOAT_EQ(q[1], 0.5f * -0.5f + 0.5f * -1.0f);
}

TEST_F(EvaluateTimelineTest, TrackWeightScalesAndMuteSilences) {
  timeline_.tracks.push_back(MakeTrack("hero", {Strip("three", 0.0f, 1.0f)}, 0.25f));
  std::vector<float> q = Eval(0.5f);
  EXPECT_FLOAT_EQ(q[0], 0.25f * 3.0f + 0.75f * 0.25f);
  EXPECT_FLOAT_EQ(q[1], 0.25f * -1.0f + 0.75f * -1.0f);
  timeline_.tracks[0].mute = true;
  EXPECT_EQ(Eval(0.5f), (std::vector<float>{0.25f, -1.0f}));
}

TEST_F(EvaluateTimelineTest, OtherCharactersTracksAreIgnored) {
  timeline_.tracks.push_back(MakeTrack("walker", {Strip("three", 0.0f, 1.0f)}));
  timeline_.tracks.push_back(MakeTrack("hero", {Strip("one", 0.0f, 1.0f)}));
  EXPECT_FLOAT_EQ(Eval(0.5f)[0], 1.0f);
}

TEST_F(EvaluateTimelineTest, HardCutHandsOverToTheNextStrip) {
  timeline_.tracks.push_back(
      MakeTrack("hero", {Strip("one", 0.0f, 1.0f), Strip("three", 1.0f, 1.0f)}));
  EXPECT_FLOAT_EQ(Eval(0.999f)[0], 1.0f);
  EXPECT_FLOAT_EQ(Eval(1.0f)[0], 3.0f);
  // The last strip's end still plays it (once mode stops on the end).
  EXPECT_FLOAT_EQ(Eval(2.0f)[0], 3.0f);
  EXPECT_FLOAT_EQ(Eval(2.0f)[1], -2.0f);  // clip time 1: the last frame
}

TEST_F(EvaluateTimelineTest, LoopingStripWrapsItsClip) {
  timeline_.tracks.push_back(MakeTrack("hero", {Strip("one", 0.0f, 3.0f)}));
  EXPECT_FLOAT_EQ(Eval(2.25f)[1], 0.5f);  // clip time 0.25
  timeline_.tracks[0].strips[0].loop_clip = false;
  EXPECT_FLOAT_EQ(Eval(2.25f)[1], 2.0f);  // held on the last frame
}

TEST_F(EvaluateTimelineTest, StripOfMissingClipPlaysNothing) {
  timeline_.tracks.push_back(MakeTrack("hero", {Strip("gone", 0.0f, 1.0f)}));
  EXPECT_EQ(Eval(0.5f), (std::vector<float>{0.25f, -1.0f}));
}

TEST_F(EvaluateTimelineTest, DofsTheClipDoesNotAnimateBlendTheirDefaults) {
  Clip partial;
  partial.name = "partial";
  partial.character = "hero";
  partial.GetOrAddChannel("a.rx").curve = Curve({MakeKey(0.0f, 5.0f, Interpolation::kLinear)});
  clips_.push_back(partial);
  timeline_.tracks.push_back(MakeTrack("hero", {Strip("partial", 0.0f, 1.0f)}));
  timeline_.tracks.push_back(MakeTrack("hero", {Strip("one", 0.0f, 1.0f)}));
  const std::vector<float> q = Eval(0.5f);
  EXPECT_FLOAT_EQ(q[0], 3.0f);                // (5 + 1) / 2
  EXPECT_FLOAT_EQ(q[1], (-1.0f + 1.0f) / 2);  // (default + 1) / 2
}

}  // namespace
}  // namespace kinevo::core
