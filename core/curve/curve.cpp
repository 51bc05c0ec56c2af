// Curve: keys, Blender's handle types, evaluation and sequential sampling.
//
// Sections:
//   1. Key helpers
//   2. Editing (insert / set / remove keep keys sorted, then recalc handles)
//   3. RecalculateHandles (free, aligned, vector, auto, auto-clamped)
//   4. Evaluation (search, segments, extrapolation)
//   5. Bezier segment solver
//   6. CurveCursor
#include "core/curve/curve.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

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

}  // namespace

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
// 2. Editing

Curve::Curve(std::vector<Key> keys) : keys_(std::move(keys)) {
  SortAndMerge(keys_);
  RecalculateHandles();
}

int Curve::InsertKey(const Key& key) {
  auto it = std::lower_bound(keys_.begin(), keys_.end(), key.time,
                             [](const Key& k, float t) { return k.time < t; });
  int index = static_cast<int>(it - keys_.begin());
  if (index < KeyCount() && keys_[index].time - key.time <= kSameTime) {
    keys_[index] = key;
  } else if (index > 0 && key.time - keys_[index - 1].time <= kSameTime) {
    --index;
    keys_[index] = key;
  } else {
    keys_.insert(it, key);
  }
  RecalculateHandles();
  return index;
}

int Curve::SetKey(int i, const Key& key) {
  assert(i >= 0 && i < KeyCount());
  keys_.erase(keys_.begin() + i);
  // Re-inserting keeps the invariant: a key moved onto another key's time
  // replaces it, exactly like inserting there.
  return InsertKey(key);
}

void Curve::RemoveKey(int i) {
  assert(i >= 0 && i < KeyCount());
  keys_.erase(keys_.begin() + i);
  RecalculateHandles();
}

int Curve::MoveHandle(int i, bool left, glm::vec2 position) {
  assert(i >= 0 && i < KeyCount());
  Key& k = keys_[i];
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
  RecalculateHandles();
  return i;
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
  const int n = KeyCount();
  if (n == 0) {
    segments_.clear();
    return;
  }
  const bool cyclic =
      extrapolation_ == Extrapolation::kCycle && n >= 2 && keys_.back().time > keys_.front().time;
  const glm::vec2 wrap = Position(keys_.back()) - Position(keys_.front());

  for (int i = 0; i < n; ++i) {
    Key& k = keys_[i];
    const glm::vec2 p = Position(k);

    if (n == 1) {
      if (IsAuto(k.left_type) || k.left_type == HandleType::kVector) {
        k.left_handle = p - glm::vec2(kLoneHandleLength, 0.0f);
      }
      if (IsAuto(k.right_type) || k.right_type == HandleType::kVector) {
        k.right_handle = p + glm::vec2(kLoneHandleLength, 0.0f);
      }
    } else {
      const bool is_end = i == 0 || i == n - 1;
      glm::vec2 prev, next;
      if (i > 0) {
        prev = Position(keys_[i - 1]);
      } else if (cyclic) {
        prev = Position(keys_[n - 2]) - wrap;
      } else {
        prev = 2.0f * p - Position(keys_[1]);
      }
      if (i < n - 1) {
        next = Position(keys_[i + 1]);
      } else if (cyclic) {
        next = Position(keys_[1]) + wrap;
      } else {
        next = 2.0f * p - Position(keys_[n - 2]);
      }
      const float dx_a = p.x - prev.x;
      const float dx_b = next.x - p.x;

      if (IsAuto(k.left_type) || IsAuto(k.right_type)) {
        const float sa = (p.y - prev.y) / dx_a;
        const float sb = (next.y - p.y) / dx_b;
        float m = 0.5f * (sa + sb);
        const bool real_neighbours = !is_end || cyclic;
        if (is_end && !cyclic && extrapolation_ == Extrapolation::kConstant) m = 0.0f;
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

    if (i > 0) ClampHandleTime(p, keys_[i - 1].time, -1.0f, k.left_handle);
    if (i < n - 1) ClampHandleTime(p, keys_[i + 1].time, 1.0f, k.right_handle);
  }

  // Solvers are only read for bezier segments; a curve without any (a BVH
  // capture: one linear key per frame) keeps none, which saves 88 bytes per
  // key to allocate and fill.
  if (std::none_of(keys_.begin(), keys_.end() - 1,
                   [](const Key& k) { return k.interpolation == Interpolation::kBezier; })) {
    segments_.clear();
    return;
  }
  segments_.resize(static_cast<size_t>(n - 1));
  for (int i = 0; i + 1 < n; ++i) {
    segments_[i] = BezierSolver::Make(Position(keys_[i]), keys_[i].right_handle,
                                      keys_[i + 1].left_handle, Position(keys_[i + 1]));
  }
}

// ---------------------------------------------------------------------------
// 4. Evaluation

float Curve::Evaluate(float t) const {
  const int n = KeyCount();
  if (n == 0) return 0.0f;
  if (n == 1) return keys_[0].value;
  float value;
  if (Extrapolate(keys_, extrapolation_, t, &value)) return value;
  return EvaluateSegment(FindSegment(t), t);
}

int Curve::FindSegment(float t) const {
  const int n = KeyCount();
  if (n < 2) return -1;
  // The last segment start i in [0, n-2] with keys_[i].time <= t (0 if none).
  int lo = 0;
  int hi = n - 2;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (keys_[mid].time <= t) {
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
  const Key& a = keys_[i];
  const Key& b = keys_[i + 1];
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
      return static_cast<float>(segments_[i].Solve(t));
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
