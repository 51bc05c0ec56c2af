// Curve: one scalar channel (a DOF or an environment value) as a function of
// time, defined by keys. The editable "gene" of evolution, what the curve
// editor shows, and what sampling bakes.
//
// The interpolation stored on a key governs the segment from that key to the
// next one (as in Blender). Bezier handles are absolute (time, value) points,
// like Blender's F-curve handles; their types are resolved by
// Curve::RecalculateHandles(), which every editing method calls for you.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "core/curve/easing.h"

namespace kinevo::core {

enum class Interpolation { kConstant, kLinear, kBezier, kEasing };

// Blender's handle types.
//   kFree: both handles move independently.
//   kAligned: the handles stay collinear through the key (lengths free).
//   kVector: the handle points a third of the way toward the neighbouring key.
//   kAuto: smooth, computed from the neighbours (Catmull-Rom-like).
//   kAutoClamped: like kAuto, but flat at extremes so the curve never
//     overshoots the key values.
enum class HandleType { kFree, kAligned, kVector, kAuto, kAutoClamped };

// What the curve does before its first key and after its last.
enum class Extrapolation { kConstant, kLinear, kCycle };

struct Key {
  float time = 0.0f;                                     // seconds
  float value = 0.0f;                                    // radians, metres, or the channel's unit
  Interpolation interpolation = Interpolation::kBezier;  // of the segment leaving this key
  Easing easing{};                                       // used when interpolation == kEasing
  HandleType left_type = HandleType::kAutoClamped;
  HandleType right_type = HandleType::kAutoClamped;
  glm::vec2 left_handle{0.0f};   // absolute (time, value); left_handle.x <= time
  glm::vec2 right_handle{0.0f};  // absolute (time, value); right_handle.x >= time

  bool operator==(const Key&) const = default;
};

// Makes a key with the given interpolation and auto-clamped handles.
Key MakeKey(float time, float value, Interpolation interpolation = Interpolation::kBezier);
Key MakeEasedKey(float time, float value, Easing easing);

class Curve {
 public:
  Curve() = default;
  explicit Curve(std::vector<Key> keys);  // sorts by time, then recalculates handles

  // A dense capture channel: key i is a plain linear key (default easing,
  // auto-clamped handles) of `values[i]` at SampleTime(start, rate, i), which
  // is what the importers and Bake make. Stored as the values alone (4 bytes
  // a key instead of sizeof(Key)); see "Storage" below. Requires rate > 0 and
  // finite values; fewer than kMinSampledKeys keys are stored as plain keys.
  static Curve Sampled(float start, float rate, std::vector<float> values);
  // The time of sample i: computed in double and rounded once, as importers
  // and Bake compute frame times (start + i / rate).
  static float SampleTime(float start, float rate, size_t i) {
    return static_cast<float>(static_cast<double>(start) +
                              static_cast<double>(i) / static_cast<double>(rate));
  }
  static constexpr int kMinSampledKeys = 16;

  // Storage. Keys live behind a shared, immutable representation, copied on
  // write: copying a Curve (a project snapshot, an undo record) costs one
  // reference count, and an edit of one copy never shows in another, even
  // when the other is being read on a worker thread (the autosave).
  //
  // A curve of at least kMinSampledKeys plain linear keys one frame apart
  // (every capture) is held in sampled form: start, rate and one float per
  // key. The constructor picks it when the keys qualify; evaluation, the key
  // count, key(i), KeyTime / KeyValue and the binary block writer read it
  // directly. keys() must return a vector and so builds one, once per
  // representation (about sizeof(Key) a key, freed with the representation):
  // hot paths use KeyCount() / key(i) instead. Any edit (InsertKey, SetKey,
  // RemoveKey, MoveHandle) first turns that curve into ordinary keys.
  bool IsSampled() const;
  // Sampled form only (0 otherwise): the first key's time and the rate.
  float SampleStart() const;
  float SampleRate() const;
  // Bytes the keys take in memory (not counting a keys() vector built on demand).
  size_t KeyBytes() const;

  // Keys are sorted by strictly increasing time.
  const std::vector<Key>& keys() const;
  int KeyCount() const;
  bool empty() const { return KeyCount() == 0; }
  // Key i by value (0 <= i < KeyCount()), handles resolved.
  Key key(int i) const;
  // Key i's time and value, without building the key.
  float KeyTime(int i) const;
  float KeyValue(int i) const;

  Extrapolation extrapolation() const;
  // Also recalculates handles: auto handles of the end keys depend on it.
  void set_extrapolation(Extrapolation e);

  // Inserts a key, or replaces the key already at that time (within 1e-6 s).
  // Returns the key's index.
  int InsertKey(const Key& key);
  // Replaces key i (re-sorting if its time moved past a neighbour); returns
  // its new index.
  int SetKey(int i, const Key& key);
  void RemoveKey(int i);
  // Moves key i's left (or right) handle to `position`, as dragging it in the
  // curve editor does in Blender: an auto / auto-clamped pair becomes aligned,
  // a vector handle becomes free, and an aligned partner turns to stay
  // collinear with the moved handle. Returns i.
  int MoveHandle(int i, bool left, glm::vec2 position);
  void Clear();

  // Resolves auto / auto-clamped / vector / aligned handles and clamps every
  // handle's time into its segment so each bezier segment stays a function of
  // time. Idempotent.
  void RecalculateHandles();

  // The value at time t. O(log k) (O(1) in sampled form). An empty curve
  // evaluates to 0.
  float Evaluate(float t) const;
  // Index of the segment (key i to key i+1) containing t, clamped to
  // [0, KeyCount() - 2]; -1 when KeyCount() < 2.
  int FindSegment(float t) const;
  // The value at t in segment i (keys i and i+1), with no search.
  float EvaluateSegment(int i, float t) const;

  float StartTime() const { return empty() ? 0.0f : KeyTime(0); }
  float EndTime() const { return empty() ? 0.0f : KeyTime(KeyCount() - 1); }

  // Same keys (with handles) and extrapolation, whatever the storage.
  bool operator==(const Curve& other) const;

 private:
  friend float EvaluateBezierSegment(glm::vec2, glm::vec2, glm::vec2, glm::vec2, float);
  // A bezier segment in solver form: time normalised to s in [0, 1] over the
  // segment, x(u) = ((ax u + bx) u + cx) u and y(u) = ((ay u + by) u + cy) u + y0.
  // Derived from the keys (RecalculateHandles keeps one per segment) so that
  // sampling does no set-up work.
  struct BezierSolver {
    double x0 = 0.0, inv_span = 0.0;
    double ax = 0.0, bx = 0.0, cx = 0.0;
    double ay = 0.0, by = 0.0, cy = 0.0, y0 = 0.0;
    bool linear_x = false;  // handles at thirds of the span: x(u) ~ u
    static BezierSolver Make(glm::vec2 p0, glm::vec2 p1, glm::vec2 p2, glm::vec2 p3);
    // y at time t, for t strictly inside the segment.
    double Solve(double t) const;
  };
  struct Rep;  // curve.cpp

  // The representation, made exclusive to this curve (copied if shared).
  Rep& Own();
  // Own(), in keyed form (a sampled representation is expanded).
  Rep& OwnKeys();

  // Null for an empty curve with constant extrapolation (the default).
  std::shared_ptr<const Rep> rep_;
};

// Sequential sampling in O(1) amortised: remembers the last segment and walks
// forward (or back) from it. Valid while the curve is not edited.
class CurveCursor {
 public:
  explicit CurveCursor(const Curve& curve) : curve_(&curve) {}
  float Evaluate(float t);

 private:
  const Curve* curve_;
  int segment_ = 0;
};

// Evaluates the cubic bezier segment from p0 (key) via handles p1, p2 to p3
// (next key) at time t: solves x(u) = t for u in [0, 1], returns y(u).
// Requires p0.x <= p1.x, p2.x <= p3.x (the curve clamps handles so).
float EvaluateBezierSegment(glm::vec2 p0, glm::vec2 p1, glm::vec2 p2, glm::vec2 p3, float t);

}  // namespace kinevo::core
