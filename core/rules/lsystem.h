// L-systems (Lindenmayer): an axiom rewritten `iterations` times by rules,
// every symbol in parallel; deterministic (one rule per symbol) or
// stochastic (several weighted rules per symbol, chosen from core::Rng's
// stream (seed, iteration, position), so a seed gives one plant everywhere).
// A 3D turtle reads the result as a branching skeleton that grows up +Y.
//
// The string grows exponentially with the iterations, so Expand bounds the
// length from symbol counts before it builds any string.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/base/status.h"

namespace kinevo::core::rules {

inline constexpr int kMaxLSystemIterations = 16;
inline constexpr int kMaxLSystemLength = 100000;  // symbols after the last iteration
inline constexpr int kMaxLSystemRuleText = 256;   // symbols in the axiom or a successor
inline constexpr int kMaxLSystemRules = 64;
inline constexpr int kMaxPlantSegments = 1024;  // drawn segments (joints of the plant)

struct LSystemRule {
  char symbol = 'F';
  std::string successor;
  double weight = 1.0;  // > 0; relative to the symbol's other rules
  bool operator==(const LSystemRule&) const = default;
};

struct LSystem {
  std::string axiom = "F";
  std::vector<LSystemRule> rules;  // a symbol without a rule stays as it is
  float angle_degrees = 25.0f;     // the turtle's turn for '+' and '-'
  int iterations = 4;              // 0..kMaxLSystemIterations
  uint64_t seed = 1;               // used when a symbol has several rules
  bool operator==(const LSystem&) const = default;
};

// Problems with the system itself (sizes, weights, iterations), "" if none.
std::string LSystemProblem(const LSystem& system);

// An upper bound of the length after `iterations` rewrites (exact for a
// deterministic system), computed from symbol counts; saturates just above
// kMaxLSystemLength.
int64_t ExpandedLengthBound(const LSystem& system, int iterations);

// The string after system.iterations rewrites. Refuses, before building it,
// a system whose string would pass kMaxLSystemLength: "L-system: iteration 9
// would make 262144 symbols, above the limit of 100000 (fewer iterations or
// shorter rules)".
Expected<std::string> Expand(const LSystem& system);

// A drawn segment: from the end of `parent` (-1: the root at the origin).
struct PlantSegment {
  int parent = -1;
  glm::vec3 from{0.0f};
  glm::vec3 to{0.0f};
  int depth = 0;  // segments between the root and this one's start
};

// The turtle, in 3D as in The Algorithmic Beauty of Plants: 'F' and 'G'
// draw a segment of `step` metres along the heading H; by the angle, '+' and
// '-' yaw left and right (H toward the left L, or away), '^' and '&' pitch up
// and down (H toward the up U, or away), '\\' and '/' roll left and right (U
// toward L, or away), '|' turns around; '[' pushes and ']' pops the state;
// other symbols only steer the rewriting. The turtle starts at the origin
// heading +Y, with L = -X and U = +Z, so a string of only '+' and '-' draws
// in the XY plane, '+' counter-clockwise seen from +Z.
// Fails on an unmatched bracket or more than kMaxPlantSegments segments.
Expected<std::vector<PlantSegment>> DrawPlant(const std::string& symbols, float angle_degrees,
                                              float step);

}  // namespace kinevo::core::rules
