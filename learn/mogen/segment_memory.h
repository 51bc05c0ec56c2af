// ALL(t) of one DIM channel as the paper stores it (§2.3.3): the curve f_i
// split into the fewest monotonic segments q_k between bending points T_k,
// kept so that its inverse g(i, y) — every time at which f_i had the value
// y — is a lookup over segments, not a scan over samples.
//
// Our reading (docs/MOGEN.md):
//   - Time is the step index t (t ΔT seconds); f_i between two steps is the
//     linear interpolation of their samples, so g(i, y) returns fractional
//     steps.
//   - "Monotonic" is within `tolerance`: a bend is only recognised once the
//     curve has come back by more than it, so sensor noise on a still channel
//     does not cut it into thousands of one-step segments. A segment is also
//     closed after `max_length` steps so that a channel that never bends
//     still becomes patterns.
//   - A closed segment is merged into a stored one of the same direction and
//     length whose samples all lie within `tolerance` (the stored one stands
//     for both; its hit counter C_k goes up). A stored segment remembers the
//     times it occurred (at most `max_occurrences`, the newest). When more
//     than `max_segments` are stored, the one with the fewest hits (the
//     oldest among equals) is dropped with its occurrences; occurrences
//     older than `max_span` steps are dropped too. Memory is therefore
//     bounded by max_segments * (max_length + 1) samples plus
//     max_segments * max_occurrences occurrences, however long the input.
//   - The segment still being traced (the "open" one) is part of ALL(t).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <span>
#include <vector>

namespace kinevo::learn::mogen {

struct SegmentLimits {
  float tolerance = 1e-3f;     // channel units, >= 0: bend hysteresis and merge distance
  int max_length = 32;         // steps per segment, >= 2
  int max_segments = 256;      // stored per channel, >= 1
  int max_occurrences = 8;     // remembered times per stored segment, >= 1
  int64_t max_span = 1 << 17;  // steps of history kept, >= 2
};

class SegmentMemory {
 public:
  // One stored monotonic piece q_k. `values[j]` is f at start + j for every
  // occurrence; both bending points are included, the last one belongs to
  // the next segment.
  struct Segment {
    std::vector<float> values;
    int8_t direction = 0;  // +1 rising, -1 falling, 0 flat (within tolerance)
    float lo = 0.0f, hi = 0.0f;
    int64_t hits = 0;  // C_k: merges plus uses by the generator
    // The steps of its first sample at each remembered occurrence, oldest
    // first; empty: the slot is free.
    std::vector<int64_t> starts;
  };
  struct Occurrence {
    int64_t start;    // step of the segment's first sample
    int32_t segment;  // index into segments()
  };

  SegmentMemory() = default;
  explicit SegmentMemory(const SegmentLimits& limits) : limits_(limits) {}

  // Appends the sample at the next step (the first call is step 0). Returns
  // true when this sample closed a segment at a bending point (for the
  // relation matrix's co-occurrence), false otherwise.
  bool Append(float value);

  // f_i(t) for a fractional step t, linearly interpolated; nullopt when t is
  // before the stored history, after the last sample, or its segment was
  // dropped.
  std::optional<float> ValueAt(double t) const;

  // g(i, y): calls visit(t) for every time t at which the stored curve
  // equals y (in no particular order), on segments of the given direction (0: any
  // direction; flat segments never match a nonzero direction). A crossing
  // exactly on a bending point is reported once.
  // `newest` limits each stored segment to its newest that many
  // occurrences (ST1 reads a bounded number of patterns, Fea, while the
  // replay and the window match can reach every remembered one).
  template <typename Visit>
  void Lookup(float y, int direction, Visit&& visit, int newest = 1 << 30) const;
  // The same, collected: the paper's g(i, y) as a vector, sorted.
  std::vector<double> Times(float y, int direction = 0) const;

  // Raises the hit counter of the segment holding step t (the generator
  // used it); no effect when t is not stored.
  void Hit(double t);

  // Steps appended so far; the last sample is at step_count() - 1.
  int64_t step_count() const { return next_step_; }
  const SegmentLimits& limits() const { return limits_; }
  const std::vector<Segment>& segments() const { return segments_; }
  const std::vector<Occurrence>& occurrences() const { return occurrences_; }
  int stored_segments() const { return stored_; }
  int64_t open_start() const { return open_start_; }
  std::span<const float> open_values() const { return open_; }
  int open_direction() const { return open_direction_; }
  // Heap bytes held (segments, occurrences, the open segment).
  size_t MemoryBytes() const;

  // For the memory file (memory_file.cpp): rebuilds a memory from its
  // stored segments (free slots included, as empty ones), the open segment
  // and the step count. nullopt with the reason in *why when they are
  // inconsistent (a segment shorter than 2 samples or longer than
  // max_length + 1, unsorted or future starts, more segments or occurrences
  // than the limits allow, an open segment that does not end at the last
  // step).
  static std::optional<SegmentMemory> FromParts(const SegmentLimits& limits,
                                                std::vector<Segment> segments, int64_t open_start,
                                                std::vector<float> open, int open_direction,
                                                int64_t next_step, std::string* why);

 private:
  void Close(int64_t start, std::vector<float> values, int direction);
  void DropSegment(int s);
  void RemoveOccurrence(int64_t start);
  // The occurrence holding step t in [start, start + length), or -1.
  int64_t FindOccurrence(int64_t t) const;
  std::optional<float> SampleAt(int64_t t) const;

  SegmentLimits limits_;
  std::vector<Segment> segments_;
  std::vector<Occurrence> occurrences_;  // sorted by start
  int stored_ = 0;
  int64_t next_step_ = 0;
  int64_t open_start_ = 0;
  std::vector<float> open_;  // samples open_start_ .. next_step_ - 1
  int open_direction_ = 0;
  float open_extreme_ = 0.0f;  // the running max (rising) or min (falling)
  int open_extreme_index_ = 0;
};

// ---- inline: the lookup is the hot loop of ST1 -------------------------------

namespace detail {

// The fractional index u in [0, n-1] where the monotonic samples v cross y,
// or -1 when y lies outside them. Inline: it is the inner loop of ST1.
inline double CrossingIndex(std::span<const float> v, int direction, float y) {
  const size_t n = v.size();
  if (n == 0) return -1.0;
  // Samples are monotonic within the tolerance; a binary search for the
  // first sample at or past y (in the segment's direction) finds a crossing
  // even where a dip below the tolerance breaks strict order.
  const auto past = [&](float x) { return direction >= 0 ? x >= y : x <= y; };
  if (!past(v[n - 1])) return -1.0;
  if (past(v[0])) return v[0] == y ? 0.0 : -1.0;
  size_t lo = 0, hi = n - 1;  // !past(v[lo]), past(v[hi])
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    (past(v[mid]) ? hi : lo) = mid;
  }
  const double a = v[lo], b = v[hi];
  return static_cast<double>(lo) + (b == a ? 0.0 : (y - a) / (b - a));
}

}  // namespace detail

template <typename Visit>
void SegmentMemory::Lookup(float y, int direction, Visit&& visit, int newest) const {
  // By segment, not by occurrence: the range test is paid once per stored
  // pattern (Fea), however often it occurred.
  for (const Segment& s : segments_) {
    if (s.starts.empty() || y < s.lo || y > s.hi) continue;
    if (direction != 0 ? s.direction != direction : s.direction == 0) continue;
    const double u = detail::CrossingIndex(s.values, s.direction, y);
    // The last sample belongs to the next segment.
    if (u < 0.0 || u >= static_cast<double>(s.values.size() - 1)) continue;
    const size_t skip = s.starts.size() > static_cast<size_t>(newest)
                            ? s.starts.size() - static_cast<size_t>(newest)
                            : 0;
    for (size_t k = skip; k < s.starts.size(); ++k) visit(static_cast<double>(s.starts[k]) + u);
  }
  if (open_.size() >= 2 && open_direction_ != 0 &&
      (direction == 0 || direction == open_direction_)) {
    const double u = detail::CrossingIndex(open_, open_direction_, y);
    if (u >= 0.0) visit(static_cast<double>(open_start_) + u);
  }
}

}  // namespace kinevo::learn::mogen
