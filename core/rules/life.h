// Cellular automata in the Life family (the thesis's rule-based systems,
// §5.8): Conway's Life and any outer-totalistic rule in B/S notation
// ("B3/S23" is Life, "B36/S23" HighLife), on a bounded grid (cells outside are
// dead) or a toroidal one (edges wrap), and the bake that turns a run into a
// "board" character whose cells rise while alive, keyed per generation.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/status.h"

namespace kinevo::core::rules {

inline constexpr int kMaxLifeSide = 32;           // cells per side of a grid
inline constexpr int kMaxLifeGenerations = 1000;  // generations in one bake

// Which neighbour counts (0..8 of the Moore neighbourhood) make a dead cell
// born (bit n of `birth`) and keep a live one alive (bit n of `survive`).
struct LifeRule {
  uint16_t birth = 1u << 3;
  uint16_t survive = (1u << 2) | (1u << 3);
  bool operator==(const LifeRule&) const = default;
};

// Parses "B3/S23" (either order, case-insensitive, "B/S2" for no births;
// digits 0..8 each at most once per part). The message says what is wrong
// for the caller to prefix with its place.
Expected<LifeRule> ParseLifeRule(std::string_view text);
// The canonical text, digits ascending: "B3/S23".
std::string LifeRuleText(const LifeRule& rule);

// A grid of width x height cells, row-major (cell (x, y) at y * width + x),
// 1 alive, 0 dead.
struct LifeGrid {
  int width = 0;
  int height = 0;
  bool toroidal = false;
  std::vector<uint8_t> cells;

  // An all-dead grid; 1 <= width, height <= kMaxLifeSide (asserts).
  static LifeGrid Empty(int width, int height, bool toroidal);
  bool Alive(int x, int y) const { return cells[static_cast<size_t>(y) * width + x] != 0; }
  void Set(int x, int y, bool alive) { cells[static_cast<size_t>(y) * width + x] = alive ? 1 : 0; }
  int Population() const;
  bool operator==(const LifeGrid&) const = default;
};

// One generation: every cell at once (double-buffered, as the thesis's Note
// 12 says), counting neighbours across the edges on a toroidal grid and as
// dead beyond them on a bounded one.
LifeGrid StepLife(const LifeGrid& grid, const LifeRule& rule);

// Cells alive with probability `density` in [0, 1], from core::Rng's stream
// (seed, 0x11fe): the same seed gives the same grid everywhere.
void SeedLife(LifeGrid* grid, uint64_t seed, double density);

}  // namespace kinevo::core::rules
