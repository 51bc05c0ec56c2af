// The "rules" document and its bakes (see rules_document.h).
//
// Sections:
//   1. Defaults
//   2. Reading (JsonCursor, errors with the JSON path) and writing
//   3. Bakes: the Life board and the plant
#include "core/rules/rules_document.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/base/json_reader.h"
#include "core/base/status_try.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core::rules {

// ---------------------------------------------------------------------------
// 1. Defaults

RulesDocument DefaultRulesDocument() {
  RulesDocument doc;
  // A glider heading to +x, +y (down-right on the board).
  for (auto [x, y] : {std::pair{2, 1}, {3, 2}, {1, 3}, {2, 3}, {3, 3}})
    doc.life.grid.Set(x, y, true);
  doc.plant.system.axiom = "X";
  doc.plant.system.rules = {{'X', "F+[[X]-X]-F[-FX]+X", 1.0}, {'F', "FF", 1.0}};
  doc.plant.system.angle_degrees = 25.0f;
  doc.plant.system.iterations = 4;
  return doc;
}

// ---------------------------------------------------------------------------
// 2. Reading and writing

namespace {

Status ReadPositive(const JsonCursor& c, std::string_view key, float* out) {
  if (!c.Has(key)) return Status::Ok();
  auto n = c.NumberAt(key);
  if (!n.ok()) return n.status();
  if (!std::isfinite(*n) || !(*n > 0.0) || *n > 10.0) {
    return c.ErrorAt(key, "expected a number in (0, 10]");
  }
  *out = static_cast<float>(*n);
  return Status::Ok();
}

Status ReadLife(const JsonCursor& c, LifeSettings* life) {
  KINEVO_TRY(c.ExpectObject());
  KINEVO_TRY(c.ExpectKeys({"rule", "width", "height", "toroidal", "cells", "generation",
                           "generations", "seconds_per_generation", "cell_size", "rise"}));
  std::string rule = LifeRuleText(life->rule);
  KINEVO_TRY(c.OptionalString("rule", &rule));
  auto parsed = ParseLifeRule(rule);
  if (!parsed.ok()) return c.ErrorAt("rule", parsed.status().message());
  life->rule = *parsed;
  int width = life->grid.width, height = life->grid.height;
  bool toroidal = life->grid.toroidal;
  KINEVO_TRY(c.OptionalInteger("width", 1, kMaxLifeSide, &width));
  KINEVO_TRY(c.OptionalInteger("height", 1, kMaxLifeSide, &height));
  KINEVO_TRY(c.OptionalBool("toroidal", &toroidal));
  LifeGrid grid = LifeGrid::Empty(width, height, toroidal);
  if (auto cells = c.Find("cells")) {
    KINEVO_TRY(cells->ExpectArray());
    if (cells->size() != static_cast<size_t>(height)) {
      return cells->Error("expected " + std::to_string(height) + " rows (the height), got " +
                          std::to_string(cells->size()));
    }
    for (int y = 0; y < height; ++y) {
      JsonCursor row = cells->Element(static_cast<size_t>(y));
      auto text = row.String();
      if (!text.ok()) return text.status();
      if (text->size() != static_cast<size_t>(width)) {
        return row.Error("expected " + std::to_string(width) + " cells (the width), got " +
                         std::to_string(text->size()));
      }
      for (int x = 0; x < width; ++x) {
        const char ch = (*text)[static_cast<size_t>(x)];
        if (ch != '.' && ch != '#') {
          return row.Error("expected '.' (dead) or '#' (alive), got '" + std::string(1, ch) +
                           "' at cell " + std::to_string(x));
        }
        grid.Set(x, y, ch == '#');
      }
    }
  } else if (width != life->grid.width || height != life->grid.height) {
    // A new size without cells: an empty board.
  } else {
    grid.cells = life->grid.cells;
  }
  life->grid = std::move(grid);
  KINEVO_TRY(c.OptionalInteger("generation", 0, 1000000000, &life->generation));
  KINEVO_TRY(c.OptionalInteger("generations", 1, kMaxLifeGenerations, &life->generations));
  KINEVO_TRY(ReadPositive(c, "seconds_per_generation", &life->seconds_per_generation));
  KINEVO_TRY(ReadPositive(c, "cell_size", &life->cell_size));
  KINEVO_TRY(ReadPositive(c, "rise", &life->rise));
  return Status::Ok();
}

Status ReadSymbols(const JsonCursor& c, std::string_view key, std::string* out) {
  auto text = c.StringAt(key);
  if (!text.ok()) return text.status();
  if (text->size() > static_cast<size_t>(kMaxLSystemRuleText)) {
    return c.ErrorAt(key, "expected at most " + std::to_string(kMaxLSystemRuleText) +
                              " symbols, got " + std::to_string(text->size()));
  }
  *out = *text;
  return Status::Ok();
}

Status ReadPlant(const JsonCursor& c, PlantSettings* plant) {
  KINEVO_TRY(c.ExpectObject());
  KINEVO_TRY(
      c.ExpectKeys({"axiom", "rules", "angle", "iterations", "seed", "step", "seconds_per_step"}));
  LSystem& s = plant->system;
  if (c.Has("axiom")) {
    KINEVO_TRY(ReadSymbols(c, "axiom", &s.axiom));
    if (s.axiom.empty()) return c.ErrorAt("axiom", "expected at least one symbol");
  }
  if (auto rules = c.Find("rules")) {
    KINEVO_TRY(rules->ExpectArray());
    if (rules->size() > static_cast<size_t>(kMaxLSystemRules)) {
      return rules->Error("expected at most " + std::to_string(kMaxLSystemRules) + " rules, got " +
                          std::to_string(rules->size()));
    }
    s.rules.clear();
    for (size_t i = 0; i < rules->size(); ++i) {
      JsonCursor r = rules->Element(i);
      KINEVO_TRY(r.ExpectObject());
      KINEVO_TRY(r.ExpectKeys({"symbol", "successor", "weight"}));
      LSystemRule rule;
      auto symbol = r.StringAt("symbol");
      if (!symbol.ok()) return symbol.status();
      if (symbol->size() != 1) return r.ErrorAt("symbol", "expected one character");
      rule.symbol = (*symbol)[0];
      KINEVO_TRY(ReadSymbols(r, "successor", &rule.successor));
      KINEVO_TRY(r.OptionalNumber("weight", 1e-9, 1e9, &rule.weight));
      s.rules.push_back(rule);
    }
  }
  KINEVO_TRY(c.OptionalNumber("angle", -360.0, 360.0, &s.angle_degrees));
  KINEVO_TRY(c.OptionalInteger("iterations", 0, kMaxLSystemIterations, &s.iterations));
  int64_t seed = static_cast<int64_t>(s.seed);
  KINEVO_TRY(c.OptionalInteger("seed", 0, int64_t{1} << 52, &seed));
  s.seed = static_cast<uint64_t>(seed);
  KINEVO_TRY(ReadPositive(c, "step", &plant->step));
  KINEVO_TRY(ReadPositive(c, "seconds_per_step", &plant->seconds_per_step));
  return Status::Ok();
}

Status ReadBinding(const JsonCursor& c, RuleBinding* b) {
  KINEVO_TRY(c.ExpectObject());
  KINEVO_TRY(c.ExpectKeys({"signal", "cell", "clip", "dof", "scale", "offset"}));
  auto signal = c.StringAt("signal");
  if (!signal.ok()) return signal.status();
  bool known = false;
  for (RuleSignal s :
       {RuleSignal::kLifePopulation, RuleSignal::kLifeCell, RuleSignal::kTurtleAngle})
    if (*signal == RuleSignalName(s)) {
      b->signal = s;
      known = true;
    }
  if (!known)
    return c.ErrorAt(
        "signal",
        "expected \"life_population\", \"life_cell\" or \"turtle_angle\", got \"" + *signal + "\"");
  if (b->signal == RuleSignal::kLifeCell) {
    auto cell = c.Find("cell");
    if (!cell) return c.Error("a \"life_cell\" binding needs \"cell\": [x, y]");
    KINEVO_TRY(cell->ExpectArray());
    if (cell->size() != 2) return cell->Error("expected [x, y]");
    // Within the largest board here; within this board at bake time (the
    // board may be resized after the binding is made).
    auto x = cell->Element(0).Integer(0, kMaxLifeSide - 1);
    if (!x.ok()) return x.status();
    auto y = cell->Element(1).Integer(0, kMaxLifeSide - 1);
    if (!y.ok()) return y.status();
    b->cell_x = static_cast<int>(*x);
    b->cell_y = static_cast<int>(*y);
  }
  auto clip = c.StringAt("clip");
  if (!clip.ok()) return clip.status();
  auto dof = c.StringAt("dof");
  if (!dof.ok()) return dof.status();
  b->clip = *clip;
  b->dof = *dof;
  KINEVO_TRY(c.OptionalNumber("scale", -1e6, 1e6, &b->scale));
  KINEVO_TRY(c.OptionalNumber("offset", -1e6, 1e6, &b->offset));
  return Status::Ok();
}

}  // namespace

const char* RuleSignalName(RuleSignal signal) {
  switch (signal) {
    case RuleSignal::kLifePopulation:
      return "life_population";
    case RuleSignal::kLifeCell:
      return "life_cell";
    case RuleSignal::kTurtleAngle:
      return "turtle_angle";
  }
  return "?";
}

Expected<RulesDocument> ReadRulesDocument(std::string_view text, std::string_view source) {
  auto json = ParseJson(text, source);
  if (!json.ok()) return json.status();
  const JsonCursor root(*json, std::string(source), "/extensions/rules");
  KINEVO_TRY(root.ExpectObject());
  KINEVO_TRY(root.ExpectKeys({"life", "lsystem", "bindings"}));
  RulesDocument doc = DefaultRulesDocument();
  if (auto life = root.Find("life")) KINEVO_TRY(ReadLife(*life, &doc.life));
  if (auto plant = root.Find("lsystem")) KINEVO_TRY(ReadPlant(*plant, &doc.plant));
  if (auto bindings = root.Find("bindings")) {
    KINEVO_TRY(bindings->ExpectArray());
    if (bindings->size() > static_cast<size_t>(kMaxRuleBindings)) {
      return bindings->Error("expected at most " + std::to_string(kMaxRuleBindings) +
                             " bindings, got " + std::to_string(bindings->size()));
    }
    doc.bindings.resize(bindings->size());
    for (size_t i = 0; i < bindings->size(); ++i)
      KINEVO_TRY(ReadBinding(bindings->Element(i), &doc.bindings[i]));
  }
  return doc;
}

std::string WriteRulesDocument(const RulesDocument& doc) {
  const LifeSettings& life = doc.life;
  nlohmann::json cells = nlohmann::json::array();
  for (int y = 0; y < life.grid.height; ++y) {
    std::string row(static_cast<size_t>(life.grid.width), '.');
    for (int x = 0; x < life.grid.width; ++x)
      if (life.grid.Alive(x, y)) row[static_cast<size_t>(x)] = '#';
    cells.push_back(row);
  }
  nlohmann::json rules = nlohmann::json::array();
  for (const LSystemRule& r : doc.plant.system.rules) {
    rules.push_back(
        {{"symbol", std::string(1, r.symbol)}, {"successor", r.successor}, {"weight", r.weight}});
  }
  const LSystem& s = doc.plant.system;
  nlohmann::json root = {{"life",
                          {{"rule", LifeRuleText(life.rule)},
                           {"width", life.grid.width},
                           {"height", life.grid.height},
                           {"toroidal", life.grid.toroidal},
                           {"cells", cells},
                           {"generation", life.generation},
                           {"generations", life.generations},
                           {"seconds_per_generation", life.seconds_per_generation},
                           {"cell_size", life.cell_size},
                           {"rise", life.rise}}},
                         {"lsystem",
                          {{"axiom", s.axiom},
                           {"rules", rules},
                           {"angle", s.angle_degrees},
                           {"iterations", s.iterations},
                           {"seed", s.seed},
                           {"step", doc.plant.step},
                           {"seconds_per_step", doc.plant.seconds_per_step}}}};
  if (!doc.bindings.empty()) {
    nlohmann::json bindings = nlohmann::json::array();
    for (const RuleBinding& b : doc.bindings) {
      nlohmann::json j = {{"signal", RuleSignalName(b.signal)},
                          {"clip", b.clip},
                          {"dof", b.dof},
                          {"scale", b.scale},
                          {"offset", b.offset}};
      if (b.signal == RuleSignal::kLifeCell) j["cell"] = {b.cell_x, b.cell_y};
      bindings.push_back(std::move(j));
    }
    root["bindings"] = std::move(bindings);
  }
  return root.dump();
}

// ---------------------------------------------------------------------------
// 3. Bakes

namespace {

constexpr float kFrameRate = 30.0f;

std::string CellJoint(int x, int y) {
  return "cell_" + std::to_string(x) + "_" + std::to_string(y);
}
std::string PostJoint(int x, int y) {
  return "post_" + std::to_string(x) + "_" + std::to_string(y);
}

}  // namespace

Expected<RuleBake> BakeLifeBoard(const LifeSettings& life) {
  const LifeGrid& start = life.grid;
  const int w = start.width, h = start.height;
  // Every generation's board, 0..generations (bounded by kMaxLifeSide^2 x
  // kMaxLifeGenerations bytes: 1 MB).
  std::vector<LifeGrid> boards;
  boards.reserve(static_cast<size_t>(life.generations) + 1);
  boards.push_back(start);
  for (int g = 0; g < life.generations; ++g) boards.push_back(StepLife(boards.back(), life.rule));

  SkeletonBuilder builder;
  builder.AddJoint("board", -1, glm::vec3(0.0f), glm::quat(1.0f, 0.0f, 0.0f, 0.0f),
                   RotationOrder::kXYZ, {});
  // Each cell is a fixed "post" on the board and a "cell" joint above it
  // that rises. Posts chain along each row from a post at the row's start
  // (so the bones draw the board's rows, not a star from the root); only the
  // cells move, and they are leaves, so nothing else moves with them.
  const glm::quat identity(1.0f, 0.0f, 0.0f, 0.0f);
  for (int y = 0; y < h; ++y) {
    int previous = 0;
    for (int x = 0; x < w; ++x) {
      const glm::vec3 at = x == 0 ? glm::vec3(-(w - 1) * 0.5f * life.cell_size, 0.0f,
                                              (y - (h - 1) * 0.5f) * life.cell_size)
                                  : glm::vec3(life.cell_size, 0.0f, 0.0f);
      previous = builder.AddJoint(PostJoint(x, y), previous, at, identity, RotationOrder::kXYZ, {});
      builder.AddJoint(
          CellJoint(x, y), previous, glm::vec3(0.0f), identity, RotationOrder::kXYZ,
          {DofSpec{DofKind::kTranslateY, 0.0f, life.rise, start.Alive(x, y) ? life.rise : 0.0f}});
    }
  }
  auto skeleton = builder.Build();
  if (!skeleton.ok()) return skeleton.status();

  RuleBake bake;
  bake.character = "Life board";
  bake.skeleton = std::move(*skeleton);
  Clip& clip = bake.clip;
  clip.name = "life";
  clip.character = bake.character;
  clip.frame_rate = kFrameRate;
  const double dt = life.seconds_per_generation;
  clip.duration = static_cast<float>(dt * life.generations);
  const double ramp = dt * 0.2;
  int64_t keys = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::vector<Key> cell;
      bool alive = start.Alive(x, y);
      cell.push_back(MakeKey(0.0f, alive ? life.rise : 0.0f, Interpolation::kLinear));
      for (int g = 1; g <= life.generations; ++g) {
        const bool now = boards[static_cast<size_t>(g)].Alive(x, y);
        if (now == alive) continue;
        const float t = static_cast<float>(g * dt);
        cell.push_back(MakeKey(static_cast<float>(g * dt - ramp), alive ? life.rise : 0.0f,
                               Interpolation::kLinear));
        cell.push_back(MakeKey(t, now ? life.rise : 0.0f, Interpolation::kLinear));
        alive = now;
      }
      if (cell.size() == 1) continue;  // never changes: the rest pose shows it
      keys += static_cast<int64_t>(cell.size());
      if (keys > kMaxBakeKeys) {
        return Status::Error("Life bake: more than " + std::to_string(kMaxBakeKeys) +
                             " keys, the limit (a smaller board or fewer generations)");
      }
      Channel channel;
      channel.target = CellJoint(x, y) + ".ty";
      channel.curve = Curve(std::move(cell));
      clip.channels.push_back(std::move(channel));
    }
  }
  KINEVO_TRY(ValidateClip(clip, bake.skeleton));
  return bake;
}

Expected<RuleBake> BakePlant(const PlantSettings& plant) {
  auto symbols = Expand(plant.system);
  if (!symbols.ok()) return symbols.status();
  auto segments = DrawPlant(*symbols, plant.system.angle_degrees, plant.step);
  if (!segments.ok()) return segments.status();
  if (segments->empty()) {
    return Status::Error("L-system: the string draws no segment (no 'F' or 'G')");
  }
  SkeletonBuilder builder;
  builder.AddJoint("plant", -1, glm::vec3(0.0f), glm::quat(1.0f, 0.0f, 0.0f, 0.0f),
                   RotationOrder::kXYZ, {});
  const float reach = 10.0f;
  // A plant drawn in the XY plane keeps two DOFs a segment (as before the
  // turtle turned 3D); one that pitches or rolls out of it gets tz too.
  bool flat = true;
  for (const PlantSegment& s : *segments) flat = flat && s.to.z == 0.0f && s.from.z == 0.0f;
  const int axes = flat ? 2 : 3;
  for (size_t i = 0; i < segments->size(); ++i) {
    const PlantSegment& s = (*segments)[i];
    const glm::vec3 d = s.to - s.from;
    std::vector<DofSpec> dofs = {DofSpec{DofKind::kTranslateX, -reach, reach, d.x},
                                 DofSpec{DofKind::kTranslateY, -reach, reach, d.y}};
    if (!flat) dofs.push_back(DofSpec{DofKind::kTranslateZ, -reach, reach, d.z});
    builder.AddJoint("seg_" + std::to_string(i), s.parent + 1, glm::vec3(0.0f),
                     glm::quat(1.0f, 0.0f, 0.0f, 0.0f), RotationOrder::kXYZ, dofs);
  }
  auto skeleton = builder.Build();
  if (!skeleton.ok()) return skeleton.status();

  RuleBake bake;
  bake.character = "Plant";
  bake.skeleton = std::move(*skeleton);
  Clip& clip = bake.clip;
  clip.name = "plant";
  clip.character = bake.character;
  clip.frame_rate = kFrameRate;
  int deepest = 0;
  for (const PlantSegment& s : *segments) deepest = std::max(deepest, s.depth);
  const double dt = plant.seconds_per_step;
  clip.duration = static_cast<float>(dt * (deepest + 1));
  for (size_t i = 0; i < segments->size(); ++i) {
    const PlantSegment& s = (*segments)[i];
    const glm::vec3 d = s.to - s.from;
    const float t0 = static_cast<float>(dt * s.depth);
    const float t1 = static_cast<float>(dt * (s.depth + 1));
    for (int axis = 0; axis < axes; ++axis) {
      Channel channel;
      channel.target = "seg_" + std::to_string(i) + (axis == 0 ? ".tx" : axis == 1 ? ".ty" : ".tz");
      channel.curve = Curve({MakeKey(t0, 0.0f, Interpolation::kLinear),
                             MakeKey(t1, d[axis], Interpolation::kLinear)});
      clip.channels.push_back(std::move(channel));
    }
  }
  KINEVO_TRY(ValidateClip(clip, bake.skeleton));
  return bake;
}

}  // namespace kinevo::core::rules
