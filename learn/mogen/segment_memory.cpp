#include "learn/mogen/segment_memory.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace kinevo::learn::mogen {

bool SegmentMemory::Append(float value) {
  const int64_t t = next_step_++;
  if (open_.empty()) {
    open_start_ = t;
    open_.assign(1, value);
    open_direction_ = 0;
    return false;
  }
  open_.push_back(value);
  const int last = static_cast<int>(open_.size()) - 1;
  const float tol = limits_.tolerance;

  if (open_direction_ == 0) {
    const float d = value - open_[0];
    if (d > tol || d < -tol) {
      open_direction_ = d > 0 ? 1 : -1;
      open_extreme_ = value;
      open_extreme_index_ = last;
    } else if (last >= limits_.max_length) {
      std::vector<float> closed = std::move(open_);
      const int64_t start = open_start_;
      open_start_ = t;
      open_.assign(1, value);
      Close(start, std::move(closed), 0);
    }
    return false;
  }

  const bool further = open_direction_ > 0 ? value >= open_extreme_ : value <= open_extreme_;
  if (further) {
    open_extreme_ = value;
    open_extreme_index_ = last;
  } else if (std::fabs(value - open_extreme_) > tol) {
    // A bending point T_k at the extreme: the segment ends there and the
    // next one, in the other direction, starts there.
    const int p = open_extreme_index_;
    if (p == 0) {
      // Reversed right at the start (after a cut for length): the segment
      // simply runs the other way.
      open_direction_ = -open_direction_;
      open_extreme_ = value;
      open_extreme_index_ = last;
      return false;
    }
    std::vector<float> closed(open_.begin(), open_.begin() + p + 1);
    std::vector<float> rest(open_.begin() + p, open_.end());
    const int64_t start = open_start_;
    const int direction = open_direction_;
    open_start_ = start + p;
    open_ = std::move(rest);
    open_direction_ = -direction;
    open_extreme_index_ = 0;
    open_extreme_ = open_[0];
    for (int j = 1; j < static_cast<int>(open_.size()); ++j) {
      if (open_direction_ > 0 ? open_[j] >= open_extreme_ : open_[j] <= open_extreme_) {
        open_extreme_ = open_[j];
        open_extreme_index_ = j;
      }
    }
    Close(start, std::move(closed), direction);
    return true;
  }
  if (static_cast<int>(open_.size()) - 1 >= limits_.max_length) {
    // Too long: close it here and go on in the same direction.
    std::vector<float> closed = std::move(open_);
    const int64_t start = open_start_;
    open_start_ = t;
    open_.assign(1, value);
    open_extreme_ = value;
    open_extreme_index_ = 0;
    Close(start, std::move(closed), open_direction_);
  }
  return false;
}

void SegmentMemory::Close(int64_t start, std::vector<float> values, int direction) {
  assert(values.size() >= 2);
  const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
  const float lo = *lo_it, hi = *hi_it;

  // Merge into the closest stored segment within the tolerance.
  int best = -1;
  float best_distance = 0.0f;
  for (size_t s = 0; s < segments_.size(); ++s) {
    const Segment& seg = segments_[s];
    if (seg.starts.empty() || seg.direction != direction || seg.values.size() != values.size()) {
      continue;
    }
    if (seg.lo > hi + limits_.tolerance || seg.hi < lo - limits_.tolerance) continue;
    float distance = 0.0f;
    for (size_t j = 0; j < values.size() && distance <= limits_.tolerance; ++j) {
      distance = std::max(distance, std::fabs(seg.values[j] - values[j]));
    }
    if (distance <= limits_.tolerance && (best < 0 || distance < best_distance)) {
      best = static_cast<int>(s);
      best_distance = distance;
    }
  }

  int target = best;
  if (target >= 0) {
    segments_[static_cast<size_t>(target)].hits += 1;
  } else {
    for (size_t s = 0; s < segments_.size(); ++s) {
      if (segments_[s].starts.empty()) {
        target = static_cast<int>(s);
        break;
      }
    }
    if (target < 0) {
      target = static_cast<int>(segments_.size());
      segments_.emplace_back();
    }
    Segment& seg = segments_[static_cast<size_t>(target)];
    seg.values = std::move(values);
    seg.direction = static_cast<int8_t>(direction);
    seg.lo = lo;
    seg.hi = hi;
    seg.hits = 1;
    ++stored_;
  }
  Segment& seg = segments_[static_cast<size_t>(target)];
  seg.starts.push_back(start);
  occurrences_.push_back({start, target});  // closes come in time order
  if (static_cast<int>(seg.starts.size()) > limits_.max_occurrences) {
    RemoveOccurrence(seg.starts.front());
    seg.starts.erase(seg.starts.begin());
  }

  // Too many patterns: forget the least hit one (the oldest among equals),
  // never the one just stored.
  while (stored_ > limits_.max_segments) {
    int victim = -1;
    for (size_t s = 0; s < segments_.size(); ++s) {
      const Segment& c = segments_[s];
      if (c.starts.empty() || static_cast<int>(s) == target) continue;
      if (victim < 0) {
        victim = static_cast<int>(s);
        continue;
      }
      const Segment& v = segments_[static_cast<size_t>(victim)];
      if (c.hits < v.hits || (c.hits == v.hits && c.starts.back() < v.starts.back())) {
        victim = static_cast<int>(s);
      }
    }
    if (victim < 0) break;
    DropSegment(victim);
  }

  // Too old: past the span.
  const int64_t oldest = next_step_ - limits_.max_span;
  size_t old = 0;
  while (old < occurrences_.size() && occurrences_[old].start < oldest) {
    Segment& s = segments_[static_cast<size_t>(occurrences_[old].segment)];
    s.starts.erase(s.starts.begin());  // the oldest of its occurrences
    if (s.starts.empty()) {
      s.values = {};
      --stored_;
    }
    ++old;
  }
  if (old > 0) occurrences_.erase(occurrences_.begin(), occurrences_.begin() + old);
}

void SegmentMemory::DropSegment(int s) {
  Segment& seg = segments_[static_cast<size_t>(s)];
  for (const int64_t start : seg.starts) RemoveOccurrence(start);
  seg.starts = {};
  seg.values = {};
  --stored_;
}

void SegmentMemory::RemoveOccurrence(int64_t start) {
  auto it = std::lower_bound(occurrences_.begin(), occurrences_.end(), start,
                             [](const Occurrence& o, int64_t s) { return o.start < s; });
  if (it != occurrences_.end() && it->start == start) occurrences_.erase(it);
}

int64_t SegmentMemory::FindOccurrence(int64_t t) const {
  auto it = std::upper_bound(occurrences_.begin(), occurrences_.end(), t,
                             [](int64_t s, const Occurrence& o) { return s < o.start; });
  if (it == occurrences_.begin()) return -1;
  --it;
  const Segment& s = segments_[static_cast<size_t>(it->segment)];
  if (t > it->start + static_cast<int64_t>(s.values.size()) - 1) return -1;
  return it - occurrences_.begin();
}

std::optional<float> SegmentMemory::SampleAt(int64_t t) const {
  if (t < 0 || t >= next_step_) return std::nullopt;
  if (t >= open_start_ && !open_.empty()) return open_[static_cast<size_t>(t - open_start_)];
  const int64_t k = FindOccurrence(t);
  if (k < 0) return std::nullopt;
  const Occurrence& o = occurrences_[static_cast<size_t>(k)];
  return segments_[static_cast<size_t>(o.segment)].values[static_cast<size_t>(t - o.start)];
}

std::optional<float> SegmentMemory::ValueAt(double t) const {
  if (!(t >= 0.0) || t > static_cast<double>(next_step_ - 1)) return std::nullopt;
  const double whole = std::floor(t);
  const int64_t i = static_cast<int64_t>(whole);
  const double frac = t - whole;
  const std::optional<float> a = SampleAt(i);
  if (!a || frac == 0.0) return a;
  const std::optional<float> b = SampleAt(i + 1);
  if (!b) return std::nullopt;
  return static_cast<float>(*a + (*b - *a) * frac);
}

std::vector<double> SegmentMemory::Times(float y, int direction) const {
  std::vector<double> times;
  Lookup(y, direction, [&](double t) { times.push_back(t); });
  std::sort(times.begin(), times.end());
  return times;
}

void SegmentMemory::Hit(double t) {
  if (!(t >= 0.0)) return;
  const int64_t k = FindOccurrence(static_cast<int64_t>(std::floor(t)));
  if (k >= 0 && static_cast<int64_t>(std::floor(t)) < open_start_) {
    segments_[static_cast<size_t>(occurrences_[static_cast<size_t>(k)].segment)].hits += 1;
  }
}

size_t SegmentMemory::MemoryBytes() const {
  size_t bytes = segments_.capacity() * sizeof(Segment) +
                 occurrences_.capacity() * sizeof(Occurrence) + open_.capacity() * sizeof(float);
  for (const Segment& s : segments_) {
    bytes += s.values.capacity() * sizeof(float) + s.starts.capacity() * sizeof(int64_t);
  }
  return bytes;
}

std::optional<SegmentMemory> SegmentMemory::FromParts(const SegmentLimits& limits,
                                                      std::vector<Segment> segments,
                                                      int64_t open_start, std::vector<float> open,
                                                      int open_direction, int64_t next_step,
                                                      std::string* why) {
  const auto fail = [&](std::string text) -> std::optional<SegmentMemory> {
    if (why != nullptr) *why = std::move(text);
    return std::nullopt;
  };
  SegmentMemory m(limits);
  m.next_step_ = next_step;
  for (size_t s = 0; s < segments.size(); ++s) {
    Segment& seg = segments[s];
    if (seg.starts.empty()) {
      seg.values = {};
      continue;
    }
    const std::string at = "segment " + std::to_string(s);
    if (seg.values.size() < 2 || seg.values.size() > static_cast<size_t>(limits.max_length) + 1) {
      return fail(at + ": expected 2 to " + std::to_string(limits.max_length + 1) + " values");
    }
    if (seg.direction < -1 || seg.direction > 1) return fail(at + ": direction must be -1, 0 or 1");
    if (static_cast<int>(seg.starts.size()) > limits.max_occurrences) {
      return fail(at + ": more than " + std::to_string(limits.max_occurrences) + " occurrences");
    }
    for (size_t k = 0; k < seg.starts.size(); ++k) {
      const int64_t end = seg.starts[k] + static_cast<int64_t>(seg.values.size()) - 1;
      if (seg.starts[k] < 0 || end > open_start || (k > 0 && seg.starts[k] <= seg.starts[k - 1])) {
        return fail(at + ": occurrence " + std::to_string(k) +
                    " is out of order or after the open segment");
      }
      m.occurrences_.push_back({seg.starts[k], static_cast<int32_t>(s)});
    }
    const auto [lo, hi] = std::minmax_element(seg.values.begin(), seg.values.end());
    seg.lo = *lo;
    seg.hi = *hi;
    ++m.stored_;
  }
  if (m.stored_ > limits.max_segments) {
    return fail("more than " + std::to_string(limits.max_segments) + " segments");
  }
  std::sort(m.occurrences_.begin(), m.occurrences_.end(),
            [](const Occurrence& a, const Occurrence& b) { return a.start < b.start; });
  for (size_t k = 1; k < m.occurrences_.size(); ++k) {
    if (m.occurrences_[k].start == m.occurrences_[k - 1].start) {
      return fail("two segments start at step " + std::to_string(m.occurrences_[k].start));
    }
  }
  if (open_direction < -1 || open_direction > 1) return fail("open direction must be -1, 0 or 1");
  if (next_step > 0) {
    if (open.empty() || open.size() > static_cast<size_t>(limits.max_length) + 1 ||
        open_start + static_cast<int64_t>(open.size()) != next_step || open_start < 0) {
      return fail("the open segment must hold the samples from its start to the last step");
    }
  } else if (!open.empty()) {
    return fail("an open segment without steps");
  }
  m.segments_ = std::move(segments);
  m.open_start_ = open_start;
  m.open_ = std::move(open);
  m.open_direction_ = open_direction;
  if (!m.open_.empty()) {
    m.open_extreme_ = m.open_[0];
    m.open_extreme_index_ = 0;
    for (int j = 1; j < static_cast<int>(m.open_.size()); ++j) {
      if (open_direction > 0 ? m.open_[j] >= m.open_extreme_ : m.open_[j] <= m.open_extreme_) {
        m.open_extreme_ = m.open_[j];
        m.open_extreme_index_ = j;
      }
    }
  }
  return m;
}

}  // namespace kinevo::learn::mogen
