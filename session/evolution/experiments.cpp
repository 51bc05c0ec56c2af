#include "session/evolution/experiments.h"

// Section index: FK of a clip (where the boxes go); the experiments; their
// classifier; runs over seeds; the simulated user.

#include <algorithm>
#include <filesystem>
#include <initializer_list>
#include <limits>

#include "core/base/atomic_file.h"
#include "core/base/json_reader.h"
#include "evolve/fitness/ranking.h"
#include "evolve/ga/ga.h"
#include "evolve/genome/genome_clip.h"
#include "learn/classifier/dataset.h"
#include "session/evolution/classifier_term.h"
#include "session/evolution/evolution_session.h"
#include "session/learning/classifier_setup.h"

namespace kinevo::session {
namespace {

using nlohmann::json;

// ---- FK of a clip: where the boxes go --------------------------------------------

// The model-space FK of a clip, frame-major.
struct Fk {
  int frames = 0;
  int joints = 0;
  std::vector<glm::mat4> globals;
  glm::vec3 Pos(int f, int j) const {
    return glm::vec3(globals[static_cast<size_t>(f * joints + j)][3]);
  }
};

core::Expected<Fk> RunFk(const core::Clip& clip, const core::Skeleton& s) {
  auto baked = core::Bake(clip, s);
  if (!baked.ok()) return core::Status::Error(baked.message());
  Fk fk;
  fk.frames = baked->frame_count();
  fk.joints = s.JointCount();
  fk.globals.resize(static_cast<size_t>(fk.frames * fk.joints));
  std::vector<float> q(static_cast<size_t>(s.DofCount()));
  for (int f = 0; f < fk.frames; ++f) {
    for (int d = 0; d < s.DofCount(); ++d) q[static_cast<size_t>(d)] = baked->at(f, d);
    s.Forward(q, std::span<glm::mat4>(fk.globals.data() + static_cast<size_t>(f * fk.joints),
                                      static_cast<size_t>(fk.joints)));
  }
  return fk;
}

json Vec(const glm::vec3& v) {
  return json::array({v.x, v.y, v.z});
}

// The names of `names` the skeleton has, in order.
std::vector<std::string> DofsPresent(const core::Skeleton& s,
                                     std::initializer_list<std::string> names) {
  std::vector<std::string> out;
  for (const std::string& n : names) {
    if (s.FindDof(n) >= 0) out.push_back(n);
  }
  return out;
}

// The character's skeleton and a clip of it, or an error naming what is missing.
struct CharacterClip {
  const core::Skeleton* skeleton = nullptr;
  const core::Clip* clip = nullptr;
};
core::Expected<CharacterClip> Find(const core::Project& p, const std::string& character,
                                   const std::string& clip,
                                   std::initializer_list<const char*> joints) {
  const int c = p.scene.FindCharacter(character);
  if (c < 0)
    return core::Status::Error("experiments: the project has no character \"" + character + "\"");
  const int k = p.FindClip(clip);
  if (k < 0) return core::Status::Error("experiments: the project has no clip \"" + clip + "\"");
  CharacterClip out{&p.scene.characters[static_cast<size_t>(c)].skeleton,
                    &p.clips[static_cast<size_t>(k)]};
  for (const char* j : joints) {
    if (out.skeleton->FindJoint(j) < 0) {
      return core::Status::Error("experiments: character \"" + character + "\" has no joint \"" +
                                 j + "\"");
    }
  }
  return out;
}

json GaSettings(const ExperimentOptions& o, double value_sigma) {
  return {{"population", o.population},
          {"generations", o.generations},
          {"selection", {{"method", "tournament"}, {"tournament_size", 2}}},
          {"mutation", {{"point_probability", 0.3}, {"value_sigma", value_sigma}}},
          {"elitism", 1},
          {"threads", o.threads}};
}

}  // namespace

// ---- The experiments ------------------------------------------------------------

core::Expected<Experiment> KickExperiment(const core::Project& p, const std::string& character,
                                          const ExperimentOptions& o) {
  const bool walker = character == "walker";
  const std::string kick = walker ? "walker_kick" : "kick";
  const std::string other =
      o.arms_from_punch ? (walker ? "walker_punch" : "punch") : (walker ? "walker_jump" : "jump");
  auto found = Find(p, character, kick, {"l_toe_tip", "r_toe_tip", "l_ankle", "r_ankle"});
  if (!found.ok()) return found.status();
  if (p.FindClip(other) < 0) {
    return core::Status::Error("experiments: the project has no clip \"" + other + "\"");
  }
  const core::Skeleton& s = *found->skeleton;
  auto fk = RunFk(*found->clip, s);
  if (!fk.ok()) return fk.status();
  // The kicking foot is the toe that rises highest.
  int toe = -1, frame = 0;
  float top = -std::numeric_limits<float>::max();
  for (const char* name : {"l_toe_tip", "r_toe_tip"}) {
    const int j = s.FindJoint(name);
    for (int f = 0; f < fk->frames; ++f) {
      if (fk->Pos(f, j).y > top) top = fk->Pos(f, j).y, toe = j, frame = f;
    }
  }
  const std::string side = s.Joints()[static_cast<size_t>(toe)].name.substr(0, 2);  // "l_" / "r_"
  Experiment e;
  e.kind = ExperimentKind::kKick;
  e.title = o.arms_from_punch ? "kick a raised box, arms from a punch" : "kick a raised box";
  e.character = character;
  e.wanted_class = "kick";
  e.toe = toe;
  e.original_toe_peak = top;
  e.kicking_leg_section = side == "l_" ? "left_leg" : "right_leg";
  const glm::vec3 peak = fk->Pos(frame, toe);
  e.box.size = glm::vec3(0.25f, 0.2f, 0.25f);
  e.box.center = peak + glm::vec3(0.0f, o.kick_box_rise + 0.5f * e.box.size.y, 0.0f);
  e.foot = {{toe, {}}, {s.FindJoint(side + "ankle"), {}}};
  std::vector<std::string> dofs =
      DofsPresent(s, {side + "thigh.rx", side + "thigh.rz", side + "knee.rx", side + "ankle.rx",
                      "hips.rx", "spine.rx"});
  if (o.arms_from_punch) {
    for (const std::string& arm :
         DofsPresent(s, {"l_upper_arm.rx", "l_upper_arm.rz", "l_elbow.rx", "r_upper_arm.rx",
                         "r_upper_arm.rz", "r_elbow.rx"})) {
      dofs.push_back(arm);
    }
  }
  const json box = {{"center", Vec(e.box.center)}, {"size", Vec(e.box.size)}};
  e.config = GaSettings(o, 0.08);
  e.config["character"] = character;
  e.config["base_clip"] = kick;
  e.config["examples"] =
      json::array({{{"clip", kick}, {"dofs", dofs}}, {{"clip", other}, {"dofs", dofs}}});
  e.config["fitness"] = json::array({{{"term", "box_hits"},
                                      {"weight", 1.0},
                                      {"joints", json::array({side + "toe_tip", side + "ankle"})},
                                      {"box", box}},
                                     {{"term", "target_distance"},
                                      {"weight", 0.5},
                                      {"joint", side + "toe_tip"},
                                      {"target", Vec(e.box.center)},
                                      {"aggregate", "min"}},
                                     {{"term", "jerk"}, {"weight", 1e-5}}});
  return e;
}

core::Expected<Experiment> WalkExperiment(const core::Project& p, const std::string& character,
                                          const ExperimentOptions& o) {
  const bool walker = character == "walker";
  const std::string walk = walker ? "walker_walk" : "walk";
  const std::string run = walker ? "walker_run" : "run";
  auto found = Find(p, character, walk, {"r_toe_tip", "r_heel"});
  if (!found.ok()) return found.status();
  if (p.FindClip(run) < 0) {
    return core::Status::Error("experiments: the project has no clip \"" + run + "\"");
  }
  const core::Skeleton& s = *found->skeleton;
  if (s.FindDof("hips.tz") < 0) {
    return core::Status::Error("experiments: character \"" + character + "\" has no DOF hips.tz");
  }
  const core::Clip& clip = *found->clip;
  auto fk = RunFk(clip, s);
  if (!fk.ok()) return fk.status();
  const int toe = s.FindJoint("r_toe_tip"), heel = s.FindJoint("r_heel");
  const float forward = fk->Pos(0, toe).z >= fk->Pos(0, heel).z ? 1.0f : -1.0f;
  float zmin = std::numeric_limits<float>::max(), zmax = -zmin;
  for (int f = 0; f < fk->frames; ++f) {
    zmin = std::min(zmin, fk->Pos(f, toe).z);
    zmax = std::max(zmax, fk->Pos(f, toe).z);
  }
  // The demo's walks are in place: a ramp on hips.tz makes the character
  // travel, at about the speed its stance foot slides back (a stance of
  // ~55 % of the cycle covers the stride).
  const float rate = forward * (zmax - zmin) / (0.55f * clip.duration);
  Experiment e;
  e.kind = ExperimentKind::kWalk;
  e.title = "walk past a box on the floor";
  e.character = character;
  e.wanted_class = "walk";
  e.forward = forward;
  e.toe = toe;
  // Where the travelling right toe is highest in its swing: a low box there
  // that the original swing clips.
  core::Clip moving = clip;
  ApplyRootMotion(s, {s.FindDof("hips.tz"), rate}, moving);
  auto mfk = RunFk(moving, s);
  if (!mfk.ok()) return mfk.status();
  int frame = 0;
  float top = -std::numeric_limits<float>::max();
  for (int f = 0; f < mfk->frames; ++f) {
    if (mfk->Pos(f, toe).y > top) top = mfk->Pos(f, toe).y, frame = f;
  }
  e.original_toe_peak = top;
  const glm::vec3 t = mfk->Pos(frame, toe);
  const float h = top + 0.03f;
  e.box.size = glm::vec3(0.12f, h, 0.06f);
  e.box.center = glm::vec3(t.x, 0.5f * h, t.z);
  const std::vector<std::string> dofs = DofsPresent(
      s, {"l_thigh.rx", "l_knee.rx", "l_ankle.rx", "r_thigh.rx", "r_knee.rx", "r_ankle.rx"});
  const json box = {{"center", Vec(e.box.center)}, {"size", Vec(e.box.size)}};
  e.config = GaSettings(o, 0.05);
  e.config["character"] = character;
  e.config["base_clip"] = walk;
  e.config["root_motion"] = json::array({{{"dof", "hips.tz"}, {"rate", rate}}});
  e.config["examples"] =
      json::array({{{"clip", walk}, {"dofs", dofs}}, {{"clip", run}, {"dofs", dofs}}});
  // Contact is in metre-seconds (small numbers): weighted up. The final toe
  // position target keeps the stride (the foot must still land past the box).
  const glm::vec3 land = e.box.center + glm::vec3(0.0f, -e.box.center.y, forward * 0.15f);
  e.config["fitness"] = json::array({{{"term", "box_avoidance"}, {"weight", 200.0}, {"box", box}},
                                     {{"term", "target_distance"},
                                      {"weight", 0.5},
                                      {"joint", "r_toe_tip"},
                                      {"target", Vec(land)},
                                      {"aggregate", "min"}},
                                     {{"term", "jerk"}, {"weight", 1e-5}}});
  return e;
}

core::Expected<EvolveSetup> MakeExperimentSetup(const core::Project& project,
                                                const Experiment& experiment, uint64_t seed) {
  json config = experiment.config;
  config["seed"] = seed;
  return MakeEvolveSetup(project, config, "<" + experiment.title + ">");
}

bool Succeeded(const Experiment& e, const evolve::MotionProblem& problem,
               const evolve::Genome& genome) {
  // A non-owning pointer: the baker lives only in this call.
  evolve::CandidateBaker baker(std::shared_ptr<const evolve::MotionProblem>(
      std::shared_ptr<const evolve::MotionProblem>{}, &problem));
  const evolve::Candidate& c = baker.Bake(genome, 0);
  if (e.kind == ExperimentKind::kKick) return evolve::BoxHitsTerm(e.foot, e.box).Evaluate(c) >= 1.0;
  if (evolve::BoxAvoidanceTerm(e.box).Evaluate(c) < 0.0) return false;
  float reach = -std::numeric_limits<float>::max();
  for (int f = 0; f < c.FrameCount(); ++f)
    reach = std::max(reach, e.forward * c.Position(f, e.toe).z);
  return reach > e.forward * e.box.center.z + e.box.size.z * 0.5f;
}

evolve::Genome OriginalGenome(const EvolveSetup& setup) {
  std::vector<int> dofs;
  for (const evolve::Gene& g : setup.initial.front().genes) dofs.push_back(g.dof);
  return evolve::GenomeFromClip(setup.problem->base(), setup.problem->skeleton(), dofs,
                                setup.limits.front().max_points);
}

// ---- The classifier of the experiments --------------------------------------------

core::Expected<learn::MotionClassifier> TrainExperimentClassifier(const std::string& dataset_path,
                                                                  const std::string& project_path,
                                                                  const std::string& character,
                                                                  uint64_t seed) {
  auto text = core::ReadFile(dataset_path, size_t{64} << 20);
  if (!text.ok()) return text.status();
  auto value = core::ParseJson(*text, dataset_path);
  if (!value.ok()) return value.status();
  json& d = *value;
  if (!d.is_object()) return core::Status::Error(dataset_path + ": expected a dataset object");
  const bool own = d.contains("character") && d["character"].is_object() &&
                   d["character"].value("name", "") == character;
  // The dataset's sections name its own character's DOFs: another character
  // takes its bundled sections.
  if (!own) d.erase("sections");
  d["character"] = {{"project", std::filesystem::absolute(project_path).string()},
                    {"name", character}};
  auto dataset = learn::DatasetFromJson(d, dataset_path,
                                        std::filesystem::path(dataset_path).parent_path().string());
  if (!dataset.ok()) return dataset.status();
  auto setup = MakeTrainingSetup(*dataset, dataset_path, learn::ClassifierConfig{},
                                 SpectrumOverride{}, /*augment=*/true);
  if (!setup.ok()) return setup.status();
  auto classifier = learn::MotionClassifier::Create(setup->config);
  if (!classifier.ok()) return classifier.status();
  // kinevo-cli train's defaults (app/cli/train_command.cpp) with --seed.
  learn::ClassifierTrainingOptions options;
  options.network.max_epochs = 100;
  options.network.validation_fraction = 0.2;
  options.seed = seed;
  options.network.split_seed = seed;
  auto report = classifier->Train(setup->examples, options);
  if (!report.ok()) return core::Status::Error(dataset_path + ": " + report.message());
  return std::move(classifier).value();
}

core::Status AddClassConstraint(EvolveSetup& setup,
                                std::shared_ptr<const learn::MotionClassifier> classifier,
                                const std::string& label, const std::string& section,
                                double weight) {
  if (setup.problem == nullptr) return core::Status::Error("class constraint: no motion problem");
  if (classifier == nullptr || !classifier->trained()) {
    return core::Status::Error("class constraint: the classifier is not trained");
  }
  const std::string& trained_for = classifier->config().character;
  if (!trained_for.empty() && trained_for != setup.character) {
    return core::Status::Error("class constraint: the classifier was trained for character \"" +
                               trained_for + "\", but the evolved character is \"" +
                               setup.character + "\"");
  }
  const int label_index = classifier->config().LabelIndex(label);
  if (label_index < 0) {
    return core::Status::Error("class constraint: the classifier has no class \"" + label + "\"");
  }
  int section_index = -1;
  if (!section.empty()) {
    const auto& sections = classifier->config().sections;
    for (size_t i = 0; i < sections.size(); ++i) {
      if (sections[i].name == section) section_index = static_cast<int>(i);
    }
    if (section_index < 0) {
      return core::Status::Error("class constraint: the classifier has no section \"" + section +
                                 "\"");
    }
  }
  auto term = std::make_shared<const ClassifierTerm>(
      std::move(classifier), "<the experiment's classifier>", label, ClassifierTerm::Mode::kMustBe,
      section, label_index, section_index);
  evolve::WeightedSum fitness = setup.problem->fitness();
  fitness.Add(term, weight);
  auto problem =
      evolve::MotionProblem::Make(setup.problem->skeleton(), setup.problem->base(), fitness);
  if (!problem.ok()) return problem.status();
  setup.problem = std::move(problem).value();
  return core::Status::Ok();
}

bool RecognisedAs(const learn::MotionClassifier& classifier, const evolve::MotionProblem& problem,
                  const evolve::Genome& genome, const std::string& label) {
  evolve::CandidateBaker baker(std::shared_ptr<const evolve::MotionProblem>(
      std::shared_ptr<const evolve::MotionProblem>{}, &problem));
  auto c = classifier.Classify(*baker.Bake(genome, 0).motion);
  return c.ok() && c->label == label;
}

// ---- Runs over seeds ---------------------------------------------------------------

core::Expected<std::vector<ExperimentRun>> RunExperiment(const core::Project& project,
                                                         const Experiment& experiment,
                                                         int seed_count,
                                                         const ConstraintChoice& constraint,
                                                         const learn::MotionClassifier* judge) {
  std::vector<ExperimentRun> runs;
  for (int seed = 1; seed <= seed_count; ++seed) {
    auto setup = MakeExperimentSetup(project, experiment, static_cast<uint64_t>(seed));
    if (!setup.ok()) return setup.status();
    if (constraint.classifier != nullptr) {
      core::Status st = AddClassConstraint(*setup, constraint.classifier, experiment.wanted_class,
                                           constraint.section, constraint.weight);
      if (!st.ok()) return st;
    }
    EvolutionSession evolution(std::move(setup).value());
    if (core::Status st = evolution.Start(); !st.ok()) return st;
    const evolve::MotionProblem& problem = *evolution.setup().problem;
    ExperimentRun run;
    auto record = [&](const evolve::GenerationStats& stats) {
      const evolve::Genome& best = evolution.ga().Best().genome;
      run.best_fitness.push_back(stats.best);
      run.success.push_back(Succeeded(experiment, problem, best));
      if (judge != nullptr) {
        run.recognised.push_back(RecognisedAs(*judge, problem, best, experiment.wanted_class));
      }
      return true;
    };
    record(evolution.Stats());
    evolution.Run(record);
    runs.push_back(std::move(run));
  }
  return runs;
}

// ---- The simulated user --------------------------------------------------------------

float HighestToe(const Experiment& experiment, const evolve::Candidate& candidate) {
  float top = -std::numeric_limits<float>::max();
  for (int f = 0; f < candidate.FrameCount(); ++f) {
    top = std::max(top, candidate.Position(f, experiment.toe).y);
  }
  return top;
}

core::Expected<SimulatedUserRun> RunSimulatedUser(const core::Project& project,
                                                  const Experiment& experiment, uint64_t seed,
                                                  const SimulatedUserOptions& options) {
  auto setup = MakeExperimentSetup(project, experiment, seed);
  if (!setup.ok()) return setup.status();
  // The ranking is the only fitness term: the GA never sees the criterion.
  auto ranking = std::make_shared<evolve::RankingTerm>(/*unranked_score=*/0.0);
  evolve::WeightedSum fitness;
  fitness.Add(ranking, 1.0);
  auto problem = evolve::MotionProblem::Make(setup->problem->skeleton(), setup->problem->base(),
                                             std::move(fitness));
  if (!problem.ok()) return problem.status();
  evolve::GeneticAlgorithm ga(setup->ga, setup->limits, evolve::MakeEvaluatorFactory(*problem));
  if (core::Status st = ga.Initialize(setup->initial); !st.ok()) return st;
  evolve::CandidateBaker baker(*problem);
  SimulatedUserRun run;
  for (int generation = 0;; ++generation) {
    // What the user sees: the grid's tiles, the population best first.
    std::vector<evolve::Individual> shown = SortBestFirst(ga.population());
    if (options.grid > 0 && shown.size() > static_cast<size_t>(options.grid)) {
      shown.resize(static_cast<size_t>(options.grid));
    }
    std::vector<std::pair<float, uint64_t>> judged;
    for (const evolve::Individual& ind : shown) {
      judged.emplace_back(HighestToe(experiment, baker.Bake(ind.genome, ind.id)), ind.id);
    }
    std::sort(judged.begin(), judged.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    std::vector<uint64_t> best_first;
    for (const auto& [criterion, id] : judged) best_first.push_back(id);
    ranking->SetRanking(best_first);
    ga.Reevaluate();
    run.favourite_toe.push_back(judged.front().first);
    if (judged.front().first >= options.threshold) {
      run.generations_needed = generation;
      break;
    }
    if (generation >= options.max_generations) break;
    ga.Step();
  }
  return run;
}

}  // namespace kinevo::session
