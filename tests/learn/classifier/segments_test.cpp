// Segmenting long motions: the merge step on hand-made windows (bad input
// first), then a trained classifier on a motion made of known pieces.
#include "learn/classifier/segments.h"

#include <gtest/gtest.h>

#include <cmath>

#include "learn/synthetic_motions.h"

namespace kinevo::learn {
namespace {

const std::vector<std::string> kLabels = {"walk", "kick"};

WindowLabel Window(double start, double end, double p_walk) {
  return {start, end, {p_walk, 1.0 - p_walk}};
}

TEST(SegmentOptions, RefusesNonPositiveSizes) {
  SegmentOptions o;
  o.window = 0.0;
  EXPECT_EQ(o.Validate().message(), "segments: window must be > 0 seconds");
  o = {};
  o.hop = -1.0;
  EXPECT_EQ(o.Validate().message(), "segments: hop must be > 0 seconds");
  o = {};
  o.min_segment = NAN;
  EXPECT_EQ(o.Validate().message(), "segments: min_segment must be >= 0 seconds");
}

TEST(MergeWindows, RefusesNoWindowsAndWrongLabelCounts) {
  EXPECT_EQ(MergeWindows({}, 1.0, kLabels, {}).message(), "segments: no classified window");
  EXPECT_EQ(MergeWindows({{0.0, 1.0, {1.0}}}, 1.0, kLabels, {}).message(),
            "segments: a window has 1 probabilities for 2 labels");
  EXPECT_EQ(MergeWindows({Window(0, 1, 1)}, 0.0, kLabels, {}).message(),
            "segments: the motion lasts no time");
}

TEST(MergeWindows, OneLabelThroughoutIsOneSegment) {
  SegmentOptions o;
  o.window = 1.0;
  o.hop = 0.5;
  auto s =
      MergeWindows({Window(0, 1, 0.8), Window(0.5, 1.5, 0.6), Window(1, 2, 0.7)}, 2.0, kLabels, o);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(s->size(), 1u);
  EXPECT_EQ((*s)[0].name, "walk");
  EXPECT_DOUBLE_EQ((*s)[0].start, 0.0);
  EXPECT_DOUBLE_EQ((*s)[0].end, 2.0);
  // Slots 0.25: window 0; 0.75: windows 0, 1; 1.25: 1, 2; 1.75: 2.
  EXPECT_NEAR((*s)[0].probability, (0.8 + 0.7 + 0.65 + 0.7) / 4.0, 1e-12);
}

TEST(MergeWindows, AChangeSplitsAtTheSlotsThatFavourEachLabel) {
  SegmentOptions o;
  o.window = 1.0;
  o.hop = 0.5;
  o.min_segment = 0.0;
  // Walk for two windows, kick for the last two.
  auto s = MergeWindows(
      {Window(0, 1, 0.9), Window(0.5, 1.5, 0.8), Window(1, 2, 0.1), Window(1.5, 2.5, 0.2)}, 2.5,
      kLabels, o);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(s->size(), 2u);
  EXPECT_EQ((*s)[0].name, "walk");
  EXPECT_EQ((*s)[1].name, "kick");
  // Slot 1.0-1.5 sees windows 1 (0.8 walk) and 2 (0.1): kick 0.55 > walk 0.45.
  EXPECT_DOUBLE_EQ((*s)[0].end, 1.0);
  EXPECT_DOUBLE_EQ((*s)[1].start, 1.0);
  EXPECT_DOUBLE_EQ((*s)[1].end, 2.5);
}

TEST(MergeWindows, ABlipShorterThanTheMinimumJoinsTheLikelierNeighbour) {
  SegmentOptions o;
  o.window = 0.5;
  o.hop = 0.5;
  o.min_segment = 0.6;
  auto s = MergeWindows({Window(0, 0.5, 0.9), Window(0.5, 1.0, 0.4), Window(1.0, 1.5, 0.9)}, 1.5,
                        kLabels, o);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(s->size(), 1u);
  EXPECT_EQ((*s)[0].name, "walk");
  o.min_segment = 0.0;
  s = MergeWindows({Window(0, 0.5, 0.9), Window(0.5, 1.0, 0.4), Window(1.0, 1.5, 0.9)}, 1.5,
                   kLabels, o);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->size(), 3u);
}

TEST(FormatSegments, OneLinePerRange) {
  std::vector<LabelSegment> s = {{0.0, 3.2, 0, "walk", 0.91}, {3.2, 4.1, 1, "kick", 0.775}};
  EXPECT_EQ(FormatSegments(s),
            "0.00\xE2\x80\x93"
            "3.20 s walk (0.91)\n3.20\xE2\x80\x93"
            "4.10 s kick (0.78)\n");
}

// A motion made of known pieces: three walk cycles (one clip repeated; a
// cycle ends where it starts, so the joins are smooth) then three runs (two
// cycles each, likewise). Both are cyclic, so every window sees a whole
// cycle at some phase, as in training; one-off actions (a kick, a jump)
// repeated back to back make windows that hold the end of one and the start
// of the next, which synthetic training never shows.
// The classifier (trained on other synthetic motions) must find one walk
// range and one run range, split within one window of the true change.
// Training takes most of this test's time (about 0.3 s).
TEST(SegmentMotion, FindsTheRangesOfAMotionMadeOfKnownPieces) {
  testing::SyntheticMotions train_source(101);
  const std::vector<LabelledMotion> train = train_source.Set(20);
  ClassifierConfig config;
  config.sections = testing::WalkerSections();
  config.section_hidden_units = 6;
  config.motion_hidden_units = 6;
  auto classifier = MotionClassifier::Create(config);
  ASSERT_TRUE(classifier.ok());
  ClassifierTrainingOptions training;
  training.network.max_epochs = 30;
  training.network.validation_fraction = 0.2;
  training.seed = 3;
  ASSERT_TRUE(classifier->Train(train, training).ok());

  testing::SyntheticMotions pieces(77);
  const core::BakedClip walk = pieces.Make("walk");
  // A run as long as the walk, so one window holds a clip's worth of either.
  core::BakedClip run_clip = pieces.Make("run");
  while (std::abs(run_clip.frame_count() - walk.frame_count()) > 4) run_clip = pieces.Make("run");
  ASSERT_EQ(walk.frame_rate(), run_clip.frame_rate());
  std::vector<float> values;
  const int c = walk.channel_count();
  auto append = [&](const core::BakedClip& clip, int repeats) {
    for (int r = 0; r < repeats; ++r) {
      // Drop each piece's last frame: the next piece's first frame replaces it.
      values.insert(values.end(), clip.values().begin(), clip.values().end() - c);
    }
  };
  append(walk, 3);
  append(run_clip, 3);
  auto joined = walk.WithValues(values);
  ASSERT_TRUE(joined.ok());
  const double rate = walk.frame_rate();
  const double change = 3.0 * (walk.frame_count() - 1) / rate;  // seconds
  const double window = (walk.frame_count() - 1) / rate;

  SegmentOptions options;
  options.window = window;
  options.hop = 0.1;
  auto result = SegmentMotion(*classifier, *joined, options);
  ASSERT_TRUE(result.ok()) << result.message();
  ASSERT_EQ(result->segments.size(), 2u) << FormatSegments(result->segments);
  EXPECT_EQ(result->segments[0].name, "walk");
  EXPECT_EQ(result->segments[1].name, "run");
  EXPECT_NEAR(result->segments[0].end, change, window) << FormatSegments(result->segments);
  EXPECT_DOUBLE_EQ(result->segments[0].start, 0.0);
  EXPECT_NEAR(result->segments[1].end, (joined->frame_count() - 1) / rate, 1e-9);
  EXPECT_GT(result->segments[0].probability, 0.5);
  EXPECT_GT(result->segments[1].probability, 0.5);
}

TEST(SegmentMotion, RefusesAnUntrainedClassifier) {
  ClassifierConfig config;
  config.sections = testing::WalkerSections();
  auto classifier = MotionClassifier::Create(config);
  ASSERT_TRUE(classifier.ok());
  testing::SyntheticMotions source(5);
  auto r = SegmentMotion(*classifier, source.Make("walk"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "segments: the classifier is not trained");
}

}  // namespace
}  // namespace kinevo::learn
