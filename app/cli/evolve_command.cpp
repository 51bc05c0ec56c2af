#include "app/cli/evolve_command.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "core/project/project_io.h"
#include "session/evolution/evolution_session.h"

namespace kinevo::app {

int RunEvolveCommand(std::span<const std::string_view> args) {
  std::string project_path, config_path, out_path;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if ((a == "--config" || a == "-c" || a == "-o" || a == "--output") && i + 1 < args.size()) {
      (a == "-o" || a == "--output" ? out_path : config_path) = std::string(args[++i]);
    } else if (!a.empty() && a[0] != '-' && project_path.empty()) {
      project_path = std::string(a);
    } else {
      std::fprintf(stderr, "kinevo-cli evolve: unexpected argument '%.*s'\n",
                   static_cast<int>(a.size()), a.data());
      return 1;
    }
  }
  if (project_path.empty() || config_path.empty() || out_path.empty()) {
    std::fprintf(stderr,
                 "kinevo-cli evolve: needs PROJECT, --config FILE and -o OUT\n"
                 "usage: kinevo-cli evolve PROJECT --config evolve.json -o best.kinevo\n");
    return 1;
  }
  auto fail = [](const std::string& message) {
    std::fprintf(stderr, "kinevo-cli evolve: %s\n", message.c_str());
    return 1;
  };
  auto project = core::LoadProject(project_path);
  if (!project.ok()) return fail(project.message());
  auto setup = session::LoadEvolveSetup(project.value(), config_path);
  if (!setup.ok()) return fail(setup.message());
  session::EvolutionSession evolution(std::move(setup).value());
  const session::EvolveSetup& s = evolution.setup();
  std::printf("evolving %d DOFs of %s from %zu genomes, %d generations\n",
              static_cast<int>(s.limits.size()), s.character.c_str(), s.initial.size(),
              s.generations);
  std::printf("%10s %14s %14s\n", "generation", "best", "mean");
  auto print = [](const evolve::GenerationStats& stats) {
    std::printf("%10d %14.6g %14.6g\n", stats.generation, stats.best, stats.mean);
    std::fflush(stdout);
    return true;
  };
  if (core::Status st = evolution.Start(); !st.ok()) return fail(st.message());
  print(evolution.Stats());
  evolution.Run(print);
  const std::vector<evolve::Individual> sorted = evolution.SortedPopulation();
  const size_t kept = std::min(sorted.size(), static_cast<size_t>(s.keep));
  auto keep = evolution.KeepCommand(project.value(),
                                    std::span<const evolve::Individual>(sorted.data(), kept));
  if (!keep.ok()) return fail(keep.message());
  if (core::Status st = keep.value()->Apply(project.value()); !st.ok()) return fail(st.message());
  if (core::Status st = core::SaveProject(project.value(), out_path); !st.ok()) {
    return fail(st.message());
  }
  std::printf("wrote %s with %d evolved clip(s) \"%s_1\".. (best fitness %.6g)\n", out_path.c_str(),
              static_cast<int>(kept), s.name_prefix.c_str(), sorted.front().fitness);
  return 0;
}

}  // namespace kinevo::app
