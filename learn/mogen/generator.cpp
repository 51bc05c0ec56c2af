#include "learn/mogen/generator.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>

namespace kinevo::learn::mogen {
namespace {

constexpr int kKernelBins = 64;  // fractional positions of a kernel centre
constexpr int kGaussBins = 256;  // |d| in [0, radius] for Generator::Gauss
constexpr double kPi = 3.14159265358979323846;

size_t RingSize(int64_t span) {
  size_t size = 1;
  while (static_cast<int64_t>(size) < span) size <<= 1;
  return size;
}

std::string Range(std::string_view name, double lo, double hi, double got) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%.*s: expected a number in [%g, %g], got %g",
                static_cast<int>(name.size()), name.data(), lo, hi, got);
  return buf;
}

}  // namespace

const char* StepRuleName(StepRule rule) {
  switch (rule) {
    case StepRule::kCopy:
      return "copy";
    case StepRule::kVelocity:
      return "velocity";
    case StepRule::kBlend:
      return "blend";
  }
  return "copy";
}

bool ParseStepRule(std::string_view name, StepRule* rule) {
  for (StepRule r : {StepRule::kCopy, StepRule::kVelocity, StepRule::kBlend}) {
    if (name == StepRuleName(r)) {
      *rule = r;
      return true;
    }
  }
  return false;
}

GeneratorSettings PaperSettings() {
  GeneratorSettings s;
  s.driven_weight = 1.0f;
  s.balance_driven = false;
  s.window = 0;
  s.blend = 1;
  return s;
}

std::string ValidateSettings(const GeneratorSettings& s) {
  const auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  if (!in(s.maxlen, 0, 64)) return Range("maxlen", 0, 64, s.maxlen);
  if (!in(s.sigma, 0.25, 8)) return Range("sigma", 0.25, 8, s.sigma);
  if (!in(s.maxima, 1, 64)) return Range("maxima", 1, 64, s.maxima);
  if (!(s.group_ratio > 0.0f && s.group_ratio <= 1.0f)) {
    return Range("group_ratio", 0, 1, s.group_ratio);
  }
  if (!in(s.relation_weight, 0, 100)) return Range("relation_weight", 0, 100, s.relation_weight);
  if (!in(s.persistence, 0, 100)) return Range("persistence", 0, 100, s.persistence);
  if (!(s.attention_decay >= 0.0f && s.attention_decay < 1.0f)) {
    return Range("attention_decay", 0, 0.999, s.attention_decay);
  }
  if (!in(s.attention_keys, 1, 64)) return Range("attention_keys", 1, 64, s.attention_keys);
  if (!in(s.driven_weight, 0, 100)) return Range("driven_weight", 0, 100, s.driven_weight);
  if (!in(s.window, 0, 64)) return Range("window", 0, 64, s.window);
  if (!in(s.blend, 1, 16)) return Range("blend", 1, 16, s.blend);
  if (!(s.blend_decay >= 0.0f && s.blend_decay < 1.0f)) {
    return Range("blend_decay", 0, 0.999, s.blend_decay);
  }
  if (!in(s.max_segment_length, 2, 1024)) {
    return Range("max_segment_length", 2, 1024, s.max_segment_length);
  }
  if (!in(s.max_segments, 1, 65536)) return Range("max_segments", 1, 65536, s.max_segments);
  if (!in(s.max_occurrences, 1, 1024)) return Range("max_occurrences", 1, 1024, s.max_occurrences);
  if (!in(s.st1_occurrences, 1, s.max_occurrences)) {
    return Range("st1_occurrences", 1, s.max_occurrences, s.st1_occurrences);
  }
  if (!in(static_cast<double>(s.max_span), 16, 1 << 22)) {
    return Range("max_span", 16, 1 << 22, static_cast<double>(s.max_span));
  }
  return {};
}

Generator::Generator(std::vector<DimChannel> channels, const GeneratorSettings& settings)
    : channels_(std::move(channels)), settings_(settings) {
  assert(ValidateSettings(settings_).empty());
  assert(!channels_.empty());
  const size_t n = channels_.size();
  for (const DimChannel& c : channels_) {
    SegmentLimits limits;
    limits.tolerance = c.tolerance;
    limits.max_length = settings_.max_segment_length;
    limits.max_segments = settings_.max_segments;
    limits.max_occurrences = settings_.max_occurrences;
    limits.max_span = settings_.max_span;
    memory_.emplace_back(limits);
  }
  recent_.frames.assign(n * static_cast<size_t>(settings_.maxlen + 2), 0.0f);
  recent_.driven.assign(n, 0);
  recent_.attention.resize(n);
  recent_.selected.assign(n, -1.0);
  recent_.offset.assign(n, 0.0f);
  recent_.jumped.assign(n, 1);
  user_.assign(n, 0.0f);
  user_driven_.assign(n, 0);
  frame_.assign(n, 0.0f);
  co_bends_.assign(n * n, 0);
  bends_.assign(n, 0);
  last_bend_.assign(n, -1000);

  // The Gaussian of ST1 tabulated at integer offsets j from a centre whose
  // fractional part is f = bin / kKernelBins; shared by every lookup.
  radius_ = static_cast<int>(std::ceil(3.0 * settings_.sigma));
  const int width = 2 * radius_ + 2;
  kernel_.resize(static_cast<size_t>(kKernelBins * width));
  const double s2 = 2.0 * settings_.sigma * settings_.sigma;
  gauss_.resize(kGaussBins + 1);
  for (int b = 0; b <= kGaussBins; ++b) {
    const double d = static_cast<double>(b) * radius_ / kGaussBins;
    gauss_[static_cast<size_t>(b)] = static_cast<float>(std::exp(-d * d / s2));
  }
  for (int b = 0; b < kKernelBins; ++b) {
    const double f = static_cast<double>(b) / kKernelBins;
    for (int j = 0; j < width; ++j) {
      const double d = static_cast<double>(j - radius_) - f;
      kernel_[static_cast<size_t>(b * width + j)] = static_cast<float>(std::exp(-d * d / s2));
    }
  }
}

void Generator::Observe(std::span<const float> frame, std::span<const uint8_t> driven) {
  assert(frame.size() == channels_.size() && driven.size() == channels_.size());
  std::copy(frame.begin(), frame.end(), user_.begin());
  std::copy(driven.begin(), driven.end(), user_driven_.begin());
  observed_ = true;
}

float Generator::RecentValue(const Recent& r, int channel, int k) const {
  const size_t n = channels_.size();
  const int index = r.count - 1 - k;
  assert(index >= 0);
  return r.frames[static_cast<size_t>(index) * n + static_cast<size_t>(channel)];
}

void Generator::PushRecent(Recent& r, std::span<const float> frame) const {
  const size_t n = channels_.size();
  const int capacity = settings_.maxlen + 2;
  if (r.count == capacity) {
    std::copy(r.frames.begin() + static_cast<std::ptrdiff_t>(n), r.frames.end(), r.frames.begin());
    --r.count;
  }
  std::copy(frame.begin(), frame.end(),
            r.frames.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(r.count) * n));
  ++r.count;
}

std::optional<float> Generator::HistoryValue(size_t u, double t,
                                             std::span<const float> imagined) const {
  const int64_t last = steps_ - 1;
  if (t <= static_cast<double>(last)) return memory_[u].ValueAt(t);
  const size_t n = channels_.size();
  const auto sample = [&](int64_t step) -> std::optional<float> {
    if (step <= last) return memory_[u].ValueAt(static_cast<double>(step));
    const size_t k = static_cast<size_t>(step - steps_);
    if ((k + 1) * n > imagined.size()) return std::nullopt;
    return imagined[k * n + u];
  };
  const double whole = std::floor(t);
  const double frac = t - whole;
  const std::optional<float> a = sample(static_cast<int64_t>(whole));
  if (!a || frac == 0.0) return a;
  const std::optional<float> b = sample(static_cast<int64_t>(whole) + 1);
  if (!b) return std::nullopt;
  return static_cast<float>(*a + (*b - *a) * frac);
}

void Generator::NextFrame(const Recent& r, std::span<const float> user,
                          std::span<const uint8_t> driven, std::vector<float>& offset,
                          std::span<float> out, std::span<const float> imagined) const {
  const int n = channel_count();
  for (int i = 0; i < n; ++i) {
    const size_t u = static_cast<size_t>(i);
    if (driven[u] != 0) {
      out[u] = user[u];
      continue;
    }
    const float current = r.count > 0 ? RecentValue(r, i, 0) : 0.0f;
    // f_i(T + dt): from the driven channels' replay places, weighted, when
    // they chose (the places whose samples were forgotten drop out), else
    // from T_i.
    const auto replayed = [&](double dt) -> std::optional<float> {
      if (r.replay.empty()) {
        const double t = r.selected[u];
        return t >= 0.0 ? HistoryValue(u, t + dt, imagined) : std::nullopt;
      }
      float sum = 0.0f, weight = 0.0f;
      for (const ReplayTime& p : r.replay) {
        if (const std::optional<float> v = HistoryValue(u, p.time + dt, imagined)) {
          sum += p.weight * *v;
          weight += p.weight;
        }
      }
      if (!(weight > 0.0f)) return std::nullopt;
      return sum / weight;
    };
    const std::optional<float> next = replayed(1.0);
    if (!next) {
      out[u] = current;  // nothing to replay: hold
      continue;
    }
    switch (settings_.rule) {
      case StepRule::kCopy:
        out[u] = *next;
        break;
      case StepRule::kVelocity: {
        const std::optional<float> at = replayed(0.0);
        out[u] = at ? current + (*next - *at) : current;
        break;
      }
      case StepRule::kBlend: {
        if (r.jumped[u] != 0 || r.driven[u] != 0) {
          const std::optional<float> at = replayed(0.0);
          offset[u] = at ? current - *at : 0.0f;
        }
        out[u] = *next + offset[u];
        offset[u] *= settings_.blend_decay;
        break;
      }
    }
  }
}

std::span<const float> Generator::Step() {
  const size_t n = channels_.size();
  if (!observed_) std::fill(user_driven_.begin(), user_driven_.end(), 0);
  if (steps_ == 0) {
    for (size_t i = 0; i < n; ++i) frame_[i] = user_driven_[i] != 0 ? user_[i] : 0.0f;
  } else {
    NextFrame(recent_, user_, user_driven_, recent_.offset, frame_);
  }

  // Commit to ALL(t); the relation matrix counts bends within ±1 step.
  const int64_t t = steps_;
  for (size_t i = 0; i < n; ++i) {
    if (!memory_[i].Append(frame_[i])) continue;
    for (size_t j = 0; j < n; ++j) {
      if (j != i && last_bend_[j] >= t - 1) {
        ++co_bends_[i * n + j];
        ++co_bends_[j * n + i];
      }
    }
    ++bends_[i];
    last_bend_[i] = t;
  }
  // C_k: the segments the generator replayed were hit.
  for (size_t i = 0; i < n; ++i) {
    if (user_driven_[i] == 0 && recent_.selected[i] >= 0.0) {
      memory_[i].Hit(recent_.selected[i] + 1.0);
    }
  }
  PushRecent(recent_, frame_);
  recent_.now = t;
  recent_.driven = user_driven_;
  ++steps_;
  Simulate(recent_, user_driven_, scratch_);
  observed_ = false;
  return frame_;
}

std::vector<float> Generator::Predict(int n) const {
  // The imagery replays the simulations the last ST3 selected: every T_i
  // (and every replay place) moves on by ΔT a step, as Step() would move
  // them while the replay goes on, without re-running the ST rules on
  // imagined frames (30 ST passes cost 30 steps; docs/MOGEN.md). A replay
  // that reaches Tc reads the frames imagined so far, as the full loop
  // would find its own output there. The first frame is exactly what
  // Step() would commit with no input.
  const size_t channels = channels_.size();
  std::vector<float> out;
  if (n <= 0 || steps_ == 0) return out;
  out.resize(static_cast<size_t>(n) * channels);
  Recent r = recent_;
  const std::vector<uint8_t> none(channels, 0);
  const std::vector<float> no_user(channels, 0.0f);
  for (int k = 0; k < n; ++k) {
    std::span<float> frame(out.data() + static_cast<size_t>(k) * channels, channels);
    NextFrame(r, no_user, none, r.offset, frame,
              std::span<const float>(out.data(), static_cast<size_t>(k) * channels));
    PushRecent(r, frame);
    r.now += 1;
    r.driven = none;
    for (double& t : r.selected) {
      if (t >= 0.0) t += 1.0;
    }
    std::fill(r.jumped.begin(), r.jumped.end(), 0);
    for (ReplayTime& p : r.replay) p.time += 1.0;
  }
  return out;
}

std::vector<float> Generator::PredictSimulating(int n) const {
  const size_t channels = channels_.size();
  std::vector<float> out;
  if (n <= 0 || steps_ == 0) return out;
  out.resize(static_cast<size_t>(n) * channels);
  Recent r = recent_;
  const std::vector<uint8_t> none(channels, 0);
  const std::vector<float> no_user(channels, 0.0f);
  for (int k = 0; k < n; ++k) {
    std::span<float> frame(out.data() + static_cast<size_t>(k) * channels, channels);
    NextFrame(r, no_user, none, r.offset, frame);
    PushRecent(r, frame);
    r.now += 1;
    r.driven = none;
    if (k + 1 < n) Simulate(r, none, predict_scratch_);
  }
  return out;
}

void Generator::Simulate(Recent& r, std::span<const uint8_t> driven, Scratch& s) const {
  const int n = channel_count();
  const int maxlen = settings_.maxlen;
  const int64_t span = settings_.max_span;
  const int width = 2 * radius_ + 2;
  // The ring is a power of two at least max_span long: a mask, not a modulo.
  if (s.st2.empty()) s.st2.assign(RingSize(span), 0.0f);
  const int64_t mask = static_cast<int64_t>(s.st2.size()) - 1;
  for (const int64_t t : s.touched) s.st2[static_cast<size_t>(t & mask)] = 0.0f;
  s.touched.clear();
  s.centres.clear();
  s.centre_begin.assign(static_cast<size_t>(n) + 1, 0);

  // Candidate times T must leave f(T + ΔT) in ALL(t) and not be the latest
  // curve matching itself: T <= Tc - maxlen - 1 (the paper's
  // t < Tc + ΔT - ΔLen), and T + 1 <= the last committed step.
  const int64_t last_stored = steps_ - 1;
  const int64_t latest = std::min<int64_t>(r.now - maxlen - 1, last_stored - 1);
  const int64_t earliest = std::max<int64_t>(0, steps_ - span + 1);
  s.latest = latest;

  // The weight of a driven channel in ST2 and in the division.
  int driven_count = 0;
  for (int i = 0; i < n; ++i) driven_count += driven[static_cast<size_t>(i)] != 0 ? 1 : 0;
  float driven_w = settings_.driven_weight;
  if (settings_.balance_driven && driven_count > 0 && driven_count < n) {
    driven_w *= static_cast<float>(n - driven_count) / static_cast<float>(driven_count);
  }

  // ---- ST1, summed into ST2 ---------------------------------------------------
  const double norm = 1.0 / (std::sqrt(2.0 * kPi) * settings_.sigma);
  for (int i = 0; i < n; ++i) {
    const size_t u = static_cast<size_t>(i);
    s.centre_begin[u] = s.centres.size();
    const float w = driven[u] != 0 ? driven_w : 1.0f;
    if (w <= 0.0f || latest < earliest) continue;
    const float eps = 0.1f * channels_[u].tolerance;
    for (int k = 0; k <= maxlen && k + 1 < r.count; ++k) {
      const float y = RecentValue(r, i, k);
      const float d = y - RecentValue(r, i, k + 1);
      const int direction = d > eps ? 1 : (d < -eps ? -1 : 0);
      if (direction == 0) continue;  // a still curve says nothing about phase
      const float wk = static_cast<float>(norm / (k + 1)) * w;
      const double shift = static_cast<double>(k);
      memory_[u].Lookup(
          y, direction,
          [&](double tau) {
            const double c = tau + shift;
            if (c > static_cast<double>(latest + radius_) || c < static_cast<double>(earliest))
              return;
            s.centres.push_back({c, wk});
          },
          settings_.st1_occurrences);
    }
    for (size_t c = s.centre_begin[u]; c < s.centres.size(); ++c) {
      const double centre = s.centres[c].time;
      const double whole = std::floor(centre);
      const int bin = std::min(kKernelBins - 1, static_cast<int>((centre - whole) * kKernelBins));
      const float* kernel = &kernel_[static_cast<size_t>(bin * width)];
      const int64_t base = static_cast<int64_t>(whole) - radius_;
      for (int j = 0; j < width; ++j) {
        const int64_t t = base + j;
        if (t < earliest || t > latest) continue;
        float& cell = s.st2[static_cast<size_t>(t & mask)];
        if (cell == 0.0f) s.touched.push_back(t);
        cell += s.centres[c].weight * kernel[j];
      }
    }
  }
  s.centre_begin[static_cast<size_t>(n)] = s.centres.size();

  const auto st2 = [&](int64_t t) {
    return t < earliest || t > latest ? 0.0f : s.st2[static_cast<size_t>(t & mask)];
  };

  // ---- ST3: maxima sorted by area, plus the continuations ---------------------
  s.candidates.clear();
  for (const int64_t t : s.touched) {
    const float v = st2(t);
    if (!(v > st2(t - 1) && v >= st2(t + 1))) continue;
    s.candidates.push_back({static_cast<double>(t), 0.5f * (v + st2(t + 1)), false});
  }
  const auto by_area = [](const Candidate& a, const Candidate& b) {
    return a.area != b.area ? a.area > b.area : a.time > b.time;
  };
  const size_t keep = std::min(s.candidates.size(), static_cast<size_t>(settings_.maxima));
  std::partial_sort(s.candidates.begin(), s.candidates.begin() + static_cast<std::ptrdiff_t>(keep),
                    s.candidates.end(), by_area);
  s.candidates.resize(keep);
  // Sub-step peak: the weighted mean of the kernel centres within one step
  // of the maximum (a parabola through the samples is biased towards whole
  // steps, which in autopilot locks a 27.5-step gait onto 28). One pass over
  // the centres, each finding its candidates by binary search.
  if (!s.candidates.empty()) {
    std::vector<std::pair<double, size_t>> by_time;
    for (size_t j = 0; j < s.candidates.size(); ++j) by_time.push_back({s.candidates[j].time, j});
    std::sort(by_time.begin(), by_time.end());
    std::vector<double> sum_wt(s.candidates.size(), 0.0), sum_w(s.candidates.size(), 0.0);
    for (const Centre& c : s.centres) {
      auto it =
          std::lower_bound(by_time.begin(), by_time.end(), std::make_pair(c.time - 1.0, size_t{0}));
      for (; it != by_time.end() && it->first <= c.time + 1.0; ++it) {
        const double w = static_cast<double>(c.weight);  // ST2's weights
        sum_wt[it->second] += w * c.time;
        sum_w[it->second] += w;
      }
    }
    for (size_t j = 0; j < s.candidates.size(); ++j) {
      if (sum_w[j] > 0.0) s.candidates[j].time = sum_wt[j] / sum_w[j];
    }
  }
  for (const AttentionGroup& g : r.groups) {
    const double t = g.time + 1.0;
    if (t + 1.0 > static_cast<double>(last_stored)) continue;
    const int64_t whole = static_cast<int64_t>(std::floor(t));
    const float frac = static_cast<float>(t - static_cast<double>(whole));
    const float v = st2(whole) * (1.0f - frac) + st2(whole + 1) * frac;
    Candidate cont{t, v * (1.0f + settings_.persistence), true};
    bool merged = false;
    for (Candidate& c : s.candidates) {
      if (std::fabs(c.time - t) < 0.5) {
        // The replay goes on, re-centred on the peak: a continuation alone
        // would keep the first estimate's sub-step error forever.
        c = {c.time, std::max(c.area * (1.0f + settings_.persistence), cont.area), true};
        merged = true;
        break;
      }
    }
    if (!merged) s.candidates.push_back(cont);
  }
  std::sort(s.candidates.begin(), s.candidates.end(), by_area);
  if (s.candidates.empty()) {
    r.groups.clear();
    return;  // nothing recurs yet: attention stays as it was
  }

  // The driven channels pick T among the candidates (GeneratorSettings::window).
  r.replay.clear();
  // Nothing to complete while every channel is driven (training).
  const int chosen = settings_.window > 0 && driven_count > 0 && driven_count < n
                         ? MatchDrivenWindow(r, driven, latest, earliest, s)
                         : -1;

  // ST1_i(T_j), pulled towards the related channels' (the relation matrix).
  const size_t m = s.candidates.size();
  s.scores.assign(static_cast<size_t>(n) * m, 0.0f);
  {
    std::vector<std::pair<double, size_t>> by_time;
    for (size_t j = 0; j < m; ++j) by_time.push_back({s.candidates[j].time, j});
    std::sort(by_time.begin(), by_time.end());
    const double reach = static_cast<double>(radius_);
    for (int i = 0; i < n; ++i) {
      float* row = &s.scores[static_cast<size_t>(i) * m];
      for (size_t c = s.centre_begin[static_cast<size_t>(i)];
           c < s.centre_begin[static_cast<size_t>(i) + 1]; ++c) {
        const Centre& centre = s.centres[c];
        auto it = std::lower_bound(by_time.begin(), by_time.end(),
                                   std::make_pair(centre.time - reach, size_t{0}));
        for (; it != by_time.end() && it->first <= centre.time + reach; ++it) {
          row[it->second] += centre.weight * Gauss(it->first - centre.time);
        }
      }
    }
  }
  s.pulled = s.scores;
  if (settings_.relation_weight > 0.0f) {
    // R, refreshed every 16 steps: it changes slowly and costs N^2 roots.
    if (s.relation.size() != static_cast<size_t>(n) * static_cast<size_t>(n) || steps_ % 16 == 0 ||
        &s == &predict_scratch_) {
      s.relation.resize(static_cast<size_t>(n) * static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) {
        for (int l = 0; l < n; ++l) s.relation[static_cast<size_t>(i * n + l)] = Relation(i, l);
      }
    }
    std::vector<float> sum(m);
    for (int i = 0; i < n; ++i) {
      float total = 0.0f;
      std::fill(sum.begin(), sum.end(), 0.0f);
      for (int l = 0; l < n; ++l) {
        if (l == i) continue;
        // A small prior keeps channels without learned relations in touch;
        // a driven channel weighs as it does in ST2.
        const float rel =
            s.relation[static_cast<size_t>(i) * static_cast<size_t>(n) + static_cast<size_t>(l)] +
            0.05f;
        total += rel;
        const float w = rel * (driven[static_cast<size_t>(l)] != 0 ? driven_w : 1.0f);
        for (size_t j = 0; j < m; ++j) sum[j] += w * s.scores[static_cast<size_t>(l) * m + j];
      }
      if (total <= 0.0f) continue;
      for (size_t j = 0; j < m; ++j) {
        s.pulled[static_cast<size_t>(i) * m + j] += settings_.relation_weight * sum[j] / total;
      }
    }
  }

  // divide: in area order, a channel joins the first T_j that is nearly its best.
  std::vector<int> group_of(static_cast<size_t>(n), chosen >= 0 ? chosen : 0);
  for (int i = 0; i < n && chosen < 0; ++i) {
    const float* row = &s.pulled[static_cast<size_t>(i) * m];
    const float best = *std::max_element(row, row + m);
    if (best <= 0.0f) continue;  // no evidence: the largest group
    for (size_t j = 0; j < m; ++j) {
      if (row[j] >= settings_.group_ratio * best) {
        group_of[static_cast<size_t>(i)] = static_cast<int>(j);
        break;
      }
    }
  }
  r.groups.clear();
  std::vector<int> group_index(m, -1);
  for (int i = 0; i < n; ++i) {
    const size_t j = static_cast<size_t>(group_of[static_cast<size_t>(i)]);
    if (group_index[j] < 0) {
      group_index[j] = static_cast<int>(r.groups.size());
      r.groups.push_back(
          {s.candidates[j].time, s.candidates[j].area, s.candidates[j].continued, {}});
    }
    r.groups[static_cast<size_t>(group_index[j])].channels.push_back(i);
  }
  std::sort(r.groups.begin(), r.groups.end(), [](const AttentionGroup& a, const AttentionGroup& b) {
    return a.area != b.area ? a.area > b.area : a.time > b.time;
  });

  // attention: the replay moves on by ΔT, decays, and each group's T_j is
  // raised above every other time of its channels; each total stays 1.
  const size_t max_keys = static_cast<size_t>(settings_.attention_keys);
  for (const AttentionGroup& g : r.groups) {
    for (const int i : g.channels) {
      const size_t u = static_cast<size_t>(i);
      std::vector<AttentionKey>& keys = r.attention[u];
      float top = 0.0f;
      for (AttentionKey& key : keys) {
        key.time += 1.0;
        key.value *= 1.0f - settings_.attention_decay;
        top = std::max(top, key.value);
      }
      auto it = std::find_if(keys.begin(), keys.end(), [&](const AttentionKey& key) {
        return std::fabs(key.time - g.time) < 0.5;
      });
      if (it != keys.end()) {
        it->time = g.time;
        it->value = top + 1.0f;
      } else {
        keys.push_back({g.time, top + 1.0f});
      }
      if (keys.size() > max_keys) {
        // Forget the weakest, never the one just raised (it is the largest).
        auto weakest = std::min_element(
            keys.begin(), keys.end(),
            [](const AttentionKey& a, const AttentionKey& b) { return a.value < b.value; });
        keys.erase(weakest);
      }
      float total = 0.0f;
      for (const AttentionKey& key : keys) total += key.value;
      for (AttentionKey& key : keys) key.value /= total;
      std::sort(keys.begin(), keys.end(),
                [](const AttentionKey& a, const AttentionKey& b) { return a.time < b.time; });
      const double previous = r.selected[u];
      // A jump: not the replay moving on (the re-centring moves T by
      // fractions of a step).
      r.jumped[u] = previous < 0.0 || std::fabs(g.time - (previous + 1.0)) > 0.5 ? 1 : 0;
      r.selected[u] = g.time;
    }
  }
}

int Generator::MatchDrivenWindow(Recent& r, std::span<const uint8_t> driven, int64_t latest,
                                 int64_t earliest, Scratch& s) const {
  const int n = channel_count();
  const int window = settings_.window;
  // The query: the driven channels' last `window` committed samples
  // f_i(Tc - k), shorter where the history is.
  s.query_channels.clear();
  for (int i = 0; i < n; ++i) {
    if (driven[static_cast<size_t>(i)] != 0) s.query_channels.push_back(i);
  }
  s.query.assign(s.query_channels.size() * static_cast<size_t>(window), 0.0f);
  int length = static_cast<int>(std::min<int64_t>(window, r.now + 1));
  for (size_t q = 0; q < s.query_channels.size(); ++q) {
    const SegmentMemory& m = memory_[static_cast<size_t>(s.query_channels[q])];
    for (int k = 0; k < length; ++k) {
      const std::optional<float> v = m.ValueAt(static_cast<double>(r.now - k));
      if (!v) {
        length = k;  // a forgotten sample: the window ends there
        break;
      }
      s.query[q * static_cast<size_t>(window) + static_cast<size_t>(k)] = *v;
    }
  }
  if (length == 0 || s.query_channels.empty()) return -1;
  // The distance at t, or infinity once it passes `limit` (only a
  // candidate's best place survives, so a worse one need not be finished).
  const auto distance = [&](double t, float limit) {
    if (t > static_cast<double>(latest) || t - (length - 1) < static_cast<double>(earliest)) {
      return std::numeric_limits<float>::infinity();
    }
    float d = 0.0f;
    for (size_t q = 0; q < s.query_channels.size(); ++q) {
      const SegmentMemory& m = memory_[static_cast<size_t>(s.query_channels[q])];
      const float* query = &s.query[q * static_cast<size_t>(window)];
      for (int k = 0; k < length; ++k) {
        const std::optional<float> v = m.ValueAt(t - k);
        if (!v) return std::numeric_limits<float>::infinity();
        const float e = query[k] - *v;
        d += e * e;
      }
      if (d > limit) return std::numeric_limits<float>::infinity();
    }
    return d;
  };
  // Each candidate moved to its best place within ±1 step: ST2's maxima are
  // where channels cross the same values, not where the curves lie closest.
  struct Scored {
    double time;
    float distance;
    int candidate;
  };
  std::vector<Scored> scored;
  for (size_t j = 0; j < s.candidates.size(); ++j) {
    Scored best{s.candidates[j].time, std::numeric_limits<float>::infinity(), static_cast<int>(j)};
    for (const double delta : {0.0, -1.0, -0.5, 0.5, 1.0}) {
      const double t = s.candidates[j].time + delta;
      const float d = distance(t, best.distance);
      if (d < best.distance) best = {t, d, static_cast<int>(j)};
    }
    if (std::isfinite(best.distance)) scored.push_back(best);
  }
  if (scored.empty()) return -1;
  std::sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.time > b.time;
  });
  float total = 0.0f;
  for (const Scored& c : scored) {
    if (r.replay.size() == static_cast<size_t>(settings_.blend)) break;
    const bool seen = std::any_of(r.replay.begin(), r.replay.end(), [&](const ReplayTime& p) {
      return std::fabs(p.time - c.time) < 0.5;
    });
    if (seen) continue;
    // 1 / distance, as nearest-neighbour matching weighs its k best; the
    // epsilon keeps an exact repeat finite.
    const float w = 1.0f / (c.distance + 1e-6f);
    r.replay.push_back({c.time, w, c.distance});
    total += w;
  }
  for (ReplayTime& p : r.replay) p.weight /= total;
  s.candidates[static_cast<size_t>(scored.front().candidate)].time = scored.front().time;
  return scored.front().candidate;
}

float Generator::Gauss(double d) const {
  // exp(-d^2 / 2 sigma^2) for |d| <= radius, interpolated from the table.
  const double x = std::fabs(d) * kGaussBins / radius_;
  const size_t i = std::min(static_cast<size_t>(x), static_cast<size_t>(kGaussBins - 1));
  const float f = static_cast<float>(x - static_cast<double>(i));
  return gauss_[i] + (gauss_[i + 1] - gauss_[i]) * f;
}

float Generator::KernelSum(const Scratch& s, int channel, double t) const {
  if (s.centre_begin.size() <= static_cast<size_t>(channel) + 1) return 0.0f;
  const double reach = static_cast<double>(radius_);
  float sum = 0.0f;
  for (size_t c = s.centre_begin[static_cast<size_t>(channel)];
       c < s.centre_begin[static_cast<size_t>(channel) + 1]; ++c) {
    const double d = t - s.centres[c].time;
    if (d > reach || d < -reach) continue;
    sum += s.centres[c].weight * Gauss(d);
  }
  return sum;
}

std::span<const AttentionKey> Generator::attention(int channel) const {
  return recent_.attention[static_cast<size_t>(channel)];
}

float Generator::St2At(int64_t t) const {
  const int64_t span = settings_.max_span;
  if (scratch_.st2.empty() || t > scratch_.latest || t < 0 || t <= steps_ - span) return 0.0f;
  return scratch_.st2[static_cast<size_t>(t & static_cast<int64_t>(scratch_.st2.size() - 1))];
}

float Generator::St1At(int channel, double t) const {
  return KernelSum(scratch_, channel, t);
}

float Generator::Relation(int i, int j) const {
  const size_t n = channels_.size();
  const uint32_t bi = bends_[static_cast<size_t>(i)], bj = bends_[static_cast<size_t>(j)];
  if (i == j) return 1.0f;
  if (bi == 0 || bj == 0) return 0.0f;
  // Co-occurrence beyond chance: two channels bending independently meet
  // within the ±1-step window b_i b_j 3 / steps times.
  const double co = co_bends_[static_cast<size_t>(i) * n + static_cast<size_t>(j)];
  const double both = std::sqrt(static_cast<double>(bi) * static_cast<double>(bj));
  const double chance = static_cast<double>(bi) * static_cast<double>(bj) * 3.0 /
                        static_cast<double>(std::max<int64_t>(steps_, 1));
  if (both <= chance) return 0.0f;
  return static_cast<float>(std::clamp((co - chance) / (both - chance), 0.0, 1.0));
}

size_t Generator::MemoryBytes() const {
  size_t bytes =
      co_bends_.capacity() * sizeof(uint32_t) + recent_.frames.capacity() * sizeof(float);
  for (const SegmentMemory& m : memory_) bytes += m.MemoryBytes();
  for (const Scratch* s : {&scratch_, static_cast<const Scratch*>(&predict_scratch_)}) {
    bytes += s->centres.capacity() * sizeof(Centre) + s->st2.capacity() * sizeof(float) +
             s->touched.capacity() * sizeof(int64_t) + s->scores.capacity() * sizeof(float) * 2;
  }
  return bytes;
}

Generator::State Generator::SaveState() const {
  State s;
  s.steps = steps_;
  s.memory = memory_;
  s.recent_frames.assign(
      recent_.frames.begin(),
      recent_.frames.begin() +
          static_cast<std::ptrdiff_t>(static_cast<size_t>(recent_.count) * channels_.size()));
  s.recent_count = recent_.count;
  s.driven = recent_.driven;
  s.attention = recent_.attention;
  s.selected = recent_.selected;
  s.offset = recent_.offset;
  s.jumped = recent_.jumped;
  s.groups = recent_.groups;
  s.replay = recent_.replay;
  s.co_bends = co_bends_;
  s.bends = bends_;
  s.last_bend = last_bend_;
  return s;
}

void Generator::LoadState(State s) {
  const size_t n = channels_.size();
  steps_ = s.steps;
  memory_ = std::move(s.memory);
  recent_.frames.assign(n * static_cast<size_t>(settings_.maxlen + 2), 0.0f);
  std::copy(s.recent_frames.begin(), s.recent_frames.end(), recent_.frames.begin());
  recent_.count = s.recent_count;
  recent_.driven = std::move(s.driven);
  recent_.attention = std::move(s.attention);
  recent_.selected = std::move(s.selected);
  recent_.offset = std::move(s.offset);
  recent_.jumped = std::move(s.jumped);
  recent_.groups = std::move(s.groups);
  recent_.replay = std::move(s.replay);
  recent_.now = steps_ - 1;
  co_bends_ = std::move(s.co_bends);
  bends_ = std::move(s.bends);
  last_bend_ = std::move(s.last_bend);
  observed_ = false;
  // The ST buffers are derived: recompute them as the last step left them.
  scratch_ = Scratch{};
  if (steps_ > 0) {
    Recent copy = recent_;
    Simulate(copy, recent_.driven, scratch_);
  }
}

}  // namespace kinevo::learn::mogen
