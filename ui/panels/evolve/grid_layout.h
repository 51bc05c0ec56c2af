#pragma once

// The Evolve workspace's arithmetic, kept apart from drawing so it is tested
// without a window: how N candidates tile the grid area, which tile a point
// is over, how dragging a tile onto another or pressing a number key
// reorders the user's ranking, and the history plot's axes. Every function
// is pure; rectangles are in ImGui (window) pixels, y down.

#include <span>
#include <vector>

namespace kinevo::ui {

struct GridRect {
  float x = 0, y = 0, width = 0, height = 0;
  bool Contains(float px, float py) const {
    return px >= x && px < x + width && py >= y && py < y + height;
  }
};

// Columns and rows of a grid of tiles.
struct GridShape {
  int columns = 1;
  int rows = 1;
  int Cells() const { return columns * rows; }
};

// The fewest tiles shown at once and the most (the paper's grid: 3 x 3 to 4 x 4).
inline constexpr int kMinGridTiles = 1;
inline constexpr int kMaxGridTiles = 16;

// The landscape grid for `count` tiles (clamped to [1, 16]): 1, 2 x 1,
// 2 x 2, 3 x 2, 3 x 3 (7-9), 4 x 3 (10-12), 4 x 4 (13-16). Columns >= rows,
// because the grid area is wider than tall.
GridShape GridShapeFor(int count);

// Tile `index` (row-major) of `shape` inside `area`, with `gap` pixels
// between tiles and around them. Tiles are equal; the grid is centred. An
// index outside the shape gives an empty rectangle.
GridRect TileRect(const GridRect& area, GridShape shape, int index, float gap);

// The tile of `count` (row-major, the first `count` cells of `shape`) under
// (px, py), or -1 over a gap, outside the area, or over an empty cell.
int TileAt(const GridRect& area, GridShape shape, int count, float gap, float px, float py);

// Drag-to-reorder: the entry at position `from` of `order` moves to position
// `to` and the entries between shift by one towards `from` (a list's drag
// and drop, as a file manager reorders). Positions out of range leave the
// order unchanged.
std::vector<int> MoveInOrder(std::span<const int> order, int from, int to);

// A number key on a hovered tile: the entry at position `at` gets rank
// `rank` (1 = best), i.e. MoveInOrder(order, at, rank - 1); a rank past the
// end puts it last.
std::vector<int> RankAt(std::span<const int> order, int at, int rank);

// The history plot's value axis: [lo, hi] covering every finite value with
// a little headroom, widened to at least `min_span` around a constant
// series; {0, 1} without a finite value.
struct PlotRange {
  float lo = 0.0f, hi = 1.0f;
};
PlotRange PlotRangeOf(std::span<const float> a, std::span<const float> b, float min_span = 1e-3f);

// The plot's frame: generations 0..last along x in [x0, x1], values
// range.lo..range.hi along y from y1 (bottom) up to y0 (top).
struct PlotAxes {
  float x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  int last_generation = 0;  // >= 0
  PlotRange range;
  float X(int generation) const;
  float Y(float value) const;
  // The generation nearest screen x (clamped to [0, last_generation]).
  int GenerationAt(float x) const;
};

}  // namespace kinevo::ui
