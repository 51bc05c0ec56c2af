// ModifierCursor (see modifier_cursor.h).
//
// Below(t) for a stack M_0..M_k is, unrolled: walk down from M_k, each time
// modifier mapping the time it is asked at (t_i) to the time it asks the
// level below at; evaluate the keys at the bottom; walk back up, each value
// modifier (and cycles' offset) changing the value with its own t_i. The
// arithmetic of each step is the recursive one's, so the results agree.
#include "core/curve/modifier_cursor.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>

namespace kinevo::core {

namespace {

// std::floor, without the library call it is on x86-64's baseline (SSE2 has
// no rounding instruction): exact for every double, through an integer
// conversion where |x| < 2^52 (where every double below is an integer
// anyway, std::floor itself).
inline double Floor(double x) {
  if (!(std::fabs(x) < 4503599627370496.0)) return std::floor(x);
  const double truncated = static_cast<double>(static_cast<int64_t>(x));
  return truncated > x ? truncated - 1.0 : truncated;
}

}  // namespace

ModifierCursor::ModifierCursor(const Curve& curve, std::span<const Modifier> stack,
                               float frame_rate)
    : keys_(curve) {
  if (curve.extrapolation() == Extrapolation::kCycle && curve.KeyCount() >= 2) {
    cycle_keys_ = true;
    key_t0_ = curve.StartTime();
    key_t1_ = curve.EndTime();
    key_period_ = static_cast<double>(key_t1_) - key_t0_;
  }
  levels_.reserve(stack.size());
  for (size_t i = 0; i < stack.size(); ++i) {
    const Modifier& m = stack[i];
    if (m.muted) continue;
    Level level{};
    if (const auto* c = std::get_if<CyclesModifier>(&m.params)) {
      level.op = Op::kCycles;
      level.before = c->before;
      level.after = c->after;
      level.t0 = curve.StartTime();
      level.t1 = curve.EndTime();
      level.period = level.t1 - level.t0;
      if (c->before == CycleMode::kRepeatOffset || c->after == CycleMode::kRepeatOffset) {
        const std::span<const Modifier> below = stack.first(i);
        level.delta =
            static_cast<double>(EvaluateModified(curve, below, frame_rate, curve.EndTime())) -
            EvaluateModified(curve, below, frame_rate, curve.StartTime());
      }
    } else if (const auto* st = std::get_if<SteppedModifier>(&m.params)) {
      level.op = Op::kStepped;
      level.h = st->step / static_cast<double>(frame_rate);
      level.o = st->offset / static_cast<double>(frame_rate);
    } else if (const auto* n = std::get_if<NoiseModifier>(&m.params)) {
      level.op = Op::kNoise;
      level.scale = n->scale;
      level.phase = n->phase;
      level.amplitude = n->amplitude;
      level.seed = n->seed;
    } else if (const auto* e = std::get_if<EnvelopeModifier>(&m.params)) {
      level.op = Op::kEnvelope;
      level.reference = e->reference;
      level.first = static_cast<int>(envelope_.size());
      const std::vector<EnvelopePoint>& p = e->points;
      if (p.empty()) {
        envelope_.push_back({0.0, 0.0, 1.0, 0.0, 1.0, 1.0});
      } else if (p.size() == 1) {
        envelope_.push_back({p[0].time, p[0].time, p[0].scale, 0.0, 1.0, p[0].scale});
      } else {
        for (size_t j = 0; j + 1 < p.size(); ++j) {
          envelope_.push_back({p[j].time, p[j + 1].time, p[j].scale,
                               static_cast<double>(p[j + 1].scale) - p[j].scale,
                               static_cast<double>(p[j + 1].time) - p[j].time, p[j + 1].scale});
        }
      }
      level.count = static_cast<int>(envelope_.size()) - level.first;
    } else {
      const auto& g = std::get<GeneratorModifier>(m.params);
      level.op = Op::kGenerator;
      level.additive = g.additive;
      level.first = static_cast<int>(coefficients_.size());
      level.count = static_cast<int>(g.coefficients.size());
      for (float c : g.coefficients) coefficients_.push_back(c);
    }
    levels_.push_back(level);
  }
  level_time_.resize(levels_.size());
  level_cycle_.resize(levels_.size());
}

float ModifierCursor::Evaluate(float t) {
  const int n = static_cast<int>(levels_.size());
  // Down: the time each level is asked at, stopping early where a time
  // modifier asks the level below at the same time as last call (a stepped
  // hold): the value below it is then the one remembered.
  int first_up = 0;  // the lowest level the up pass applies
  float v = 0.0f;
  bool have_value = false;
  for (int i = n - 1; i >= 0 && !have_value; --i) {
    Level& level = levels_[i];
    level_time_[i] = t;
    if (level.op == Op::kStepped) {
      const double held = level.o + Floor((t - level.o) / level.h + 1e-6) * level.h;
      t = static_cast<float>(held);
    } else if (level.op == Op::kCycles) {
      level_cycle_[i] = 0.0;
      const CycleMode mode =
          t < level.t0 ? level.before : (t > level.t1 ? level.after : CycleMode::kNone);
      if (mode != CycleMode::kNone && level.period > 0.0) {
        const double x = (static_cast<double>(t) - level.t0) / level.period;
        const double cycle = Floor(x);
        double r = (x - cycle) * level.period;
        if (mode == CycleMode::kMirror && std::fmod(std::fabs(cycle), 2.0) == 1.0) {
          r = level.period - r;
        }
        if (mode == CycleMode::kRepeatOffset) level_cycle_[i] = cycle;
        t = static_cast<float>(level.t0 + r);
      }
    } else {
      continue;
    }
    level.asked = t;
    if (level.memo_valid && t == level.memo_time) {
      v = level.memo_value;
      first_up = i;
      have_value = true;
    }
  }
  // Bottom: the keys. A cycling curve's wrap is done here by a division
  // corrected to the exact remainder, which is what Curve's std::fmod gives,
  // at a fraction of its cost.
  if (!have_value && cycle_keys_ && (t < key_t0_ || t > key_t1_)) {
    const double x = static_cast<double>(t) - key_t0_;
    double r = x - Floor(x / key_period_) * key_period_;
    if (r < 0.0) r += key_period_;
    if (r >= key_period_) r -= key_period_;
    t = std::min(static_cast<float>(key_t0_ + r), key_t1_);
  }
  if (!have_value) {
    if (has_last_ && t == last_key_time_) {
      v = last_key_value_;
    } else {
      v = keys_.Evaluate(t);
      last_key_time_ = t;
      last_key_value_ = v;
      has_last_ = true;
    }
  }
  // Up: the value modifiers, each at its own time.
  for (int i = first_up; i < n; ++i) {
    Level& level = levels_[i];
    const double ti = level_time_[i];
    switch (level.op) {
      case Op::kStepped:
        level.memo_time = level.asked;
        level.memo_value = v;
        level.memo_valid = true;
        break;
      case Op::kCycles:
        level.memo_time = level.asked;
        level.memo_value = v;
        level.memo_valid = true;
        if (level_cycle_[i] != 0.0) v = static_cast<float>(v + level_cycle_[i] * level.delta);
        break;
      case Op::kNoise: {
        const double x =
            level_time_[i] / level.scale + level.phase;  // in float, as ValueNoise's caller
        const double cell = Floor(x);
        const long long k = static_cast<long long>(cell);
        if (!level.cell_valid || k != level.cell) {
          level.cell = k;
          level.a = LatticeNoise(level.seed, k);
          level.b = LatticeNoise(level.seed, k + 1);
          level.cell_valid = true;
        }
        const double s = x - cell;
        const double w = s * s * (3.0 - 2.0 * s);
        const float noise = static_cast<float>(level.a + (level.b - level.a) * w);
        v = static_cast<float>(static_cast<double>(v) + level.amplitude * noise);
        break;
      }
      case Op::kEnvelope: {
        const EnvelopeSegment* seg = envelope_.data() + level.first;
        double scale;
        if (ti <= seg[0].t0) {
          scale = seg[0].s0;
        } else if (ti >= seg[level.count - 1].t1) {
          scale = seg[level.count - 1].s1;
        } else {
          int j = std::clamp(level.segment, 0, level.count - 1);
          while (j + 1 < level.count && ti >= seg[j].t1) ++j;
          while (j > 0 && ti < seg[j].t0) --j;
          level.segment = j;
          scale = seg[j].s0 + seg[j].ds * ((ti - seg[j].t0) / seg[j].dt);
        }
        v = static_cast<float>(level.reference + (v - level.reference) * scale);
        break;
      }
      case Op::kGenerator: {
        const double* c = coefficients_.data() + level.first;
        double p = 0.0;
        for (int j = level.count - 1; j >= 0; --j) p = p * ti + c[j];
        v = static_cast<float>(level.additive ? v + p : p);
        break;
      }
    }
  }
  return v;
}

// ---------------------------------------------------------------------------
// Batch: the same arithmetic as Evaluate(t), one level at a time over a block.

void ModifierCursor::Evaluate(std::span<const float> times, std::span<float> out) {
  assert(times.size() == out.size());
  const size_t levels = levels_.size();
  // Rows as long as the longest block asked for so far: a short clip's Bake
  // does not pay for (or zero) a full block per level.
  const size_t block = std::min<size_t>(kBatchBlock, times.size());
  if (block > batch_block_) {
    batch_block_ = block;
    batch_time_.resize(levels * block);
    batch_cycle_.resize(levels * block);
    batch_asked_.resize(levels);
  }
  for (size_t begin = 0; begin < times.size(); begin += block) {
    const int count = static_cast<int>(std::min(block, times.size() - begin));
    EvaluateBlock(times.data() + begin, count, out.data() + begin);
  }
}

void ModifierCursor::EvaluateBlock(const float* times, int count, float* out) {
  const int n = static_cast<int>(levels_.size());
  // Down: asked_at[i] is the block of times level i is asked at; a time
  // modifier writes the times it asks the level below at into its own row.
  const float** asked_at = batch_asked_.data();
  const float* t = times;
  for (int i = n - 1; i >= 0; --i) {
    Level& level = levels_[i];
    asked_at[i] = t;
    if (level.op != Op::kStepped && level.op != Op::kCycles) continue;
    float* below = batch_time_.data() + static_cast<size_t>(i) * batch_block_;
    if (level.op == Op::kStepped) {
      const double h = level.h, o = level.o;
      for (int j = 0; j < count; ++j) {
        below[j] = static_cast<float>(o + Floor((t[j] - o) / h + 1e-6) * h);
      }
    } else {
      // The cycle numbers are only kept where a side adds the offset.
      const bool offset =
          level.before == CycleMode::kRepeatOffset || level.after == CycleMode::kRepeatOffset;
      double discard;
      double* cycles = batch_cycle_.data() + static_cast<size_t>(i) * batch_block_;
      const double t0 = level.t0, t1 = level.t1, period = level.period;
      for (int j = 0; j < count; ++j) {
        const float tj = t[j];
        const CycleMode mode = tj < t0 ? level.before : (tj > t1 ? level.after : CycleMode::kNone);
        double& cycle_j = offset ? cycles[j] : discard;
        cycle_j = 0.0;
        if (mode == CycleMode::kNone || !(period > 0.0)) {
          below[j] = tj;
          continue;
        }
        const double x = (static_cast<double>(tj) - t0) / period;
        const double cycle = Floor(x);
        double r = (x - cycle) * period;
        if (mode == CycleMode::kMirror && std::fmod(std::fabs(cycle), 2.0) == 1.0) {
          r = period - r;
        }
        if (mode == CycleMode::kRepeatOffset) cycle_j = cycle;
        below[j] = static_cast<float>(t0 + r);
      }
    }
    t = below;
  }
  // Bottom: the keys, a held time (stepped) read once.
  float* v = out;
  float last_time = last_key_time_, last_value = last_key_value_;
  bool has_last = has_last_;
  for (int j = 0; j < count; ++j) {
    float tj = t[j];
    if (cycle_keys_ && (tj < key_t0_ || tj > key_t1_)) {
      const double x = static_cast<double>(tj) - key_t0_;
      double r = x - Floor(x / key_period_) * key_period_;
      if (r < 0.0) r += key_period_;
      if (r >= key_period_) r -= key_period_;
      tj = std::min(static_cast<float>(key_t0_ + r), key_t1_);
    }
    if (!has_last || tj != last_time) {
      last_value = keys_.Evaluate(tj);
      last_time = tj;
      has_last = true;
    }
    v[j] = last_value;
  }
  last_key_time_ = last_time;
  last_key_value_ = last_value;
  has_last_ = has_last;
  // Up: the value modifiers (and cycles' offset), each at its own times.
  for (int i = 0; i < n; ++i) {
    Level& level = levels_[i];
    const float* ti = asked_at[i];
    switch (level.op) {
      case Op::kStepped:
        break;
      case Op::kCycles: {
        if (level.before != CycleMode::kRepeatOffset && level.after != CycleMode::kRepeatOffset) {
          break;  // no offset: the values pass through
        }
        const double* cycles = batch_cycle_.data() + static_cast<size_t>(i) * batch_block_;
        const double delta = level.delta;
        for (int j = 0; j < count; ++j) {
          if (cycles[j] != 0.0) v[j] = static_cast<float>(v[j] + cycles[j] * delta);
        }
        break;
      }
      case Op::kNoise: {
        // The lattice walked incrementally: a new cell's two values are
        // hashed once, when the times enter it.
        const float scale = level.scale, phase = level.phase, amplitude = level.amplitude;
        long long cell_index = level.cell;
        double a = level.a, b = level.b;
        bool valid = level.cell_valid;
        for (int j = 0; j < count; ++j) {
          const double x = ti[j] / scale + phase;  // in float, as the recursion
          const double cell = Floor(x);
          const long long k = static_cast<long long>(cell);
          if (!valid || k != cell_index) {
            cell_index = k;
            a = LatticeNoise(level.seed, k);
            b = LatticeNoise(level.seed, k + 1);
            valid = true;
          }
          const double s = x - cell;
          const double w = s * s * (3.0 - 2.0 * s);
          const float noise = static_cast<float>(a + (b - a) * w);
          v[j] = static_cast<float>(static_cast<double>(v[j]) + amplitude * noise);
        }
        level.cell = cell_index;
        level.a = a;
        level.b = b;
        level.cell_valid = valid;
        break;
      }
      case Op::kEnvelope: {
        const EnvelopeSegment* seg = envelope_.data() + level.first;
        const int last = level.count - 1;
        const double reference = level.reference;
        int segment = std::clamp(level.segment, 0, last);
        for (int j = 0; j < count; ++j) {
          const double tj = ti[j];
          double scale;
          if (tj <= seg[0].t0) {
            scale = seg[0].s0;
          } else if (tj >= seg[last].t1) {
            scale = seg[last].s1;
          } else {
            while (segment < last && tj >= seg[segment].t1) ++segment;
            while (segment > 0 && tj < seg[segment].t0) --segment;
            scale = seg[segment].s0 + seg[segment].ds * ((tj - seg[segment].t0) / seg[segment].dt);
          }
          v[j] = static_cast<float>(reference + (v[j] - reference) * scale);
        }
        level.segment = segment;
        break;
      }
      case Op::kGenerator: {
        const double* c = coefficients_.data() + level.first;
        const int terms = level.count;
        const bool additive = level.additive;
        for (int j = 0; j < count; ++j) {
          const double tj = ti[j];
          double p = 0.0;
          for (int k = terms - 1; k >= 0; --k) p = p * tj + c[k];
          v[j] = static_cast<float>(additive ? v[j] + p : p);
        }
        break;
      }
    }
  }
}

}  // namespace kinevo::core
