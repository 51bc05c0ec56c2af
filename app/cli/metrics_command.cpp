#include "app/cli/metrics_command.h"

#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/cli/cli_args.h"
#include "core/clip/metrics.h"
#include "core/project/project_io.h"

namespace kinevo::app {
namespace {

using Json = nlohmann::json;

Json ToJson(const core::ClipMetrics& m, bool channels) {
  Json j = {{"clip", m.clip},
            {"deviation", m.deviation},
            {"repetition_period_s", m.repetition.period},
            {"repetition_strength", m.repetition.strength},
            {"control", m.control},
            {"ns_per_frame", m.ns_per_frame},
            {"feel", m.feel}};
  if (channels) {
    Json list = Json::array();
    for (const core::ChannelMetrics& c : m.channels) {
      list.push_back({{"target", c.target},
                      {"deviation", c.deviation},
                      {"repetition_period_s", c.repetition.period},
                      {"repetition_strength", c.repetition.strength},
                      {"control", c.control}});
    }
    j["channels"] = std::move(list);
  }
  return j;
}

std::string FeelText(int feel) {
  return feel == 0 ? "-" : std::to_string(feel) + "/5";
}

// One reference row of docs/PROCEDURAL.md: a 1 s clip at 30 fps whose one
// channel rises from 0 to 1 over its keys, plus the technique's modifiers.
struct Row {
  std::string technique;
  core::Channel channel;
};

core::Channel Ramp(core::Interpolation interpolation) {
  core::Channel ch;
  ch.target = "x";
  ch.curve = core::Curve({core::MakeKey(0.0f, 0.0f, interpolation),
                          core::MakeKey(1.0f, 1.0f, core::Interpolation::kLinear)});
  return ch;
}

std::vector<Row> ReferenceRows() {
  std::vector<Row> rows;
  rows.push_back({"keys, linear", Ramp(core::Interpolation::kLinear)});
  rows.push_back({"keys, constant (stepped key)", Ramp(core::Interpolation::kConstant)});
  rows.push_back({"keys, bezier (auto-clamped)", Ramp(core::Interpolation::kBezier)});
  {
    // A walk-like cycle: 5 keys, bezier.
    core::Channel ch;
    ch.target = "x";
    ch.curve = core::Curve({core::MakeKey(0.0f, 0.0f), core::MakeKey(0.25f, 1.0f),
                            core::MakeKey(0.5f, 0.0f), core::MakeKey(0.75f, -1.0f),
                            core::MakeKey(1.0f, 0.0f)});
    rows.push_back({"keys, a cycle of 4 bezier segments", ch});
  }
  for (int i = 0; i < core::kEasingCount; ++i) {
    const core::Easing e = core::EasingAt(i);
    if (e.family == core::EasingFamily::kLinear) continue;
    core::Channel ch = Ramp(core::Interpolation::kEasing);
    core::Key k = ch.curve.key(0);
    k.easing = e;
    ch.curve.SetKey(0, k);
    rows.push_back({"easing " + core::EasingName(e), ch});
  }
  const auto with = [](std::string name, core::Modifier m) {
    core::Channel ch = Ramp(core::Interpolation::kLinear);
    ch.modifiers = {std::move(m)};
    return Row{std::move(name), ch};
  };
  rows.push_back(with("modifier noise (amp 0.1, 0.25 s)", {core::NoiseModifier{}}));
  {
    // Cycles only show outside the keys: keys over the first 0.25 s.
    core::Channel ch;
    ch.target = "x";
    ch.curve = core::Curve(
        {core::MakeKey(0.0f, 0.0f), core::MakeKey(0.125f, 1.0f), core::MakeKey(0.25f, 0.0f)});
    ch.modifiers = {{core::CyclesModifier{}}};
    rows.push_back({"modifier cycles (repeat, 0.25 s keys)", ch});
  }
  rows.push_back(with("modifier envelope (1 -> 0.5)", core::MakeModifier(2)));
  rows.push_back(with("modifier stepped (on twos)", {core::SteppedModifier{}}));
  rows.push_back(with("modifier stepped (on fours)", {core::SteppedModifier{4.0f, 0.0f}}));
  rows.push_back(with("modifier generator (0.2 t^2, additive)",
                      {core::GeneratorModifier{{0.0f, 0.0f, 0.2f}, true}}));
  {
    core::Channel ch = Ramp(core::Interpolation::kBezier);
    ch.modifiers = {{core::CyclesModifier{}},
                    {core::NoiseModifier{}},
                    core::MakeModifier(2),
                    {core::SteppedModifier{}},
                    {core::GeneratorModifier{{0.0f, 0.0f, 0.2f}, true}}};
    rows.push_back({"5-modifier stack over bezier keys", ch});
  }
  return rows;
}

int PrintTable() {
  std::printf(
      "| Technique | Deviation D | Repetition R (period s, strength) | Control C | Performance "
      "P (ns/frame) |\n|---|---|---|---|---|\n");
  for (Row& row : ReferenceRows()) {
    core::Clip clip;
    clip.name = row.technique;
    clip.duration = 1.0f;
    clip.channels = {row.channel};
    const core::Expected<core::ClipMetrics> m = core::MeasureClip(clip);
    if (!m.ok()) return Fail("metrics", m.message());
    std::printf("| %s | %.4f | %.3f, %.2f | %d | %.1f |\n", row.technique.c_str(), m->deviation,
                m->repetition.period, m->repetition.strength, m->control, m->ns_per_frame);
  }
  return 0;
}

}  // namespace

int RunMetricsCommand(Args args) {
  std::string project_path, clip_name;
  bool json = false, channels = false, table = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (a == "--clip" && i + 1 < args.size()) {
      clip_name = args[++i];
    } else if (a == "--json") {
      json = true;
    } else if (a == "--channels") {
      channels = true;
    } else if (a == "--table") {
      table = true;
    } else if (!a.empty() && a[0] != '-' && project_path.empty()) {
      project_path = a;
    } else {
      return Fail("metrics",
                  "unexpected argument '" + std::string(a) + "' (see 'kinevo-cli help metrics')");
    }
  }
  if (table)
    return project_path.empty() ? PrintTable() : Fail("metrics", "--table takes no PROJECT");
  if (project_path.empty()) return Fail("metrics", "missing PROJECT");
  auto project = core::LoadProject(project_path);
  if (!project.ok()) return Fail("metrics", project.message());
  if (!clip_name.empty() && project->FindClip(clip_name) < 0) {
    return Fail("metrics", "no clip named '" + clip_name + "' in " + project_path);
  }
  Json out = Json::array();
  if (!json) {
    std::printf("%-24s %8s %9s %9s %8s %12s %5s\n", "clip", "D", "R period", "R", "C", "P ns/frame",
                "feel");
  }
  for (const core::Clip& clip : project->clips) {
    if (!clip_name.empty() && clip.name != clip_name) continue;
    const core::Expected<core::ClipMetrics> m = core::MeasureClip(clip);
    if (!m.ok()) return Fail("metrics", m.message());
    if (json) {
      out.push_back(ToJson(*m, channels));
      continue;
    }
    std::printf("%-24s %8.4f %8.3fs %9.3f %8d %12.1f %5s\n", clip.name.c_str(), m->deviation,
                m->repetition.period, m->repetition.strength, m->control, m->ns_per_frame,
                FeelText(m->feel).c_str());
    if (channels) {
      for (const core::ChannelMetrics& c : m->channels) {
        std::printf("  %-22s %8.4f %8.3fs %9.3f %8d\n", c.target.c_str(), c.deviation,
                    c.repetition.period, c.repetition.strength, c.control);
      }
    }
  }
  if (json) std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace kinevo::app
