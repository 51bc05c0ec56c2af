// Curve modifiers (see modifier.h for the evaluation order and contracts).
//
// Sections:
//   1. Names and defaults
//   2. Validation and parameter counts
//   3. Value noise
//   4. Evaluation: the definition (the stack walked from the top down,
//      recursively, so a time modifier can read the channel below it at
//      another time) and the same unrolled into two loops
#include "core/curve/modifier.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/base/random.h"

namespace kinevo::core {

// ---------------------------------------------------------------------------
// 1. Names and defaults

std::string_view ModifierKindName(int kind_index) {
  static constexpr std::string_view kNames[kModifierKindCount] = {"noise", "cycles", "envelope",
                                                                  "stepped", "generator"};
  return kind_index >= 0 && kind_index < kModifierKindCount ? kNames[kind_index] : "?";
}

std::string_view ModifierKindName(const Modifier& modifier) {
  return ModifierKindName(static_cast<int>(modifier.params.index()));
}

Modifier MakeModifier(int kind_index) {
  switch (kind_index) {
    case 0:
      return {NoiseModifier{}};
    case 1:
      return {CyclesModifier{}};
    case 2:
      return {EnvelopeModifier{0.0f, {{0.0f, 1.0f}, {1.0f, 0.5f}}}};
    case 3:
      return {SteppedModifier{}};
    default:
      return {GeneratorModifier{}};
  }
}

std::string_view CycleModeName(CycleMode mode) {
  switch (mode) {
    case CycleMode::kNone:
      return "none";
    case CycleMode::kRepeat:
      return "repeat";
    case CycleMode::kRepeatOffset:
      return "repeat_offset";
    case CycleMode::kMirror:
      return "mirror";
  }
  return "none";
}

// ---------------------------------------------------------------------------
// 2. Validation and parameter counts

namespace {

struct ProblemOf {
  std::string operator()(const NoiseModifier& m) const {
    if (!std::isfinite(m.amplitude) || m.amplitude < 0.0f) return "amplitude must be >= 0";
    if (!std::isfinite(m.scale) || !(m.scale > 0.0f)) return "scale must be > 0 seconds";
    if (!std::isfinite(m.phase)) return "phase must be a finite number";
    return "";
  }
  std::string operator()(const CyclesModifier&) const { return ""; }
  std::string operator()(const EnvelopeModifier& m) const {
    if (!std::isfinite(m.reference)) return "reference must be a finite number";
    if (m.points.size() > static_cast<size_t>(kMaxEnvelopePoints)) {
      return std::to_string(m.points.size()) + " control points exceed the limit of " +
             std::to_string(kMaxEnvelopePoints);
    }
    for (size_t i = 0; i < m.points.size(); ++i) {
      const EnvelopePoint& p = m.points[i];
      if (!std::isfinite(p.time) || !std::isfinite(p.scale)) {
        return "control point " + std::to_string(i) + " is not finite";
      }
      if (i > 0 && !(p.time > m.points[i - 1].time)) {
        return "control point " + std::to_string(i) +
               " is not after the previous one; times must increase";
      }
    }
    return "";
  }
  std::string operator()(const SteppedModifier& m) const {
    if (!std::isfinite(m.step) || !(m.step >= 1.0f)) return "step must be >= 1 frame";
    if (!std::isfinite(m.offset)) return "offset must be a finite number";
    return "";
  }
  std::string operator()(const GeneratorModifier& m) const {
    if (m.coefficients.empty()) return "a generator needs at least one coefficient";
    if (m.coefficients.size() > static_cast<size_t>(kMaxGeneratorOrder) + 1) {
      return std::to_string(m.coefficients.size()) + " coefficients exceed the limit of " +
             std::to_string(kMaxGeneratorOrder + 1);
    }
    for (float c : m.coefficients) {
      if (!std::isfinite(c)) return "coefficients must be finite numbers";
    }
    return "";
  }
};

struct CountOf {
  int operator()(const NoiseModifier&) const { return 4; }
  int operator()(const CyclesModifier&) const { return 2; }
  int operator()(const EnvelopeModifier& m) const {
    return 1 + 2 * static_cast<int>(m.points.size());
  }
  int operator()(const SteppedModifier&) const { return 2; }
  int operator()(const GeneratorModifier& m) const {
    return static_cast<int>(m.coefficients.size()) + 1;
  }
};

}  // namespace

std::string ModifierProblem(const Modifier& modifier) {
  return std::visit(ProblemOf{}, modifier.params);
}

int ModifierParameterCount(const Modifier& modifier) {
  return std::visit(CountOf{}, modifier.params);
}

// ---------------------------------------------------------------------------
// 3. Value noise

float LatticeNoise(int seed, long long k) {
  // Two SplitMix64 rounds mix (seed, k) into 64 bits; the top 24 map to
  // [-1, 1] exactly representable in float.
  uint64_t state = (static_cast<uint64_t>(static_cast<uint32_t>(seed)) << 32) ^
                   static_cast<uint64_t>(k) * 0xD1B54A32D192ED03ull;
  SplitMix64(state);
  const uint64_t bits = SplitMix64(state) >> 40;
  return static_cast<float>(static_cast<double>(bits) / static_cast<double>((1u << 24) - 1) * 2.0 -
                            1.0);
}

float ValueNoise(int seed, double x) {
  const double cell = std::floor(x);
  const double s = x - cell;
  const long long k = static_cast<long long>(cell);
  const double a = LatticeNoise(seed, k);
  const double b = LatticeNoise(seed, k + 1);
  const double w = s * s * (3.0 - 2.0 * s);
  return static_cast<float>(a + (b - a) * w);
}

// ---------------------------------------------------------------------------
// 4. Evaluation

namespace {

float Below(const Curve& curve, std::span<const Modifier> stack, float frame_rate, float t);

// The envelope's scale at t: linear between points, held beyond.
double EnvelopeScale(const EnvelopeModifier& m, double t) {
  const std::vector<EnvelopePoint>& p = m.points;
  if (p.empty()) return 1.0;
  if (t <= p.front().time) return p.front().scale;
  if (t >= p.back().time) return p.back().scale;
  const auto it = std::upper_bound(p.begin(), p.end(), t,
                                   [](double x, const EnvelopePoint& q) { return x < q.time; });
  const EnvelopePoint& b = *it;
  const EnvelopePoint& a = *(it - 1);
  const double u = (t - a.time) / (static_cast<double>(b.time) - a.time);
  return a.scale + (static_cast<double>(b.scale) - a.scale) * u;
}

float EvaluateCycles(const CyclesModifier& m, const Curve& curve, std::span<const Modifier> below,
                     float frame_rate, float t) {
  const float t0 = curve.StartTime();
  const float t1 = curve.EndTime();
  const double period = static_cast<double>(t1) - t0;
  const CycleMode mode = t < t0 ? m.before : (t > t1 ? m.after : CycleMode::kNone);
  if (mode == CycleMode::kNone || !(period > 0.0)) return Below(curve, below, frame_rate, t);
  // t = t0 + n P + r, 0 <= r < P; n < 0 before the range.
  const double x = (static_cast<double>(t) - t0) / period;
  const double n = std::floor(x);
  double r = (x - n) * period;
  if (mode == CycleMode::kMirror && std::fmod(std::fabs(n), 2.0) == 1.0) r = period - r;
  const float v = Below(curve, below, frame_rate, static_cast<float>(t0 + r));
  if (mode != CycleMode::kRepeatOffset) return v;
  const double delta = static_cast<double>(Below(curve, below, frame_rate, t1)) -
                       Below(curve, below, frame_rate, t0);
  return static_cast<float>(v + n * delta);
}

// f_{k}(t) for the stack's last modifier k = stack.size() - 1.
float Below(const Curve& curve, std::span<const Modifier> stack, float frame_rate, float t) {
  if (stack.empty()) return curve.Evaluate(t);
  const Modifier& top = stack.back();
  const std::span<const Modifier> below = stack.first(stack.size() - 1);
  if (top.muted) return Below(curve, below, frame_rate, t);
  if (const auto* m = std::get_if<CyclesModifier>(&top.params)) {
    return EvaluateCycles(*m, curve, below, frame_rate, t);
  }
  if (const auto* m = std::get_if<SteppedModifier>(&top.params)) {
    const double h = m->step / static_cast<double>(frame_rate);
    const double o = m->offset / static_cast<double>(frame_rate);
    // A hair of slack so that a t computed as f / rate lands on its own step.
    const double held = o + std::floor((t - o) / h + 1e-6) * h;
    return Below(curve, below, frame_rate, static_cast<float>(held));
  }
  const double v = Below(curve, below, frame_rate, t);
  if (const auto* m = std::get_if<NoiseModifier>(&top.params)) {
    return static_cast<float>(v + m->amplitude * ValueNoise(m->seed, t / m->scale + m->phase));
  }
  if (const auto* m = std::get_if<EnvelopeModifier>(&top.params)) {
    return static_cast<float>(m->reference + (v - m->reference) * EnvelopeScale(*m, t));
  }
  const auto& g = std::get<GeneratorModifier>(top.params);
  double p = 0.0;  // Horner
  for (auto c = g.coefficients.rbegin(); c != g.coefficients.rend(); ++c) p = p * t + *c;
  return static_cast<float>(g.additive ? v + p : p);
}

}  // namespace

float EvaluateModifiedRecursive(const Curve& curve, std::span<const Modifier> stack,
                                float frame_rate, float t) {
  return Below(curve, stack, frame_rate, t);
}

// The recursion unrolled: down the stack, each time modifier mapping the time
// it is asked at to the time it asks below; the keys once; back up, each
// value modifier at its own time. Every expression is the recursive one's
// (same types, same order), so the results are the same floats.
float EvaluateModified(const Curve& curve, std::span<const Modifier> stack, float frame_rate,
                       float t) {
  const size_t n = stack.size();
  if (n == 0) return curve.Evaluate(t);
  if (n > static_cast<size_t>(kMaxModifiers)) return Below(curve, stack, frame_rate, t);
  float asked[kMaxModifiers];
  double cycle[kMaxModifiers];  // a repeat-with-offset level's cycle number n
  bool offset[kMaxModifiers];
  for (size_t i = n; i-- > 0;) {
    const Modifier& top = stack[i];
    asked[i] = t;
    offset[i] = false;
    if (top.muted) continue;
    if (const auto* m = std::get_if<CyclesModifier>(&top.params)) {
      const float t0 = curve.StartTime();
      const float t1 = curve.EndTime();
      const double period = static_cast<double>(t1) - t0;
      const CycleMode mode = t < t0 ? m->before : (t > t1 ? m->after : CycleMode::kNone);
      if (mode == CycleMode::kNone || !(period > 0.0)) continue;
      const double x = (static_cast<double>(t) - t0) / period;
      const double c = std::floor(x);
      double r = (x - c) * period;
      if (mode == CycleMode::kMirror && std::fmod(std::fabs(c), 2.0) == 1.0) r = period - r;
      offset[i] = mode == CycleMode::kRepeatOffset;
      cycle[i] = c;
      t = static_cast<float>(t0 + r);
    } else if (const auto* m = std::get_if<SteppedModifier>(&top.params)) {
      const double h = m->step / static_cast<double>(frame_rate);
      const double o = m->offset / static_cast<double>(frame_rate);
      const double held = o + std::floor((t - o) / h + 1e-6) * h;
      t = static_cast<float>(held);
    }
  }
  float v = curve.Evaluate(t);
  for (size_t i = 0; i < n; ++i) {
    const Modifier& top = stack[i];
    if (top.muted) continue;
    const float ti = asked[i];
    switch (top.params.index()) {
      case 0: {
        const auto& m = *std::get_if<NoiseModifier>(&top.params);
        v = static_cast<float>(static_cast<double>(v) +
                               m.amplitude * ValueNoise(m.seed, ti / m.scale + m.phase));
        break;
      }
      case 1:
        if (offset[i]) {
          const std::span<const Modifier> below = stack.first(i);
          const double delta =
              static_cast<double>(EvaluateModified(curve, below, frame_rate, curve.EndTime())) -
              EvaluateModified(curve, below, frame_rate, curve.StartTime());
          v = static_cast<float>(v + cycle[i] * delta);
        }
        break;
      case 2: {
        const auto& m = *std::get_if<EnvelopeModifier>(&top.params);
        v = static_cast<float>(m.reference +
                               (static_cast<double>(v) - m.reference) * EnvelopeScale(m, ti));
        break;
      }
      case 3:
        break;
      default: {
        const auto& g = *std::get_if<GeneratorModifier>(&top.params);
        double p = 0.0;  // Horner
        for (auto c = g.coefficients.rbegin(); c != g.coefficients.rend(); ++c) p = p * ti + *c;
        v = static_cast<float>(g.additive ? static_cast<double>(v) + p : p);
        break;
      }
    }
  }
  return v;
}

}  // namespace kinevo::core
