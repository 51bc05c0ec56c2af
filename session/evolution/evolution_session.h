// One evolution session, as `kinevo-cli evolve` and the editor's Evolve
// panel drive it: a validated EvolveSetup, the GA stepped one generation at
// a time (a panel shows progress between steps and may stop), the current
// population best first, and "keep": chosen candidates written as clips by
// one undoable command.
//
// Contract: deterministic for setup.ga.seed whatever the thread count;
// stepping generation by generation gives the same population as Run().
// Step() and Run() block; a front end that must stay responsive calls them
// on a worker thread and, each frame, reads Latest() (a copy published
// after every generation) and may call RequestCancel(): those two are the
// calls that are safe from another thread while Step or Run is going.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "core/base/status.h"
#include "core/command/command.h"
#include "core/project/project.h"
#include "evolve/ga/ga.h"
#include "session/evolution/evolve_setup.h"

namespace kinevo::session {

// What a panel shows of a generation.
struct EvolutionProgress {
  evolve::GenerationStats stats;               // of the generation below
  std::vector<evolve::Individual> best_first;  // its population, best first
};

class EvolutionSession {
 public:
  explicit EvolutionSession(EvolveSetup setup);
  ~EvolutionSession();
  EvolutionSession(EvolutionSession&&) noexcept;
  EvolutionSession& operator=(EvolutionSession&&) noexcept;

  // Whether the setup can run: a problem, at least 2 initial genomes of one
  // gene per limit, elitism smaller than the population, keep >= 1,
  // generations >= 0, a name prefix. Messages say which value is wrong.
  core::Status Validate() const;

  // Validates, builds the GA and evaluates the initial population
  // (generation 0). Call once, before anything below.
  core::Status Start();
  bool started() const { return ga_ != nullptr; }

  // Breeds one generation; returns its statistics. Start() must have
  // succeeded.
  evolve::GenerationStats Step();
  // Steps until generation() == setup().generations, calling `progress`
  // after each; stops early when it returns false or on RequestCancel().
  // Returns the generations stepped.
  int Run(const evolve::ProgressCallback& progress = {});
  // Thread-safe: Run stops after the generation in progress.
  void RequestCancel();
  // Thread-safe: the last generation published by Start, Step or Run (empty
  // before Start).
  EvolutionProgress Latest() const;

  int generation() const;
  evolve::GenerationStats Stats() const;
  // The GA itself (its Best(), population), for callers that need more.
  const evolve::GeneticAlgorithm& ga() const { return *ga_; }
  const EvolveSetup& setup() const { return setup_; }

  // The current population, best first; non-finite fitness last; equal
  // fitness by id, so the order is deterministic.
  std::vector<evolve::Individual> SortedPopulation() const;

  // One undoable command adding, for each of `chosen` (in that order), its
  // clip "<prefix>_<k>" (k from 1) animating setup().character; a name the
  // project already has becomes "<name> (2)", ... (UniqueName). Undo removes
  // them all. Fails when a genome cannot be built into a clip.
  core::Expected<std::unique_ptr<core::Command>> KeepCommand(
      const core::Project& project, std::span<const evolve::Individual> chosen) const;

 private:
  // Copies the GA's current generation into latest_, on the stepping thread.
  void Publish();

  struct Published {
    mutable std::mutex mutex;
    EvolutionProgress progress;
  };

  EvolveSetup setup_;
  std::unique_ptr<evolve::GeneticAlgorithm> ga_;
  std::unique_ptr<Published> latest_ = std::make_unique<Published>();
};

// Orders `population` best first, as SortedPopulation does.
std::vector<evolve::Individual> SortBestFirst(std::vector<evolve::Individual> population);

}  // namespace kinevo::session
