#include "ui/pad/draw_ahead_pad.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <glm/geometric.hpp>

#include "learn/mogen/evaluation.h"
#include "learn/mogen/generator.h"
#include "learn/mogen/pose_channels.h"

namespace kinevo::ui {
namespace {

constexpr const char* kCompleters[] = {"mogen", "nearest", "linear", "hold"};

// The pad's DIM channels. Tolerances (the generator's bend hysteresis and
// merge distance): 0.004 canvas units is about 2 px on a 500 px canvas, a
// hand's tremor; the pen channel only ever jumps between 0 and 1.
learn::mogen::PoseChannels PadChannels() {
  learn::mogen::PoseChannels layout;
  layout.channels = {{"pen.x", 0.004f}, {"pen.y", 0.004f}, {"pen.down", 0.25f}};
  layout.velocity.assign(layout.channels.size(), 0);
  layout.rotation.assign(layout.channels.size(), 0);
  return layout;
}

std::unique_ptr<learn::mogen::Completer> MakePadCompleter(std::string_view name) {
  // "mogen" is the generator with docs/MOGEN.md's defaults (copy rule).
  const std::string full = name == "mogen" ? "mogen-copy" : std::string(name);
  return learn::mogen::MakeCompleter(full, PadChannels());
}

// A frame longer than this is a stall (a dialog, a breakpoint), not seconds
// of drawing to replay.
constexpr double kMaxTick = 0.25;

// A lifted pen that moved less than this (canvas units, half a pixel on a
// 500 px canvas) since the last step is resting, not moving to the next
// stroke: the step is idle, like any pause.
constexpr float kStill = 0.001f;

}  // namespace

std::span<const char* const> DrawAheadPad::CompleterNames() {
  return kCompleters;
}

DrawAheadPad::DrawAheadPad(const PadSettings& settings) : settings_(settings) {
  assert(settings.step >= 1.0 / 240.0 - 1e-12 && settings.step <= 0.1 + 1e-12);
  assert(settings.fade_seconds > 0.0);
  assert(settings.predict_seconds >= 0.0 && settings.predict_seconds <= 4.0);
  assert(settings.lift_seconds >= 0.0);
  assert(settings.max_log_steps >= 1);
  completer_ = MakePadCompleter("mogen");
  completer_name_ = "mogen";
  next_step_time_ = settings_.step;
}

void DrawAheadPad::Tick(double dt, const PenSample& pen) {
  dt = std::clamp(dt, 0.0, kMaxTick);
  const double start = clock_;
  clock_ += dt;
  bool stepped = false;
  // Steps at fixed times on the pad's clock; the pen between two ticks is
  // where a straight line between the two samples puts it (both over the
  // canvas), so the strokes do not depend on the display rate.
  while (next_step_time_ <= clock_ + 1e-9) {
    PenSample at = pen;
    if (previous_.over && pen.over && dt > 0.0) {
      const float u = static_cast<float>((next_step_time_ - start) / dt);
      at.pos = previous_.pos + (pen.pos - previous_.pos) * std::clamp(u, 0.0f, 1.0f);
    }
    RunStep(next_step_time_, at);
    next_step_time_ = settings_.step * static_cast<double>(++steps_ + 1);
    stepped = true;
  }
  previous_ = pen;
  // A lift keeps the draw-ahead made at the last pen-down step (aged by
  // the lift's steps): a short lift between two strokes does not make it
  // jump to wherever the lifted pen channel would take it.
  if (stepped && !keep_prediction_) Predict();
  Fade();
}

void DrawAheadPad::RunStep(double time, const PenSample& pen) {
  const glm::vec2 p = glm::clamp(pen.pos, glm::vec2(0.0f), glm::vec2(1.0f));
  PadStepKind kind = PadStepKind::kIdle;
  if (pen.down) {
    kind = PadStepKind::kUser;
  } else if (autopilot_ && learned_steps_ > 0) {
    kind = PadStepKind::kAutopilot;
  }
  // Just lifted: moving, the step is learned; at rest, a pause. Either way
  // the draw-ahead of the last pen-down step stays, aged by a step.
  const bool lifted = kind == PadStepKind::kIdle && pen.over &&
                      time - last_down_ <= settings_.lift_seconds + 1e-9 && learned_steps_ > 0;
  if (lifted && glm::distance(p, last_pos_) > kStill) kind = PadStepKind::kLift;
  last_pos_ = p;
  if (lifted) {
    if (!prediction_.empty()) prediction_.erase(prediction_.begin());
    for (PadPrediction& q : prediction_) q.ahead -= static_cast<float>(settings_.step);
  }
  keep_prediction_ = lifted;
  if (kind != PadStepKind::kAutopilot) {
    autopilot_seconds_ = 0.0;
    autopilot_points_ = 0;
    autopilot_distance_ = 0.0f;
  }
  if (kind != last_kind_) EndStroke();
  last_kind_ = kind;

  switch (kind) {
    case PadStepKind::kIdle:
      break;
    case PadStepKind::kUser:
      last_down_ = time;
      Learn({p.x, p.y, 1.0f});
      Append(false, p, time);
      break;
    case PadStepKind::kLift:
      EndStroke();
      Learn({p.x, p.y, 0.0f});
      break;
    case PadStepKind::kAutopilot: {
      const std::span<const float> out = completer_->Step();
      autopilot_pen_ = glm::clamp(glm::vec2(out[0], out[1]), glm::vec2(0.0f), glm::vec2(1.0f));
      autopilot_down_ = out[2] > 0.5f;
      autopilot_seconds_ += settings_.step;
      if (autopilot_down_) {
        Append(true, autopilot_pen_, time);
        ++autopilot_points_;
        autopilot_distance_ = std::max(autopilot_distance_, DistanceToDrawing(autopilot_pen_));
      } else {
        EndStroke();
      }
      break;
    }
  }
}

void DrawAheadPad::Learn(const std::array<float, kChannels>& frame) {
  static constexpr uint8_t kAll[kChannels] = {1, 1, 1};
  completer_->Observe(frame, kAll);
  completer_->Step();
  ++learned_steps_;
  log_.push_back(frame);
  if (log_.size() > static_cast<size_t>(settings_.max_log_steps)) log_.pop_front();
}

void DrawAheadPad::Append(bool autopilot, glm::vec2 pos, double time) {
  if (!stroke_open_ || strokes_.empty() || strokes_.back().autopilot != autopilot) {
    strokes_.push_back(PadStroke{autopilot, {}});
    stroke_open_ = true;
  }
  strokes_.back().points.push_back(PadPoint{pos, time});
}

void DrawAheadPad::Predict() {
  prediction_.clear();
  if (last_kind_ == PadStepKind::kIdle || completer_->step_count() == 0) return;
  const int n = static_cast<int>(std::lround(settings_.predict_seconds / settings_.step));
  if (n <= 0) return;
  const std::vector<float> frames = completer_->Predict(n);
  prediction_.reserve(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const float* f = frames.data() + static_cast<size_t>(k) * kChannels;
    prediction_.push_back(
        PadPrediction{glm::clamp(glm::vec2(f[0], f[1]), glm::vec2(0.0f), glm::vec2(1.0f)),
                      static_cast<float>((k + 1) * settings_.step), f[2] > 0.5f});
  }
}

void DrawAheadPad::Fade() {
  const double oldest = clock_ - settings_.fade_seconds;
  for (PadStroke& s : strokes_) {
    auto keep = std::find_if(s.points.begin(), s.points.end(),
                             [oldest](const PadPoint& p) { return p.time >= oldest; });
    s.points.erase(s.points.begin(), keep);
  }
  const bool open_survives = stroke_open_ && !strokes_.empty() && !strokes_.back().points.empty();
  std::erase_if(strokes_, [](const PadStroke& s) { return s.points.empty(); });
  stroke_open_ = open_survives;
}

void DrawAheadPad::Clear() {
  strokes_.clear();
  stroke_open_ = false;
  prediction_.clear();
}

void DrawAheadPad::Train() {
  completer_ = MakePadCompleter(completer_name_);
  log_.clear();
  learned_steps_ = 0;
  autopilot_seconds_ = 0.0;
  autopilot_points_ = 0;
  autopilot_distance_ = 0.0f;
  Clear();
}

bool DrawAheadPad::SetCompleter(std::string_view name) {
  if (std::find(std::begin(kCompleters), std::end(kCompleters), name) == std::end(kCompleters)) {
    return false;
  }
  completer_ = MakePadCompleter(name);
  completer_name_ = std::string(name);
  static constexpr uint8_t kAll[kChannels] = {1, 1, 1};
  for (const std::array<float, kChannels>& frame : log_) {
    completer_->Observe(frame, kAll);
    completer_->Step();
  }
  autopilot_seconds_ = 0.0;
  autopilot_points_ = 0;
  autopilot_distance_ = 0.0f;
  Predict();
  return true;
}

size_t DrawAheadPad::PointCount() const {
  size_t n = 0;
  for (const PadStroke& s : strokes_) n += s.points.size();
  return n;
}

int DrawAheadPad::Patterns() const {
  const auto* g = dynamic_cast<const learn::mogen::Generator*>(completer_.get());
  if (g == nullptr) return 0;
  int n = 0;
  for (int i = 0; i < g->channel_count(); ++i) n += g->memory(i).stored_segments();
  return n;
}

float DrawAheadPad::DistanceToDrawing(glm::vec2 p) const {
  float best = 10.0f;
  for (const std::array<float, kChannels>& f : log_) {
    if (f[2] < 0.5f) continue;
    best = std::min(best, glm::distance(p, glm::vec2(f[0], f[1])));
  }
  return best;
}

float DrawAheadPad::PredictionDistance() const {
  float worst = 0.0f;
  for (const PadPrediction& p : prediction_) {
    if (p.down) worst = std::max(worst, DistanceToDrawing(p.pos));
  }
  return worst;
}

}  // namespace kinevo::ui
