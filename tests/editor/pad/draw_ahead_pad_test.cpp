#include "ui/pad/draw_ahead_pad.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/base/random.h"

namespace kinevo::ui {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr glm::vec2 kCentre{0.5f, 0.5f};
constexpr float kRadius = 0.3f;
constexpr double kPeriod = 1.85;  // seconds per circle: 55.5 steps, not a whole number

glm::vec2 Circle(double t) {
  const double a = 2.0 * kPi * t / kPeriod;
  return kCentre +
         kRadius * glm::vec2(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)));
}

// Ticks the pad at `fps` for `seconds`, the pen down at path(clock).
void Draw(DrawAheadPad& pad, double seconds, double fps,
          const std::function<glm::vec2(double)>& path) {
  const int frames = static_cast<int>(std::lround(seconds * fps));
  for (int i = 0; i < frames; ++i) {
    const double t = pad.clock() + 1.0 / fps;
    pad.Tick(1.0 / fps, PenSample{true, true, path(t)});
  }
}

void Wait(DrawAheadPad& pad, double seconds, double fps) {
  const int frames = static_cast<int>(std::lround(seconds * fps));
  for (int i = 0; i < frames; ++i) pad.Tick(1.0 / fps, PenSample{});
}

// A hand's circle: the radius wobbles by 4 % and every frame jitters.
glm::vec2 HandCircle(double t, core::Rng& rng) {
  const float wobble = 1.0f + 0.04f * static_cast<float>(std::sin(2.0 * kPi * t / 5.3));
  const glm::vec2 jitter(static_cast<float>(rng.Normal() * 0.002),
                         static_cast<float>(rng.Normal() * 0.002));
  return kCentre + (Circle(t) - kCentre) * wobble + jitter;
}

// A figure-eight (a Lissajous 1:2) with the same hand: it crosses itself,
// so where the pen is does not say where it goes; the recent curve does.
glm::vec2 HandEight(double t, core::Rng& rng) {
  const double a = 2.0 * kPi * t / kPeriod;
  const glm::vec2 jitter(static_cast<float>(rng.Normal() * 0.002),
                         static_cast<float>(rng.Normal() * 0.002));
  return kCentre +
         glm::vec2(0.3f * static_cast<float>(std::sin(a)),
                   0.15f * static_cast<float>(std::sin(2.0 * a))) +
         jitter;
}

// ---- the fixed step ----------------------------------------------------------

TEST(DrawAheadPad, StepsAtTheFixedRateWhateverTheFrameRate) {
  std::vector<std::vector<PadPoint>> strokes;
  for (double fps : {24.0, 60.0, 144.0}) {
    DrawAheadPad pad;
    Draw(pad, 2.0, fps, Circle);
    EXPECT_EQ(pad.step_count(), 60) << fps << " fps";
    ASSERT_EQ(pad.strokes().size(), 1u) << fps << " fps";
    EXPECT_EQ(pad.strokes()[0].points.size(), 60u) << fps << " fps";
    EXPECT_NEAR(pad.learned_seconds(), 2.0, 1e-9) << fps << " fps";
    strokes.push_back(pad.strokes()[0].points);
  }
  // The pen between frames is interpolated along the chord: at 24 fps the
  // chord of the circle is at most 0.0007 from the arc. The first step
  // comes before the first 24 fps frame, which has no earlier sample to
  // interpolate from: it takes that frame's pen.
  for (size_t i = 1; i < strokes[0].size(); ++i) {
    EXPECT_NEAR(strokes[0][i].time, strokes[2][i].time, 1e-9);
    EXPECT_LT(glm::distance(strokes[0][i].pos, strokes[2][i].pos), 0.002f) << "point " << i;
    EXPECT_LT(glm::distance(strokes[1][i].pos, Circle(strokes[1][i].time)), 0.002f)
        << "point " << i;
  }
}

TEST(DrawAheadPad, AStalledFrameRunsAQuarterSecondAtMost) {
  DrawAheadPad pad;
  pad.Tick(10.0, PenSample{true, true, {0.5f, 0.5f}});
  EXPECT_EQ(pad.step_count(), 7);  // 0.25 s / (1/30 s)
  EXPECT_NEAR(pad.clock(), 0.25, 1e-12);
}

// ---- fading ------------------------------------------------------------------

TEST(DrawAheadPad, StrokesFadeAndAreDroppedAfterTheFadeTime) {
  DrawAheadPad pad;  // fade_seconds 4
  Draw(pad, 1.0, 60.0, Circle);
  ASSERT_EQ(pad.PointCount(), 30u);
  Wait(pad, 3.5, 60.0);              // clock 4.5: the points drawn before 0.5 s are gone
  EXPECT_EQ(pad.PointCount(), 16u);  // drawn at 15/30 ... 30/30 s
  for (const PadPoint& p : pad.strokes()[0].points) EXPECT_GE(p.time, 0.5 - 1e-9);
  Wait(pad, 0.55, 60.0);  // clock 5.05: all drawn by 1.0 s are older than 4 s
  EXPECT_TRUE(pad.strokes().empty());
  EXPECT_EQ(pad.PointCount(), 0u);
}

TEST(DrawAheadPad, MemoryStaysBoundedOverTenMinutesOfDrawing) {
  PadSettings settings;
  settings.max_log_steps = 600;
  DrawAheadPad pad(settings);
  size_t most = 0;
  for (int minute = 0; minute < 10; ++minute) {
    Draw(pad, 60.0, 30.0, Circle);
    most = std::max(most, pad.PointCount());
  }
  EXPECT_LE(most, 121u);  // fade_seconds / step + the point drawn at the edge
  EXPECT_EQ(pad.log_frames(), 600u);
  EXPECT_NEAR(pad.learned_seconds(), 600.0, 1e-6);
  EXPECT_LE(pad.Patterns(), 3 * 128);  // the generator's per-channel limit
}

// ---- what is learned and when --------------------------------------------------

TEST(DrawAheadPad, IdleTimeIsNotLearnedAndLiftsAreForHalfASecond) {
  DrawAheadPad pad;
  Draw(pad, 1.0, 30.0, Circle);
  EXPECT_EQ(pad.log_frames(), 30u);
  // The pen up but over the canvas and moving: 0.5 s of lift steps (15),
  // then idle. During the lift the draw-ahead of the last pen-down step
  // stays, one step shorter each step.
  const std::vector<PadPrediction> drawn = pad.prediction();
  ASSERT_EQ(drawn.size(), 30u);
  auto lifted = [](int i) { return PenSample{true, false, {0.2f + 0.01f * i, 0.2f}}; };
  for (int i = 0; i < 3; ++i) pad.Tick(1.0 / 30.0, lifted(i));
  EXPECT_EQ(pad.last_step(), PadStepKind::kLift);
  ASSERT_EQ(pad.prediction().size(), 27u);
  EXPECT_EQ(pad.prediction()[0].pos, drawn[3].pos);
  EXPECT_NEAR(pad.prediction()[0].ahead, 1.0 / 30.0, 1e-6);
  for (int i = 3; i < 60; ++i) pad.Tick(1.0 / 30.0, lifted(i));
  EXPECT_EQ(pad.log_frames(), 45u);
  EXPECT_EQ(pad.last_step(), PadStepKind::kIdle);
  EXPECT_TRUE(pad.prediction().empty());
  // Away from the canvas: nothing is learned either.
  Wait(pad, 2.0, 30.0);
  EXPECT_EQ(pad.log_frames(), 45u);
  EXPECT_NEAR(pad.learned_seconds(), 1.5, 1e-9);
  EXPECT_EQ(pad.step_count(), 150);
}

TEST(DrawAheadPad, ALiftedPenAtRestIsAPause) {
  DrawAheadPad pad;
  Draw(pad, 1.0, 30.0, Circle);
  const glm::vec2 rest = pad.strokes().back().points.back().pos;
  for (int i = 0; i < 10; ++i) pad.Tick(1.0 / 30.0, PenSample{true, false, rest});
  EXPECT_EQ(pad.last_step(), PadStepKind::kIdle);
  EXPECT_EQ(pad.log_frames(), 30u);
  // The draw-ahead stays through the lift window (0.5 s), then goes.
  EXPECT_EQ(pad.prediction().size(), 20u);
  for (int i = 0; i < 10; ++i) pad.Tick(1.0 / 30.0, PenSample{true, false, rest});
  EXPECT_TRUE(pad.prediction().empty());
}

TEST(DrawAheadPad, AutopilotNeedsSomethingLearned) {
  DrawAheadPad pad;
  pad.set_autopilot(true);
  Wait(pad, 1.0, 30.0);
  EXPECT_EQ(pad.last_step(), PadStepKind::kIdle);
  EXPECT_TRUE(pad.strokes().empty());
}

TEST(DrawAheadPad, ThePenAlwaysWinsOverTheAutopilot) {
  DrawAheadPad pad;
  Draw(pad, 2 * kPeriod, 30.0, Circle);
  pad.set_autopilot(true);
  Wait(pad, 1.0, 30.0);
  ASSERT_EQ(pad.last_step(), PadStepKind::kAutopilot);
  ASSERT_TRUE(pad.strokes().back().autopilot);
  const glm::vec2 pen(0.9f, 0.1f);
  pad.Tick(1.0 / 30.0, PenSample{true, true, pen});
  EXPECT_EQ(pad.last_step(), PadStepKind::kUser);
  EXPECT_FALSE(pad.strokes().back().autopilot);
  EXPECT_EQ(pad.strokes().back().points.back().pos, pen);
  EXPECT_EQ(pad.autopilot_seconds(), 0.0);
  EXPECT_EQ(pad.autopilot_points(), 0);
  // Lifted again, the autopilot takes over at the next step.
  pad.Tick(1.0 / 30.0, PenSample{true, false, pen});
  EXPECT_EQ(pad.last_step(), PadStepKind::kAutopilot);
}

TEST(DrawAheadPad, ClearKeepsWhatWasLearnedTrainForgetsIt) {
  DrawAheadPad pad;
  Draw(pad, 2 * kPeriod, 30.0, Circle);
  const int patterns = pad.Patterns();
  EXPECT_GT(patterns, 0);
  pad.Clear();
  EXPECT_TRUE(pad.strokes().empty());
  EXPECT_TRUE(pad.prediction().empty());
  EXPECT_EQ(pad.Patterns(), patterns);
  EXPECT_NEAR(pad.learned_seconds(), 2 * kPeriod, 1.0 / 30.0);
  pad.Train();
  EXPECT_EQ(pad.Patterns(), 0);
  EXPECT_EQ(pad.learned_seconds(), 0.0);
  EXPECT_EQ(pad.log_frames(), 0u);
  pad.set_autopilot(true);
  Wait(pad, 0.5, 30.0);
  EXPECT_EQ(pad.last_step(), PadStepKind::kIdle);
}

TEST(DrawAheadPad, SwitchingCompletersRelearnsTheSameDrawing) {
  DrawAheadPad switched, direct;
  EXPECT_FALSE(switched.SetCompleter("mogen-velocity"));
  EXPECT_EQ(switched.completer_name(), "mogen");
  ASSERT_TRUE(direct.SetCompleter("nearest"));
  Draw(switched, 3 * kPeriod, 30.0, Circle);
  Draw(direct, 3 * kPeriod, 30.0, Circle);
  ASSERT_TRUE(switched.SetCompleter("nearest"));
  EXPECT_EQ(switched.completer_name(), "nearest");
  EXPECT_EQ(switched.Patterns(), 0);
  ASSERT_EQ(switched.prediction().size(), 30u);
  ASSERT_EQ(direct.prediction().size(), 30u);
  for (size_t i = 0; i < 30; ++i) {
    EXPECT_EQ(switched.prediction()[i].pos, direct.prediction()[i].pos) << i;
    EXPECT_EQ(switched.prediction()[i].down, direct.prediction()[i].down) << i;
  }
}

// ---- the draw-ahead and the autopilot on a hand-drawn circle ---------------------

struct ShapeRun {
  float predict_mean = 0, predict_max = 0;      // |prediction - truth| over the next second
  float autopilot_mean = 0, autopilot_max = 0;  // |autopilot - truth| over 4 s
  float autopilot_radial = 0;                   // circle: the largest ||p - c| - R| over the 4 s
  int autopilot_down = 0;                       // autopilot steps with the pen down (of 120)
  float near = 0;                               // the pad's own autopilot_distance() after the 4 s
};

// The user draws `laps` laps of the shape at 60 fps, lifts the pen (off the
// canvas), and the autopilot draws for 4 s. The truth is the ideal shape
// going on at the same speed.
ShapeRun RunShape(const char* completer, double laps, bool eight) {
  DrawAheadPad pad;
  EXPECT_TRUE(pad.SetCompleter(completer));
  core::Rng rng(7);
  Draw(pad, laps * kPeriod, 60.0,
       [&](double t) { return eight ? HandEight(t, rng) : HandCircle(t, rng); });
  core::Rng none(7);
  auto truth = [&](double t) {
    if (!eight) return Circle(t);
    const double a = 2.0 * kPi * t / kPeriod;
    return kCentre + glm::vec2(0.3f * static_cast<float>(std::sin(a)),
                               0.15f * static_cast<float>(std::sin(2.0 * a)));
  };
  ShapeRun r;
  const double now = pad.clock();
  EXPECT_EQ(pad.prediction().size(), 30u);
  for (const PadPrediction& p : pad.prediction()) {
    const float e = glm::distance(p.pos, truth(now + p.ahead));
    r.predict_mean += e / static_cast<float>(pad.prediction().size());
    r.predict_max = std::max(r.predict_max, e);
  }
  pad.set_autopilot(true);
  constexpr int kSteps = 120;
  for (int i = 0; i < kSteps; ++i) {
    pad.Tick(1.0 / 30.0, PenSample{});
    const glm::vec2 p = pad.autopilot_pen();
    const float e = glm::distance(p, truth(pad.clock()));
    r.autopilot_mean += e / kSteps;
    r.autopilot_max = std::max(r.autopilot_max, e);
    r.autopilot_radial =
        std::max(r.autopilot_radial, std::abs(glm::distance(p, kCentre) - kRadius));
    r.autopilot_down += pad.autopilot_pen_down() ? 1 : 0;
  }
  r.near = pad.autopilot_distance();
  EXPECT_EQ(pad.autopilot_points(), r.autopilot_down);
  EXPECT_NEAR(pad.autopilot_seconds(), 4.0, 1e-6);
  return r;
}

TEST(DrawAheadPad, AfterThreeCirclesThePredictionStaysOnTheCircle) {
  const ShapeRun r = RunShape("mogen", 3, false);
  // Within 0.05 canvas units (a sixth of the radius) over the whole second.
  EXPECT_LT(r.predict_max, 0.05f);
  EXPECT_LT(r.predict_mean, 0.04f);
  // Holding the pen still is off by more than the radius on average.
  EXPECT_GT(RunShape("hold", 3, false).predict_mean, 0.3f);
}

TEST(DrawAheadPad, AutopilotContinuesTheCircleForFourSeconds) {
  const ShapeRun r = RunShape("mogen", 3, false);
  EXPECT_EQ(r.autopilot_down, 120);
  EXPECT_LT(r.autopilot_mean, 0.04f);  // against the circle going on at the user's speed
  EXPECT_LT(r.autopilot_max, 0.06f);
  EXPECT_LT(r.autopilot_radial, 0.03f);  // and on the circle's line
  EXPECT_LT(r.near, 0.03f);              // what the panel publishes for scripts
  const ShapeRun hold = RunShape("hold", 3, false), linear = RunShape("linear", 3, false);
  EXPECT_LT(r.autopilot_mean, hold.autopilot_mean / 4);
  EXPECT_GT(linear.autopilot_radial, 0.3f);  // a straight line off the canvas
}

TEST(DrawAheadPad, AutopilotContinuesAFigureEight) {
  const ShapeRun r = RunShape("mogen", 3, true);
  EXPECT_EQ(r.autopilot_down, 120);
  EXPECT_LT(r.predict_max, 0.05f);
  EXPECT_LT(r.autopilot_mean, 0.05f);
  EXPECT_LT(r.near, 0.03f);
}

// The table of docs/PAD.md: every completer on both shapes after 2, 3 and 5
// laps (printed), and the order it shows asserted.
TEST(DrawAheadPad, CompletersCompared) {
  for (bool eight : {false, true}) {
    for (double laps : {2.0, 3.0, 5.0}) {
      float mogen = 0, hold = 0;
      for (const char* name : DrawAheadPad::CompleterNames()) {
        const ShapeRun r = RunShape(name, laps, eight);
        std::printf("| %s | %.0f | %s | %.3f | %.3f | %.3f | %.3f |\n", eight ? "eight" : "circle",
                    laps, name, r.predict_mean, r.predict_max, r.autopilot_mean, r.autopilot_max);
        if (std::string(name) == "mogen") mogen = r.autopilot_mean;
        if (std::string(name) == "hold") hold = r.autopilot_mean;
      }
      EXPECT_LT(mogen, hold / 4) << (eight ? "eight" : "circle") << " after " << laps << " laps";
    }
  }
}

TEST(DrawAheadPad, Deterministic) {
  auto run = [] {
    DrawAheadPad pad;
    Draw(pad, 2 * kPeriod, 60.0, Circle);
    pad.set_autopilot(true);
    Wait(pad, 2.0, 60.0);
    return pad.strokes().back().points;
  };
  const std::vector<PadPoint> a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].pos, b[i].pos) << i;
}

}  // namespace
}  // namespace kinevo::ui
