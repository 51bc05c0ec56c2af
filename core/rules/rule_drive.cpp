#include "core/rules/rule_drive.h"

#include <algorithm>
#include <cmath>

namespace kinevo::core::rules {

Expected<RuleSeries> BindingSeries(const RulesDocument& doc, const RuleBinding& binding) {
  RuleSeries series;
  switch (binding.signal) {
    case RuleSignal::kLifePopulation:
    case RuleSignal::kLifeCell: {
      const LifeGrid& start = doc.life.grid;
      const bool cell = binding.signal == RuleSignal::kLifeCell;
      if (cell && (binding.cell_x >= start.width || binding.cell_y >= start.height))
        return Status::Error("cell " + std::to_string(binding.cell_x) + "," +
                             std::to_string(binding.cell_y) + " is outside the " +
                             std::to_string(start.width) + " x " + std::to_string(start.height) +
                             " board");
      series.seconds = doc.life.seconds_per_generation;
      LifeGrid grid = start;
      series.values.reserve(static_cast<size_t>(doc.life.generations) + 1);
      for (int g = 0; g <= doc.life.generations; ++g) {
        if (g > 0) grid = StepLife(grid, doc.life.rule);
        series.values.push_back(cell ? (grid.Alive(binding.cell_x, binding.cell_y) ? 1.0f : 0.0f)
                                     : static_cast<float>(grid.Population()));
      }
      return series;
    }
    case RuleSignal::kTurtleAngle: {
      series.seconds = doc.plant.seconds_per_step;
      LSystem system = doc.plant.system;
      const int iterations = system.iterations;
      for (int i = 0; i <= iterations; ++i) {
        system.iterations = i;
        auto symbols = Expand(system);
        if (!symbols.ok()) return symbols.status();
        auto segments = DrawPlant(*symbols, system.angle_degrees, doc.plant.step);
        if (!segments.ok()) return segments.status();
        float angle = 0.0f;
        if (!segments->empty()) {
          const auto d = segments->back().to - segments->back().from;
          angle = std::atan2(-d.x, d.y);
        }
        series.values.push_back(angle);
      }
      return series;
    }
  }
  return Status::Error("unknown signal");
}

Expected<BindingBake> BakeBinding(const RulesDocument& doc, int index, const Clip* clip,
                                  const Skeleton* skeleton, std::string_view source) {
  const std::string at =
      std::string(source) + " /extensions/rules/bindings/" + std::to_string(index);
  if (index < 0 || index >= static_cast<int>(doc.bindings.size()))
    return Status::Error(at + ": no such binding (the document has " +
                         std::to_string(doc.bindings.size()) + ")");
  const RuleBinding& b = doc.bindings[static_cast<size_t>(index)];
  BindingBake bake;
  if (clip == nullptr) return Status::Error(at + "/clip: the project has no clip '" + b.clip + "'");
  if (skeleton == nullptr)
    return Status::Error(at + "/clip: clip '" + clip->name + "' has no character");
  const int dof = skeleton->FindDof(b.dof);
  if (dof < 0)
    return Status::Error(at + "/dof: character '" + clip->character + "' has no DOF '" + b.dof +
                         "'");
  auto series = BindingSeries(doc, b);
  if (!series.ok()) {
    const char* field = b.signal == RuleSignal::kLifeCell ? "/cell" : "/signal";
    return Status::Error(at + field + ": " + series.message());
  }
  const Interpolation interpolation =
      b.signal == RuleSignal::kLifeCell ? Interpolation::kConstant : Interpolation::kLinear;
  std::vector<Key> keys;
  keys.reserve(series->values.size());
  for (size_t g = 0; g < series->values.size(); ++g) {
    const float t = static_cast<float>(static_cast<double>(g) * series->seconds);
    const float v = skeleton->dof(dof).Clamp(b.offset + b.scale * series->values[g]);
    keys.push_back(MakeKey(t, v, interpolation));
  }
  bake.target = skeleton->dof(dof).name;
  bake.duration = std::max(clip->duration, keys.empty() ? 0.0f : keys.back().time);
  bake.curve = Curve(std::move(keys));
  return bake;
}

}  // namespace kinevo::core::rules
