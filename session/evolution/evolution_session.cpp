#include "session/evolution/evolution_session.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "evolve/genome/genome_clip.h"
#include "core/base/unique_name.h"

namespace kinevo::session {

std::vector<evolve::Individual> SortBestFirst(std::vector<evolve::Individual> population) {
  auto key = [](double f) { return std::isfinite(f) ? f : -INFINITY; };
  std::stable_sort(population.begin(), population.end(), [&](const auto& a, const auto& b) {
    if (key(a.fitness) != key(b.fitness)) return key(a.fitness) > key(b.fitness);
    return a.id < b.id;
  });
  return population;
}

EvolutionSession::EvolutionSession(EvolveSetup setup) : setup_(std::move(setup)) {}
EvolutionSession::~EvolutionSession() = default;
EvolutionSession::EvolutionSession(EvolutionSession&&) noexcept = default;
EvolutionSession& EvolutionSession::operator=(EvolutionSession&&) noexcept = default;

core::Status EvolutionSession::Validate() const {
  const EvolveSetup& s = setup_;
  auto fail = [](const std::string& what) {
    return core::Status::Error("evolution setup: " + what);
  };
  if (s.character.empty()) return fail("no character");
  if (s.problem == nullptr) return fail("no motion problem (skeleton, base motion, fitness)");
  if (s.limits.empty()) return fail("no evolved DOF");
  if (s.initial.size() < 2) {
    return fail("the initial population holds " + std::to_string(s.initial.size()) +
                " genome(s), at least 2 are needed");
  }
  for (size_t i = 0; i < s.initial.size(); ++i) {
    if (s.initial[i].genes.size() != s.limits.size()) {
      return fail("initial genome " + std::to_string(i) + " has " +
                  std::to_string(s.initial[i].genes.size()) +
                  " genes, expected one per evolved DOF (" + std::to_string(s.limits.size()) + ")");
    }
  }
  if (s.ga.elitism < 0 || static_cast<size_t>(s.ga.elitism) >= s.initial.size()) {
    return fail("elitism " + std::to_string(s.ga.elitism) +
                " must be >= 0 and smaller than the population (" +
                std::to_string(s.initial.size()) + ")");
  }
  if (s.generations < 0) return fail("generations must be >= 0");
  if (s.keep < 1) return fail("keep must be >= 1");
  if (s.name_prefix.empty()) return fail("the clip name prefix must not be empty");
  return core::Status::Ok();
}

core::Status EvolutionSession::Start() {
  if (core::Status st = Validate(); !st.ok()) return st;
  auto ga = std::make_unique<evolve::GeneticAlgorithm>(
      setup_.ga, setup_.limits, evolve::MakeEvaluatorFactory(setup_.problem));
  if (core::Status st = ga->Initialize(setup_.initial); !st.ok()) return st;
  ga_ = std::move(ga);
  Publish();
  return core::Status::Ok();
}

evolve::GenerationStats EvolutionSession::Step() {
  ga_->Step();
  Publish();
  return ga_->Stats();
}

int EvolutionSession::Run(const evolve::ProgressCallback& progress) {
  const int remaining = std::max(0, setup_.generations - ga_->generation());
  return ga_
      ->Run(remaining,
            [&](const evolve::GenerationStats& stats) {
              Publish();
              return progress ? progress(stats) : true;
            })
      .generations;
}

void EvolutionSession::Publish() {
  EvolutionProgress progress{ga_->Stats(), SortedPopulation()};
  std::lock_guard<std::mutex> lock(latest_->mutex);
  latest_->progress = std::move(progress);
}

EvolutionProgress EvolutionSession::Latest() const {
  std::lock_guard<std::mutex> lock(latest_->mutex);
  return latest_->progress;
}

void EvolutionSession::RequestCancel() {
  if (ga_ != nullptr) ga_->RequestCancel();
}

int EvolutionSession::generation() const {
  return ga_->generation();
}

evolve::GenerationStats EvolutionSession::Stats() const {
  return ga_->Stats();
}

std::vector<evolve::Individual> EvolutionSession::SortedPopulation() const {
  return SortBestFirst(ga_->population());
}

core::Expected<std::unique_ptr<core::Command>> EvolutionSession::KeepCommand(
    const core::Project& project, std::span<const evolve::Individual> chosen) const {
  if (chosen.empty()) return core::Status::Error("Keep: no candidate chosen");
  std::set<std::string> names;
  for (const core::Clip& c : project.clips) names.insert(c.name);
  std::vector<std::unique_ptr<core::Command>> commands;
  for (size_t k = 0; k < chosen.size(); ++k) {
    auto clip =
        evolve::BuildClip(setup_.problem->base(), chosen[k].genome, setup_.problem->skeleton());
    if (!clip.ok()) return core::Status::Error(clip.message());
    clip->name = core::UniqueName(setup_.name_prefix + "_" + std::to_string(k + 1), names);
    names.insert(clip->name);
    clip->character = setup_.character;
    commands.push_back(core::AddClipCommand(std::move(clip.value())));
  }
  const size_t n = chosen.size();
  return core::MacroCommand(
      "Keep " + std::to_string(n) + (n == 1 ? " evolved clip" : " evolved clips"),
      std::move(commands));
}

}  // namespace kinevo::session
