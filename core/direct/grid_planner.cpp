#include "core/direct/grid_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>
#include <string>

namespace kinevo::core::direct {
namespace {

bool Blocks(const DirectProp& p, const GridPlanOptions& o) {
  switch (p.kind) {
    case PropKind::kBarrier:
      return o.block_barrier;
    case PropKind::kTrap:
      return o.block_trap;
    case PropKind::kDoor:
      return o.block_door;
    case PropKind::kTunnel:
      return o.block_tunnel;
    case PropKind::kBridge:
      return o.block_bridge;
  }
  return false;
}

std::string Where(glm::vec2 p) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "(%.2f, %.2f)", p.x, p.y);
  return buf;
}

struct Grid {
  glm::vec2 origin{0.0f};  // centre of cell (0, 0)
  float cell = 0.2f;
  int nx = 0, nz = 0;
  std::vector<uint8_t> blocked;

  glm::vec2 Centre(int i) const {
    return origin + cell * glm::vec2(static_cast<float>(i % nx), static_cast<float>(i / nx));
  }
  int Nearest(glm::vec2 p) const {
    const glm::vec2 g = (p - origin) / cell;
    const int x = std::clamp(static_cast<int>(std::lround(g.x)), 0, nx - 1);
    const int z = std::clamp(static_cast<int>(std::lround(g.y)), 0, nz - 1);
    return z * nx + x;
  }
};

}  // namespace

Expected<GridPlan> PlanGridPath(std::span<const DirectProp> props, glm::vec2 start, glm::vec2 goal,
                                const GridPlanOptions& o) {
  if (!(o.cell >= 0.05f && o.cell <= 2.0f))
    return Status::Error("plan path: the cell size must be in [0.05, 2] m");
  if (!(o.radius >= 0.0f && o.radius <= 2.0f))
    return Status::Error("plan path: the character's radius must be in [0, 2] m");
  if (!(o.margin >= 0.0f && o.margin <= 100.0f))
    return Status::Error("plan path: the margin must be in [0, 100] m");
  for (glm::vec2 p : {start, goal}) {
    if (!(std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate))
      return Status::Error("plan path: " + Where(p) + " is out of range");
  }
  std::vector<const DirectProp*> blocking;
  for (const DirectProp& p : props)
    if (Blocks(p, o)) blocking.push_back(&p);
  // The footprint of the character must be clear, not only its root.
  auto blocked_by = [&](glm::vec2 p) -> const DirectProp* {
    for (const DirectProp* b : blocking)
      if (b->Contains(p, o.radius)) return b;
    return nullptr;
  };
  if (const DirectProp* b = blocked_by(start))
    return Status::Error("plan path: the start " + Where(start) + " is inside " +
                         PropKindName(b->kind) + " '" + b->name + "' grown by the radius");
  if (const DirectProp* b = blocked_by(goal))
    return Status::Error("plan path: the goal " + Where(goal) + " is inside " +
                         PropKindName(b->kind) + " '" + b->name +
                         "' grown by the character's radius; pick a free spot");

  if (glm::distance(start, goal) < o.cell)
    return Status::Error("plan path: the goal " + Where(goal) + " is within one cell of the start");
  glm::vec2 lo = glm::min(start, goal), hi = glm::max(start, goal);
  for (const DirectProp* b : blocking) {
    const float r = 0.5f * std::hypot(b->width, b->depth);
    lo = glm::min(lo, b->xz - r);
    hi = glm::max(hi, b->xz + r);
  }
  lo -= o.margin + o.radius;
  hi += o.margin + o.radius;
  Grid g;
  g.cell = o.cell;
  g.origin = lo;
  const double nx = std::ceil((hi.x - lo.x) / o.cell) + 1.0,
               nz = std::ceil((hi.y - lo.y) / o.cell) + 1.0;
  if (nx * nz > static_cast<double>(o.max_cells)) {
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  "plan path: the area is %.0f x %.0f cells of %.2f m, over the limit of %d", nx,
                  nz, o.cell, o.max_cells);
    return Status::Error(buf);
  }
  g.nx = static_cast<int>(nx);
  g.nz = static_cast<int>(nz);
  const int n = g.nx * g.nz;
  g.blocked.assign(static_cast<size_t>(n), 0);
  for (int i = 0; i < n; ++i) g.blocked[static_cast<size_t>(i)] = blocked_by(g.Centre(i)) ? 1 : 0;

  // The cells nearest the ends may be blocked even though the ends are not
  // (the grid is coarser than the props); start from the nearest free one.
  auto nearest_free = [&](glm::vec2 p) {
    int best = -1;
    float best_d = std::numeric_limits<float>::infinity();
    const int c = g.Nearest(p);
    const int cx = c % g.nx, cz = c / g.nx;
    for (int dz = -2; dz <= 2; ++dz)
      for (int dx = -2; dx <= 2; ++dx) {
        const int x = cx + dx, z = cz + dz;
        if (x < 0 || z < 0 || x >= g.nx || z >= g.nz) continue;
        const int i = z * g.nx + x;
        const float d = glm::distance(g.Centre(i), p);
        if (!g.blocked[static_cast<size_t>(i)] && d < best_d) best = i, best_d = d;
      }
    return best;
  };
  const int s = nearest_free(start), t = nearest_free(goal);
  if (s < 0 || t < 0)
    return Status::Error("plan path: no free cell near the " +
                         std::string(s < 0 ? "start" : "goal"));

  // A* with the octile distance (exact on an 8-connected grid without
  // obstacles, so admissible and consistent). The open list orders by f,
  // then by the cell index, so ties never depend on insertion order.
  const float kDiag = std::sqrt(2.0f);
  auto h = [&](int i) {
    const float dx = std::abs(static_cast<float>(i % g.nx - t % g.nx));
    const float dz = std::abs(static_cast<float>(i / g.nx - t / g.nx));
    return o.cell * (std::max(dx, dz) + (kDiag - 1.0f) * std::min(dx, dz));
  };
  std::vector<float> cost(static_cast<size_t>(n), std::numeric_limits<float>::infinity());
  std::vector<int> from(static_cast<size_t>(n), -1);
  std::vector<uint8_t> closed(static_cast<size_t>(n), 0);
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  cost[static_cast<size_t>(s)] = 0.0f;
  open.push({h(s), s});
  GridPlan plan;
  plan.grid = {g.nx, g.nz};
  while (!open.empty()) {
    const int i = open.top().second;
    open.pop();
    if (closed[static_cast<size_t>(i)]) continue;
    closed[static_cast<size_t>(i)] = 1;
    ++plan.expanded;
    if (i == t) break;
    const int x = i % g.nx, z = i / g.nx;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dz == 0) continue;
        const int ax = x + dx, az = z + dz;
        if (ax < 0 || az < 0 || ax >= g.nx || az >= g.nz) continue;
        const int j = az * g.nx + ax;
        if (g.blocked[static_cast<size_t>(j)] || closed[static_cast<size_t>(j)]) continue;
        // No corner cutting: a diagonal step needs both side cells free.
        if (dx != 0 && dz != 0 &&
            (g.blocked[static_cast<size_t>(z * g.nx + ax)] ||
             g.blocked[static_cast<size_t>(az * g.nx + x)]))
          continue;
        const float c = cost[static_cast<size_t>(i)] + o.cell * (dx != 0 && dz != 0 ? kDiag : 1.0f);
        if (c < cost[static_cast<size_t>(j)]) {
          cost[static_cast<size_t>(j)] = c;
          from[static_cast<size_t>(j)] = i;
          open.push({c + h(j), j});
        }
      }
  }
  if (!closed[static_cast<size_t>(t)])
    return Status::Error("plan path: no path from " + Where(start) + " to " + Where(goal) +
                         ": the props close it off (a character needs " +
                         std::to_string(static_cast<int>(std::lround(200.0f * o.radius))) +
                         " cm of room)");

  std::vector<glm::vec2> cells;
  for (int i = t; i >= 0; i = from[static_cast<size_t>(i)]) cells.push_back(g.Centre(i));
  std::reverse(cells.begin(), cells.end());
  cells.front() = start;
  cells.back() = goal;
  for (size_t k = 1; k < cells.size(); ++k)
    plan.grid_length += glm::distance(cells[k - 1], cells[k]);

  // Line-of-sight smoothing ("string pulling"): from each kept point jump
  // to the farthest later cell it sees, sampled every quarter cell.
  auto sees = [&](glm::vec2 a, glm::vec2 b) {
    const float len = glm::distance(a, b);
    const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.25f * o.cell))));
    for (int k = 0; k <= steps; ++k)
      if (blocked_by(a + (b - a) * (static_cast<float>(k) / steps))) return false;
    return true;
  };
  plan.points.push_back(cells.front());
  size_t at = 0;
  while (at + 1 < cells.size()) {
    // Forward, so the work stays linear in the path's length for convex
    // props (a long detour does not test every pair of its cells).
    size_t next = at + 1;
    while (next + 1 < cells.size() && sees(cells[at], cells[next + 1])) ++next;
    plan.points.push_back(cells[next]);
    at = next;
  }
  for (size_t k = 1; k < plan.points.size(); ++k)
    plan.length += glm::distance(plan.points[k - 1], plan.points[k]);
  return plan;
}

}  // namespace kinevo::core::direct
