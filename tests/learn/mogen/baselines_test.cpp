#include "learn/mogen/baselines.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "learn/mogen/synthetic_gait.h"  // tests/learn/mogen

namespace kinevo::learn::mogen {
namespace {

using testing::GaitFrame;
using testing::GaitValue;

void Feed(Completer& c, const std::vector<std::vector<float>>& frames) {
  for (const auto& f : frames) {
    c.Observe(f, std::vector<uint8_t>(f.size(), 1));
    c.Step();
  }
}

TEST(HoldCompleter, HoldsTheLastValueAndTheUserWins) {
  HoldCompleter c(2);
  Feed(c, {{1.0f, 2.0f}, {3.0f, 4.0f}});
  c.Observe(std::vector<float>{9.0f, 0.0f}, std::vector<uint8_t>{1, 0});
  const std::span<const float> f = c.Step();
  EXPECT_EQ(f[0], 9.0f);
  EXPECT_EQ(f[1], 4.0f);
  EXPECT_EQ(c.Predict(3), (std::vector<float>{9, 4, 9, 4, 9, 4}));
  EXPECT_EQ(c.step_count(), 3);
}

TEST(LinearCompleter, ContinuesTheLastVelocity) {
  LinearCompleter c(1);
  Feed(c, {{1.0f}, {3.0f}});
  EXPECT_EQ(c.Step()[0], 5.0f);  // autopilot
  EXPECT_EQ(c.Predict(2), (std::vector<float>{7.0f, 9.0f}));
}

TEST(Completers, EmptyHistoryPredictsNothing) {
  HoldCompleter hold(3);
  NearestCompleter nearest(3);
  EXPECT_TRUE(hold.Predict(5).empty());
  EXPECT_TRUE(nearest.Predict(5).empty());
  // The first step without input has nothing to continue: zeros.
  EXPECT_EQ(nearest.Step()[1], 0.0f);
}

// Matching the driven channel's last window against the history finds the
// same phase one period back; the undriven channels continue from there.
TEST(NearestCompleter, ContinuesThePeriodFromTheDrivenChannels) {
  const int n = 4;
  const double period = 24.0;
  NearestCompleter c(n);
  for (int t = 0; t < 120; ++t) {
    c.Observe(GaitFrame(n, t, period), std::vector<uint8_t>(n, 1));
    c.Step();
  }
  const std::vector<uint8_t> driven{1, 0, 0, 0};
  for (int t = 120; t < 170; ++t) {
    c.Observe(GaitFrame(n, t, period), driven);
    const std::span<const float> f = c.Step();
    EXPECT_EQ(f[0], GaitValue(0, t, period));
    for (int ch = 1; ch < n; ++ch) EXPECT_NEAR(f[ch], GaitValue(ch, t, period), 1e-3) << t;
  }
  // Autopilot: all channels imagined, still the gait.
  const std::vector<float> p = c.Predict(24);
  for (int k = 0; k < 24; ++k) {
    for (int ch = 0; ch < n; ++ch) {
      EXPECT_NEAR(p[static_cast<size_t>(k * n + ch)], GaitValue(ch, 170 + k, period), 1e-3);
    }
  }
}

TEST(NearestCompleter, IsDeterministic) {
  NearestCompleter a(3), b(3);
  for (int t = 0; t < 80; ++t) {
    const std::vector<float> f = GaitFrame(3, t, 17.0);
    const std::vector<uint8_t> driven{1, static_cast<uint8_t>(t < 50), 0};
    a.Observe(f, driven);
    b.Observe(f, driven);
    const std::span<const float> fa = a.Step();
    const std::span<const float> fb = b.Step();
    for (int c = 0; c < 3; ++c) ASSERT_EQ(fa[c], fb[c]);
  }
}

}  // namespace
}  // namespace kinevo::learn::mogen
