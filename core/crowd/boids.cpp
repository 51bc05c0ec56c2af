#include "core/crowd/boids.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>

#include "core/base/random.h"
#include "core/base/thread_pool.h"
#include "core/runtime/simd.h"

namespace kinevo::core::crowd {
namespace {

// Agents per parallel chunk: fixed, so the split never depends on the pool.
constexpr int kChunk = 512;

glm::vec2 ClampLength(glm::vec2 v, float max_length) {
  const float l2 = glm::dot(v, v);
  if (l2 <= max_length * max_length) return v;
  return v * (max_length / std::sqrt(l2));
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
  inv_cell_ = 1.0f / cell_;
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

PropFrame PropFrame::Of(const direct::DirectProp& prop, float grow) {
  PropFrame f;
  f.centre = prop.xz;
  const float c = std::cos(prop.yaw), s = std::sin(prop.yaw);
  f.ax = glm::vec2(c, -s);
  f.az = glm::vec2(s, c);
  f.hx = 0.5f * prop.width + grow;
  f.hz = 0.5f * prop.depth + grow;
  f.reach = std::sqrt(f.hx * f.hx + f.hz * f.hz);
  return f;
}

glm::vec2 PropFrame::Nearest(glm::vec2 p, bool* inside) const {
  const glm::vec2 d = p - centre;
  const float lx = glm::dot(d, ax), lz = glm::dot(d, az);
  *inside = std::abs(lx) < hx && std::abs(lz) < hz;
  if (*inside) {
    // Out through the nearest edge.
    const float ex = hx - std::abs(lx), ez = hz - std::abs(lz);
    if (ex < ez) return centre + ax * std::copysign(hx, lx) + az * lz;
    return centre + ax * lx + az * std::copysign(hz, lz);
  }
  return centre + ax * std::clamp(lx, -hx, hx) + az * std::clamp(lz, -hz, hz);
}

Flock::Flock(BoidParams params, BoidTarget target, std::vector<direct::DirectProp> obstacles)
    : params_(params), target_(std::move(target)), obstacles_(std::move(obstacles)) {
  const std::vector<glm::vec2>& pts = target_.path.points();
  path_length_.assign(pts.size(), 0.0f);
  for (size_t i = 1; i < pts.size(); ++i)
    path_length_[i] = path_length_[i - 1] + glm::distance(pts[i - 1], pts[i]);
  for (const direct::DirectProp& prop : obstacles_) props_.push_back(PropFrame::Of(prop));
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

void Flock::SteerAgent(int i, glm::vec2 p, glm::vec2 v, const Flockmates& mates, float dt) {
  const BoidParams& P = params_;
  const size_t ui = static_cast<size_t>(i);
  glm::vec2 alignment(0.0f), cohesion(0.0f);
  if (mates.count > 0) {
    const float inv = 1.0f / static_cast<float>(mates.count);
    alignment = mates.velocity_sum * inv - v;
    cohesion = (mates.centre_sum * inv - p) * (P.speed / P.neighbour_radius);
  }
  const glm::vec2 separation = mates.separation * P.speed;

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
  for (const PropFrame& prop : props_) {
    // Farther than the circumcircle plus body and range: out of range for
    // sure (the rectangle lies inside the circle).
    const glm::vec2 dc = p - prop.centre;
    const float far = prop.reach + P.body_radius + P.obstacle_range;
    if (glm::dot(dc, dc) >= far * far) continue;
    bool inside = false;
    const glm::vec2 c = prop.Nearest(p, &inside);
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

void Flock::GatherSlots(bool velocities) {
  const std::span<const glm::vec2> sorted = grid_.sorted();
  const std::span<const int> order = grid_.order();
  const size_t n = sorted.size();
  // Four spare lanes past the end: a group of 4 may start at the last slot.
  slot_x_.assign(n + 4, 0.0f);
  slot_z_.assign(n + 4, 0.0f);
  for (size_t k = 0; k < n; ++k) {
    slot_x_[k] = sorted[k].x;
    slot_z_[k] = sorted[k].y;
  }
  if (!velocities) return;
  slot_vx_.assign(n + 4, 0.0f);
  slot_vz_.assign(n + 4, 0.0f);
  for (size_t k = 0; k < n; ++k) {
    const glm::vec2 v = state_.velocity[static_cast<size_t>(order[k])];
    slot_vx_[k] = v.x;
    slot_vz_[k] = v.y;
  }
}

namespace {

using simd::F4;

// Lane i of a group starting at slot m is slot m + i.
const float kLaneIndex[4] = {0.0f, 1.0f, 2.0f, 3.0f};
// Set bits of a 4-bit lane mask (no popcnt instruction in the x86-64 baseline).
constexpr int kLaneCount[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};

float Sum(F4 a) {
  float l[4];
  simd::Store(l, a);
  return (l[0] + l[1]) + (l[2] + l[3]);
}

// Lanes of the group at slot m that are neighbour candidates: before the
// run's end and not the agent itself (slot k).
F4 CandidateLanes(int m, int end, int k) {
  const F4 idx = simd::Load(kLaneIndex);
  const F4 in_run = simd::Less(idx, simd::Splat(static_cast<float>(end - m)));
  const F4 self = simd::Equal(idx, simd::Splat(static_cast<float>(k - m)));
  return simd::Select(self, in_run, simd::Zero());
}

}  // namespace

void Flock::SteerSlots(int begin, int end, float dt) {
  const float* xs = slot_x_.data();
  const float* zs = slot_z_.data();
  const float* vxs = slot_vx_.data();
  const float* vzs = slot_vz_.data();
  const int* order = grid_.order().data();
  const float r = params_.neighbour_radius;
  const float sep_r = params_.separation_radius;
  const float sep_r2 = sep_r * sep_r;
  const int cap = params_.max_neighbours;
  const F4 r2v = simd::Splat(r * r), sep_r2v = simd::Splat(sep_r2);
  const F4 inv_sep = simd::Splat(1.0f / sep_r), one = simd::Splat(1.0f);
  const F4 tiny = simd::Splat(1e-12f);
  for (int k = begin; k < end; ++k) {
    const glm::vec2 p(xs[k], zs[k]);
    const F4 px = simd::Splat(p.x), pz = simd::Splat(p.y);
    F4 sx = simd::Zero(), sz = sx, vx = sx, vz = sx, cx = sx, cz = sx;
    Flockmates m;  // the scalar part: groups that reach the cap or hold a twin
    // One neighbour, as the rules read it; false once the cap is reached.
    auto one_mate = [&](int n) {
      const glm::vec2 q(xs[n], zs[n]);
      const glm::vec2 d = p - q;
      const float d2 = glm::dot(d, d);
      if (d2 < sep_r2) {
        const float dist = std::sqrt(d2);
        // Two agents on one spot part along x, the lower index to -x.
        const glm::vec2 away =
            dist > 1e-6f ? d / dist : glm::vec2(order[k] < order[n] ? -1.0f : 1.0f, 0.0f);
        m.separation += away * (1.0f - dist / sep_r);
      }
      m.velocity_sum += glm::vec2(vxs[n], vzs[n]);
      m.centre_sum += q;
      return ++m.count < cap;
    };
    grid_.ForEachRunWithin(p, r, [&](int run_begin, int run_end) {
      for (int g = run_begin; g < run_end; g += 4) {
        const F4 qx = simd::Load(xs + g), qz = simd::Load(zs + g);
        const F4 dx = px - qx, dz = pz - qz;
        const F4 d2 = dx * dx + dz * dz;
        // Within the radius (d2 <= r2, as the scalar query) among the candidates.
        const F4 within =
            simd::Select(simd::Less(r2v, d2), CandidateLanes(g, run_end, k), simd::Zero());
        const int bits = simd::MoveMask(within);
        if (bits == 0) continue;
        const int found = kLaneCount[bits];
        if (m.count + found >= cap || (simd::MoveMask(simd::Less(d2, tiny)) & bits) != 0) {
          // In grid order, one at a time: the cap keeps exactly the first
          // `cap` flockmates, and twins need their indices.
          for (int lane = 0; lane < 4; ++lane)
            if ((bits >> lane & 1) != 0 && !one_mate(g + lane)) return false;
          continue;
        }
        m.count += found;
        const F4 sep = simd::Select(simd::Less(d2, sep_r2v), simd::Zero(), within);
        const F4 dist = simd::Sqrt(d2);
        // away * (1 - dist / sep_r) = d * (1 - dist / sep_r) / dist.
        const F4 f = (one - dist * inv_sep) / dist;
        sx = sx + simd::Select(sep, simd::Zero(), dx * f);
        sz = sz + simd::Select(sep, simd::Zero(), dz * f);
        vx = vx + simd::Select(within, simd::Zero(), simd::Load(vxs + g));
        vz = vz + simd::Select(within, simd::Zero(), simd::Load(vzs + g));
        cx = cx + simd::Select(within, simd::Zero(), qx);
        cz = cz + simd::Select(within, simd::Zero(), qz);
      }
      return true;
    });
    m.separation += glm::vec2(Sum(sx), Sum(sz));
    m.velocity_sum += glm::vec2(Sum(vx), Sum(vz));
    m.centre_sum += glm::vec2(Sum(cx), Sum(cz));
    SteerAgent(order[k], p, glm::vec2(vxs[k], vzs[k]), m, dt);
  }
}

void Flock::SteerNaive(int i, float dt) {
  // The grid's order (cell by cell) differs from index order, and the
  // neighbour cap keeps the first max_neighbours: with fewer neighbours
  // than the cap the sums only differ by float rounding.
  const std::vector<glm::vec2>& pos = state_.position;
  const glm::vec2 p = pos[static_cast<size_t>(i)];
  const float r2 = params_.neighbour_radius * params_.neighbour_radius;
  const float sep_r = params_.separation_radius;
  Flockmates m;
  for (int j = 0; j < size() && m.count < params_.max_neighbours; ++j) {
    if (j == i) continue;
    const glm::vec2 q = pos[static_cast<size_t>(j)];
    const glm::vec2 d = p - q;
    if (glm::dot(d, d) > r2) continue;
    const float dist = std::sqrt(glm::dot(d, d));
    if (dist < sep_r) {
      const glm::vec2 away = dist > 1e-6f ? d / dist : glm::vec2(i < j ? -1.0f : 1.0f, 0.0f);
      m.separation += away * (1.0f - dist / sep_r);
    }
    m.velocity_sum += state_.velocity[static_cast<size_t>(j)];
    m.centre_sum += q;
    ++m.count;
  }
  SteerAgent(i, p, state_.velocity[static_cast<size_t>(i)], m, dt);
}

glm::vec2 Flock::PushOut(glm::vec2 p, glm::vec2 push) const {
  glm::vec2 q = p + push;
  for (const PropFrame& prop : grown_props_) {
    const glm::vec2 dc = q - prop.centre;
    if (glm::dot(dc, dc) >= prop.reach * prop.reach) continue;  // cannot be inside
    bool inside = false;
    const glm::vec2 c = prop.Nearest(q, &inside);
    // Just past the edge: Contains counts the edge itself as inside.
    if (inside) q = c + (c - q) * (1e-3f / std::max(glm::distance(c, q), 1e-6f));
  }
  return q;
}

void Flock::SeparateSlots(int begin, int end, std::vector<glm::vec2>* to) const {
  // Bodies are discs of body_radius: each agent moves half of every overlap
  // away from the other (both move, so the pair ends apart), then out of any
  // prop grown by its radius. Jacobi: reads the sorted positions, writes
  // `to` by agent.
  const float* xs = slot_x_.data();
  const float* zs = slot_z_.data();
  const int* order = grid_.order().data();
  const float min_d = 2.0f * params_.body_radius;
  const F4 min_d2v = simd::Splat(min_d * min_d), min_dv = simd::Splat(min_d);
  const F4 half = simd::Splat(0.5f), tiny = simd::Splat(1e-12f);
  for (int k = begin; k < end; ++k) {
    const glm::vec2 p(xs[k], zs[k]);
    const F4 px = simd::Splat(p.x), pz = simd::Splat(p.y);
    F4 ux = simd::Zero(), uz = ux;
    glm::vec2 push(0.0f);
    grid_.ForEachRunWithin(p, min_d, [&](int run_begin, int run_end) {
      for (int g = run_begin; g < run_end; g += 4) {
        const F4 dx = px - simd::Load(xs + g), dz = pz - simd::Load(zs + g);
        const F4 d2 = dx * dx + dz * dz;
        const F4 overlap =
            simd::Select(simd::Less(d2, min_d2v), simd::Zero(), CandidateLanes(g, run_end, k));
        const int bits = simd::MoveMask(overlap);
        if (bits == 0) continue;
        if ((simd::MoveMask(simd::Less(d2, tiny)) & bits) != 0) {
          for (int lane = 0; lane < 4; ++lane) {
            if ((bits >> lane & 1) == 0) continue;
            const int n = g + lane;
            const glm::vec2 d = p - glm::vec2(xs[n], zs[n]);
            const float dist = std::sqrt(glm::dot(d, d));
            const glm::vec2 away =
                dist > 1e-6f ? d / dist : glm::vec2(order[k] < order[n] ? -1.0f : 1.0f, 0.0f);
            push += away * (0.5f * (min_d - dist));
          }
          continue;
        }
        const F4 dist = simd::Sqrt(d2);
        // away * (min_d - dist) / 2 = d * (min_d - dist) / (2 dist).
        const F4 f = half * (min_dv - dist) / dist;
        ux = ux + simd::Select(overlap, simd::Zero(), dx * f);
        uz = uz + simd::Select(overlap, simd::Zero(), dz * f);
      }
      return true;
    });
    push += glm::vec2(Sum(ux), Sum(uz));
    (*to)[static_cast<size_t>(order[k])] = PushOut(p, push);
  }
}

void Flock::SeparateNaive(int i, const std::vector<glm::vec2>& from,
                          std::vector<glm::vec2>* to) const {
  const glm::vec2 p = from[static_cast<size_t>(i)];
  const float min_d = 2.0f * params_.body_radius;
  glm::vec2 push(0.0f);
  for (int j = 0; j < static_cast<int>(from.size()); ++j) {
    if (j == i) continue;
    const glm::vec2 d = p - from[static_cast<size_t>(j)];
    if (glm::dot(d, d) >= min_d * min_d) continue;
    const float dist = std::sqrt(glm::dot(d, d));
    const glm::vec2 away = dist > 1e-6f ? d / dist : glm::vec2(i < j ? -1.0f : 1.0f, 0.0f);
    push += away * (0.5f * (min_d - dist));
  }
  (*to)[static_cast<size_t>(i)] = PushOut(p, push);
}

template <typename Fn>
void Flock::RunChunks(ThreadPool* pool, int count, Fn&& fn) {
  const int chunks = (count + kChunk - 1) / kChunk;
  if (pool == nullptr || pool->ThreadCount() == 1 || chunks <= 1) {
    fn(0, count);
    return;
  }
  pool->ParallelFor(chunks, [&](int c, int) { fn(c * kChunk, std::min(count, (c + 1) * kChunk)); });
}

void Flock::Project(bool naive, ThreadPool* pool) {
  const int n = size();
  if (grown_for_ != params_.body_radius) {
    grown_props_.clear();
    for (const direct::DirectProp& prop : obstacles_)
      grown_props_.push_back(PropFrame::Of(prop, params_.body_radius));
    grown_for_ = params_.body_radius;
  }
  scratch_.resize(static_cast<size_t>(n));
  std::vector<glm::vec2>* from = &next_.position;
  std::vector<glm::vec2>* to = &scratch_;
  for (int pass = 0; pass < std::max(params_.separation_passes, 1); ++pass) {
    if (naive) {
      for (int i = 0; i < n; ++i) SeparateNaive(i, *from, to);
    } else {
      grid_.Build(*from, 2.0f * params_.body_radius);
      GatherSlots(false);
      RunChunks(pool, n, [&](int a, int b) { SeparateSlots(a, b, to); });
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

void Flock::Step(float dt, ThreadPool* pool) {
  const int n = size();
  if (n == 0 || !(dt > 0.0f)) return;
  grid_.Build(state_.position, params_.neighbour_radius);
  // Neighbours' velocities in the grid's order, beside its sorted positions.
  GatherSlots(true);
  RunChunks(pool, n, [&](int a, int b) { SteerSlots(a, b, dt); });
  Project(false, pool);
}

void Flock::StepNaive(float dt) {
  const int n = size();
  if (n == 0 || !(dt > 0.0f)) return;
  for (int i = 0; i < n; ++i) SteerNaive(i, dt);
  Project(true, nullptr);
}

}  // namespace kinevo::core::crowd
