#include "core/clip/metrics.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace kinevo::core {
namespace {

constexpr int kSamplesPerPart = 256;
constexpr double kFlat = 1e-6;
// The autocorrelation a period longer than half the clip must reach: its
// overlap is short (half a period or more), so only a strong likeness counts.
constexpr double kConfidentPartial = 0.8;

// (1 / (t1 - t0)) * integral over [t0, t1] of |f(t) - l(t)| dt, where l runs
// from a at t0 to b at t1; midpoint rule.
double MeanAbsoluteGap(const Channel& ch, float frame_rate, double t0, double t1, double a,
                       double b) {
  double sum = 0.0;
  for (int i = 0; i < kSamplesPerPart; ++i) {
    const double u = (i + 0.5) / kSamplesPerPart;
    const double t = t0 + (t1 - t0) * u;
    sum += std::fabs(EvaluateChannel(ch, frame_rate, static_cast<float>(t)) - (a + (b - a) * u));
  }
  return sum / kSamplesPerPart;
}

std::vector<double> FrameSamples(const Channel& ch, float frame_rate, float duration) {
  Clip shape;
  shape.duration = duration;
  shape.frame_rate = frame_rate;
  const int n = std::max(1, shape.FrameCount());
  std::vector<double> x(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) {
    const float t = std::min(static_cast<float>(f / static_cast<double>(frame_rate)), duration);
    x[f] = EvaluateChannel(ch, frame_rate, t);
  }
  return x;
}

double Variance(const std::vector<double>& x) {
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double var = 0.0;
  for (double v : x) var += (v - mean) * (v - mean);
  return var / static_cast<double>(x.size());
}

}  // namespace

double ChannelDeviation(const Channel& ch, float frame_rate, float duration) {
  const std::vector<Key>& keys = ch.curve.keys();
  if (keys.empty()) {
    return std::min(1.0, MeanAbsoluteGap(ch, frame_rate, 0.0, duration, 0.0, 0.0));
  }
  double lo = keys.front().value, hi = lo;
  for (const Key& k : keys) lo = std::min<double>(lo, k.value), hi = std::max<double>(hi, k.value);
  const double range = hi - lo > kFlat ? hi - lo : 1.0;
  double weighted = 0.0, total = 0.0;
  auto add = [&](double t0, double t1, double a, double b) {
    if (!(t1 > t0)) return;
    const double scale = std::fabs(b - a) > kFlat ? std::fabs(b - a) : range;
    weighted += (t1 - t0) * MeanAbsoluteGap(ch, frame_rate, t0, t1, a, b) / scale;
    total += t1 - t0;
  };
  add(0.0, std::min<double>(keys.front().time, duration), keys.front().value, keys.front().value);
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    add(keys[i].time, keys[i + 1].time, keys[i].value, keys[i + 1].value);
  }
  add(std::max<double>(keys.back().time, 0.0), duration, keys.back().value, keys.back().value);
  return total > 0.0 ? std::min(1.0, weighted / total) : 0.0;
}

Repetition ChannelRepetition(const Channel& ch, float frame_rate, float duration) {
  std::vector<double> x = FrameSamples(ch, frame_rate, duration);
  const size_t n = x.size();
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  double energy = 0.0;
  for (double& v : x) {
    v -= mean;
    energy += v * v;
  }
  energy /= static_cast<double>(n);
  if (energy < 1e-12) return {0.0, 1.0};
  // Lags up to N / 2 (two periods in the clip); past that, up to 2N / 3, a
  // period with at least half a period repeated after it (see metrics.h).
  const size_t max_lag = n / 2;
  const size_t partial_lag = std::max(max_lag, 2 * n / 3);
  std::vector<double> r(partial_lag + 1, 0.0);
  for (size_t k = 1; k <= partial_lag; ++k) {
    double s = 0.0;
    for (size_t i = 0; i + k < n; ++i) s += x[i] * x[i + k];
    r[k] = s / static_cast<double>(n - k) / energy;
  }
  size_t k = 1;
  while (k <= max_lag && r[k] >= 0.0) ++k;  // first drop below 0
  const size_t first_negative = k;
  // The peaks after that; the period is the first one within 90 % of the
  // highest (multiples of the period peak about as high as the period).
  std::vector<size_t> peaks;
  double best = 0.0;
  for (; k <= max_lag; ++k) {
    // At the last lag, r one lag further (computed for the partial search)
    // tells a peak from a rise that goes on past half the clip.
    if (r[k] >= r[k - 1] && (k == partial_lag || r[k] >= r[k + 1]) && r[k] > 0.0) {
      peaks.push_back(k);
      best = std::max(best, r[k]);
    }
  }
  Repetition out;
  for (size_t p : peaks) {
    if (r[p] >= 0.9 * best) {
      out.period = static_cast<double>(p) / frame_rate;
      out.strength = std::min(1.0, r[p]);
      return out;
    }
  }
  // One period and a partial one: r went below 0 within the first half and
  // comes back to a true local peak (not the end of the lags) beyond it,
  // strongly enough to trust a shorter overlap.
  if (first_negative > max_lag) return out;
  for (k = max_lag + 1; k < partial_lag; ++k) {
    if (r[k] >= r[k - 1] && r[k] >= r[k + 1] && r[k] >= kConfidentPartial) {
      out.period = static_cast<double>(k) / frame_rate;
      out.strength = std::min(1.0, r[k]);
      return out;
    }
  }
  return out;
}

int ChannelControl(const Channel& ch) {
  int c = 0;
  for (const Key& k : ch.curve.keys()) {
    c += 2;
    if (k.interpolation == Interpolation::kEasing) c += 1;
    if (k.interpolation == Interpolation::kBezier) {
      auto set_by_hand = [](HandleType h) {
        return h == HandleType::kFree || h == HandleType::kAligned;
      };
      c += set_by_hand(k.left_type) ? 2 : 0;
      c += set_by_hand(k.right_type) ? 2 : 0;
    }
  }
  for (const Modifier& m : ch.modifiers) {
    if (!m.muted) c += ModifierParameterCount(m);
  }
  return c;
}

Expected<ClipMetrics> MeasureClip(const Clip& clip, bool measure_performance) {
  if (!(clip.duration > 0.0f) || !(clip.frame_rate > 0.0f) || !std::isfinite(clip.duration) ||
      !std::isfinite(clip.frame_rate)) {
    return Status::Error("clip '" + clip.name + "': duration and frame rate must be > 0");
  }
  for (const Channel& ch : clip.channels) {
    for (size_t m = 0; m < ch.modifiers.size(); ++m) {
      if (std::string problem = ModifierProblem(ch.modifiers[m]); !problem.empty()) {
        return Status::Error("clip '" + clip.name + "' channel '" + ch.target + "' modifier " +
                             std::to_string(m) + ": " + problem);
      }
    }
  }
  ClipMetrics out;
  out.clip = clip.name;
  out.feel = clip.feel;
  double weight = 0.0, best_variance = -1.0;
  for (const Channel& ch : clip.channels) {
    if (!IsAnimated(ch)) continue;
    ChannelMetrics m;
    m.target = ch.target;
    m.deviation = ChannelDeviation(ch, clip.frame_rate, clip.duration);
    m.repetition = ChannelRepetition(ch, clip.frame_rate, clip.duration);
    m.control = ChannelControl(ch);
    const double var = Variance(FrameSamples(ch, clip.frame_rate, clip.duration));
    out.deviation += m.deviation;
    out.repetition.strength += var * m.repetition.strength;
    weight += var;
    if (var > best_variance) {
      best_variance = var;
      out.repetition.period = m.repetition.period;
    }
    out.control += m.control;
    out.channels.push_back(std::move(m));
  }
  if (!out.channels.empty()) out.deviation /= static_cast<double>(out.channels.size());
  out.repetition.strength = weight > 1e-12 ? out.repetition.strength / weight : 1.0;

  if (measure_performance && !out.channels.empty()) {
    const int frames = clip.FrameCount();
    std::vector<double> passes;
    volatile float sink = 0.0f;  // keeps the samples from being optimised away
    for (int pass = 0; pass < 5; ++pass) {
      const auto start = std::chrono::steady_clock::now();
      float acc = 0.0f;
      for (int f = 0; f < frames; ++f) {
        const float t =
            std::min(static_cast<float>(f / static_cast<double>(clip.frame_rate)), clip.duration);
        for (const Channel& ch : clip.channels) {
          if (IsAnimated(ch)) acc += EvaluateChannel(ch, clip.frame_rate, t);
        }
      }
      sink = sink + acc;
      const std::chrono::duration<double, std::nano> took =
          std::chrono::steady_clock::now() - start;
      passes.push_back(took.count() / frames);
    }
    std::sort(passes.begin(), passes.end());
    out.ns_per_frame = passes[passes.size() / 2];
  }
  return out;
}

}  // namespace kinevo::core
