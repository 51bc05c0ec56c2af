// The two experiments of Zakaria's paper (§4) as presets a front end can
// build and run: "kick a raised box" and "walk past a box on the floor", on
// any character of the project with the demo's joint names (walker,
// humanoid); with or without the classifier constraint ("must be a kick",
// "must be a walk"); and a simulated user who drives ranking-only evolution
// by a criterion the GA is never given. `kinevo-cli evolve-experiments`
// runs them over many seeds and prints docs/EVOLUTION_RESULTS.md; the
// editor may offer the setups as presets; the tests build them.
//
// Section index: the experiments (KickExperiment, WalkExperiment,
// Succeeded); their classifier (TrainExperimentClassifier,
// AddClassConstraint, RecognisedAs); runs over seeds (RunExperiment); the
// simulated user (HighestToe, RunSimulatedUser).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/base/status.h"
#include "core/project/project.h"
#include "evolve/fitness/candidate.h"
#include "evolve/fitness/motion_evaluator.h"
#include "evolve/fitness/terms.h"
#include "evolve/genome/genome.h"
#include "learn/classifier/motion_classifier.h"
#include "session/evolution/evolve_setup.h"

namespace kinevo::session {

// ---- The experiments ------------------------------------------------------------

struct ExperimentOptions {
  int population = 30;   // >= 4
  int generations = 30;  // >= 0
  int threads = 2;       // evaluation threads; results do not depend on it
  // Kick: the box's underside this far above the original kick's highest
  // toe point (metres; the documented experiment uses 0.20).
  float kick_box_rise = 0.20f;
  // Kick: the second example is the character's punch instead of its jump,
  // and both arms' DOFs are marked as well (upper arm and elbow), so a
  // candidate may take a punch's arms while its leg kicks the box — a test
  // of whether the evolved motion is still a kick.
  bool arms_from_punch = false;
};

enum class ExperimentKind { kKick, kWalk };

// One experiment on one character: the evolve config (layout of
// docs/EVOLUTION.md, "The evolve command"; "seed" is filled per run) and
// what success means, from the best candidate's motion.
struct Experiment {
  ExperimentKind kind = ExperimentKind::kKick;
  std::string title;         // "kick a raised box", "walk past a box on the floor"
  std::string character;     // the project's character name
  std::string wanted_class;  // the classifier's class the motion must stay: "kick", "walk"
  nlohmann::json config;     // without "seed"
  evolve::Box box;           // model space, metres
  // Kick: the kicking foot's toe tip and ankle (success: one enters the box).
  std::vector<evolve::EffectorPoint> foot;
  // The kicking toe (kick) or the right toe (walk).
  int toe = -1;
  // The highest the toe gets in the original motion (model-space y, metres).
  float original_toe_peak = 0.0f;
  // Walk: +1 or -1, the direction of travel along z.
  float forward = 1.0f;
  // Kick: the classifier section of the kicking leg ("left_leg" or
  // "right_leg", the bundled characters' section names); walk: "" (both
  // legs are evolved).
  std::string kicking_leg_section;
};

// Kick: base clip the character's kick ("kick", or "walker_kick" for the
// walker); examples the kick and the jump with the kicking leg's thigh,
// knee and ankle (and hips.rx, spine.rx where the skeleton has them) marked;
// the box (0.25 x 0.20 x 0.25 m) floats with its underside
// options.kick_box_rise (0.20 m) above the highest point of the original
// kick's toe, centred over it. Fitness: 1 x
// box hits (toe tip or ankle) + 0.5 x (minus the toe's closest distance to
// the box centre) + 1e-5 x jerk. Errors name the missing clip or joint.
core::Expected<Experiment> KickExperiment(const core::Project& project,
                                          const std::string& character,
                                          const ExperimentOptions& options);

// Walk: base clip the walk ("walk" / "walker_walk") made to travel by a
// hips.tz ramp at the speed its stance foot slides back; examples the walk
// and the run with both legs' thigh, knee and ankle marked; a box on the
// floor where the travelling right toe is highest, 3 cm taller than that
// height (so the original walk clips it). Fitness: 200 x box avoidance
// (minus the penetration in metre-seconds) + 0.5 x (minus the right toe's
// closest distance to a landing point 0.15 m past the box) + 1e-5 x jerk.
core::Expected<Experiment> WalkExperiment(const core::Project& project,
                                          const std::string& character,
                                          const ExperimentOptions& options);

// The experiment's setup for one seed (MakeEvolveSetup of the config).
core::Expected<EvolveSetup> MakeExperimentSetup(const core::Project& project,
                                                const Experiment& experiment, uint64_t seed);

// Success of a genome: kick — its toe tip or ankle enters the box at least
// once; walk — zero contact with the box (no joint or bone sample inside it)
// and the right toe gets past the box's far face.
bool Succeeded(const Experiment& experiment, const evolve::MotionProblem& problem,
               const evolve::Genome& genome);

// The base clip's own curves for the experiment's evolved DOFs, as a genome.
evolve::Genome OriginalGenome(const EvolveSetup& setup);

// ---- The classifier of the experiments --------------------------------------------

// Trains the classifier that judges `character`'s motions from a dataset
// file (tests/data/learn/standard_motions.json): as `kinevo-cli train
// DATASET -o MODEL --seed SEED` does (100 epochs, 20 % validation,
// Levenberg-Marquardt, the dataset's augmentation). A classifier reads DOF
// indices of one skeleton, so for a character other than the dataset's the
// dataset is read with that character named instead (every clip and
// capture retargeted onto it) and the bundled character's sections
// (assets::ClassifierSections) instead of the file's. Deterministic for a
// seed. `project_path` is the project holding `character` (the dataset's
// clips name their own projects). Errors name the dataset.
core::Expected<learn::MotionClassifier> TrainExperimentClassifier(const std::string& dataset_path,
                                                                  const std::string& project_path,
                                                                  const std::string& character,
                                                                  uint64_t seed);

// The classifier constraint "must be <label>" on the whole motion (section
// empty) or one section, added with `weight` to the setup's fitness (the
// problem is rebuilt with one more term; everything else is kept). Fails on
// an untrained classifier, an unknown label or section, or one that reads
// DOFs the skeleton lacks.
core::Status AddClassConstraint(EvolveSetup& setup,
                                std::shared_ptr<const learn::MotionClassifier> classifier,
                                const std::string& label, const std::string& section,
                                double weight);

// Whether the classifier's whole-motion arg-max for the genome's motion is
// `label` (false when the motion cannot be classified).
bool RecognisedAs(const learn::MotionClassifier& classifier, const evolve::MotionProblem& problem,
                  const evolve::Genome& genome, const std::string& label);

// ---- Runs over seeds ---------------------------------------------------------------

struct ConstraintChoice {
  std::shared_ptr<const learn::MotionClassifier> classifier;  // null: no constraint
  std::string section;                                        // "" : the whole motion
  double weight = 1.0;
};

// What happened in one seed's run, for the best candidate of generation g
// (g = 0 .. generations).
struct ExperimentRun {
  std::vector<double> best_fitness;
  std::vector<bool> success;
  // Classifier's arg-max == wanted class (with `judge`; empty without).
  std::vector<bool> recognised;
};

// Runs the experiment for seeds 1 .. seed_count with the constraint (or
// without, when constraint.classifier is null); `judge` (may be null)
// decides "still recognised as its class" whether or not the constraint is
// on. Deterministic; results do not depend on options.threads.
core::Expected<std::vector<ExperimentRun>> RunExperiment(const core::Project& project,
                                                         const Experiment& experiment,
                                                         int seed_count,
                                                         const ConstraintChoice& constraint,
                                                         const learn::MotionClassifier* judge);

// ---- The simulated user --------------------------------------------------------------

// The user's criterion in the simulated-user experiment: the highest the
// experiment's toe gets over the motion (model-space y, metres). The GA
// never sees it; only the user's ranking by it.
float HighestToe(const Experiment& experiment, const evolve::Candidate& candidate);

struct SimulatedUserOptions {
  // Candidates the user sees and ranks per generation: the population best
  // first (SortBestFirst, as the editor's grid shows it), the first `grid`
  // of it; the rest stay unranked (score 0). 0: the whole population.
  int grid = 0;
  int max_generations = 30;
  // Reached when the user's favourite (the top of the ranking) has a toe
  // at least this high (metres, model space).
  float threshold = 0.0f;
};

struct SimulatedUserRun {
  // The first generation whose favourite reaches the threshold; -1 when
  // none does within max_generations.
  int generations_needed = -1;
  std::vector<float> favourite_toe;  // per generation, the favourite's criterion
};

// Ranking-only evolution driven by a script: the experiment's genome and
// initial population, fitness = the user's RankingTerm alone. Each
// generation the user ranks the candidates it sees by HighestToe (ties by
// id), SetRanking, GeneticAlgorithm::Reevaluate (as the editor's loop
// does), then the GA breeds the next one.
core::Expected<SimulatedUserRun> RunSimulatedUser(const core::Project& project,
                                                  const Experiment& experiment, uint64_t seed,
                                                  const SimulatedUserOptions& options);

}  // namespace kinevo::session
