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
#include "evolve/fitness/ranking.h"
#include "evolve/ga/ga.h"

namespace kinevo::session {

class ClassifierTerm;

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
  // The user's ranking term when the fitness has one ({"term": "ranking"}):
  // the one object the session re-ranks between generations (the problem's
  // fitness holds the same term). Null without one.
  std::shared_ptr<evolve::RankingTerm> ranking;
  // The classifier terms of the fitness, in config order (for recognising
  // candidates in the grid).
  std::vector<std::shared_ptr<const ClassifierTerm>> classifier_terms;
  // The config this setup was read from (null when built from settings).
  nlohmann::json config;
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
  // The ranking term among `fitness`'s terms, if any (see EvolveSetup).
  std::shared_ptr<evolve::RankingTerm> ranking;
  std::vector<std::shared_ptr<const ClassifierTerm>> classifier_terms;
};

// Prop `prop` of the project's scene in the model space of `character` (the
// fitness terms' space): its box's centre and size (size scaled by the
// node's world scale; rotation ignored: boxes are axis-aligned). Errors name
// the missing prop or character.
struct ModelSpaceBox {
  glm::vec3 center{0.0f};
  glm::vec3 size{0.0f};
};
core::Expected<ModelSpaceBox> PropInModelSpace(const core::Project& project,
                                               const std::string& character,
                                               const std::string& prop);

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
// A relative classifier model path is relative to `source`'s folder; the
// model "project" is the classifier saved in the project
// (project.extensions["classifier"]). A box term or target_distance may
// name a scene prop ("prop": NAME) instead of a literal box / target: its
// box (position) in the character's model space (PropInModelSpace).
// {"term": "ranking", "weight": w} is the user's ranking (EvolveSetup::ranking).
core::Expected<EvolveSetup> MakeEvolveSetup(const core::Project& project,
                                            const nlohmann::json& config,
                                            const std::string& source);

// Reads and parses the config file `path` (at most 16 MiB), then
// MakeEvolveSetup. Errors name the file ("PATH: not valid JSON (byte N): ...").
core::Expected<EvolveSetup> LoadEvolveSetup(const core::Project& project, const std::string& path);

}  // namespace kinevo::session
