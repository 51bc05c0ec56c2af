#include "core/rules/lsystem.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/glm.hpp>

#include "core/base/random.h"

namespace kinevo::core::rules {

namespace {

// For each byte: the indices of its rules in system.rules.
using RuleTable = std::array<std::vector<int>, 256>;

RuleTable MakeTable(const LSystem& system) {
  RuleTable table;
  for (size_t i = 0; i < system.rules.size(); ++i) {
    table[static_cast<unsigned char>(system.rules[i].symbol)].push_back(static_cast<int>(i));
  }
  return table;
}

}  // namespace

std::string LSystemProblem(const LSystem& system) {
  if (system.axiom.empty()) return "the axiom is empty";
  if (system.axiom.size() > static_cast<size_t>(kMaxLSystemRuleText)) {
    return "the axiom has " + std::to_string(system.axiom.size()) +
           " symbols, above the limit of " + std::to_string(kMaxLSystemRuleText);
  }
  if (system.rules.size() > static_cast<size_t>(kMaxLSystemRules)) {
    return std::to_string(system.rules.size()) + " rules exceed the limit of " +
           std::to_string(kMaxLSystemRules);
  }
  for (size_t i = 0; i < system.rules.size(); ++i) {
    const LSystemRule& r = system.rules[i];
    if (r.successor.size() > static_cast<size_t>(kMaxLSystemRuleText)) {
      return "rule " + std::to_string(i) + " has " + std::to_string(r.successor.size()) +
             " symbols, above the limit of " + std::to_string(kMaxLSystemRuleText);
    }
    if (!std::isfinite(r.weight) || !(r.weight > 0.0)) {
      return "rule " + std::to_string(i) + ": weight must be > 0";
    }
  }
  if (system.iterations < 0 || system.iterations > kMaxLSystemIterations) {
    return "iterations must be 0 to " + std::to_string(kMaxLSystemIterations);
  }
  if (!std::isfinite(system.angle_degrees)) return "the angle must be a finite number";
  return "";
}

int64_t ExpandedLengthBound(const LSystem& system, int iterations) {
  const RuleTable table = MakeTable(system);
  std::array<int64_t, 256> count{};
  for (char c : system.axiom) ++count[static_cast<unsigned char>(c)];
  constexpr int64_t kCap = int64_t{kMaxLSystemLength} + 1;
  auto total = [&] {
    int64_t n = 0;
    for (int64_t c : count) n = std::min(kCap, n + c);
    return n;
  };
  for (int it = 0; it < iterations; ++it) {
    std::array<int64_t, 256> next{};
    for (int s = 0; s < 256; ++s) {
      if (count[s] == 0) continue;
      if (table[s].empty()) {
        next[s] = std::min(kCap, next[s] + count[s]);
        continue;
      }
      // Each occurrence becomes one of the successors: bound by the one that
      // adds the most symbols, per symbol kind it produces.
      std::array<int64_t, 256> most{};
      for (int r : table[s]) {
        std::array<int64_t, 256> made{};
        for (char c : system.rules[r].successor) ++made[static_cast<unsigned char>(c)];
        for (int k = 0; k < 256; ++k) most[k] = std::max(most[k], made[k]);
      }
      for (int k = 0; k < 256; ++k) {
        if (most[k] == 0) continue;
        const int64_t add = count[s] > kCap / most[k] ? kCap : count[s] * most[k];
        next[k] = std::min(kCap, next[k] + add);
      }
    }
    count = next;
    if (total() >= kCap) return kCap;
  }
  return total();
}

Expected<std::string> Expand(const LSystem& system) {
  if (std::string problem = LSystemProblem(system); !problem.empty()) {
    return Status::Error("L-system: " + problem);
  }
  for (int it = 1; it <= system.iterations; ++it) {
    const int64_t bound = ExpandedLengthBound(system, it);
    if (bound > kMaxLSystemLength) {
      return Status::Error("L-system: iteration " + std::to_string(it) + " would make more than " +
                           std::to_string(kMaxLSystemLength) +
                           " symbols, the limit (use fewer iterations or shorter rules)");
    }
  }
  const RuleTable table = MakeTable(system);
  std::string current = system.axiom;
  for (int it = 0; it < system.iterations; ++it) {
    std::string next;
    next.reserve(static_cast<size_t>(ExpandedLengthBound(system, it + 1)));
    for (size_t i = 0; i < current.size(); ++i) {
      const std::vector<int>& choices = table[static_cast<unsigned char>(current[i])];
      if (choices.empty()) {
        next += current[i];
      } else if (choices.size() == 1) {
        next += system.rules[choices[0]].successor;
      } else {
        double sum = 0.0;
        for (int r : choices) sum += system.rules[r].weight;
        Rng rng = Rng::Stream(system.seed, static_cast<uint64_t>(it), i);
        double u = rng.Uniform() * sum;
        int pick = choices.back();
        for (int r : choices) {
          if (u < system.rules[r].weight) {
            pick = r;
            break;
          }
          u -= system.rules[r].weight;
        }
        next += system.rules[pick].successor;
      }
    }
    current = std::move(next);
  }
  return current;
}

Expected<std::vector<PlantSegment>> DrawPlant(const std::string& symbols, float angle_degrees,
                                              float step) {
  // The turtle's frame (The Algorithmic Beauty of Plants, §1.5): heading H,
  // left L, up U, kept orthonormal by turning them in pairs; in double so a
  // long string's rounding stays far below a millimetre.
  struct Turtle {
    glm::dvec3 position{0.0};
    glm::dvec3 h{0.0, 1.0, 0.0};
    glm::dvec3 l{-1.0, 0.0, 0.0};
    glm::dvec3 u{0.0, 0.0, 1.0};
    int joint = -1;  // the segment whose end the turtle stands on
    int depth = 0;
  };
  const double turn = angle_degrees * 3.14159265358979323846 / 180.0;
  const double c = std::cos(turn), sn = std::sin(turn);
  // Turns a toward b by the angle (b away from a), sign -1 the other way.
  auto rotate = [&](glm::dvec3& a, glm::dvec3& b, double sign) {
    const glm::dvec3 a2 = a * c + b * (sign * sn);
    b = b * c - a * (sign * sn);
    a = a2;
  };
  std::vector<PlantSegment> segments;
  std::vector<Turtle> stack;
  Turtle turtle;
  for (size_t i = 0; i < symbols.size(); ++i) {
    switch (symbols[i]) {
      case 'F':
      case 'G': {
        if (segments.size() >= static_cast<size_t>(kMaxPlantSegments)) {
          return Status::Error("L-system: the plant would have more than " +
                               std::to_string(kMaxPlantSegments) +
                               " segments, the limit (use fewer iterations)");
        }
        PlantSegment s;
        s.parent = turtle.joint;
        s.from = glm::vec3(turtle.position);
        turtle.position += turtle.h * static_cast<double>(step);
        s.to = glm::vec3(turtle.position);
        s.depth = turtle.depth;
        segments.push_back(s);
        turtle.joint = static_cast<int>(segments.size()) - 1;
        ++turtle.depth;
        break;
      }
      case '+':  // yaw left: H toward L
        rotate(turtle.h, turtle.l, 1.0);
        break;
      case '-':  // yaw right
        rotate(turtle.h, turtle.l, -1.0);
        break;
      case '^':  // pitch up: H toward U
        rotate(turtle.h, turtle.u, 1.0);
        break;
      case '&':  // pitch down
        rotate(turtle.h, turtle.u, -1.0);
        break;
      case '\\':  // roll left: U toward L
        rotate(turtle.u, turtle.l, 1.0);
        break;
      case '/':  // roll right
        rotate(turtle.u, turtle.l, -1.0);
        break;
      case '|':  // turn around (yaw 180 degrees)
        turtle.h = -turtle.h;
        turtle.l = -turtle.l;
        break;
      case '[':
        if (stack.size() >= static_cast<size_t>(kMaxLSystemLength)) break;
        stack.push_back(turtle);
        break;
      case ']':
        if (stack.empty()) {
          return Status::Error("L-system: ']' at symbol " + std::to_string(i + 1) +
                               " has no matching '['");
        }
        turtle = stack.back();
        stack.pop_back();
        break;
      default:
        break;
    }
  }
  if (!stack.empty()) {
    return Status::Error("L-system: " + std::to_string(stack.size()) + " '[' never closed");
  }
  return segments;
}

}  // namespace kinevo::core::rules
