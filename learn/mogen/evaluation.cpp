#include "learn/mogen/evaluation.h"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include <glm/glm.hpp>

#include "core/runtime/dof_pose.h"
#include "learn/mogen/baselines.h"
#include "learn/mogen/generator.h"

namespace kinevo::learn::mogen {
namespace {

constexpr double kDegrees = 180.0 / 3.14159265358979323846;

struct Errors {
  double angle = 0.0, position = 0.0;
};

// The errors of `completed` (DIM values) against `truth` on the undriven
// channels; the pose for FK is the truth with the undriven non-root DOFs
// replaced.
Errors Measure(const core::Skeleton& skeleton, core::DofPoseFk& forward, const PoseChannels& layout,
               std::span<const float> truth_pose, std::span<const float> completed,
               const std::vector<uint8_t>& driven, std::vector<float>& pose,
               std::vector<glm::mat4>& fk_true, std::vector<glm::mat4>& fk) {
  const size_t n = static_cast<size_t>(layout.size());
  pose.assign(truth_pose.begin(), truth_pose.end());
  double angle = 0.0;
  int angles = 0;
  for (size_t i = 0; i < n; ++i) {
    if (driven[i] != 0 || skeleton.dof(static_cast<int>(i)).joint == 0) continue;
    pose[i] = completed[i];
    if (layout.rotation[i] != 0) {
      angle += std::fabs(static_cast<double>(completed[i]) - truth_pose[i]) * kDegrees;
      ++angles;
    }
  }
  // The runtime path (core/runtime): the same matrices as Skeleton::Forward
  // within 1e-5 m, a third of its time (docs/RUNTIME.md).
  const bool ran = forward.Run(truth_pose, fk_true) && forward.Run(pose, fk);
  assert(ran);
  (void)ran;
  double position = 0.0;
  for (size_t j = 0; j < fk.size(); ++j) {
    position += glm::length(glm::vec3(fk[j][3]) - glm::vec3(fk_true[j][3])) * 1000.0;
  }
  return {angles > 0 ? angle / angles : 0.0, fk.empty() ? 0.0 : position / fk.size()};
}

}  // namespace

std::vector<std::string> CompleterNames() {
  return {"mogen-paper-copy", "mogen-paper-velocity",
          "mogen-copy",       "mogen-velocity",
          "mogen-blend",      "hold",
          "linear",           "nearest"};
}

std::unique_ptr<Completer> MakeCompleter(const std::string& full_name, const PoseChannels& layout) {
  const int n = layout.size();
  const size_t colon = full_name.find(':');
  const std::string name = full_name.substr(0, colon);
  if (name == "hold") return std::make_unique<HoldCompleter>(n);
  if (name == "linear") return std::make_unique<LinearCompleter>(n);
  if (name == "nearest") return std::make_unique<NearestCompleter>(n);
  if (name.rfind("mogen-", 0) != 0) return nullptr;
  const bool paper = name.rfind("mogen-paper-", 0) == 0;
  GeneratorSettings settings = paper ? PaperSettings() : GeneratorSettings{};
  if (!ParseStepRule(name.substr(paper ? 12 : 6), &settings.rule)) return nullptr;
  if (paper && settings.rule == StepRule::kBlend) return nullptr;
  // "mogen-copy:maxlen=12,sigma=2": settings for experiments.
  std::string rest = colon == std::string::npos ? "" : full_name.substr(colon + 1);
  while (!rest.empty()) {
    const size_t comma = rest.find(',');
    const std::string item = rest.substr(0, comma);
    rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
    const size_t eq = item.find('=');
    if (eq == std::string::npos) return nullptr;
    const std::string key = item.substr(0, eq);
    char* end = nullptr;
    const double v = std::strtod(item.c_str() + eq + 1, &end);
    if (end == item.c_str() + eq + 1 || *end != '\0') return nullptr;
    if (key == "maxlen")
      settings.maxlen = static_cast<int>(v);
    else if (key == "sigma")
      settings.sigma = static_cast<float>(v);
    else if (key == "maxima")
      settings.maxima = static_cast<int>(v);
    else if (key == "group_ratio")
      settings.group_ratio = static_cast<float>(v);
    else if (key == "relation_weight")
      settings.relation_weight = static_cast<float>(v);
    else if (key == "persistence")
      settings.persistence = static_cast<float>(v);
    else if (key == "driven_weight")
      settings.driven_weight = static_cast<float>(v);
    else if (key == "blend_decay")
      settings.blend_decay = static_cast<float>(v);
    else if (key == "attention_decay")
      settings.attention_decay = static_cast<float>(v);
    else if (key == "window")
      settings.window = static_cast<int>(v);
    else if (key == "blend")
      settings.blend = static_cast<int>(v);
    else if (key == "max_occurrences")
      settings.max_occurrences = static_cast<int>(v);
    else if (key == "max_segments")
      settings.max_segments = static_cast<int>(v);
    else
      return nullptr;
  }
  if (!ValidateSettings(settings).empty()) return nullptr;
  return std::make_unique<Generator>(layout.channels, settings);
}

core::Expected<std::vector<EvalRow>> Evaluate(const core::Skeleton& skeleton,
                                              const std::vector<EvalMotion>& motions,
                                              const std::vector<EvalCase>& cases,
                                              const std::vector<std::string>& completers,
                                              const EvalSettings& settings,
                                              const std::function<void(int, int)>& progress) {
  const PoseChannels layout = ChannelsFor(skeleton);
  const size_t n = static_cast<size_t>(layout.size());
  std::vector<std::vector<uint8_t>> masks;
  for (const EvalCase& c : cases) {
    auto mask = DrivenMask(skeleton, c.joints);
    if (!mask) return core::Status::Error("case \"" + c.name + "\": " + mask.message());
    masks.push_back(std::move(*mask));
  }
  struct Prepared {
    std::vector<float> dim, poses;
    int frames = 0, split = 0;
  };
  std::vector<Prepared> prepared;
  for (const EvalMotion& m : motions) {
    Prepared p;
    p.dim = DimFrames(layout, m.clip, settings.step);
    p.frames = DimFrameCount(layout, p.dim);
    p.split = static_cast<int>(std::floor(p.frames * settings.train_fraction));
    if (p.frames - p.split < 20) {
      return core::Status::Error(m.name + ": too short to evaluate (" + std::to_string(p.frames) +
                                 " steps of " + std::to_string(settings.step) + " s)");
    }
    // The true poses at the same steps (velocities summed back).
    std::vector<float> start(n, 0.0f);
    for (size_t i = 0; i < n; ++i) start[i] = m.clip.at(0, static_cast<int>(i));
    p.poses = PosesFromDim(layout, p.dim, start);
    prepared.push_back(std::move(p));
  }
  for (const std::string& name : completers) {
    if (!MakeCompleter(name, layout))
      return core::Status::Error("unknown completer \"" + name + "\"");
  }

  core::Expected<core::DofPoseFk> built = core::DofPoseFk::Build(skeleton);
  if (!built.ok()) return built.status();
  core::DofPoseFk forward = std::move(built).value();
  std::vector<EvalRow> rows;
  const int total = static_cast<int>(completers.size() * cases.size() * motions.size());
  int done = 0;
  std::vector<float> pose;
  std::vector<glm::mat4> fk_true(static_cast<size_t>(skeleton.JointCount()));
  std::vector<glm::mat4> fk(static_cast<size_t>(skeleton.JointCount()));
  const std::vector<uint8_t> all(n, 1);
  for (const std::string& name : completers) {
    for (size_t c = 0; c < cases.size(); ++c) {
      for (size_t m = 0; m < motions.size(); ++m) {
        const Prepared& p = prepared[m];
        std::unique_ptr<Completer> completer = MakeCompleter(name, layout);
        for (int t = 0; t < p.split; ++t) {
          completer->Observe(std::span<const float>(p.dim).subspan(static_cast<size_t>(t) * n, n),
                             all);
          completer->Step();
        }
        EvalRow row{name, cases[c].name, motions[m].name};
        for (int t = p.split; t < p.frames; ++t) {
          const std::span<const float> truth =
              std::span<const float>(p.dim).subspan(static_cast<size_t>(t) * n, n);
          completer->Observe(truth, masks[c]);
          const std::span<const float> out = completer->Step();
          const Errors now =
              Measure(skeleton, forward, layout,
                      std::span<const float>(p.poses).subspan(static_cast<size_t>(t) * n, n), out,
                      masks[c], pose, fk_true, fk);
          row.angle_now += now.angle;
          row.position_now += now.position;
          ++row.steps;
          const int ahead = t + settings.ahead_steps;
          if (settings.ahead_steps > 0 && ahead < p.frames) {
            const std::vector<float> future = completer->Predict(settings.ahead_steps);
            const std::span<const float> last = std::span<const float>(future).subspan(
                static_cast<size_t>(settings.ahead_steps - 1) * n, n);
            const Errors e =
                Measure(skeleton, forward, layout,
                        std::span<const float>(p.poses).subspan(static_cast<size_t>(ahead) * n, n),
                        last, masks[c], pose, fk_true, fk);
            row.angle_ahead += e.angle;
            row.position_ahead += e.position;
            ++row.ahead_samples;
          }
        }
        row.angle_now /= row.steps;
        row.position_now /= row.steps;
        if (row.ahead_samples > 0) {
          row.angle_ahead /= row.ahead_samples;
          row.position_ahead /= row.ahead_samples;
        }
        rows.push_back(row);
        if (progress) progress(++done, total);
      }
    }
  }
  return rows;
}

std::string EvalTable(const std::vector<EvalRow>& rows) {
  // Means over motions, weighted by the steps (and the ahead samples).
  std::vector<EvalRow> means;
  std::map<std::pair<std::string, std::string>, size_t> index;
  for (const EvalRow& r : rows) {
    const auto key = std::make_pair(r.case_name, r.completer);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, means.size()).first;
      means.push_back({r.completer, r.case_name, "all"});
    }
    EvalRow& m = means[it->second];
    m.angle_now += r.angle_now * r.steps;
    m.position_now += r.position_now * r.steps;
    m.angle_ahead += r.angle_ahead * r.ahead_samples;
    m.position_ahead += r.position_ahead * r.ahead_samples;
    m.steps += r.steps;
    m.ahead_samples += r.ahead_samples;
  }
  for (EvalRow& m : means) {
    m.angle_now /= std::max(1, m.steps);
    m.position_now /= std::max(1, m.steps);
    m.angle_ahead /= std::max(1, m.ahead_samples);
    m.position_ahead /= std::max(1, m.ahead_samples);
  }
  std::stable_sort(means.begin(), means.end(),
                   [](const EvalRow& a, const EvalRow& b) { return a.case_name < b.case_name; });
  std::string out;
  char line[320];
  // The target's ratios: angle now against hold-last (at most 0.5) and
  // against nearest-neighbour matching (at most 1), where both ran.
  const auto ratio = [](const std::vector<EvalRow>& list, const EvalRow& r,
                        const char* baseline) -> std::string {
    for (const EvalRow& b : list) {
      if (b.completer == baseline && b.case_name == r.case_name && b.motion == r.motion &&
          b.angle_now > 0.0) {
        char text[32];
        std::snprintf(text, sizeof(text), "%.2f", r.angle_now / b.angle_now);
        return text;
      }
    }
    return "–";
  };
  const auto table = [&](const std::vector<EvalRow>& list, bool with_motion) {
    out += with_motion
               ? "| driven | motion | completer | angle now (°) | position now (mm) | "
                 "angle +0.5 s (°) | position +0.5 s (mm) | angle ÷ hold | angle ÷ nearest |\n"
                 "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n"
               : "| driven | completer | angle now (°) | position now (mm) | angle +0.5 s "
                 "(°) | position +0.5 s (mm) | angle ÷ hold | angle ÷ nearest |\n"
                 "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const EvalRow& r : list) {
      const std::string to_hold = ratio(list, r, "hold");
      const std::string to_nearest = ratio(list, r, "nearest");
      if (with_motion) {
        std::snprintf(
            line, sizeof(line), "| %s | %s | %s | %.2f | %.1f | %.2f | %.1f | %s | %s |\n",
            r.case_name.c_str(), r.motion.c_str(), r.completer.c_str(), r.angle_now, r.position_now,
            r.angle_ahead, r.position_ahead, to_hold.c_str(), to_nearest.c_str());
      } else {
        std::snprintf(line, sizeof(line), "| %s | %s | %.2f | %.1f | %.2f | %.1f | %s | %s |\n",
                      r.case_name.c_str(), r.completer.c_str(), r.angle_now, r.position_now,
                      r.angle_ahead, r.position_ahead, to_hold.c_str(), to_nearest.c_str());
      }
      out += line;
    }
  };
  out += "Mean over the captures (weighted by their test steps):\n\n";
  table(means, false);
  out += "\nPer capture:\n\n";
  table(rows, true);
  return out;
}

}  // namespace kinevo::learn::mogen
