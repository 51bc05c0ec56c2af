#include "app/cli/evolve_command.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <optional>
#include <string>

#include "core/command/command.h"
#include "core/project/project_io.h"
#include "session/evolution/evolution_document.h"
#include "session/evolution/evolution_session.h"

namespace kinevo::app {

namespace {

int Fail(const std::string& message) {
  std::fprintf(stderr, "kinevo-cli evolve: %s\n", message.c_str());
  return 1;
}

bool Print(const evolve::GenerationStats& stats) {
  std::printf("%10d %14.6g %14.6g\n", stats.generation, stats.best, stats.mean);
  std::fflush(stdout);
  return true;
}

}  // namespace

int RunEvolveCommand(std::span<const std::string_view> args) {
  std::string project_path, config_path, out_path;
  bool write_session = false, resume = false;
  std::optional<int> generations;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if ((a == "--config" || a == "-c" || a == "-o" || a == "--output") && i + 1 < args.size()) {
      (a == "-o" || a == "--output" ? out_path : config_path) = std::string(args[++i]);
    } else if (a == "--session") {
      write_session = true;
    } else if (a == "--resume") {
      resume = true;
    } else if (a == "--generations" && i + 1 < args.size()) {
      const std::string_view v = args[++i];
      int n = -1;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
      if (ec != std::errc() || end != v.data() + v.size() || n < 0 || n > 1000000) {
        return Fail("--generations expects a whole number in [0, 1000000], got '" + std::string(v) +
                    "'");
      }
      generations = n;
    } else if (!a.empty() && a[0] != '-' && project_path.empty()) {
      project_path = std::string(a);
    } else {
      std::fprintf(stderr, "kinevo-cli evolve: unexpected argument '%.*s'\n",
                   static_cast<int>(a.size()), a.data());
      return 1;
    }
  }
  if (project_path.empty() || out_path.empty() || (config_path.empty() != resume)) {
    std::fprintf(
        stderr,
        "kinevo-cli evolve: needs PROJECT, -o OUT and either --config FILE or --resume\n"
        "usage: kinevo-cli evolve PROJECT --config evolve.json -o best.kinevo [--session]\n"
        "       kinevo-cli evolve PROJECT --resume [--generations N] -o OUT\n");
    return 1;
  }
  auto project = core::LoadProject(project_path);
  if (!project.ok()) return Fail(project.message());

  // A new run from a config, or the session saved in the project.
  std::optional<session::EvolutionSession> evolution;
  int steps = 0;
  if (resume) {
    const auto it = project->extensions.find("evolution");
    if (it == project->extensions.end()) {
      return Fail(project_path +
                  ": no evolution session saved in the project (run evolve with --session, or "
                  "evolve in the editor's Evolve panel)");
    }
    const std::string source = session::EvolutionDocumentSource(project_path);
    auto doc = session::EvolutionDocumentFromText(it->second, source);
    if (!doc.ok()) return Fail(doc.message());
    auto s =
        session::EvolutionSession::FromDocument(project.value(), std::move(doc).value(), source);
    if (!s.ok()) return Fail(s.message());
    evolution.emplace(std::move(s).value());
    steps = generations.value_or(evolution->setup().generations);
    write_session = true;  // the resumed session goes on in the output
    std::printf("resuming %s at generation %d, %d more generations\n",
                evolution->setup().character.c_str(), evolution->generation(), steps);
  } else {
    auto setup = session::LoadEvolveSetup(project.value(), config_path);
    if (!setup.ok()) return Fail(setup.message());
    evolution.emplace(std::move(setup).value());
    const session::EvolveSetup& s = evolution->setup();
    steps = generations.value_or(s.generations);
    std::printf("evolving %d DOFs of %s from %zu genomes, %d generations\n",
                static_cast<int>(s.limits.size()), s.character.c_str(), s.initial.size(), steps);
    if (core::Status st = evolution->Start(); !st.ok()) return Fail(st.message());
  }
  const session::EvolveSetup& s = evolution->setup();
  std::printf("%10s %14s %14s\n", "generation", "best", "mean");
  if (!resume) Print(evolution->Stats());
  for (int g = 0; g < steps; ++g) Print(evolution->Step());

  const std::vector<evolve::Individual> sorted = evolution->SortedPopulation();
  const size_t kept = std::min(sorted.size(), static_cast<size_t>(s.keep));
  auto keep = evolution->KeepCommand(project.value(),
                                     std::span<const evolve::Individual>(sorted.data(), kept));
  if (!keep.ok()) return Fail(keep.message());
  if (core::Status st = keep.value()->Apply(project.value()); !st.ok()) return Fail(st.message());
  if (write_session) {
    // The editor's Evolve workspace opens the output where this run ended.
    auto set = core::SetExtensionCommand(
        "evolution", session::EvolutionDocumentToText(evolution->document()), "evolve");
    if (core::Status st = set->Apply(project.value()); !st.ok()) return Fail(st.message());
  }
  if (core::Status st = core::SaveProject(project.value(), out_path); !st.ok()) {
    return Fail(st.message());
  }
  std::printf("wrote %s with %d evolved clip(s) \"%s_1\"..%s (best fitness %.6g)\n",
              out_path.c_str(), static_cast<int>(kept), s.name_prefix.c_str(),
              write_session ? " and the evolution session" : "", sorted.front().fitness);
  return 0;
}

}  // namespace kinevo::app
