// Curve: keys, Blender's handle types, evaluation and sequential sampling.
//
// Sections:
//   1. Key helpers
//   2. Storage (shared, copy on write; keyed or sampled) and editing
//   3. RecalculateHandles (free, aligned, vector, auto, auto-clamped)
//   4. Evaluation (search, segments, extrapolation)
//   5. Bezier segment solver
//   6. CurveCursor
#include "core/curve/curve.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <atomic>
#include <limits>
#include <mutex>

#include <glm/geometric.hpp>

namespace kinevo::core {
namespace {

// Keys closer than this in time are the same key (InsertKey replaces).
constexpr float kSameTime = 1e-6f;
// Handle length of a lone key's auto and vector handles: with no neighbour
// there is no segment to take a third of, so the editor gets a grabbable,
// flat handle instead.
constexpr float kLoneHandleLength = 1.0f / 3.0f;
// Below this horizontal extent (s) a handle says nothing about the slope.
constexpr float kTinyTime = 1e-9f;

glm::vec2 Position(const Key& k) {
  return {k.time, k.value};
}

bool IsAuto(HandleType type) {
  return type == HandleType::kAuto || type == HandleType::kAutoClamped;
}

// Stable sort, then drop keys that share a time with the next one (the later
// key in the input wins, as repeated InsertKey would do).
void SortAndMerge(std::vector<Key>& keys) {
  // Already strictly increasing by more than kSameTime (every importer's and
  // the exporter's output): nothing to sort or merge, and no copies of a
  // capture's keys to allocate. NaN times fail the test and take the full path.
  bool increasing = true;
  for (size_t i = 1; i < keys.size() && increasing; ++i) {
    increasing = keys[i].time - keys[i - 1].time > kSameTime;
  }
  if (increasing) return;
  // NaN times (bad input, which ValidateClip reports) sort last instead of
  // breaking the comparator's strict weak order.
  std::stable_sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return a.time < b.time || (!std::isnan(a.time) && std::isnan(b.time));
  });
  std::vector<Key> merged;
  merged.reserve(keys.size());
  for (const Key& k : keys) {
    if (!merged.empty() && k.time - merged.back().time <= kSameTime) {
      merged.back() = k;
    } else {
      merged.push_back(k);
    }
  }
  keys = std::move(merged);
}

// Makes `slave` point away from `master` through p, keeping its own length.
// Leaves it alone when already collinear (so recalculation is idempotent) or
// when either handle has no length (no direction to follow).
void AlignHandle(glm::vec2 p, glm::vec2 master, glm::vec2& slave) {
  const glm::vec2 d = master - p;
  const glm::vec2 s = slave - p;
  const float ld = glm::length(d);
  const float ls = glm::length(s);
  if (!(ld > 0.0f) || !(ls > 0.0f)) return;
  const float cross = d.x * s.y - d.y * s.x;
  if (std::abs(cross) <= 1e-6f * ld * ls && glm::dot(d, s) < 0.0f) return;
  slave = p - d * (ls / ld);
}

// Shrinks handle h of key p along its own direction until its time is within
// `limit` (a neighbour key's time), so the segment stays a function of time
// and the tangent's slope is kept. `sign` is -1 for a left handle, +1 right.
void ClampHandleTime(glm::vec2 p, float limit, float sign, glm::vec2& h) {
  const float reach = sign * (h.x - p.x);
  const float room = sign * (limit - p.x);
  if (reach <= room) return;
  const float scale = room / reach;
  h = p + (h - p) * scale;
  h.x = limit;
}

// Slope used by linear extrapolation before the first key: flat for a
// constant first segment, the chord for linear and eased ones, the key's
// outer handle for bezier (then its inner handle, then the chord).
float StartSlope(const std::vector<Key>& keys) {
  const Key& a = keys[0];
  const Key& b = keys[1];
  const float chord = (b.value - a.value) / (b.time - a.time);
  switch (a.interpolation) {
    case Interpolation::kConstant:
      return 0.0f;
    case Interpolation::kLinear:
    case Interpolation::kEasing:
      return chord;
    case Interpolation::kBezier:
      if (a.time - a.left_handle.x > kTinyTime) {
        return (a.value - a.left_handle.y) / (a.time - a.left_handle.x);
      }
      if (a.right_handle.x - a.time > kTinyTime) {
        return (a.right_handle.y - a.value) / (a.right_handle.x - a.time);
      }
      return chord;
  }
  return chord;
}

// Same after the last key; the last segment's interpolation (the second-last
// key's) decides.
float EndSlope(const std::vector<Key>& keys) {
  const Key& a = keys[keys.size() - 2];
  const Key& b = keys.back();
  const float chord = (b.value - a.value) / (b.time - a.time);
  switch (a.interpolation) {
    case Interpolation::kConstant:
      return 0.0f;
    case Interpolation::kLinear:
    case Interpolation::kEasing:
      return chord;
    case Interpolation::kBezier:
      if (b.right_handle.x - b.time > kTinyTime) {
        return (b.right_handle.y - b.value) / (b.right_handle.x - b.time);
      }
      if (b.time - b.left_handle.x > kTinyTime) {
        return (b.value - b.left_handle.y) / (b.time - b.left_handle.x);
      }
      return chord;
  }
  return chord;
}

// Outside [first, last]: returns true and sets *value for constant and linear
// extrapolation; for cycle, maps t into the key range and returns false.
// Requires at least two keys.
bool Extrapolate(const std::vector<Key>& keys, Extrapolation mode, float& t, float* value) {
  const Key& first = keys.front();
  const Key& last = keys.back();
  if (t >= first.time && t <= last.time) return false;
  switch (mode) {
    case Extrapolation::kConstant:
      *value = t < first.time ? first.value : last.value;
      return true;
    case Extrapolation::kLinear:
      *value = t < first.time ? first.value + StartSlope(keys) * (t - first.time)
                              : last.value + EndSlope(keys) * (t - last.time);
      return true;
    case Extrapolation::kCycle: {
      // The key range repeats with period last - first (Blender's Cycles
      // modifier, "repeat motion": values repeat, no offset).
      const double period = static_cast<double>(last.time) - first.time;
      double r = std::fmod(static_cast<double>(t) - first.time, period);
      if (r < 0.0) r += period;
      t = std::min(static_cast<float>(first.time + r), last.time);
      return false;
    }
  }
  return false;
}

// Resolves key i's handles as RecalculateHandles does (Blender's rules, in
// section 3), reading the n key positions through pos(j). Only key i's
// handles change, and they depend on positions alone, so the keyed and the
// sampled forms share this one definition.
template <class Pos>
void ResolveKeyHandles(Key& k, int i, int n, const Pos& pos, Extrapolation extrapolation) {
  const glm::vec2 p = pos(i);
  const bool cyclic = extrapolation == Extrapolation::kCycle && n >= 2 && pos(n - 1).x > pos(0).x;
  if (n == 1) {
    if (IsAuto(k.left_type) || k.left_type == HandleType::kVector) {
      k.left_handle = p - glm::vec2(kLoneHandleLength, 0.0f);
    }
    if (IsAuto(k.right_type) || k.right_type == HandleType::kVector) {
      k.right_handle = p + glm::vec2(kLoneHandleLength, 0.0f);
    }
  } else {
    const glm::vec2 wrap = pos(n - 1) - pos(0);
    const bool is_end = i == 0 || i == n - 1;
    glm::vec2 prev, next;
    if (i > 0) {
      prev = pos(i - 1);
    } else if (cyclic) {
      prev = pos(n - 2) - wrap;
    } else {
      prev = 2.0f * p - pos(1);
    }
    if (i < n - 1) {
      next = pos(i + 1);
    } else if (cyclic) {
      next = pos(1) + wrap;
    } else {
      next = 2.0f * p - pos(n - 2);
    }
    const float dx_a = p.x - prev.x;
    const float dx_b = next.x - p.x;

    if (IsAuto(k.left_type) || IsAuto(k.right_type)) {
      const float sa = (p.y - prev.y) / dx_a;
      const float sb = (next.y - p.y) / dx_b;
      float m = 0.5f * (sa + sb);
      const bool real_neighbours = !is_end || cyclic;
      if (is_end && !cyclic && extrapolation == Extrapolation::kConstant) m = 0.0f;
      // Clamping needs both neighbours real (as in Blender); a mirrored
      // neighbour never makes an overshoot anyway.
      const bool clamp = real_neighbours && (k.left_type == HandleType::kAutoClamped ||
                                             k.right_type == HandleType::kAutoClamped);
      if (clamp) {
        const float d1 = prev.y - p.y;
        const float d2 = next.y - p.y;
        if ((d1 <= 0.0f && d2 <= 0.0f) || (d1 >= 0.0f && d2 >= 0.0f)) {
          m = 0.0f;
        } else {
          const float limit = 3.0f * std::min(std::abs(sa), std::abs(sb));
          m = std::clamp(m, -limit, limit);
        }
      }
      if (IsAuto(k.left_type)) k.left_handle = p - (dx_a / 3.0f) * glm::vec2(1.0f, m);
      if (IsAuto(k.right_type)) k.right_handle = p + (dx_b / 3.0f) * glm::vec2(1.0f, m);
    }
    if (k.left_type == HandleType::kVector) k.left_handle = p + (prev - p) / 3.0f;
    if (k.right_type == HandleType::kVector) k.right_handle = p + (next - p) / 3.0f;
  }

  // A handle on the wrong side of its key in time cannot be shrunk into
  // place; it is pulled onto the key's time (as Blender does) before
  // aligning, so an aligned partner follows the corrected direction.
  if (k.left_handle.x > k.time) k.left_handle.x = k.time;
  if (k.right_handle.x < k.time) k.right_handle.x = k.time;

  if (k.left_type == HandleType::kAligned && k.right_type != HandleType::kAligned) {
    AlignHandle(p, k.right_handle, k.left_handle);
  } else if (k.right_type == HandleType::kAligned && k.left_type != HandleType::kAligned) {
    AlignHandle(p, k.left_handle, k.right_handle);
  } else if (k.left_type == HandleType::kAligned) {
    AlignHandle(p, k.right_handle, k.left_handle);
  }

  if (i > 0) ClampHandleTime(p, pos(i - 1).x, -1.0f, k.left_handle);
  if (i < n - 1) ClampHandleTime(p, pos(i + 1).x, 1.0f, k.right_handle);
}

// A key the sampled form can hold: linear, default easing, auto-clamped
// handles (their positions follow from the key positions), finite.
bool IsPlainLinear(const Key& k) {
  return k.interpolation == Interpolation::kLinear && k.easing == Easing{} &&
         k.left_type == HandleType::kAutoClamped && k.right_type == HandleType::kAutoClamped &&
         std::isfinite(k.time) && std::isfinite(k.value);
}

// Sample times strictly increase by more than kSameTime (so the sampled form
// keeps the keyed form's invariant) and are finite.
bool SampleTimesValid(float start, float rate, size_t n) {
  if (!std::isfinite(start) || !(rate > 0.0f) || !std::isfinite(rate)) return false;
  float prev = Curve::SampleTime(start, rate, 0);
  for (size_t i = 1; i < n; ++i) {
    const float t = Curve::SampleTime(start, rate, i);
    if (!std::isfinite(t) || !(t - prev > kSameTime)) return false;
    prev = t;
  }
  return true;
}

// The rate at which `keys` (sorted, at least two) are exactly one sample
// apart from the first, or 0 when they are not. Importers and Bake compute
// frame times as start + f / rate in double, rounded once; the rate is
// recovered from the span and tried as computed, as an integer and to a
// thousandth (29.97).
float SampleRateOf(const std::vector<Key>& keys) {
  const size_t n = keys.size();
  const double span = static_cast<double>(keys.back().time) - keys.front().time;
  if (!(span > 0.0)) return 0.0f;
  const double raw = static_cast<double>(n - 1) / span;
  const float start = keys.front().time;
  for (const double candidate : {std::round(raw), std::round(raw * 1000.0) / 1000.0, raw}) {
    const float rate = static_cast<float>(candidate);
    if (!(rate > 0.0f) || !std::isfinite(rate)) continue;
    // A few probes first: most curves that do not qualify fail one of them.
    if (Curve::SampleTime(start, rate, n - 1) != keys.back().time ||
        Curve::SampleTime(start, rate, n / 2) != keys[n / 2].time) {
      continue;
    }
    bool all = true;
    for (size_t i = 1; i < n && all; ++i) all = Curve::SampleTime(start, rate, i) == keys[i].time;
    if (all) return rate;
  }
  return 0.0f;
}

}  // namespace

// The shared representation. Immutable once shared: a curve writes to it
// only through Own(), which copies it first when anyone else holds it.
struct Curve::Rep {
  Extrapolation extrapolation = Extrapolation::kConstant;
  // Keyed form.
  std::vector<Key> keys;
  // segments[i] solves the segment from key i to key i+1 (only meaningful
  // when key i's interpolation is kBezier; empty when no key is bezier).
  std::vector<BezierSolver> segments;
  // Sampled form: key i is (SampleTime(start, rate, i), values[i]).
  bool sampled = false;
  float start = 0.0f;
  float rate = 0.0f;
  std::vector<float> values;
  // Sampled form: keys() built on first use, under `expanded_once` (a
  // snapshot on a worker and the UI may ask at once).
  mutable std::once_flag expanded_once;
  mutable std::vector<Key> expanded;

  Rep() = default;
  // Copies the keys, never the on-demand vector (the copy is about to change).
  Rep(const Rep& o)
      : extrapolation(o.extrapolation),
        keys(o.keys),
        segments(o.segments),
        sampled(o.sampled),
        start(o.start),
        rate(o.rate),
        values(o.values) {}
  Rep& operator=(const Rep&) = delete;

  int Count() const { return static_cast<int>(sampled ? values.size() : keys.size()); }
  float Time(int i) const { return sampled ? SampleTime(start, rate, i) : keys[i].time; }
  float Value(int i) const { return sampled ? values[i] : keys[i].value; }
  // Sampled form: key i with its handles resolved.
  Key SampledKey(int i) const {
    Key k = MakeKey(Time(i), values[i], Interpolation::kLinear);
    ResolveKeyHandles(
        k, i, Count(), [this](int j) { return glm::vec2(Time(j), values[j]); }, extrapolation);
    return k;
  }
  // Keyed form: every key's handles, then the bezier solvers.
  void Resolve();
};

// ---------------------------------------------------------------------------
// 1. Key helpers

Key MakeKey(float time, float value, Interpolation interpolation) {
  Key k;
  k.time = time;
  k.value = value;
  k.interpolation = interpolation;
  k.left_handle = {time, value};
  k.right_handle = {time, value};
  return k;
}

Key MakeEasedKey(float time, float value, Easing easing) {
  Key k = MakeKey(time, value, Interpolation::kEasing);
  k.easing = easing;
  return k;
}

// ---------------------------------------------------------------------------
// 2. Storage and editing

namespace {
const std::vector<Key>& NoKeys() {
  static const std::vector<Key> none;
  return none;
}
}  // namespace

Curve::Curve(std::vector<Key> keys) {
  if (keys.empty()) return;
  SortAndMerge(keys);
  auto rep = std::make_shared<Rep>();
  const bool plain = keys.size() >= static_cast<size_t>(kMinSampledKeys) &&
                     std::all_of(keys.begin(), keys.end(), IsPlainLinear);
  if (const float rate = plain ? SampleRateOf(keys) : 0.0f; rate > 0.0f) {
    rep->sampled = true;
    rep->start = keys.front().time;
    rep->rate = rate;
    rep->values.resize(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) rep->values[i] = keys[i].value;
  } else {
    rep->keys = std::move(keys);
    rep->Resolve();
  }
  rep_ = std::move(rep);
}

Curve Curve::Sampled(float start, float rate, std::vector<float> values) {
  const bool finite =
      std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
  if (values.size() >= static_cast<size_t>(kMinSampledKeys) && finite &&
      SampleTimesValid(start, rate, values.size())) {
    Curve c;
    auto rep = std::make_shared<Rep>();
    rep->sampled = true;
    rep->start = start;
    rep->rate = rate;
    rep->values = std::move(values);
    c.rep_ = std::move(rep);
    return c;
  }
  std::vector<Key> keys;
  keys.reserve(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    keys.push_back(MakeKey(SampleTime(start, rate, i), values[i], Interpolation::kLinear));
  }
  return Curve(std::move(keys));
}

bool Curve::IsSampled() const {
  return rep_ && rep_->sampled;
}
float Curve::SampleStart() const {
  return IsSampled() ? rep_->start : 0.0f;
}
float Curve::SampleRate() const {
  return IsSampled() ? rep_->rate : 0.0f;
}
size_t Curve::KeyBytes() const {
  if (!rep_) return 0;
  return rep_->sampled
             ? rep_->values.size() * sizeof(float)
             : rep_->keys.size() * sizeof(Key) + rep_->segments.size() * sizeof(BezierSolver);
}

const std::vector<Key>& Curve::keys() const {
  if (!rep_) return NoKeys();
  if (!rep_->sampled) return rep_->keys;
  const Rep& r = *rep_;
  std::call_once(r.expanded_once, [&r] {
    r.expanded.resize(r.values.size());
    for (int i = 0; i < r.Count(); ++i) r.expanded[i] = r.SampledKey(i);
  });
  return r.expanded;
}

int Curve::KeyCount() const {
  return rep_ ? rep_->Count() : 0;
}

Key Curve::key(int i) const {
  assert(i >= 0 && i < KeyCount());
  return rep_->sampled ? rep_->SampledKey(i) : rep_->keys[i];
}
float Curve::KeyTime(int i) const {
  assert(i >= 0 && i < KeyCount());
  return rep_->Time(i);
}
float Curve::KeyValue(int i) const {
  assert(i >= 0 && i < KeyCount());
  return rep_->Value(i);
}

Extrapolation Curve::extrapolation() const {
  return rep_ ? rep_->extrapolation : Extrapolation::kConstant;
}

void Curve::set_extrapolation(Extrapolation e) {
  if (e == extrapolation()) return;  // what every project load does per channel
  if (IsSampled()) {
    // A fresh copy: keys() built for the old extrapolation would be stale
    // (the end keys' auto handles depend on it).
    auto rep = std::make_shared<Rep>(*rep_);
    rep->extrapolation = e;
    rep_ = std::move(rep);
    return;
  }
  Own().extrapolation = e;
  RecalculateHandles();
}

Curve::Rep& Curve::Own() {
  if (!rep_) {
    rep_ = std::make_shared<Rep>();
  } else if (rep_.use_count() > 1) {
    rep_ = std::make_shared<Rep>(*rep_);
  } else {
    // The last other owner (a snapshot on a worker thread) released it with
    // a release decrement; this pairs with it before we write.
    std::atomic_thread_fence(std::memory_order_acquire);
  }
  // Every Rep is made non-const by make_shared; only sharing makes it read-only.
  return const_cast<Rep&>(*rep_);
}

Curve::Rep& Curve::OwnKeys() {
  Rep& r = Own();
  if (r.sampled) {
    std::vector<Key> keys(r.values.size());
    for (int i = 0; i < r.Count(); ++i) keys[i] = r.SampledKey(i);
    r.sampled = false;
    r.values = {};
    r.expanded = {};
    r.keys = std::move(keys);
    r.segments.clear();  // all linear: no bezier solvers
  }
  return r;
}

void Curve::Clear() {
  const Extrapolation e = extrapolation();
  rep_.reset();
  if (e != Extrapolation::kConstant) Own().extrapolation = e;
}

int Curve::InsertKey(const Key& key) {
  Rep& r = OwnKeys();
  std::vector<Key>& keys = r.keys;
  auto it = std::lower_bound(keys.begin(), keys.end(), key.time,
                             [](const Key& k, float t) { return k.time < t; });
  int index = static_cast<int>(it - keys.begin());
  if (index < static_cast<int>(keys.size()) && keys[index].time - key.time <= kSameTime) {
    keys[index] = key;
  } else if (index > 0 && key.time - keys[index - 1].time <= kSameTime) {
    --index;
    keys[index] = key;
  } else {
    keys.insert(it, key);
  }
  r.Resolve();
  return index;
}

int Curve::SetKey(int i, const Key& key) {
  assert(i >= 0 && i < KeyCount());
  Rep& r = OwnKeys();
  r.keys.erase(r.keys.begin() + i);
  // Re-inserting keeps the invariant: a key moved onto another key's time
  // replaces it, exactly like inserting there.
  return InsertKey(key);
}

void Curve::RemoveKey(int i) {
  assert(i >= 0 && i < KeyCount());
  Rep& r = OwnKeys();
  r.keys.erase(r.keys.begin() + i);
  r.Resolve();
}

int Curve::MoveHandle(int i, bool left, glm::vec2 position) {
  assert(i >= 0 && i < KeyCount());
  Rep& r = OwnKeys();
  Key& k = r.keys[i];
  HandleType& moved = left ? k.left_type : k.right_type;
  HandleType& other = left ? k.right_type : k.left_type;
  // Blender: grabbing an auto handle makes the pair aligned (the tangent stays
  // smooth); grabbing a vector handle frees it.
  if (IsAuto(moved)) {
    moved = HandleType::kAligned;
    other = HandleType::kAligned;
  } else if (moved == HandleType::kVector) {
    moved = HandleType::kFree;
  }
  (left ? k.left_handle : k.right_handle) = position;
  // The moved handle leads; an aligned partner follows it.
  const glm::vec2 p = Position(k);
  if (other == HandleType::kAligned) {
    if (left) {
      if (k.left_handle.x > k.time) k.left_handle.x = k.time;
      AlignHandle(p, k.left_handle, k.right_handle);
    } else {
      if (k.right_handle.x < k.time) k.right_handle.x = k.time;
      AlignHandle(p, k.right_handle, k.left_handle);
    }
  }
  r.Resolve();
  return i;
}

bool Curve::operator==(const Curve& other) const {
  if (rep_ == other.rep_) return true;
  if (extrapolation() != other.extrapolation()) return false;
  const int n = KeyCount();
  if (n != other.KeyCount()) return false;
  if (n == 0) return true;
  if (IsSampled() && other.IsSampled() && rep_->start == other.rep_->start &&
      rep_->rate == other.rep_->rate) {
    return rep_->values == other.rep_->values;
  }
  if (!IsSampled() && !other.IsSampled()) return rep_->keys == other.rep_->keys;
  for (int i = 0; i < n; ++i) {
    if (key(i) != other.key(i)) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------
// 3. RecalculateHandles
//
// Blender's F-curve rules (BKE_nurb_handle_calc with the "continuous
// acceleration" handle length), restated:
//   - Neighbours: the previous and next keys. At the ends of a non-cyclic
//     curve the missing neighbour is the mirror of the present one through the
//     key; a cyclic curve wraps to the key before the last (after the first),
//     offset by one period.
//   - auto: slope m = mean of the slopes to the two neighbours; each handle
//     spans a third of its segment's time, so with auto handles on both ends
//     of a segment x(u) is linear in u.
//   - auto-clamped: m = 0 where the key is a local extreme or equals a
//     neighbour; elsewhere |m| is limited so neither handle passes the
//     neighbour's value (the curve never overshoots the keys).
//   - first/last keys with auto handles: flat under constant extrapolation
//     (Blender's automatic ease in/out), the end segment's slope otherwise.
//   - vector: a third of the way toward the neighbour key.
//   - aligned: rotated to stay collinear with the opposite handle, keeping its
//     own length (when both are aligned the left follows the right).
//   - every handle's time is kept inside its segment, shrinking the handle
//     along its direction.

void Curve::RecalculateHandles() {
  // The sampled form's handles follow from its keys each time they are read.
  if (!rep_ || rep_->sampled) return;
  Own().Resolve();
}

void Curve::Rep::Resolve() {
  const int n = static_cast<int>(keys.size());
  if (n == 0) {
    segments.clear();
    return;
  }
  const auto pos = [this](int j) { return Position(keys[j]); };
  for (int i = 0; i < n; ++i) ResolveKeyHandles(keys[i], i, n, pos, extrapolation);

  // Solvers are only read for bezier segments; a curve without any keeps
  // none, which saves 88 bytes per key to allocate and fill.
  if (std::none_of(keys.begin(), keys.end() - 1,
                   [](const Key& k) { return k.interpolation == Interpolation::kBezier; })) {
    segments.clear();
    return;
  }
  segments.resize(static_cast<size_t>(n - 1));
  for (int i = 0; i + 1 < n; ++i) {
    segments[i] = BezierSolver::Make(Position(keys[i]), keys[i].right_handle,
                                     keys[i + 1].left_handle, Position(keys[i + 1]));
  }
}

// ---------------------------------------------------------------------------
// 4. Evaluation

namespace {

// Extrapolate() for the sampled form: every segment is linear, so the slopes
// beyond the ends are the end chords.
bool ExtrapolateSampled(float first_time, float last_time, float first_value, float second_time,
                        float second_value, float before_last_time, float before_last_value,
                        float last_value, Extrapolation mode, float& t, float* value) {
  if (t >= first_time && t <= last_time) return false;
  switch (mode) {
    case Extrapolation::kConstant:
      *value = t < first_time ? first_value : last_value;
      return true;
    case Extrapolation::kLinear:
      *value = t < first_time ? first_value + (second_value - first_value) /
                                                  (second_time - first_time) * (t - first_time)
                              : last_value + (last_value - before_last_value) /
                                                 (last_time - before_last_time) * (t - last_time);
      return true;
    case Extrapolation::kCycle: {
      const double period = static_cast<double>(last_time) - first_time;
      double r = std::fmod(static_cast<double>(t) - first_time, period);
      if (r < 0.0) r += period;
      t = std::min(static_cast<float>(first_time + r), last_time);
      return false;
    }
  }
  return false;
}

}  // namespace

float Curve::Evaluate(float t) const {
  const int n = KeyCount();
  if (n == 0) return 0.0f;
  const Rep& r = *rep_;
  if (n == 1) return r.Value(0);
  float value;
  if (r.sampled) {
    if (ExtrapolateSampled(r.Time(0), r.Time(n - 1), r.values[0], r.Time(1), r.values[1],
                           r.Time(n - 2), r.values[n - 2], r.values[n - 1], r.extrapolation, t,
                           &value)) {
      return value;
    }
  } else if (Extrapolate(r.keys, r.extrapolation, t, &value)) {
    return value;
  }
  return EvaluateSegment(FindSegment(t), t);
}

int Curve::FindSegment(float t) const {
  const int n = KeyCount();
  if (n < 2) return -1;
  const Rep& r = *rep_;
  if (r.sampled) {
    // The frame index from the rate, then corrected by the exact sample
    // times so the segment is the one the keyed search would find.
    const double f = (static_cast<double>(t) - r.start) * r.rate;
    int s = f > 0.0 ? static_cast<int>(std::min(f, static_cast<double>(n - 2))) : 0;
    while (s < n - 2 && r.Time(s + 1) <= t) ++s;
    while (s > 0 && r.Time(s) > t) --s;
    return s;
  }
  // The last segment start i in [0, n-2] with keys[i].time <= t (0 if none).
  int lo = 0;
  int hi = n - 2;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (r.keys[mid].time <= t) {
      lo = mid;
    } else {
      hi = mid - 1;
    }
  }
  return lo;
}

// Flattened (the bezier solver inlined): sampling a whole curve (Bake,
// CurveCursor, the GA's genes) calls this once per sample, and the solver's
// own call was a third of that cost.
[[gnu::flatten]] float Curve::EvaluateSegment(int i, float t) const {
  assert(i >= 0 && i + 1 < KeyCount());
  const Rep& r = *rep_;
  if (r.sampled) {
    const float ta = r.Time(i);
    const float tb = r.Time(i + 1);
    if (!(t > ta)) return r.values[i];
    if (t >= tb) return r.values[i + 1];
    const float u = (t - ta) / (tb - ta);
    return r.values[i] + (r.values[i + 1] - r.values[i]) * u;
  }
  const Key& a = r.keys[i];
  const Key& b = r.keys[i + 1];
  if (!(t > a.time)) return a.value;  // also NaN: a defined value, not garbage
  if (t >= b.time) return b.value;
  switch (a.interpolation) {
    case Interpolation::kConstant:
      return a.value;
    case Interpolation::kLinear: {
      const float u = (t - a.time) / (b.time - a.time);
      return a.value + (b.value - a.value) * u;
    }
    case Interpolation::kBezier:
      return static_cast<float>(r.segments[i].Solve(t));
    case Interpolation::kEasing: {
      const float u = (t - a.time) / (b.time - a.time);
      return a.value + (b.value - a.value) * Ease(a.easing, u);
    }
  }
  return a.value;
}

// ---------------------------------------------------------------------------
// 5. Bezier segment solver
//
// x(u) is monotone when both handles' times lie in [x0, x3] (the Bernstein
// coefficients of x' are a = x1-x0 >= 0, b = x2-x1, c = x3-x2 >= 0 and one can
// show b^2 <= ac there), so x(u) = t has one root, bracketed in [0, 1]. Newton
// from the chord guess converges in one step for auto handles (x linear in u)
// and in a few otherwise; a step leaving the bracket, or a flat x', falls back
// to bisection, so the solve always terminates.

Curve::BezierSolver Curve::BezierSolver::Make(glm::vec2 p0, glm::vec2 p1, glm::vec2 p2,
                                              glm::vec2 p3) {
  BezierSolver b;
  b.x0 = p0.x;
  const double span = static_cast<double>(p3.x) - b.x0;
  b.inv_span = span > 0.0 ? 1.0 / span : 0.0;
  const double x1 = (p1.x - b.x0) * b.inv_span;
  const double x2 = (p2.x - b.x0) * b.inv_span;
  b.cx = 3.0 * x1;
  b.bx = 3.0 * (x2 - 2.0 * x1);
  b.ax = 1.0 + 3.0 * (x1 - x2);
  // Auto handles sit at the thirds of the span, where x(u) = u exactly. Their
  // stored float times round off the thirds by up to an ulp of the key time;
  // treating x as linear then moves the sample by no more than that rounding
  // already did, and saves the solve (the common case when baking).
  const double ulps = 4.0 * std::numeric_limits<float>::epsilon() *
                      std::max({std::abs(b.x0), std::abs(static_cast<double>(p3.x)), span});
  b.linear_x = span > 0.0 && std::abs(p1.x - (b.x0 + span / 3.0)) <= ulps &&
               std::abs(p2.x - (b.x0 + 2.0 * span / 3.0)) <= ulps;
  b.y0 = p0.y;
  b.cy = 3.0 * (static_cast<double>(p1.y) - b.y0);
  b.by = 3.0 * (static_cast<double>(p2.y) - 2.0 * p1.y + b.y0);
  b.ay = static_cast<double>(p3.y) - b.y0 + 3.0 * (static_cast<double>(p1.y) - p2.y);
  return b;
}

double Curve::BezierSolver::Solve(double t) const {
  // Stop when x is within 1e-9 of the span of t: far below a float time's
  // resolution for any segment longer than a few milliseconds.
  constexpr double kTolerance = 1e-9;
  const double s = std::clamp((t - x0) * inv_span, 0.0, 1.0);
  double u = s;
  if (!linear_x) {
    double fx = ((ax * u + bx) * u + cx) * u - s;
    if (std::abs(fx) > kTolerance) {
      double lo = 0.0;
      double hi = 1.0;
      for (int iter = 0; iter < 60; ++iter) {
        // Selects, not branches: the sign of fx is unpredictable and a
        // mispredicted branch costs more than the Newton step.
        lo = fx < 0.0 ? u : lo;
        hi = fx > 0.0 ? u : hi;
        const double dx = (3.0 * ax * u + 2.0 * bx) * u + cx;
        double next = u - fx / dx;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // also catches dx == 0
        u = next;
        fx = ((ax * u + bx) * u + cx) * u - s;
        if (std::abs(fx) <= kTolerance || hi - lo <= 1e-15) break;
      }
    }
  }
  return ((ay * u + by) * u + cy) * u + y0;
}

float EvaluateBezierSegment(glm::vec2 p0, glm::vec2 p1, glm::vec2 p2, glm::vec2 p3, float t) {
  if (!(p3.x > p0.x)) return t < p3.x ? p0.y : p3.y;
  if (!(t > p0.x)) return p0.y;
  if (t >= p3.x) return p3.y;
  return static_cast<float>(Curve::BezierSolver::Make(p0, p1, p2, p3).Solve(t));
}

// ---------------------------------------------------------------------------
// 6. CurveCursor

float CurveCursor::Evaluate(float t) {
  // The sampled form finds its segment in O(1) already.
  if (curve_->IsSampled()) return curve_->Evaluate(t);
  const std::vector<Key>& keys = curve_->keys();
  const int n = static_cast<int>(keys.size());
  if (n == 0) return 0.0f;
  if (n == 1) return keys[0].value;
  float value;
  if (Extrapolate(keys, curve_->extrapolation(), t, &value)) return value;

  // Same segment as Curve::FindSegment (the last start <= t), found by
  // walking a few steps from the previous one; a long jump binary-searches.
  constexpr int kMaxWalk = 4;
  int s = std::clamp(segment_, 0, n - 2);
  int steps = 0;
  while (s < n - 2 && keys[s + 1].time <= t && steps < kMaxWalk) {
    ++s;
    ++steps;
  }
  while (s > 0 && keys[s].time > t && steps < kMaxWalk) {
    --s;
    ++steps;
  }
  if (steps == kMaxWalk) s = curve_->FindSegment(t);
  segment_ = s;
  return curve_->EvaluateSegment(s, t);
}

}  // namespace kinevo::core
