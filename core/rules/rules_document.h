// The extension document "rules" (core::Project::extensions): the project's
// Life board and L-system plant as the Rules panel edits them, changed only by
// core::SetExtensionCommand (undoable), and the bakes that turn each into a
// character plus a clip of ordinary keys (so it plays, edits and exports like
// any clip).
//
//   {"life": {"rule": "B3/S23", "width": 16, "height": 16, "toroidal": true,
//             "cells": ["..#.....", ...] (one string a row, '#' alive),
//             "generation": 0, "generations": 32, "seconds_per_generation": 0.25,
//             "cell_size": 0.2, "rise": 0.15},
//    "lsystem": {"axiom": "X", "rules": [{"symbol": "X", "successor": "F[+X]F[-X]+X",
//                "weight": 1}], "angle": 25, "iterations": 4, "seed": 1,
//                "step": 0.08, "seconds_per_step": 0.12},
//    "bindings": [{"signal": "life_population", "clip": "wave", "dof": "r_elbow.rz",
//                  "scale": 0.05, "offset": 0}, {"signal": "life_cell", "cell": [2, 3], ...}]}
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/rules/life.h"
#include "core/rules/lsystem.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core::rules {

inline constexpr const char* kRulesExtension = "rules";
inline constexpr int kMaxBakeKeys = 200000;  // keys in one baked clip

struct LifeSettings {
  LifeRule rule;
  LifeGrid grid = LifeGrid::Empty(16, 16, true);  // the board now (seeded, drawn, stepped)
  int generation = 0;                    // generations stepped since the board was seeded or drawn
  int generations = 32;                  // generations a bake runs, 1..kMaxLifeGenerations
  float seconds_per_generation = 0.25f;  // (0, 10]
  float cell_size = 0.2f;                // metres between cell centres, (0, 10]
  float rise = 0.15f;                    // metres a live cell stands up, (0, 10]
  bool operator==(const LifeSettings&) const = default;
};

struct PlantSettings {
  LSystem system;
  float step = 0.08f;              // metres a segment, (0, 10]
  float seconds_per_step = 0.12f;  // growth time of one segment, (0, 10]
  bool operator==(const PlantSettings&) const = default;
};

inline constexpr int kMaxRuleBindings = 64;

// What a binding reads from a rule system, one value per generation.
enum class RuleSignal {
  kLifePopulation,  // "life_population": live cells of the board, generation 0..generations
  kLifeCell,        // "life_cell": 1 while cell (cell_x, cell_y) is alive, else 0
  kTurtleAngle,     // "turtle_angle": the L-system's string after 0..iterations rewrites,
                    // drawn by the turtle: its last segment's angle (radians, counter-
                    // clockwise from +Y in the XY plane; 0 when it draws none)
};

// A rule system driving an existing character's joint, as the thesis's
// rule-based section drives props and joints: the signal, mapped as
// offset + scale * signal (clamped to the DOF's limits), is baked to keys on
// `dof` of the clip `clip` (generation g at g * the system's seconds per
// generation: Life's seconds_per_generation, the plant's seconds_per_step).
struct RuleBinding {
  RuleSignal signal = RuleSignal::kLifePopulation;
  int cell_x = 0, cell_y = 0;  // kLifeCell: the cell, within the board
  std::string clip;            // the clip whose channel is keyed (names its character)
  std::string dof;             // the DOF's name in that character's skeleton ("l_elbow.rz")
  float scale = 0.05f;         // DOF units (radians, metres) per signal unit, finite
  float offset = 0.0f;         // DOF units, finite
  bool operator==(const RuleBinding&) const = default;
};

// "life_population", "life_cell", "turtle_angle".
const char* RuleSignalName(RuleSignal signal);

struct RulesDocument {
  LifeSettings life;
  PlantSettings plant;
  std::vector<RuleBinding> bindings;  // at most kMaxRuleBindings; saved only when not empty
  bool operator==(const RulesDocument&) const = default;
};

// A glider on a 16 x 16 torus under Life; the classic fractal plant
// (X -> F+[[X]-X]-F[-FX]+X, F -> FF, 25 degrees, 4 iterations).
RulesDocument DefaultRulesDocument();

// Reads the document; an error names `source` and the JSON path
// ("demo.kinevo /extensions/rules/life/width: expected an integer from 1 to
// 32, got 500"). Missing members take the defaults.
Expected<RulesDocument> ReadRulesDocument(std::string_view text, std::string_view source);
// Compact canonical JSON (keys sorted), as Project::extensions keeps it.
std::string WriteRulesDocument(const RulesDocument& document);

// A character and its clip, for the editor to add as one undo step.
struct RuleBake {
  std::string character;  // a suggested name; the caller makes it unique
  Skeleton skeleton;
  Clip clip;  // clip.character == character
};

// A "Life board": a root joint and, per cell, a fixed post on the XZ plane
// (`cell_size` apart, chained along each row) with a "cell_X_Y" joint on it
// whose "ty" DOF raises it; the clip runs the board
// for `generations` generations from its current cells and keys each cell
// that ever changes: a live cell stands at `rise`, a dead one at 0, moving
// linearly over the last fifth of the generation before it changes. Refuses
// more than kMaxBakeKeys keys.
Expected<RuleBake> BakeLifeBoard(const LifeSettings& life);

// A "plant": the expanded L-system drawn by the turtle, one joint per
// segment (tx, ty DOFs, and tz when the turtle leaves the XY plane: the segment's vector in the
// parent's frame; the rest pose is the grown plant). The clip grows it from the root: a segment at
// depth d grows from 0 to full length over [d, d + 1] * seconds_per_step.
Expected<RuleBake> BakePlant(const PlantSettings& plant);

}  // namespace kinevo::core::rules
