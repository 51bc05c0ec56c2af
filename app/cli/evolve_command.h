// `kinevo-cli evolve`: a genetic algorithm run described by a JSON config
// (layout in docs/EVOLUTION.md, "The evolve command"). app/ is where the
// project file, evolve/'s GA and its fitness terms meet.
//
// The pieces are exposed so that `evolve-experiments` can run the same
// pipeline many times without writing files.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/base/status.h"
#include "core/project/project.h"
#include "evolve/fitness/motion_evaluator.h"
#include "evolve/ga/ga.h"

namespace kinevo::app {

// A config turned into everything a run needs.
struct EvolveSetup {
  std::string character;
  std::shared_ptr<const evolve::MotionProblem> problem;
  std::vector<evolve::GeneLimits> limits;
  std::vector<evolve::Genome> initial;
  evolve::GaConfig ga;
  int generations = 30;
  int keep = 1;  // best candidates written as clips
  std::string name_prefix = "evolved";
};

// Reads a config (already parsed JSON) against a project. Errors name
// `source` (the config file) and the JSON path of the bad value.
core::Expected<EvolveSetup> MakeEvolveSetup(const core::Project& project,
                                            const nlohmann::json& config,
                                            const std::string& source);

// Called after every generation (including 0) with the GA.
using GenerationHook =
    std::function<void(const evolve::GenerationStats&, const evolve::GeneticAlgorithm&)>;

// Runs the GA; returns the population sorted best first.
core::Expected<std::vector<evolve::Individual>> RunEvolveSetup(const EvolveSetup& setup,
                                                               const GenerationHook& hook);

// Adds the best `setup.keep` individuals to the project as keyed clips
// "<prefix>_1", "<prefix>_2", ... (an existing clip of that name is replaced).
core::Status AddEvolvedClips(const EvolveSetup& setup, std::span<const evolve::Individual> sorted,
                             core::Project& project);

// The subcommand: kinevo-cli evolve PROJECT --config FILE -o OUT.
int RunEvolveCommand(std::span<const std::string_view> args);

}  // namespace kinevo::app
