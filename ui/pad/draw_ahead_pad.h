// The draw-ahead pad, headless (kinevo_editor): the drawing application of
// Li's paper (papers/000, §1: "draw ahead of the user in a different color
// (old lines fade away). After some training the drawing application will be
// able to draw as the user does"), on the MoGen completers of learn/mogen.
// The pad panel (ui/panels/pad_panel.*) only draws what this class holds and
// hands it the pen; docs/PAD.md says how it reads and what it measures.
//
// DIM channels: the pen's x and y in canvas units ([0, 1] across the
// canvas, y down) and whether the pen is down (0 / 1), sampled at a fixed
// step ΔT (PadSettings::step) on the pad's own clock, whatever the display
// rate: Tick(dt, pen) advances the clock by dt and runs every step that falls
// in it, with the pen's position interpolated between the previous tick's
// and this one's.
//
// Each step is one of:
//   user       the pen is down: every channel is driven (the completer
//              observes the user's values) and the point joins the user's
//              stroke;
//   lift       the pen went up less than lift_seconds ago, is still over
//              the canvas and moves: driven too, with the pen channel 0, so
//              the completer learns how the user moves between strokes (a
//              lifted pen at rest is a pause: idle);
//   autopilot  autopilot is on, the pen is not down and something was
//              learned: nothing is driven; the completer draws on its own
//              (the paper's imagery loop) and its points with the pen
//              channel above 0.5 join an autopilot stroke;
//   idle       otherwise: the completer does not step (a pause is not a
//              pattern to learn), the clock still runs so strokes fade.
// After the last step of a tick the prediction of the next predict_seconds
// (Completer::Predict) is recomputed, once per tick, never per step; lift
// steps keep the prediction of the last pen-down step, shortened by one
// step each, so the draw-ahead stays put through a short lift. The
// user's pen always wins: putting it down during autopilot takes over at
// once.
//
// Strokes fade: a point is dropped fade_seconds after it was drawn, so the
// pad holds at most fade_seconds / step points of strokes, whatever the
// session's length. The training log (the user's and lift frames since the
// last Train(), at most max_log_steps, oldest dropped) lets another completer
// relearn the same drawing when SetCompleter switches. Nothing here is
// project data: the pad has no undo (docs/PAD.md).
//
// Deterministic: the same ticks give the same strokes, predictions and
// numbers. Not thread-safe; the UI thread owns it.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include "learn/mogen/completer.h"

namespace kinevo::ui {

// The pen as the panel sees it at the end of a frame.
struct PenSample {
  bool over = false;    // the pointer is over the canvas
  bool down = false;    // the button or pen is pressed (and the press began on the canvas)
  glm::vec2 pos{0.0f};  // canvas units: (0, 0) top left, (1, 1) bottom right
};

struct PadSettings {
  double step = 1.0 / 30.0;      // ΔT, seconds, in [1/240, 1/10]
  double fade_seconds = 4.0;     // a stroke's point is dropped this long after it was drawn, > 0
  double predict_seconds = 1.0;  // the draw-ahead's length, in [0, 4]
  double lift_seconds = 0.5;     // pen-up steps still observed after a lift, >= 0
  int max_log_steps = 3600;      // training frames kept for SetCompleter, >= 1
};

enum class PadStepKind : uint8_t { kIdle, kUser, kLift, kAutopilot };

struct PadPoint {
  glm::vec2 pos{0.0f};  // canvas units
  double time = 0.0;    // the pad's clock when drawn, seconds
};

struct PadStroke {
  bool autopilot = false;  // drawn by the completer (else by the user)
  std::vector<PadPoint> points;
};

// One predicted step.
struct PadPrediction {
  glm::vec2 pos{0.0f};
  float ahead = 0.0f;  // seconds after the pad's newest step, in (0, predict_seconds]
  bool down = false;   // the predicted pen channel is above 0.5
};

class DrawAheadPad {
 public:
  // The completers the pad offers, in the panel's order: "mogen" (the
  // generator with docs/MOGEN.md's defaults), "nearest", "linear", "hold".
  static std::span<const char* const> CompleterNames();

  // Asserts that the settings are in range; starts with "mogen".
  explicit DrawAheadPad(const PadSettings& settings = {});

  // Advances the clock by dt seconds (>= 0; a frame longer than 0.25 s is
  // taken as 0.25 s, so a stalled window does not replay seconds of
  // autopilot at once) and runs the steps in it.
  void Tick(double dt, const PenSample& pen);

  void set_autopilot(bool on) { autopilot_ = on; }
  bool autopilot() const { return autopilot_; }
  // Drops the strokes and the prediction; what was learned stays.
  void Clear();
  // Forgets what was learned (a new completer, an empty training log) and
  // clears the canvas.
  void Train();
  // Switches the completer and relearns the training log into it; false
  // (nothing changes) for a name CompleterNames() does not hold.
  bool SetCompleter(std::string_view name);
  const std::string& completer_name() const { return completer_name_; }

  // ---- readable state --------------------------------------------------------
  const PadSettings& settings() const { return settings_; }
  double clock() const { return clock_; }        // seconds since construction
  int64_t step_count() const { return steps_; }  // fixed steps run, idle ones included
  PadStepKind last_step() const { return last_kind_; }
  // Strokes, oldest first; each has at least one point.
  const std::vector<PadStroke>& strokes() const { return strokes_; }
  size_t PointCount() const;
  // The next predict_seconds from the newest step (during a lift: what is
  // left of the last pen-down step's); empty while idle or before anything
  // was learned.
  const std::vector<PadPrediction>& prediction() const { return prediction_; }
  // Seconds of the user's drawing learned since the last Train() (user and
  // lift steps), and the frames kept for relearning.
  double learned_seconds() const { return static_cast<double>(learned_steps_) * settings_.step; }
  size_t log_frames() const { return log_.size(); }
  // The generator's stored patterns (monotonic segments over the three
  // channels); 0 for the baselines, which keep frames, not patterns.
  int Patterns() const;
  // The pen as the last Tick saw it (its end of the frame).
  const PenSample& pen() const { return previous_; }
  // The autopilot's pen now (valid while the last step was autopilot).
  glm::vec2 autopilot_pen() const { return autopilot_pen_; }
  bool autopilot_pen_down() const { return autopilot_down_; }
  // Continuous autopilot drawing: seconds since the autopilot last took over,
  // the points it drew since (pen down), and the largest distance (canvas
  // units) of any of them from the nearest point the user drew (training
  // log, pen down); all 0 when the autopilot is not running.
  double autopilot_seconds() const { return autopilot_seconds_; }
  int autopilot_points() const { return autopilot_points_; }
  float autopilot_distance() const { return autopilot_distance_; }
  // The same distance for the current prediction's pen-down points; 0 when
  // there are none.
  float PredictionDistance() const;
  // Distance from p to the nearest pen-down point of the training log;
  // a large value (10) when there is none.
  float DistanceToDrawing(glm::vec2 p) const;

  static constexpr int kChannels = 3;  // x, y, pen

 private:
  void RunStep(double time, const PenSample& pen);
  void Append(bool autopilot, glm::vec2 pos, double time);
  void EndStroke() { stroke_open_ = false; }
  void Learn(const std::array<float, kChannels>& frame);
  void Predict();
  void Fade();

  PadSettings settings_;
  std::unique_ptr<learn::mogen::Completer> completer_;
  std::string completer_name_;
  bool autopilot_ = false;
  double clock_ = 0.0;
  double next_step_time_ = 0.0;  // the clock time of the next step
  int64_t steps_ = 0;
  PenSample previous_;            // the pen at the end of the last tick
  glm::vec2 last_pos_{0.0f};      // the pen at the last step
  bool keep_prediction_ = false;  // the last step was just after a lift
  double last_down_ = -1e9;
  PadStepKind last_kind_ = PadStepKind::kIdle;
  std::vector<PadStroke> strokes_;
  bool stroke_open_ = false;  // the newest stroke is being drawn
  std::vector<PadPrediction> prediction_;
  std::deque<std::array<float, kChannels>> log_;  // training frames (x, y, pen), oldest first
  int64_t learned_steps_ = 0;
  glm::vec2 autopilot_pen_{0.0f};
  bool autopilot_down_ = false;
  double autopilot_seconds_ = 0.0;
  int autopilot_points_ = 0;
  float autopilot_distance_ = 0.0f;
};

}  // namespace kinevo::ui
