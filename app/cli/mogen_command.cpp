// kinevo-cli mogen train | complete | eval: a thin shell over learn/mogen
// (the generator, its memory file and the evaluation) and session/learning
// (captures and project clips on a character).
#include "app/cli/mogen_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "assets/characters/humanoid.h"
#include "core/base/atomic_file.h"
#include "core/base/unique_name.h"
#include "core/command/command.h"
#include "core/project/project_io.h"
#include "learn/mogen/evaluation.h"
#include "learn/mogen/memory_file.h"
#include "learn/mogen/pose_channels.h"
#include "session/learning/classifier_setup.h"

namespace kinevo::app {
namespace {

using Args = std::span<const std::string_view>;
namespace mogen = learn::mogen;

int Error(const char* sub, const std::string& message) {
  std::fprintf(stderr, "kinevo-cli mogen %s: %s\n", sub, message.c_str());
  return 1;
}

// --character PROJECT:NAME, else the bundled humanoid.
core::Expected<session::ClassifierTarget> TargetFor(const std::string& option) {
  if (option.empty())
    return session::ClassifierTarget{assets::kHumanoidName, assets::MakeHumanoid()};
  const size_t colon = option.rfind(':');
  if (colon == std::string::npos) {
    return core::Status::Error("--character: expected PROJECT:NAME, got \"" + option + "\"");
  }
  const std::string path = option.substr(0, colon);
  auto project = core::LoadProject(path);
  if (!project) return project.status();
  return session::ProjectTarget(*project, path, option.substr(colon + 1));
}

std::vector<std::string> SplitList(std::string_view list) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t comma = std::min(list.find(',', start), list.size());
    if (comma > start) out.emplace_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

// ---- train -------------------------------------------------------------------

int Train(Args args) {
  constexpr const char* kSelf = "train";
  std::vector<std::string> sources;
  std::string out, character, rule = "copy";
  bool paper = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "-o" && has_value) {
      out = std::string(args[++i]);
    } else if (a == "--character" && has_value) {
      character = std::string(args[++i]);
    } else if (a == "--rule" && has_value) {
      rule = std::string(args[++i]);
    } else if (a == "--paper") {
      paper = true;
    } else if (!a.empty() && a[0] != '-') {
      sources.emplace_back(a);
    } else {
      return Error(kSelf,
                   "unexpected argument '" + std::string(a) + "' (see 'kinevo-cli help mogen')");
    }
  }
  if (sources.empty() || out.empty()) {
    return Error(kSelf, "needs at least one CAPTURE and -o MEMORY (see 'kinevo-cli help mogen')");
  }
  mogen::GeneratorSettings settings = paper ? mogen::PaperSettings() : mogen::GeneratorSettings{};
  if (!mogen::ParseStepRule(rule, &settings.rule)) {
    return Error(kSelf, "--rule: expected copy, velocity or blend, got \"" + rule + "\"");
  }
  auto target = TargetFor(character);
  if (!target) return Error(kSelf, target.message());
  const mogen::PoseChannels layout = mogen::ChannelsFor(target->skeleton);
  mogen::Generator generator(layout.channels, settings);
  const size_t n = static_cast<size_t>(layout.size());
  const std::vector<uint8_t> all(n, 1);
  const double step = 1.0 / 30.0;
  for (const std::string& source : sources) {
    auto motions = session::LoadMotions(source, *target);
    if (!motions) return Error(kSelf, motions.message());
    for (const learn::NamedMotion& motion : *motions) {
      const std::vector<float> frames = mogen::DimFrames(layout, motion.clip, step);
      const int count = mogen::DimFrameCount(layout, frames);
      for (int t = 0; t < count; ++t) {
        generator.Observe(std::span<const float>(frames).subspan(static_cast<size_t>(t) * n, n),
                          all);
        generator.Step();
        if ((t + 1) % 1000 == 0) {
          std::fprintf(stderr, "mogen train: %s: %d / %d steps\n", motion.name.c_str(), t + 1,
                       count);
        }
      }
      std::printf("%s: learned %d steps (%.1f s at 30 Hz)\n", motion.name.c_str(), count,
                  count * step);
    }
  }
  if (core::Status s = mogen::SaveMemory(generator, out); !s) return Error(kSelf, s.message());
  int segments = 0;
  for (int i = 0; i < generator.channel_count(); ++i)
    segments += generator.memory(i).stored_segments();
  std::printf("wrote %s: %d channels, %lld steps, %d stored segments, %.1f KiB in memory\n",
              out.c_str(), generator.channel_count(),
              static_cast<long long>(generator.step_count()), segments,
              generator.MemoryBytes() / 1024.0);
  return 0;
}

// ---- complete ------------------------------------------------------------------

int Complete(Args args) {
  constexpr const char* kSelf = "complete";
  std::string memory_path, control, input, out, rule;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--control" && has_value) {
      control = std::string(args[++i]);
    } else if (a == "--input" && has_value) {
      input = std::string(args[++i]);
    } else if (a == "-o" && has_value) {
      out = std::string(args[++i]);
    } else if (a == "--rule" && has_value) {
      rule = std::string(args[++i]);
    } else if (!a.empty() && a[0] != '-' && memory_path.empty()) {
      memory_path = std::string(a);
    } else {
      return Error(kSelf,
                   "unexpected argument '" + std::string(a) + "' (see 'kinevo-cli help mogen')");
    }
  }
  if (memory_path.empty() || control.empty() || input.empty() || out.empty()) {
    return Error(kSelf, "needs MEMORY, --control DOFS, --input PROJECT:CLIP and -o OUT.kinevo");
  }
  const size_t colon = input.rfind(':');
  if (colon == std::string::npos) {
    return Error(kSelf, "--input: expected PROJECT.kinevo:CLIP, got \"" + input + "\"");
  }
  const std::string project_path = input.substr(0, colon), clip_name = input.substr(colon + 1);
  auto project = core::LoadProject(project_path);
  if (!project) return Error(kSelf, project.message());
  const core::Clip* clip = nullptr;
  for (const core::Clip& c : project->clips) {
    if (c.name == clip_name) clip = &c;
  }
  if (clip == nullptr) return Error(kSelf, project_path + ": no clip \"" + clip_name + "\"");
  const core::Skeleton* skeleton = project->SkeletonFor(*clip);
  if (skeleton == nullptr) {
    return Error(kSelf, project_path + ": clip \"" + clip_name + "\" animates no character");
  }
  auto generator = mogen::LoadMemory(memory_path);
  if (!generator) return Error(kSelf, generator.message());
  if (!rule.empty()) {
    mogen::StepRule r;
    if (!mogen::ParseStepRule(rule, &r)) {
      return Error(kSelf, "--rule: expected copy, velocity or blend, got \"" + rule + "\"");
    }
    (*generator)->set_rule(r);
  }
  const mogen::PoseChannels layout = mogen::ChannelsFor(*skeleton);
  if (core::Status s = mogen::CheckChannels(layout, (*generator)->channels()); !s) {
    return Error(kSelf,
                 memory_path + ": " + s.message() + " (character \"" + clip->character + "\")");
  }
  auto mask = mogen::DrivenMask(*skeleton, SplitList(control));
  if (!mask) return Error(kSelf, "--control: " + mask.message());
  auto baked = core::Bake(*clip, *skeleton);
  if (!baked) return Error(kSelf, baked.message());
  const double step = 1.0 / 30.0;
  const size_t n = static_cast<size_t>(layout.size());
  const std::vector<float> frames = mogen::DimFrames(layout, *baked, step);
  const int count = mogen::DimFrameCount(layout, frames);
  std::vector<float> completed(frames.size());
  for (int t = 0; t < count; ++t) {
    (*generator)
        ->Observe(std::span<const float>(frames).subspan(static_cast<size_t>(t) * n, n), *mask);
    const std::span<const float> f = (*generator)->Step();
    std::copy(f.begin(), f.end(), completed.begin() + static_cast<std::ptrdiff_t>(t * n));
  }
  std::vector<float> start(n);
  for (size_t i = 0; i < n; ++i) start[i] = baked->at(0, static_cast<int>(i));
  const std::vector<float> poses = mogen::PosesFromDim(layout, completed, start);
  std::set<std::string> taken;
  for (const core::Clip& c : project->clips) taken.insert(c.name);
  const std::string name = core::UniqueName(clip_name + " mogen", taken);
  core::Clip result = mogen::ClipFromPoses(*skeleton, poses, step, name, clip->character);
  if (core::Status s = core::AddClipCommand(std::move(result))->Apply(*project); !s) {
    return Error(kSelf, s.message());
  }
  if (core::Status s = core::SaveProject(*project, out); !s) return Error(kSelf, s.message());
  int driven = 0;
  for (const uint8_t d : *mask) driven += d;
  std::printf("%s: clip \"%s\": %d steps, %d DOFs driven, %d completed by %s\n", out.c_str(),
              name.c_str(), count, driven, static_cast<int>(n) - driven,
              mogen::StepRuleName((*generator)->settings().rule));
  return 0;
}

// ---- eval ----------------------------------------------------------------------

int Eval(Args args) {
  constexpr const char* kSelf = "eval";
  std::vector<std::string> captures;
  std::string out, character, completers_option;
  mogen::EvalSettings eval_settings;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "-o" && has_value) {
      out = std::string(args[++i]);
    } else if (a == "--character" && has_value) {
      character = std::string(args[++i]);
    } else if (a == "--completers" && has_value) {
      completers_option = std::string(args[++i]);
    } else if (a == "--ahead" && has_value) {
      double x = 0;
      if (!ParseDouble(args[++i], &x) || x < 0 || x > 300 || x != std::floor(x)) {
        return Error(kSelf, "--ahead: expected a whole number of steps in [0, 300]");
      }
      eval_settings.ahead_steps = static_cast<int>(x);
    } else if (!a.empty() && a[0] != '-') {
      captures.emplace_back(a);
    } else {
      return Error(kSelf,
                   "unexpected argument '" + std::string(a) + "' (see 'kinevo-cli help mogen')");
    }
  }
  if (captures.empty()) {
    // The CMU captures of the source tree, when run from its root.
    const std::filesystem::path dir = "tests/data/bvh/cmu";
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
      if (e.path().extension() == ".bvh") captures.push_back(e.path().string());
    }
    std::sort(captures.begin(), captures.end());
    if (captures.empty()) {
      return Error(
          kSelf,
          "no CAPTURE given and no tests/data/bvh/cmu/*.bvh here (run from the source tree)");
    }
  }
  auto target = TargetFor(character);
  if (!target) return Error(kSelf, target.message());
  std::vector<mogen::EvalMotion> motions;
  for (const std::string& c : captures) {
    auto loaded = session::LoadMotions(c, *target);
    if (!loaded) return Error(kSelf, loaded.message());
    for (learn::NamedMotion& m : *loaded) {
      motions.push_back({std::filesystem::path(c).filename().string(), std::move(m.clip)});
    }
  }
  const std::vector<std::string> completers =
      completers_option.empty() ? mogen::CompleterNames() : SplitList(completers_option);
  const std::vector<mogen::EvalCase> cases = {
      {"hips", {"hips"}},
      {"hips + right arm", {"hips", "r_shoulder", "r_upper_arm", "r_elbow", "r_wrist"}}};
  auto rows = mogen::Evaluate(
      target->skeleton, motions, cases, completers, eval_settings,
      [](int done, int total) { std::fprintf(stderr, "mogen eval: %d / %d runs\n", done, total); });
  if (!rows) return Error(kSelf, rows.message());
  std::string table = "Captures:";
  for (const std::string& c : captures) {
    table += ' ';
    table += std::filesystem::path(c).filename().string();
  }
  table += " (retargeted onto ";
  table += target->name;
  table += "; 30 Hz; learn the first 70 % with every DOF driven, complete the last 30 %)\n\n";
  table +=
      "Made by `build/release/app/kinevo-cli mogen eval -o docs/MOGEN_EVAL.md` from the source "
      "tree. The target: angle ÷ hold at most 0.5 and angle ÷ nearest at most 1. What the "
      "completers are, and what changed and why: [MOGEN.md](MOGEN.md#what-changed-and-why).\n\n";
  table += mogen::EvalTable(*rows);
  std::printf("%s", table.c_str());
  if (!out.empty()) {
    if (core::Status s = core::WriteFileAtomic(out, table, false); !s)
      return Error(kSelf, s.message());
  }
  return 0;
}

}  // namespace

int RunMogenCommand(Args args) {
  if (args.empty()) {
    std::fprintf(
        stderr,
        "kinevo-cli mogen: expected train, complete or eval (see 'kinevo-cli help mogen')\n");
    return 1;
  }
  const std::string_view sub = args[0];
  if (sub == "train") return Train(args.subspan(1));
  if (sub == "complete") return Complete(args.subspan(1));
  if (sub == "eval") return Eval(args.subspan(1));
  std::fprintf(stderr, "kinevo-cli mogen: unknown subcommand '%.*s' (train, complete, eval)\n",
               static_cast<int>(sub.size()), sub.data());
  return 1;
}

}  // namespace kinevo::app
