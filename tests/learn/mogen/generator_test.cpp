#include "learn/mogen/generator.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "learn/mogen/baselines.h"
#include "learn/mogen/synthetic_gait.h"  // tests/learn/mogen

namespace kinevo::learn::mogen {
namespace {

using testing::Channels;
using testing::GaitFrame;
using testing::GaitValue;

void Train(Completer& c, int channels, int steps, double period) {
  const std::vector<uint8_t> all(static_cast<size_t>(channels), 1);
  for (int t = 0; t < steps; ++t) {
    c.Observe(GaitFrame(channels, t, period), all);
    c.Step();
  }
}

TEST(GeneratorSettings, InvalidSettingsNameTheMember) {
  GeneratorSettings s;
  EXPECT_EQ(ValidateSettings(s), "");
  s.maxlen = 80;
  EXPECT_EQ(ValidateSettings(s), "maxlen: expected a number in [0, 64], got 80");
  s = {};
  s.group_ratio = 0.0f;
  EXPECT_EQ(ValidateSettings(s), "group_ratio: expected a number in [0, 1], got 0");
  StepRule rule;
  EXPECT_TRUE(ParseStepRule("velocity", &rule));
  EXPECT_EQ(rule, StepRule::kVelocity);
  EXPECT_FALSE(ParseStepRule("teleport", &rule));
}

// ST1 of a periodic channel peaks where the latest curve occurred before:
// one period back (and every period before that).
TEST(Generator, St1PeaksAtThePeriod) {
  const double period = 20.0;
  Generator g(Channels(1), {});
  Train(g, 1, 200, period);
  const int64_t now = g.step_count() - 1;
  double best_t = -1.0;
  float best = 0.0f;
  for (double t = static_cast<double>(now) - 60.0; t <= static_cast<double>(now - 9); t += 0.25) {
    const float v = g.St1At(0, t);
    if (v > best) {
      best = v;
      best_t = t;
    }
  }
  ASSERT_GT(best, 0.0f);
  const double lag = static_cast<double>(now) - best_t;
  EXPECT_NEAR(std::fmod(lag, period), 0.0, 0.5) << "lag " << lag;
  // Half a period back (the opposite phase) ST1 is far lower.
  EXPECT_LT(g.St1At(0, static_cast<double>(now) - 30.0), 0.2f * best);
}

// Two channels with periods 20 and 30 repeat together only every 60 steps:
// ST2's highest maximum is there, although each ST1 alone peaks more often.
TEST(Generator, St2FindsTheSharedPhase) {
  std::vector<DimChannel> channels = Channels(2);
  Generator g(channels, {});
  const std::vector<uint8_t> all(2, 1);
  for (int t = 0; t < 400; ++t) {
    const std::vector<float> f{GaitValue(0, t, 20.0), GaitValue(1, t, 30.0)};
    g.Observe(f, all);
    g.Step();
  }
  const int64_t now = g.step_count() - 1;
  int64_t best_t = -1;
  float best = 0.0f;
  for (int64_t t = now - 150; t <= now; ++t) {
    if (g.St2At(t) > best) {
      best = g.St2At(t);
      best_t = t;
    }
  }
  ASSERT_GE(best_t, 0);
  EXPECT_EQ((now - best_t) % 60, 0) << "lag " << now - best_t;
  // The groups: both channels in one group at that phase (fewest groups).
  ASSERT_FALSE(g.groups().empty());
  EXPECT_EQ(g.groups()[0].channels, (std::vector<int>{0, 1}));
  EXPECT_NEAR(std::fmod(static_cast<double>(now) - g.groups()[0].time, 60.0), 0.0, 0.5);
}

// Trained on ten cycles with every channel driven, then left alone, the
// generator keeps walking: within 5 % of the gait's amplitude (about 1.9)
// of the true continuation over three cycles, for the paper's copy rule.
TEST(Generator, LearnedGaitContinuesInAutopilot) {
  const int n = 6;
  const double period = 30.0;
  for (StepRule rule : {StepRule::kCopy, StepRule::kVelocity, StepRule::kBlend}) {
    GeneratorSettings s;
    s.rule = rule;
    Generator g(Channels(n), s);
    Train(g, n, 300, period);
    double worst = 0.0, hold_worst = 0.0;
    const std::vector<float> last = GaitFrame(n, 299, period);
    for (int t = 300; t < 390; ++t) {
      const std::span<const float> f = g.Step();  // nothing observed: autopilot
      for (int c = 0; c < n; ++c) {
        worst = std::max(worst, static_cast<double>(std::fabs(f[c] - GaitValue(c, t, period))));
        hold_worst =
            std::max(hold_worst, static_cast<double>(std::fabs(last[c] - GaitValue(c, t, period))));
      }
    }
    EXPECT_LT(worst, 0.05 * 1.9) << StepRuleName(rule);
    EXPECT_GT(hold_worst, 1.0);  // the test can fail: holding would
  }
}

// A gait whose period is not a whole number of steps continues for a cycle
// within 0.1 (5 % of its amplitude). (Longer, the autopilot drifts towards a whole-step period:
// its own interpolated output becomes the best match; docs/MOGEN.md.)
TEST(Generator, FractionalPeriodContinuesForACycle) {
  const int n = 4;
  const double period = 27.5;
  // A longer ST1 window (maxlen 8) locks onto a fractional period better than
  // the default 4.
  GeneratorSettings s;
  s.maxlen = 8;
  Generator g(Channels(n), s);
  Train(g, n, 330, period);
  double worst = 0.0;
  for (int t = 330; t < 358; ++t) {
    const std::span<const float> f = g.Step();
    for (int c = 0; c < n; ++c) {
      worst = std::max(worst, static_cast<double>(std::fabs(f[c] - GaitValue(c, t, period))));
    }
  }
  EXPECT_LT(worst, 0.1);
}

// Supervise: the user drives two channels, the generator completes the
// rest; a driven channel is the user's value bit for bit, whatever the rule.
TEST(Generator, UserOverrideAlwaysWins) {
  const int n = 5;
  for (StepRule rule : {StepRule::kCopy, StepRule::kVelocity, StepRule::kBlend}) {
    GeneratorSettings s;
    s.rule = rule;
    Generator g(Channels(n), s);
    Train(g, n, 200, 25.0);
    std::vector<uint8_t> driven{1, 0, 0, 1, 0};
    for (int t = 200; t < 300; ++t) {
      std::vector<float> user = GaitFrame(n, t, 25.0);
      user[3] = 7.0f + static_cast<float>(t) * 0.01f;  // far from anything learned
      if (t == 250) driven = {0, 1, 1, 0, 1};          // take over others, give back
      g.Observe(user, driven);
      const std::span<const float> f = g.Step();
      for (int c = 0; c < n; ++c) {
        if (driven[static_cast<size_t>(c)] != 0) {
          ASSERT_EQ(f[c], user[static_cast<size_t>(c)]) << "channel " << c << " step " << t;
        }
      }
    }
  }
}

TEST(Generator, SupervisedChannelsFollowTheDrivenPhase) {
  const int n = 6;
  const double period = 30.0;
  Generator g(Channels(n), {});
  Train(g, n, 300, period);
  // Drive channel 0 only, starting a third of a cycle later in phase: the
  // completed channels must follow the driven phase, not their own past.
  const std::vector<uint8_t> driven{1, 0, 0, 0, 0, 0};
  double error = 0.0;
  int count = 0;
  for (int t = 310; t < 400; ++t) {
    g.Observe(GaitFrame(n, t, period), driven);
    const std::span<const float> f = g.Step();
    if (t < 340) continue;  // let it lock on
    for (int c = 1; c < n; ++c) {
      error += std::fabs(f[c] - GaitValue(c, t, period));
      ++count;
    }
  }
  EXPECT_LT(error / count, 0.05);
}

TEST(Generator, PredictCommitsNothingAndIsDeterministic) {
  const int n = 4;
  const double period = 20.0;
  Generator a(Channels(n), {});
  Generator b(Channels(n), {});
  Train(a, n, 150, period);
  Train(b, n, 150, period);
  const std::vector<float> p1 = a.Predict(30);
  const std::vector<float> p2 = a.Predict(30);
  EXPECT_EQ(p1, p2);
  ASSERT_EQ(p1.size(), 30u * n);
  // The next second as imagined: the gait goes on.
  for (int k = 0; k < 30; ++k) {
    for (int c = 0; c < n; ++c) {
      EXPECT_NEAR(p1[static_cast<size_t>(k * n + c)], GaitValue(c, 150 + k, period), 0.05)
          << "frame " << k;
    }
  }
  // Predicting changed nothing: a steps exactly as b, which never predicted,
  // and its first step is the first predicted frame.
  for (int k = 0; k < 30; ++k) {
    const std::span<const float> fa = a.Step();
    const std::span<const float> fb = b.Step();
    for (int c = 0; c < n; ++c) {
      ASSERT_EQ(fa[c], fb[c]);
      if (k == 0) {
        ASSERT_EQ(fa[c], p1[static_cast<size_t>(c)]);
      }
    }
  }
}

// A stance: channel 0 (driven) rests at one of two values, 0 or 1, and the
// undriven channel 1 holds its own value for each (+0.8 or -0.8), with
// ramps between. Driven to rest at 1 again, the generator must put channel
// 1 at -0.8. The driven channel is still, so ST1 has no crossings there:
// the paper's ST3 alone holds whatever it had; the driven-window match
// finds the stance in the history.
float StanceValue(int c, int t) {
  const int phase = t % 60;  // 20 at rest 0, 10 rising, 20 at rest 1, 10 falling
  float x = 0.0f;
  if (phase < 20)
    x = 0.0f;
  else if (phase < 30)
    x = static_cast<float>(phase - 20) / 10.0f;
  else if (phase < 50)
    x = 1.0f;
  else
    x = 1.0f - static_cast<float>(phase - 50) / 10.0f;
  return c == 0 ? x : 0.8f - 1.6f * x;
}

double StanceError(const GeneratorSettings& settings) {
  Generator g(Channels(2), settings);
  const std::vector<uint8_t> all{1, 1};
  for (int t = 0; t < 600; ++t) {
    g.Observe(std::vector<float>{StanceValue(0, t), StanceValue(1, t)}, all);
    g.Step();
  }
  // The user jumps the driven channel to the other stance and keeps it
  // there: from rest at 0 (step 600 is phase 0) straight to rest at 1.
  const std::vector<uint8_t> driven{1, 0};
  double error = 0.0;
  for (int t = 600; t < 620; ++t) {
    g.Observe(std::vector<float>{1.0f, 0.0f}, driven);
    const std::span<const float> f = g.Step();
    if (t >= 610) error += std::fabs(f[1] - (-0.8f)) / 10.0;
  }
  return error;
}

TEST(Generator, DrivenWindowFindsAStanceTheStCurvesMiss) {
  EXPECT_LT(StanceError(GeneratorSettings{}), 0.05);
  // The paper's rules stay where they were (+0.8, the other stance): the
  // test can fail.
  EXPECT_GT(StanceError(PaperSettings()), 1.0);
}

// The replay places: at most `blend`, best first, weights summing to 1;
// none in autopilot or with the paper's rules.
TEST(Generator, ReplayBlendsTheBestWindowMatches) {
  const int n = 4;
  const double period = 20.0;
  Generator g(Channels(n), GeneratorSettings{});
  Generator paper(Channels(n), PaperSettings());
  Train(g, n, 200, period);
  Train(paper, n, 200, period);
  const std::vector<uint8_t> driven{1, 0, 0, 0};
  for (int t = 200; t < 230; ++t) {
    g.Observe(GaitFrame(n, t, period), driven);
    paper.Observe(GaitFrame(n, t, period), driven);
    g.Step();
    paper.Step();
  }
  const std::vector<ReplayTime>& replay = g.replay();
  ASSERT_GE(replay.size(), 2u);
  ASSERT_LE(replay.size(), static_cast<size_t>(GeneratorSettings{}.blend));
  float total = 0.0f;
  for (size_t k = 0; k < replay.size(); ++k) {
    total += replay[k].weight;
    if (k > 0) EXPECT_LE(replay[k - 1].distance, replay[k].distance);
    // Every place is a whole number of periods back (the driven channel's
    // window repeats only there), within the ±1 step refinement's halves.
    const double back = 229.0 - replay[k].time;
    EXPECT_NEAR(std::remainder(back, period), 0.0, 0.51) << "place " << replay[k].time;
  }
  EXPECT_NEAR(total, 1.0f, 1e-5f);
  EXPECT_TRUE(paper.replay().empty());
  g.Step();  // nothing observed: autopilot, ST3 alone
  EXPECT_TRUE(g.replay().empty());
}

// Predict replays the selection: its first frame is the next Step()
// without input, and over the next second it stays as close to the gait as
// the full imagery loop (which re-runs ST on every imagined frame).
TEST(Generator, PredictReplayMatchesTheFullLoopOnAGait) {
  const int n = 4;
  const double period = 20.0;
  Generator g(Channels(n), GeneratorSettings{});
  Train(g, n, 150, period);
  const std::vector<float> fast = g.Predict(30);
  const std::vector<float> full = g.PredictSimulating(30);
  ASSERT_EQ(fast.size(), full.size());
  double fast_error = 0.0, full_error = 0.0;
  for (int k = 0; k < 30; ++k) {
    for (int c = 0; c < n; ++c) {
      const float truth = GaitValue(c, 150 + k, period);
      fast_error = std::max(fast_error, std::fabs(static_cast<double>(fast[k * n + c] - truth)));
      full_error = std::max(full_error, std::fabs(static_cast<double>(full[k * n + c] - truth)));
    }
  }
  EXPECT_LT(fast_error, 0.05);
  EXPECT_LT(full_error, 0.05);
  for (int c = 0; c < n; ++c) EXPECT_EQ(fast[c], full[c]);  // the same first frame
}

TEST(Generator, RelationLearnsWhichChannelsBendTogether) {
  // Channels 0 and 1 share a period; channel 2 has another one.
  Generator g(Channels(3), {});
  const std::vector<uint8_t> all(3, 1);
  for (int t = 0; t < 600; ++t) {
    const std::vector<float> f{GaitValue(0, t, 20.0), GaitValue(0, t + 1, 20.0),
                               GaitValue(0, t, 37.0)};
    g.Observe(f, all);
    g.Step();
  }
  EXPECT_GT(g.Relation(0, 1), 0.8f);
  EXPECT_LT(g.Relation(0, 2), 0.5f);
  EXPECT_FLOAT_EQ(g.Relation(0, 1), g.Relation(1, 0));
}

TEST(Generator, AttentionTotalStaysConstant) {
  Generator g(Channels(3), {});
  Train(g, 3, 200, 20.0);
  for (int c = 0; c < 3; ++c) {
    float total = 0.0f, top = 0.0f;
    double top_t = -1.0;
    for (const AttentionKey& k : g.attention(c)) {
      total += k.value;
      if (k.value > top) {
        top = k.value;
        top_t = k.time;
      }
    }
    EXPECT_NEAR(total, 1.0f, 1e-5f);
    EXPECT_EQ(top_t, g.selected_time(c));
  }
}

// One hour of 60 Hz input: ALL(t), the relation and the scratch stay under
// the bound that the limits give, and do not grow in the second half.
TEST(Generator, MemoryStaysBoundedOverAnHourAt60Hz) {
  const int n = 4;
  GeneratorSettings s;
  s.max_segments = 64;
  Generator g(Channels(n), s);
  const std::vector<uint8_t> all(n, 1);
  const int steps = 60 * 60 * 60;
  size_t at_half = 0;
  std::vector<float> f(n);
  for (int t = 0; t < steps; ++t) {
    const double x = t / 60.0;
    for (int c = 0; c < n; ++c) {
      f[static_cast<size_t>(c)] =
          static_cast<float>(std::sin((1.3 + 0.37 * c) * x) + 0.4 * std::sin((4.1 + c) * x + c));
    }
    // Drive all but one channel so the generator's rules run every step.
    std::vector<uint8_t> driven = all;
    driven[static_cast<size_t>(t / 600 % n)] = 0;
    g.Observe(f, driven);
    g.Step();
    if (t == steps / 2) at_half = g.MemoryBytes();
  }
  // 4 channels x 64 segments x (33 samples + 8 occurrences) plus the ST2 ring
  // (max_span floats) and small buffers: under 1.5 MB.
  EXPECT_LT(g.MemoryBytes(), size_t{1536} * 1024);
  EXPECT_LE(g.MemoryBytes(), at_half + at_half / 4);
}

}  // namespace
}  // namespace kinevo::learn::mogen
