#include "core/crowd/boids.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>

#include "core/base/random.h"
#include "core/base/thread_pool.h"

namespace kinevo::core::crowd {
namespace {

// Agents per parallel chunk: fixed, so the split never depends on the pool.
constexpr int kChunk = 512;

glm::vec2 ClampLength(glm::vec2 v, float max_length) {
  const float l2 = glm::dot(v, v);
  if (l2 <= max_length * max_length) return v;
  return v * (max_length / std::sqrt(l2));
}

// The point of the prop's rectangle nearest p, and whether p is inside it.
glm::vec2 NearestOnProp(const direct::DirectProp& prop, glm::vec2 p, bool* inside) {
  const glm::vec2 d = p - prop.xz;
  const float c = std::cos(prop.yaw), s = std::sin(prop.yaw);
  // The local axes DirectProp::Contains uses: X = (cos, -sin), Z = (sin, cos).
  const glm::vec2 ax(c, -s), az(s, c);
  const float lx = glm::dot(d, ax), lz = glm::dot(d, az);
  const float hx = 0.5f * prop.width, hz = 0.5f * prop.depth;
  *inside = std::abs(lx) < hx && std::abs(lz) < hz;
  if (*inside) {
    // Out through the nearest edge.
    const float ex = hx - std::abs(lx), ez = hz - std::abs(lz);
    if (ex < ez) return prop.xz + ax * std::copysign(hx, lx) + az * lz;
    return prop.xz + ax * lx + az * std::copysign(hz, lz);
  }
  return prop.xz + ax * std::clamp(lx, -hx, hx) + az * std::clamp(lz, -hz, hz);
}

}  // namespace

void UniformGrid::Build(std::span<const glm::vec2> positions, float cell) {
  const int n = static_cast<int>(positions.size());
  if (n == 0) {
    columns_ = rows_ = 0;
    return;
  }
  glm::vec2 lo = positions[0], hi = positions[0];
  for (const glm::vec2& p : positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  cell_ = std::max(cell, 1e-3f);
  const glm::vec2 extent = hi - lo;
  // Grow the cell until the box fits in kMaxCells (a cell larger than the
  // radius still answers exactly, with more candidates per query).
  auto cells_for = [&](float side) {
    return (static_cast<double>(extent.x / side) + 1.0) *
           (static_cast<double>(extent.y / side) + 1.0);
  };
  while (cells_for(cell_) > kMaxCells) cell_ *= 2.0f;
  origin_ = lo;
  columns_ = static_cast<int>(extent.x / cell_) + 1;
  rows_ = static_cast<int>(extent.y / cell_) + 1;
  const size_t cells = static_cast<size_t>(columns_) * static_cast<size_t>(rows_);
  start_.assign(cells + 1, 0);
  cell_of_.resize(static_cast<size_t>(n));
  order_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int c = CellY(positions[static_cast<size_t>(i)].y) * columns_ +
                  CellX(positions[static_cast<size_t>(i)].x);
    cell_of_[static_cast<size_t>(i)] = c;
    ++start_[static_cast<size_t>(c) + 1];
  }
  for (size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  // A stable counting sort: agents ascending inside each cell. start_[c] is
  // used as the write cursor, then restored by shifting.
  for (int i = 0; i < n; ++i) {
    order_[static_cast<size_t>(start_[static_cast<size_t>(cell_of_[static_cast<size_t>(i)])]++)] =
        i;
  }
  for (size_t c = cells; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
  sorted_.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k)
    sorted_[static_cast<size_t>(k)] =
        positions[static_cast<size_t>(order_[static_cast<size_t>(k)])];
}

Flock::Flock(BoidParams params, BoidTarget target, std::vector<direct::DirectProp> obstacles)
    : params_(params), target_(std::move(target)), obstacles_(std::move(obstacles)) {
  const std::vector<glm::vec2>& pts = target_.path.points();
  path_length_.assign(pts.size(), 0.0f);
  for (size_t i = 1; i < pts.size(); ++i)
    path_length_[i] = path_length_[i - 1] + glm::distance(pts[i - 1], pts[i]);
}

void Flock::Spawn(int count, uint64_t seed, glm::vec2 centre, glm::vec2 half_extent,
                  glm::vec2 heading) {
  count = std::clamp(count, 0, kMaxAgents);
  AgentState s;
  s.position.resize(static_cast<size_t>(count));
  s.velocity.resize(static_cast<size_t>(count));
  s.path_s.assign(static_cast<size_t>(count), 0.0f);
  // A jittered grid over the rectangle (cells as square as the rectangle
  // allows, filled row by row), so a spawn is as far apart as its area
  // permits: agent i keeps to its cell, moved by up to a fifth of it.
  const glm::vec2 size = 2.0f * glm::max(half_extent, glm::vec2(1e-3f));
  const int columns = std::max(
      1, static_cast<int>(std::ceil(std::sqrt(static_cast<float>(count) * size.x / size.y))));
  const int rows = std::max(1, (count + columns - 1) / columns);
  const glm::vec2 cell = size / glm::vec2(static_cast<float>(columns), static_cast<float>(rows));
  for (int i = 0; i < count; ++i) {
    Rng rng = Rng::Stream(seed, static_cast<uint64_t>(i));
    const float jx = static_cast<float>(rng.Uniform(-0.2, 0.2));
    const float jz = static_cast<float>(rng.Uniform(-0.2, 0.2));
    const glm::vec2 c(static_cast<float>(i % columns) + 0.5f + jx,
                      static_cast<float>(i / columns) + 0.5f + jz);
    s.position[static_cast<size_t>(i)] = centre - 0.5f * size + c * cell;
    s.velocity[static_cast<size_t>(i)] = heading * (0.1f * params_.speed);
  }
  SetState(std::move(s));
}

void Flock::SetState(AgentState state) {
  state_ = std::move(state);
  const size_t n = state_.position.size();
  state_.velocity.resize(n, glm::vec2(0.0f));
  state_.path_s.resize(n, 0.0f);
  next_ = state_;
  if (target_.kind == BoidTarget::Kind::kPath) {
    // Start every agent's path search from its nearest point.
    for (size_t i = 0; i < n; ++i) {
      state_.path_s[i] = target_.path.FirstApproach(state_.position[i], 0.0f);
    }
  }
}

template <typename Neighbours>
void Flock::SteerAgent(int i, float dt, Neighbours&& neighbours) {
  const BoidParams& P = params_;
  const size_t ui = static_cast<size_t>(i);
  const glm::vec2 p = state_.position[ui];
  const glm::vec2 v = state_.velocity[ui];
  glm::vec2 separation(0.0f), velocity_sum(0.0f), centre_sum(0.0f);
  int count = 0;
  const float sep_r = P.separation_radius;
  neighbours([&](int j) {
    if (j == i) return true;
    const glm::vec2 q = state_.position[static_cast<size_t>(j)];
    const glm::vec2 d = p - q;
    const float dist = std::sqrt(glm::dot(d, d));
    if (dist < sep_r) {
      // Two agents on one spot part along x, the lower index to -x.
      const glm::vec2 away = dist > 1e-6f ? d / dist : glm::vec2(i < j ? -1.0f : 1.0f, 0.0f);
      separation += away * (1.0f - dist / sep_r);
    }
    velocity_sum += state_.velocity[static_cast<size_t>(j)];
    centre_sum += q;
    return ++count < P.max_neighbours;
  });
  glm::vec2 alignment(0.0f), cohesion(0.0f);
  if (count > 0) {
    const float inv = 1.0f / static_cast<float>(count);
    alignment = velocity_sum * inv - v;
    cohesion = (centre_sum * inv - p) * (P.speed / P.neighbour_radius);
  }
  separation *= P.speed;

  // Goal seeking / path following: a desired velocity, steered toward.
  glm::vec2 desired(0.0f);
  float s = state_.path_s[ui];
  switch (target_.kind) {
    case BoidTarget::Kind::kNone: {
      const float speed = std::sqrt(glm::dot(v, v));
      desired = speed > 1e-4f ? v * (P.speed / speed) : glm::vec2(0.0f);
      break;
    }
    case BoidTarget::Kind::kGoal: {
      const glm::vec2 to = target_.goal - p;
      const float dist = std::sqrt(glm::dot(to, to));
      if (dist > 1e-4f) desired = to * (P.speed * std::min(1.0f, dist / 2.0f) / dist);
      break;
    }
    case BoidTarget::Kind::kPath: {
      const direct::GroundPath& path = target_.path;
      s = NearestOnPath(p, s);
      const glm::vec2 off = path.Position(s) - p;
      const float best_d2 = glm::dot(off, off);
      const float remaining = path.Length() - s;
      if (remaining < target_.lookahead) {
        const glm::vec2 to = path.Position(path.Length()) - p;
        const float dist = std::sqrt(glm::dot(to, to));
        if (dist > 1e-4f) desired = to * (P.speed * std::min(1.0f, dist / 2.0f) / dist);
      } else if (best_d2 <= target_.lane * target_.lane) {
        desired = path.Tangent(s) * P.speed;
      } else {
        const glm::vec2 to = path.Position(s + target_.lookahead) - p;
        desired = to * (P.speed / std::max(std::sqrt(glm::dot(to, to)), 1e-4f));
      }
      break;
    }
  }
  const glm::vec2 seek = desired - v;

  glm::vec2 avoid(0.0f);
  for (const direct::DirectProp& prop : obstacles_) {
    bool inside = false;
    const glm::vec2 c = NearestOnProp(prop, p, &inside);
    glm::vec2 d = inside ? c - p : p - c;
    const float dist = std::sqrt(glm::dot(d, d));
    const float gap = inside ? 0.0f : dist - P.body_radius;
    if (gap >= P.obstacle_range || dist < 1e-6f) continue;
    avoid += d / dist * (1.0f - std::max(gap, 0.0f) / P.obstacle_range) * P.speed;
  }

  const BoidWeights& w = P.weights;
  const glm::vec2 accel =
      ClampLength(w.separation * separation + w.alignment * alignment + w.cohesion * cohesion +
                      w.goal * seek + w.obstacles * avoid,
                  P.max_accel);
  const glm::vec2 nv = ClampLength(v + accel * dt, P.max_speed);
  next_.velocity[ui] = nv;
  next_.position[ui] = p + nv * dt;
  next_.path_s[ui] = s;
}

void Flock::Separate(int i, bool naive, const std::vector<glm::vec2>& from,
                     std::vector<glm::vec2>* to) {
  // Bodies are discs of body_radius: each agent moves half of every overlap
  // away from the other (both move, so the pair ends apart), then out of any
  // prop grown by its radius. Jacobi: reads `from`, writes `to`.
  const size_t ui = static_cast<size_t>(i);
  const glm::vec2 p = from[ui];
  const float min_d = 2.0f * params_.body_radius;
  glm::vec2 push(0.0f);
  auto visit = [&](int j) {
    if (j == i) return;
    const glm::vec2 d = p - from[static_cast<size_t>(j)];
    const float dist = std::sqrt(glm::dot(d, d));
    if (dist >= min_d) return;
    const glm::vec2 away = dist > 1e-6f ? d / dist : glm::vec2(i < j ? -1.0f : 1.0f, 0.0f);
    push += away * (0.5f * (min_d - dist));
  };
  if (naive) {
    for (int j = 0; j < static_cast<int>(from.size()); ++j) {
      const glm::vec2 d = p - from[static_cast<size_t>(j)];
      if (glm::dot(d, d) <= min_d * min_d) visit(j);
    }
  } else {
    grid_.ForEachWithin(from, p, min_d, visit);
  }
  glm::vec2 q = p + push;
  for (const direct::DirectProp& prop : obstacles_) {
    direct::DirectProp grown = prop;
    grown.width += 2.0f * params_.body_radius;
    grown.depth += 2.0f * params_.body_radius;
    bool inside = false;
    const glm::vec2 c = NearestOnProp(grown, q, &inside);
    // Just past the edge: Contains counts the edge itself as inside.
    if (inside) q = c + (c - q) * (1e-3f / std::max(glm::distance(c, q), 1e-6f));
  }
  (*to)[ui] = q;
}

void Flock::Project(bool naive, ThreadPool* pool) {
  const int n = size();
  scratch_.resize(static_cast<size_t>(n));
  std::vector<glm::vec2>* from = &next_.position;
  std::vector<glm::vec2>* to = &scratch_;
  for (int pass = 0; pass < std::max(params_.separation_passes, 1); ++pass) {
    if (!naive) grid_.Build(*from, 2.0f * params_.body_radius);
    if (naive) {
      for (int i = 0; i < n; ++i) Separate(i, true, *from, to);
    } else {
      const int chunks = (n + kChunk - 1) / kChunk;
      auto run = [&](int c) {
        for (int i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i)
          Separate(i, false, *from, to);
      };
      if (pool == nullptr || pool->ThreadCount() == 1 || chunks <= 1) {
        for (int c = 0; c < chunks; ++c) run(c);
      } else {
        pool->ParallelFor(chunks, [&](int c, int) { run(c); });
      }
    }
    std::swap(from, to);
  }
  // `from` holds the last pass; the other buffers are rewritten next step.
  state_.position.swap(*from);
  state_.velocity.swap(next_.velocity);
  state_.path_s.swap(next_.path_s);
}

float Flock::NearestOnPath(glm::vec2 p, float s) const {
  // The nearest point on the path's segments near arc length s (agents move
  // well under a metre a step): never a jump to another stretch that
  // passes close.
  const std::vector<glm::vec2>& pts = target_.path.points();
  const std::vector<float>& cum = path_length_;
  if (pts.size() < 2) return 0.0f;
  const int last = static_cast<int>(pts.size()) - 2;
  int k = static_cast<int>(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin()) - 1;
  k = std::clamp(k, 0, last);
  float best_s = s, best_d2 = 1e30f;
  // The point of segment `seg` nearest p, kept when it is the nearest yet.
  auto consider = [&](int seg) {
    const glm::vec2 a = pts[static_cast<size_t>(seg)], b = pts[static_cast<size_t>(seg) + 1];
    const glm::vec2 ab = b - a;
    const float len2 = std::max(glm::dot(ab, ab), 1e-12f);
    const float t = std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f);
    const glm::vec2 d = a + ab * t - p;
    if (const float d2 = glm::dot(d, d); d2 < best_d2) {
      best_d2 = d2;
      best_s = cum[static_cast<size_t>(seg)] +
               t * (cum[static_cast<size_t>(seg) + 1] - cum[static_cast<size_t>(seg)]);
    }
  };
  // Walk back while the segment ends within a metre behind s, then ahead
  // while it starts within three metres.
  for (int seg = k; seg >= 0 && cum[static_cast<size_t>(seg) + 1] >= s - 1.0f; --seg) consider(seg);
  for (int seg = k + 1; seg <= last && cum[static_cast<size_t>(seg)] <= s + 3.0f; ++seg)
    consider(seg);
  return best_s;
}

void Flock::RunChunks(ThreadPool* pool, int count, void (*fn)(Flock*, int, int, float), float dt) {
  const int chunks = (count + kChunk - 1) / kChunk;
  if (pool == nullptr || pool->ThreadCount() == 1 || chunks <= 1) {
    fn(this, 0, count, dt);
    return;
  }
  pool->ParallelFor(
      chunks, [&](int c, int) { fn(this, c * kChunk, std::min(count, (c + 1) * kChunk), dt); });
}

void Flock::Step(float dt, ThreadPool* pool) {
  const int n = size();
  if (n == 0 || !(dt > 0.0f)) return;
  grid_.Build(state_.position, params_.neighbour_radius);
  RunChunks(
      pool, n,
      [](Flock* f, int a, int b, float h) {
        const float r = f->params_.neighbour_radius;
        for (int i = a; i < b; ++i) {
          const glm::vec2 p = f->state_.position[static_cast<size_t>(i)];
          f->SteerAgent(
              i, h, [&](auto&& visit) { f->grid_.ForEachWithin(f->state_.position, p, r, visit); });
        }
      },
      dt);
  Project(false, pool);
}

void Flock::StepNaive(float dt) {
  const int n = size();
  if (n == 0 || !(dt > 0.0f)) return;
  const float r2 = params_.neighbour_radius * params_.neighbour_radius;
  for (int i = 0; i < n; ++i) {
    const glm::vec2 p = state_.position[static_cast<size_t>(i)];
    SteerAgent(i, dt, [&](auto&& visit) {
      // The grid's order (cell by cell) differs from index order, and the
      // neighbour cap keeps the first max_neighbours: with fewer neighbours
      // than the cap the sums only differ by float rounding.
      for (int j = 0; j < n; ++j) {
        const glm::vec2 d = state_.position[static_cast<size_t>(j)] - p;
        if (glm::dot(d, d) <= r2 && !visit(j)) break;
      }
    });
  }
  Project(true, nullptr);
}

}  // namespace kinevo::core::crowd
