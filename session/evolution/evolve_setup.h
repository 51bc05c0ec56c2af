// What an evolution run needs, read once and validated: from the JSON config
// of `kinevo-cli evolve` (layout in docs/EVOLUTION.md, "The evolve command")
// or from the EvolveSettings a panel fills. EvolutionSession
// (evolution_session.h) runs it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/base/status.h"
#include "core/project/project.h"
#include "evolve/fitness/motion_evaluator.h"
#include "evolve/ga/ga.h"

namespace kinevo::session {

// Settings turned into everything a run needs: made by MakeEvolveSetup
// below (from EvolveSettings or a JSON config); a caller that builds one by
// hand has EvolutionSession::Validate check it before anything runs.
struct EvolveSetup {
  // The evolved character's name in the project; kept clips animate it.
  std::string character;
  // The skeleton, the base motion (DOFs that are not evolved) and the
  // fitness; never null in a valid setup.
  std::shared_ptr<const evolve::MotionProblem> problem;
  // limits[s] bounds gene slot s of every genome; one per evolved DOF.
  std::vector<evolve::GeneLimits> limits;
  // Generation 0: at least 2 genomes, each valid against `limits`.
  std::vector<evolve::Genome> initial;
  evolve::GaConfig ga;
  int generations = 30;                 // >= 0; EvolutionSession::Run steps this many
  int keep = 1;                         // the best `keep` candidates the CLI writes as clips, >= 1
  std::string name_prefix = "evolved";  // kept clips are "<prefix>_1", "<prefix>_2", ...
};

// What a panel fills (and the JSON config is read into): names of the
// project's character and clips, DOF indices of that character's skeleton.
struct EvolveSettings {
  std::string character;  // a character of the project
  std::string base_clip;  // a clip of `character`: the DOFs that are not evolved
  struct Example {
    std::string clip;       // a clip of `character`
    std::vector<int> dofs;  // the DOF curves marked interesting in it
  };
  std::vector<Example> examples;  // at least one
  // The genome's slots, in order; empty: every example's DOFs in order of
  // first mention (EvolvedDofs).
  std::vector<int> evolved_dofs;
  // Replaces the base curve of `dof` by the ramp rate * t (units per second),
  // so an in-place cycle travels.
  struct RootMotion {
    int dof = -1;
    double rate = 0.0;
  };
  std::vector<RootMotion> root_motion;
  int max_points = 8;    // control points per gene, >= 2
  int population = 20;   // >= 2
  int generations = 30;  // >= 0
  evolve::GaConfig ga;   // elitism < population
  int keep = 1;          // in [1, population]
  std::string name_prefix = "evolved";
  evolve::WeightedSum fitness;  // at least one term
};

// Replaces the curve of DOF `rm.dof` of `skeleton` in `base` (adding the
// channel when absent) by the ramp rm.rate * t, linear and extrapolated
// linearly, so an in-place cycle travels (the walk-past-a-box experiment).
// `rm.dof` must be a DOF of `skeleton`.
void ApplyRootMotion(const core::Skeleton& skeleton, const EvolveSettings::RootMotion& rm,
                     core::Clip& base);

// The evolved DOFs of `settings`: evolved_dofs, or the examples' union.
std::vector<int> EvolvedDofs(const EvolveSettings& settings);

// Builds the setup a panel's settings describe: the base motion with its
// root-motion ramps, the gene limits, the Cartesian-product initial
// population (seeded by ga.seed) and the motion problem. Errors start
// "evolution settings: " and say which value is wrong.
core::Expected<EvolveSetup> MakeEvolveSetup(const core::Project& project,
                                            const EvolveSettings& settings);

// Reads a config (already parsed JSON) against a project into EvolveSettings,
// then builds it as above. Errors name
// `source` (the config file) and the JSON path of the bad value:
// "evolve.json /selection/tournament_size: expected an integer, got a string"
// (core::JsonCursor's wording, core/base/json_reader.h).
// A relative classifier model path is relative to `source`'s folder.
core::Expected<EvolveSetup> MakeEvolveSetup(const core::Project& project,
                                            const nlohmann::json& config,
                                            const std::string& source);

// Reads and parses the config file `path` (at most 16 MiB), then
// MakeEvolveSetup. Errors name the file ("PATH: not valid JSON (byte N): ...").
core::Expected<EvolveSetup> LoadEvolveSetup(const core::Project& project, const std::string& path);

}  // namespace kinevo::session
