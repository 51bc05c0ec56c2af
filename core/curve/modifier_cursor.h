// ModifierCursor: fast sequential sampling of a channel with a modifier stack
// (see modifier.h for what the stack computes). Kept apart from modifier.h so
// the many files that include clip.h do not see it.
#pragma once

#include <span>
#include <vector>

#include "core/curve/curve.h"
#include "core/curve/modifier.h"

namespace kinevo::core {

// Sequential sampling of a modified channel: the same floats as
// EvaluateModified (every expression the recursion's, in the same types),
// without the per-sample set-up work.
// Built once per (curve, stack): muted modifiers dropped, each cycles
// modifier's f(t1) - f(t0) of the channel below computed once, the keys read
// through a CurveCursor, the noise lattice values of the current cell and the
// envelope's current segment remembered, and the value below a time modifier
// reused while it asks at the same time as the call before (a stepped hold). Evaluate allocates
// nothing. Valid while neither the curve nor the stack is edited (it keeps a pointer to the curve
// and copies of the parameters).
class ModifierCursor {
 public:
  ModifierCursor(const Curve& curve, std::span<const Modifier> stack, float frame_rate);
  float Evaluate(float t);
  // The channel at every time of `times` into `out` (same size), equal to
  // Evaluate at each time in turn: the whole batch goes through one level at a
  // time (times down the time modifiers, the keys once, values up the value
  // modifiers), each level a tight loop with no per-sample choice of modifier
  // kind, in blocks of kBatchBlock samples so the scratch stays in L1. Fastest
  // when the times increase (a channel's frames: the key segment and the noise
  // cell then advance incrementally); any order is correct. Allocates only the
  // first time (scratch sized to the stack).
  void Evaluate(std::span<const float> times, std::span<float> out);
  static constexpr int kBatchBlock = 256;

 private:
  enum class Op : unsigned char { kCycles, kStepped, kNoise, kEnvelope, kGenerator };
  struct Level {
    Op op;
    // cycles: before/after modes, t0, t1, period, f(t1) - f(t0) below.
    CycleMode before = CycleMode::kNone, after = CycleMode::kNone;
    double t0 = 0.0, t1 = 0.0, period = 0.0, delta = 0.0;
    // stepped: h, o (seconds). noise: scale, phase, amplitude (floats, as
    // the recursion computes with them), seed.
    double h = 0.0, o = 0.0;
    float scale = 1.0f, phase = 0.0f, amplitude = 0.0f;
    int seed = 0;
    // noise cache: lattice cell and its two values.
    long long cell = 0;
    double a = 0.0, b = 0.0;
    bool cell_valid = false;
    // envelope: index into envelope_, count, reference, current segment.
    int first = 0, count = 0, segment = 0;
    double reference = 0.0;
    // generator: index into coefficients_, count, additive.
    bool additive = true;
    // time modifiers: the time this call asks the level below at, and the
    // last value the level below gave (at memo_time).
    float asked = 0.0f, memo_time = 0.0f, memo_value = 0.0f;
    bool memo_valid = false;
  };
  struct EnvelopeSegment {
    // s(t) = s0 + ds (t - t0) / dt on [t0, t1] (the recursion's arithmetic);
    // s1 held after.
    double t0, t1, s0, ds, dt, s1;
  };

  CurveCursor keys_;
  std::vector<Level> levels_;  // bottom (index 0) to top
  std::vector<EnvelopeSegment> envelope_;
  std::vector<double> coefficients_;
  std::vector<float> level_time_;    // scratch: the time each level is asked at
  std::vector<double> level_cycle_;  // scratch: a cycles level's n (NaN: no offset)
  bool cycle_keys_ = false;          // the curve cycles (Extrapolation::kCycle) over [t0, t1]
  float key_t0_ = 0.0f, key_t1_ = 0.0f;
  double key_period_ = 0.0;
  float last_key_time_ = 0.0f;
  float last_key_value_ = 0.0f;
  bool has_last_ = false;
  // Batch scratch, per level: the (at most kBatchBlock) times a time modifier asks the
  // level below at, a cycles level's cycle numbers, and where the times the
  // level itself is asked at are.
  std::vector<float> batch_time_;
  std::vector<double> batch_cycle_;
  std::vector<const float*> batch_asked_;
  size_t batch_block_ = 0;  // the rows' length

  void EvaluateBlock(const float* times, int count, float* out);
};

}  // namespace kinevo::core
