#include "core/rules/life.h"

#include <cassert>
#include <cctype>

#include "core/base/random.h"

namespace kinevo::core::rules {

Expected<LifeRule> ParseLifeRule(std::string_view text) {
  LifeRule rule{0, 0};
  bool seen_b = false, seen_s = false;
  uint16_t* part = nullptr;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(text[i])));
    if (c == 'B' || c == 'S') {
      bool& seen = c == 'B' ? seen_b : seen_s;
      if (seen) return Status::Error("rule \"" + std::string(text) + "\": '" + c + "' twice");
      seen = true;
      part = c == 'B' ? &rule.birth : &rule.survive;
    } else if (c >= '0' && c <= '8' && part != nullptr) {
      const uint16_t bit = static_cast<uint16_t>(1u << (c - '0'));
      if (*part & bit) {
        return Status::Error("rule \"" + std::string(text) + "\": digit " + c + " twice");
      }
      *part |= bit;
    } else if (c == '/' && part != nullptr) {
      part = nullptr;
    } else {
      return Status::Error("rule \"" + std::string(text) +
                           "\": expected B/S notation such as \"B3/S23\" (births, then "
                           "survivals, digits 0 to 8), got '" +
                           text[i] + "' at character " + std::to_string(i + 1));
    }
  }
  if (!seen_b || !seen_s) {
    return Status::Error(
        "rule \"" + std::string(text) +
        "\": expected B/S notation such as \"B3/S23\" with both a B and an S part");
  }
  return rule;
}

std::string LifeRuleText(const LifeRule& rule) {
  std::string text = "B";
  for (int n = 0; n <= 8; ++n)
    if (rule.birth & (1u << n)) text += static_cast<char>('0' + n);
  text += "/S";
  for (int n = 0; n <= 8; ++n)
    if (rule.survive & (1u << n)) text += static_cast<char>('0' + n);
  return text;
}

LifeGrid LifeGrid::Empty(int width, int height, bool toroidal) {
  assert(width >= 1 && width <= kMaxLifeSide && height >= 1 && height <= kMaxLifeSide);
  LifeGrid grid;
  grid.width = width;
  grid.height = height;
  grid.toroidal = toroidal;
  grid.cells.assign(static_cast<size_t>(width) * height, 0);
  return grid;
}

int LifeGrid::Population() const {
  int n = 0;
  for (uint8_t c : cells) n += c;
  return n;
}

LifeGrid StepLife(const LifeGrid& grid, const LifeRule& rule) {
  LifeGrid next = grid;
  const int w = grid.width, h = grid.height;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      int n = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          int nx = x + dx, ny = y + dy;
          if (grid.toroidal) {
            nx = (nx + w) % w;
            ny = (ny + h) % h;
          } else if (nx < 0 || ny < 0 || nx >= w || ny >= h) {
            continue;
          }
          n += grid.Alive(nx, ny) ? 1 : 0;
        }
      }
      const uint16_t bit = static_cast<uint16_t>(1u << n);
      next.Set(x, y, grid.Alive(x, y) ? (rule.survive & bit) != 0 : (rule.birth & bit) != 0);
    }
  }
  return next;
}

void SeedLife(LifeGrid* grid, uint64_t seed, double density) {
  Rng rng = Rng::Stream(seed, 0x11fe);
  for (uint8_t& c : grid->cells) c = rng.Bernoulli(density) ? 1 : 0;
}

}  // namespace kinevo::core::rules
