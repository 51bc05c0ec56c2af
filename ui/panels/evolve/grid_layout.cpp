#include "ui/panels/evolve/grid_layout.h"

#include <algorithm>
#include <cmath>

namespace kinevo::ui {

GridShape GridShapeFor(int count) {
  count = std::clamp(count, kMinGridTiles, kMaxGridTiles);
  if (count == 1) return {1, 1};
  if (count == 2) return {2, 1};
  if (count <= 4) return {2, 2};
  if (count <= 6) return {3, 2};
  if (count <= 9) return {3, 3};
  if (count <= 12) return {4, 3};
  return {4, 4};
}

GridRect TileRect(const GridRect& area, GridShape shape, int index, float gap) {
  if (shape.columns < 1 || shape.rows < 1 || index < 0 || index >= shape.Cells()) return {};
  const float w = std::max(0.0f, (area.width - gap * (shape.columns + 1)) / shape.columns);
  const float h = std::max(0.0f, (area.height - gap * (shape.rows + 1)) / shape.rows);
  const int column = index % shape.columns, row = index / shape.columns;
  return {area.x + gap + column * (w + gap), area.y + gap + row * (h + gap), w, h};
}

int TileAt(const GridRect& area, GridShape shape, int count, float gap, float px, float py) {
  if (!area.Contains(px, py)) return -1;
  const int cells = std::min(count, shape.Cells());
  for (int i = 0; i < cells; ++i) {
    if (TileRect(area, shape, i, gap).Contains(px, py)) return i;
  }
  return -1;
}

std::vector<int> MoveInOrder(std::span<const int> order, int from, int to) {
  std::vector<int> out(order.begin(), order.end());
  const int n = static_cast<int>(out.size());
  if (from < 0 || from >= n || to < 0 || to >= n || from == to) return out;
  const int moved = out[from];
  out.erase(out.begin() + from);
  out.insert(out.begin() + to, moved);
  return out;
}

std::vector<int> RankAt(std::span<const int> order, int at, int rank) {
  const int n = static_cast<int>(order.size());
  return MoveInOrder(order, at, std::clamp(rank - 1, 0, std::max(n - 1, 0)));
}

PlotRange PlotRangeOf(std::span<const float> a, std::span<const float> b, float min_span) {
  float lo = INFINITY, hi = -INFINITY;
  for (std::span<const float> series : {a, b}) {
    for (float v : series) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (lo > hi) return {0.0f, 1.0f};
  if (hi - lo < min_span) {
    const float mid = 0.5f * (lo + hi);
    lo = mid - 0.5f * min_span;
    hi = mid + 0.5f * min_span;
  }
  // 5% headroom so the best curve does not run along the frame.
  const float pad = 0.05f * (hi - lo);
  return {lo - pad, hi + pad};
}

float PlotAxes::X(int generation) const {
  if (last_generation <= 0) return 0.5f * (x0 + x1);
  return x0 + (x1 - x0) * static_cast<float>(generation) / static_cast<float>(last_generation);
}

float PlotAxes::Y(float value) const {
  const float span = range.hi - range.lo;
  if (!(span > 0.0f)) return 0.5f * (y0 + y1);
  return y1 - (y1 - y0) * (value - range.lo) / span;
}

int PlotAxes::GenerationAt(float x) const {
  if (last_generation <= 0 || !(x1 > x0)) return 0;
  const float g = (x - x0) / (x1 - x0) * static_cast<float>(last_generation);
  return std::clamp(static_cast<int>(std::lround(g)), 0, last_generation);
}

}  // namespace kinevo::ui
