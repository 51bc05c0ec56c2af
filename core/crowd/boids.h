// Boids (Reynolds 1987; paper 003 §5.9) for crowds of up to kMaxAgents
// walkers on the ground: separation, alignment and cohesion among the
// neighbours within a radius, plus steering toward a goal or along a path
// and away from obstacles (core/direct's props), with a hard minimum
// distance between bodies. Neighbours are found on a uniform grid whose cell
// is the neighbour radius, so a step costs O(n * neighbours), not O(n^2).
//
// Determinism: a step reads only the previous state and visits neighbours in
// a fixed order (cells row by row, agents by index inside a cell), so the
// result is the same bit for bit on one thread or many. Nothing is allocated
// per step once the first step has sized the buffers.
//
// Speed (issue 15: 10,000 agents <= 2 ms a step on one core): each step
// counting-sorts the agents by cell and walks them in that order, reading
// neighbours' positions and velocities from arrays in the same order, so a
// query touches a few contiguous runs of memory instead of 24 scattered
// agents; distances are compared squared and a square root is taken only
// inside the separation radius; props are turned into their axes once, and
// an agent farther than a prop's circumcircle plus its range skips it.
//
// Coordinates: metres on the ground plane, glm::vec2 = (x, z) as in
// core/direct.
#pragma once

#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include <glm/vec2.hpp>

#include "core/direct/direct_scene.h"
#include "core/direct/path.h"

namespace kinevo::core {
class ThreadPool;
}

namespace kinevo::core::crowd {

inline constexpr int kMaxAgents = 10000;

// The agents sorted into square cells of side `cell` over their bounding box
// (a counting sort: `order` lists agent indices cell by cell, ascending
// inside a cell). When the box would need more than kMaxCells cells the cell
// grows, which keeps a query exact (3 x 3 cells still cover the radius) and
// the memory bounded however far the agents spread.
class UniformGrid {
 public:
  static constexpr int kMaxCells = 1 << 18;

  // Sorts `positions`; `cell` > 0 is the smallest cell side (the query
  // radius). Reuses the buffers' capacity.
  void Build(std::span<const glm::vec2> positions, float cell);
  // Calls fn(j) for every agent j with |positions[j] - p| <= radius, in the
  // grid's fixed order (p need not be an agent; `positions` are the ones
  // given to Build). An fn returning bool stops the query by returning false.
  template <typename Fn>
  void ForEachWithin(std::span<const glm::vec2> positions, glm::vec2 p, float radius,
                     Fn&& fn) const;
  // The same query in sorted terms: fn(k) for every sorted slot k with
  // |sorted()[k] - p| <= radius, in the same order (order()[k] is the
  // agent). An fn returning bool stops the query by returning false.
  template <typename Fn>
  void ForEachSlotWithin(glm::vec2 p, float radius, Fn&& fn) const;
  // The runs of slots a query of radius about p scans, one per row of
  // cells: fn(begin, end) for slots [begin, end) (not all within radius);
  // an fn returning false stops. For callers that test a run 4 at a time.
  template <typename Fn>
  void ForEachRunWithin(glm::vec2 p, float radius, Fn&& fn) const;

  // Agent indices cell by cell, and their positions in that order.
  std::span<const int> order() const { return order_; }
  std::span<const glm::vec2> sorted() const { return sorted_; }

  float cell() const { return cell_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }

 private:
  int CellX(float x) const;
  int CellY(float z) const;
  glm::vec2 origin_{0.0f};
  float cell_ = 1.0f;
  float inv_cell_ = 1.0f;  // 1 / cell_: cells are found by a multiply
  int columns_ = 0, rows_ = 0;
  std::vector<int> start_;  // columns_ * rows_ + 1 offsets into order_
  std::vector<int> order_;  // agent indices, cell by cell
  std::vector<glm::vec2>
      sorted_;  // their positions in the same order: queries read memory in a row
  std::vector<int> cell_of_;
};

// How strongly each rule steers (accelerations in m/s^2 per unit of rule).
struct BoidWeights {
  float separation = 2.0f;
  float alignment = 0.8f;
  float cohesion = 0.3f;
  float goal = 1.0f;  // goal seeking or path following
  float obstacles = 3.0f;
  bool operator==(const BoidWeights&) const = default;
};

struct BoidParams {
  float neighbour_radius = 1.5f;   // m: who counts as a flockmate; the grid's cell
  float separation_radius = 1.0f;  // m: separation pushes inside this distance
  float body_radius = 0.3f;        // m: bodies never overlap: centres >= 2 * body_radius
  float speed = 1.3f;              // m/s an agent prefers
  float max_speed = 2.0f;          // m/s, never exceeded
  float max_accel = 4.0f;          // m/s^2, the steering's bound
  int max_neighbours = 24;         // the first this many flockmates (grid order) steer
  float obstacle_range = 1.5f;     // m: props repel inside this distance of their edge
  // Passes of the minimum-distance projection per step (each a grid build
  // and a Jacobi sweep); two keep a dense crowd within a few percent.
  int separation_passes = 2;
  BoidWeights weights;
};

// Where the agents head: nothing, a point (they slow down within 2 m and
// stop there), or a path walked from its start to its end (agents steer to a
// point `lookahead` metres ahead of their nearest point on it, and stop at
// its end).
struct BoidTarget {
  enum class Kind { kNone, kGoal, kPath } kind = Kind::kNone;
  glm::vec2 goal{0.0f};
  direct::GroundPath path;
  float lane = 1.5f;       // m: inside this distance of the path, only its tangent steers
  float lookahead = 2.0f;  // m
};

// A prop as the steering reads it: its centre, local axes (the ones
// DirectProp::Contains uses: X = (cos, -sin), Z = (sin, cos)), half sizes
// and circumradius, computed once per flock instead of per agent and step.
struct PropFrame {
  glm::vec2 centre{0.0f}, ax{1.0f, 0.0f}, az{0.0f, 1.0f};
  float hx = 0.0f, hz = 0.0f;
  float reach = 0.0f;  // sqrt(hx^2 + hz^2): no point farther from centre is on it
  // `grow` metres added on every side.
  static PropFrame Of(const direct::DirectProp& prop, float grow = 0.0f);
  // The point of the rectangle nearest p, and whether p is inside it.
  glm::vec2 Nearest(glm::vec2 p, bool* inside) const;
};

// The agents' state, structure of arrays.
struct AgentState {
  std::vector<glm::vec2> position;
  std::vector<glm::vec2> velocity;
  std::vector<float> path_s;  // arc length of the nearest path point (kPath)
  int size() const { return static_cast<int>(position.size()); }
};

class Flock {
 public:
  Flock() = default;
  Flock(BoidParams params, BoidTarget target, std::vector<direct::DirectProp> obstacles);

  // Places `count` (clamped to [0, kMaxAgents]) agents on a jittered grid
  // over the rectangle centre +- half_extent (each within a fifth of a cell
  // of its cell's centre), facing `heading` (unit) at a tenth of their
  // speed; agent i's jitter comes from Rng::Stream(seed, i).
  void Spawn(int count, uint64_t seed, glm::vec2 centre, glm::vec2 half_extent,
             glm::vec2 heading = {0.0f, 1.0f});
  void SetState(AgentState state);

  // One step of dt seconds (> 0). With a pool the agents are split into
  // chunks run on its threads; the result does not depend on its size.
  void Step(float dt, ThreadPool* pool = nullptr);
  // The same rules with every pair tested (O(n^2)): the grid's reference,
  // for tests and the benchmark's ratio. Equal to Step to float rounding.
  void StepNaive(float dt);

  const AgentState& state() const { return state_; }
  const BoidParams& params() const { return params_; }
  BoidParams& mutable_params() { return params_; }
  const BoidTarget& target() const { return target_; }
  const UniformGrid& grid() const { return grid_; }
  int size() const { return state_.size(); }

 private:
  // What the neighbours add up to for one agent (the three flocking rules).
  struct Flockmates {
    glm::vec2 separation{0.0f}, velocity_sum{0.0f}, centre_sum{0.0f};
    int count = 0;
  };
  // Agent i at p with velocity v: the flocking sums plus goal and props,
  // one step of dt, written to next_.
  void SteerAgent(int i, glm::vec2 p, glm::vec2 v, const Flockmates& mates, float dt);
  void SteerSlots(int begin, int end, float dt);  // sorted slots [begin, end)
  void SteerNaive(int i, float dt);
  // The minimum-distance projection of agent i at p given its push, then
  // out of the grown props.
  glm::vec2 PushOut(glm::vec2 p, glm::vec2 push) const;
  void SeparateSlots(int begin, int end, std::vector<glm::vec2>* to) const;
  void SeparateNaive(int i, const std::vector<glm::vec2>& from, std::vector<glm::vec2>* to) const;
  void Project(bool naive, ThreadPool* pool);
  float NearestOnPath(glm::vec2 p, float s) const;
  template <typename Fn>
  static void RunChunks(ThreadPool* pool, int count, Fn&& fn);

  BoidParams params_;
  BoidTarget target_;
  std::vector<direct::DirectProp> obstacles_;
  std::vector<PropFrame> props_;        // obstacles_ as steering reads them
  std::vector<PropFrame> grown_props_;  // grown by body_radius: the projection's
  float grown_for_ = -1.0f;             // the body_radius grown_props_ were made for
  AgentState state_;
  AgentState next_;
  std::vector<glm::vec2> scratch_;  // the projection's second buffer
  // The grid's sorted positions and their velocities as separate x and z
  // arrays (structure of arrays, 4 spare zeros at the end) so a run of
  // neighbours is tested 4 at a time (core/runtime/simd.h).
  std::vector<float> slot_x_, slot_z_, slot_vx_, slot_vz_;
  void GatherSlots(bool velocities);
  std::vector<float> path_length_;  // arc length at each point of target_.path
  UniformGrid grid_;
};

// ---- implementation of the templates ----

// Monotonic in x, and Build and queries use the same function, so a query
// is exact whatever the rounding of the multiply.
inline int UniformGrid::CellX(float x) const {
  int c = static_cast<int>((x - origin_.x) * inv_cell_);
  return c < 0 ? 0 : (c >= columns_ ? columns_ - 1 : c);
}
inline int UniformGrid::CellY(float z) const {
  int c = static_cast<int>((z - origin_.y) * inv_cell_);
  return c < 0 ? 0 : (c >= rows_ ? rows_ - 1 : c);
}

template <typename Fn>
void UniformGrid::ForEachWithin(std::span<const glm::vec2> positions, glm::vec2 p, float radius,
                                Fn&& fn) const {
  (void)positions;  // read through sorted_, the same values in cell order
  ForEachSlotWithin(p, radius, [&](int k) {
    const int j = order_[static_cast<size_t>(k)];
    if constexpr (std::is_same_v<decltype(fn(j)), bool>) {
      return fn(j);
    } else {
      fn(j);
      return true;
    }
  });
}

template <typename Fn>
void UniformGrid::ForEachRunWithin(glm::vec2 p, float radius, Fn&& fn) const {
  if (columns_ == 0) return;
  const int x0 = CellX(p.x - radius), x1 = CellX(p.x + radius);
  const int y0 = CellY(p.y - radius), y1 = CellY(p.y + radius);
  for (int y = y0; y <= y1; ++y) {
    // Cells x0..x1 of a row are consecutive in the sort: one run of slots.
    const int row = y * columns_;
    if (!fn(start_[static_cast<size_t>(row + x0)], start_[static_cast<size_t>(row + x1) + 1]))
      return;
  }
}

template <typename Fn>
void UniformGrid::ForEachSlotWithin(glm::vec2 p, float radius, Fn&& fn) const {
  const float r2 = radius * radius;
  ForEachRunWithin(p, radius, [&](int begin, int end) {
    for (int k = begin; k < end; ++k) {
      const glm::vec2 d = sorted_[static_cast<size_t>(k)] - p;
      if (d.x * d.x + d.y * d.y > r2) continue;
      if constexpr (std::is_same_v<decltype(fn(k)), bool>) {
        if (!fn(k)) return false;
      } else {
        fn(k);
      }
    }
    return true;
  });
}

}  // namespace kinevo::core::crowd
