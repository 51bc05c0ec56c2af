#include "learn/mogen/segment_memory.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace kinevo::learn::mogen {
namespace {

SegmentMemory Feed(const std::vector<float>& samples, SegmentLimits limits = {}) {
  SegmentMemory m(limits);
  for (const float v : samples) m.Append(v);
  return m;
}

// The paper's Figure 4: a curve that rises through 10, falls back through
// it and rises through it again has g(i, 10) = [3, 7, 9].
TEST(SegmentMemory, PaperExampleInverse) {
  const SegmentMemory m = Feed({4, 6, 8, 10, 12, 14, 12, 10, 8, 10, 12});
  EXPECT_EQ(m.Times(10.0f), (std::vector<double>{3.0, 7.0, 9.0}));
  // Split into the fewest monotonic segments: rising to the peak at 5, falling
  // to the trough at 8 (both closed), rising again (open).
  EXPECT_EQ(m.stored_segments(), 2);
  EXPECT_EQ(m.open_start(), 8);
  EXPECT_EQ(m.open_direction(), 1);
  // By direction: the rising crossings only, the falling one only.
  EXPECT_EQ(m.Times(10.0f, 1), (std::vector<double>{3.0, 9.0}));
  EXPECT_EQ(m.Times(10.0f, -1), (std::vector<double>{7.0}));
}

TEST(SegmentMemory, InverseInterpolatesBetweenSteps) {
  const SegmentMemory m = Feed({0, 2, 4, 2, 0});
  EXPECT_EQ(m.Times(3.0f), (std::vector<double>{1.5, 2.5}));
  EXPECT_TRUE(m.Times(5.0f).empty());
  EXPECT_FLOAT_EQ(*m.ValueAt(1.25), 2.5f);
  EXPECT_FALSE(m.ValueAt(4.5).has_value());  // after the last sample
  EXPECT_FALSE(m.ValueAt(-1.0).has_value());
}

TEST(SegmentMemory, BendsWithinTheToleranceAreNotBends) {
  SegmentLimits limits;
  limits.tolerance = 0.5f;
  // Rises with a 0.2 dip: still one rising segment; then a real fall.
  const SegmentMemory m = Feed({0, 1, 2, 1.8f, 3, 4, 2, 0}, limits);
  EXPECT_EQ(m.stored_segments(), 1);
  EXPECT_EQ(m.segments()[0].values.size(), 6u);  // steps 0..5, the peak at 5
  EXPECT_EQ(m.open_start(), 5);
}

TEST(SegmentMemory, RepeatedCyclesMergeIntoFewPatterns) {
  SegmentLimits limits;
  limits.tolerance = 1e-3f;
  SegmentMemory m(limits);
  // A triangle wave of period 10: each cycle is the same rise and fall.
  for (int t = 0; t < 1000; ++t) {
    const int p = t % 10;
    m.Append(static_cast<float>(p < 5 ? p : 10 - p));
  }
  EXPECT_EQ(m.stored_segments(), 2);
  int64_t hits = 0;
  for (const auto& s : m.segments()) hits += s.hits;
  EXPECT_EQ(hits, 199);  // 199 closed segments, all but the first two merges
  // Only the newest occurrences are remembered, and their values still read.
  EXPECT_LE(m.occurrences().size(), 2u * static_cast<size_t>(limits.max_occurrences));
  EXPECT_FLOAT_EQ(*m.ValueAt(993.0), 3.0f);
  EXPECT_FALSE(m.ValueAt(5.0).has_value());  // forgotten
}

TEST(SegmentMemory, LongStillStretchesAreCut) {
  SegmentLimits limits;
  limits.max_length = 8;
  const SegmentMemory m = Feed(std::vector<float>(40, 1.0f), limits);
  // 40 samples: four closed flat segments of 8 steps (merged into one).
  EXPECT_EQ(m.stored_segments(), 1);
  EXPECT_EQ(m.occurrences().size(), 4u);
  EXPECT_TRUE(m.Times(1.0f).empty());  // flat segments carry no phase
}

TEST(SegmentMemory, LeastHitSegmentsAreDroppedAtTheLimit) {
  SegmentLimits limits;
  limits.max_segments = 4;
  limits.tolerance = 1e-4f;
  SegmentMemory m(limits);
  // Every cycle a different amplitude: nothing merges.
  for (int cycle = 0; cycle < 20; ++cycle) {
    const float a = 1.0f + 0.1f * static_cast<float>(cycle);
    for (int p = 0; p < 6; ++p) m.Append(a * static_cast<float>(p < 3 ? p : 6 - p));
  }
  EXPECT_EQ(m.stored_segments(), 4);
  EXPECT_LE(m.occurrences().size(), 4u);
}

TEST(SegmentMemory, StaysBoundedOverAnHourAt60Hz) {
  SegmentLimits limits;  // the defaults
  limits.tolerance = 1e-3f;
  SegmentMemory m(limits);
  // Three incommensurate sines and a little deterministic noise: an hour at
  // 60 Hz that never repeats exactly.
  const int steps = 60 * 60 * 60;
  uint32_t noise = 1;
  size_t at_half = 0;
  for (int t = 0; t < steps; ++t) {
    noise = noise * 1664525u + 1013904223u;
    const double x = t / 60.0;
    const float v = static_cast<float>(std::sin(2.1 * x) + 0.5 * std::sin(5.3 * x + 1.0) +
                                       0.25 * std::sin(13.7 * x) +
                                       1e-3 * (static_cast<double>(noise >> 8) / (1 << 24)));
    m.Append(v);
    if (t == steps / 2) at_half = m.MemoryBytes();
  }
  // The bound stated in segment_memory.h: max_segments * (max_length + 1)
  // samples plus max_segments * max_occurrences occurrences, plus slots.
  const size_t bound =
      static_cast<size_t>(limits.max_segments) *
          ((limits.max_length + 1) * sizeof(float) +
           limits.max_occurrences * (sizeof(int64_t) + 16) + sizeof(SegmentMemory::Segment)) *
          2 +
      4096;
  EXPECT_LE(m.MemoryBytes(), bound);
  EXPECT_LE(m.stored_segments(), limits.max_segments);
  EXPECT_LE(m.MemoryBytes(), at_half * 3 / 2 + 4096);  // no growth in the second half
}

}  // namespace
}  // namespace kinevo::learn::mogen
