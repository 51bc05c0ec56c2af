#include "app/cli/evolve_experiments_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/quaternion.hpp>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/cli_args.h"
#include "core/base/atomic_file.h"
#include "core/project/project_io.h"
#include "session/evolution/evolution_session.h"
#include "session/evolution/experiments.h"

namespace kinevo::app {
namespace {

constexpr const char* kSelf = "evolve-experiments";

struct Options {
  std::string project = "assets/demo/demo.kinevo";
  std::string dataset = "tests/data/learn/standard_motions.json";
  std::string out = "docs/EVOLUTION_RESULTS.md";
  int seeds = 20;
  uint64_t classifier_seed = 1;
  double classifier_weight = 1.0;
  double user_rise = 0.25;  // metres above the original kick's highest toe point
  int grid = 12;
  // The kick's constraint on the whole motion (false) or on the kicking
  // leg's section (true); the walk's is always on the whole motion.
  bool kick_on_leg = false;
  std::string showcase;  // a folder: kick.kinevo and walk.kinevo to look at (empty: none)
  int showcase_seed = 1;
  session::ExperimentOptions experiment;
};

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string Count(int k, int n) {
  return std::to_string(k) + " / " + std::to_string(n) + " (" + Fmt("%.0f", 100.0 * k / n) + " %)";
}

// Of the runs, how many have flag[g] set.
int CountAt(const std::vector<session::ExperimentRun>& runs,
            std::vector<bool> session::ExperimentRun::*flag, int g) {
  int k = 0;
  for (const auto& r : runs) {
    const std::vector<bool>& v = r.*flag;
    if (static_cast<size_t>(g) < v.size() && v[static_cast<size_t>(g)]) ++k;
  }
  return k;
}

std::vector<double> MeanBest(const std::vector<session::ExperimentRun>& runs, int generations) {
  std::vector<double> mean(static_cast<size_t>(generations + 1), 0.0);
  for (const auto& r : runs) {
    for (size_t g = 0; g < mean.size() && g < r.best_fitness.size(); ++g) {
      mean[g] += r.best_fitness[g] / static_cast<double>(runs.size());
    }
  }
  return mean;
}

std::string AsciiPlot(const std::vector<double>& mean) {
  const double lo = *std::min_element(mean.begin(), mean.end());
  const double hi = *std::max_element(mean.begin(), mean.end());
  std::string out = "```\n";
  for (size_t g = 0; g < mean.size(); ++g) {
    const int w = hi > lo ? static_cast<int>(std::lround(50.0 * (mean[g] - lo) / (hi - lo))) : 0;
    out += Fmt("%3.0f ", static_cast<double>(g)) + Fmt("%9.4f ", mean[g]) +
           std::string(static_cast<size_t>(w), '#') + "\n";
  }
  return out + "```\n";
}

// The project plus, for each character, the box of `experiment` as a prop
// and the seed's best candidate after all generations, without and with the
// constraint, as clips "<character>_constraint_off" / "_on": what the
// tables count, to look at (kinevo-cli render, the editor). The demo's own
// props are hidden.
core::Status AddShowcase(core::Project& showcase, const core::Project& project,
                         const session::Experiment& experiment,
                         const std::shared_ptr<const learn::MotionClassifier>& classifier,
                         double weight, int seed) {
  for (core::Node& node : showcase.scene.nodes) {
    if (node.kind == core::NodeKind::kProp) node.visible = false;
  }
  const core::Scene& scene = project.scene;
  const int c = scene.FindCharacter(experiment.character);
  const glm::vec3 origin = scene.nodes[static_cast<size_t>(scene.characters[c].node)].position;
  showcase.scene.AddProp(experiment.character + "_box", core::PropKind::kBox,
                         origin + experiment.box.center, experiment.box.size);
  // A side view from the character's outer side (the humanoid stands at
  // x = 0, the walker at x = 1.5), 0.5 m in front of it, 2.6 m away.
  const float side = origin.x > 0.5f ? 1.0f : -1.0f;
  const float half_turn = 0.5f * glm::half_pi<float>() * side;
  showcase.scene.AddCamera(experiment.character + "_side",
                           origin + glm::vec3(2.6f * side, 1.0f, 0.5f),
                           glm::quat(std::cos(half_turn), 0.0f, std::sin(half_turn), 0.0f));
  for (const bool constrained : {false, true}) {
    auto setup = session::MakeExperimentSetup(project, experiment, static_cast<uint64_t>(seed));
    if (!setup.ok()) return setup.status();
    if (constrained) {
      core::Status st =
          session::AddClassConstraint(*setup, classifier, experiment.wanted_class, "", weight);
      if (!st.ok()) return st;
    }
    setup->name_prefix = experiment.character + "_constraint_" + (constrained ? "on" : "off");
    session::EvolutionSession evolution(std::move(setup).value());
    if (core::Status st = evolution.Start(); !st.ok()) return st;
    evolution.Run();
    const std::vector<evolve::Individual> best = {evolution.SortedPopulation().front()};
    auto keep = evolution.KeepCommand(showcase, best);
    if (!keep.ok()) return keep.status();
    if (core::Status st = (*keep)->Apply(showcase); !st.ok()) return st;
  }
  return core::Status::Ok();
}

bool ParseOptions(Args args, Options* o, std::string* error) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (i + 1 >= args.size()) {
      *error = "unexpected argument '" + std::string(a) + "'";
      return false;
    }
    const std::string_view v = args[++i];
    long long n = 0;
    double x = 0;
    auto integer = [&](long long lo, long long hi, int* out) {
      if (!ParseInt(v, lo, hi, &n)) {
        *error = std::string(a) + ": expected an integer in [" + std::to_string(lo) + ", " +
                 std::to_string(hi) + "]";
        return false;
      }
      *out = static_cast<int>(n);
      return true;
    };
    if (a == "--out" || a == "-o") {
      o->out = std::string(v);
    } else if (a == "--kick-constraint-on") {
      if (v != "whole" && v != "leg") {
        *error = "--kick-constraint-on: expected whole or leg";
        return false;
      }
      o->kick_on_leg = v == "leg";
    } else if (a == "--showcase") {
      o->showcase = std::string(v);
    } else if (a == "--showcase-seed") {
      if (!integer(1, 1000, &o->showcase_seed)) return false;
    } else if (a == "--project") {
      o->project = std::string(v);
    } else if (a == "--dataset") {
      o->dataset = std::string(v);
    } else if (a == "--seeds") {
      if (!integer(1, 1000, &o->seeds)) return false;
    } else if (a == "--population") {
      if (!integer(4, 10000, &o->experiment.population)) return false;
    } else if (a == "--generations") {
      if (!integer(5, 10000, &o->experiment.generations)) return false;
    } else if (a == "--threads") {
      if (!integer(1, 256, &o->experiment.threads)) return false;
    } else if (a == "--grid") {
      if (!integer(0, 10000, &o->grid)) return false;
    } else if (a == "--classifier-seed") {
      int s = 0;
      if (!integer(0, 1 << 30, &s)) return false;
      o->classifier_seed = static_cast<uint64_t>(s);
    } else if (a == "--kick-box-rise") {
      if (!ParseDouble(v, &x) || x < 0 || x > 2) {
        *error = "--kick-box-rise: expected metres in [0, 2]";
        return false;
      }
      o->experiment.kick_box_rise = static_cast<float>(x);
    } else if (a == "--classifier-weight" || a == "--user-rise") {
      if (!ParseDouble(v, &x) || x < 0) {
        *error = std::string(a) + ": expected a number >= 0";
        return false;
      }
      (a == "--user-rise" ? o->user_rise : o->classifier_weight) = x;
    } else {
      *error = "unexpected argument '" + std::string(a) + "'";
      return false;
    }
  }
  return true;
}

}  // namespace

int RunEvolveExperimentsCommand(Args args) {
  Options o;
  if (std::string error; !ParseOptions(args, &o, &error)) return Fail(kSelf, error);
  auto project = core::LoadProject(o.project);
  if (!project.ok()) return Fail(kSelf, project.message());
  const auto start = std::chrono::steady_clock::now();
  auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  const std::vector<std::string> characters = {"walker", "humanoid"};
  const int n = o.seeds;
  const int gens = o.experiment.generations;

  // One classifier per character, trained here from the dataset.
  std::map<std::string, std::shared_ptr<const learn::MotionClassifier>> classifiers;
  std::ostringstream trained;
  for (const std::string& character : characters) {
    const auto t0 = std::chrono::steady_clock::now();
    auto c = session::TrainExperimentClassifier(o.dataset, o.project, character, o.classifier_seed);
    if (!c.ok()) return Fail(kSelf, c.message());
    classifiers[character] = std::make_shared<const learn::MotionClassifier>(std::move(c).value());
    std::printf("trained the %s's classifier (%.0f s)\n", character.c_str(), seconds_since(t0));
    std::fflush(stdout);
    trained << "- " << character << ": " << Fmt("%.0f", seconds_since(t0)) << " s to train; ";
    // How it reads the demo's own clips of the character.
    const core::Project& p = *project;
    const core::Skeleton& s = p.scene.characters[p.scene.FindCharacter(character)].skeleton;
    int right = 0, total = 0;
    std::string misses;
    for (const char* label : {"walk", "run", "kick", "punch", "jump"}) {
      const std::string name = character == "walker" ? "walker_" + std::string(label) : label;
      const int k = p.FindClip(name);
      if (k < 0) continue;
      auto baked = core::Bake(p.clips[static_cast<size_t>(k)], s);
      if (!baked.ok()) return Fail(kSelf, baked.message());
      auto r = classifiers[character]->Classify(*baked);
      if (!r.ok()) return Fail(kSelf, r.message());
      ++total;
      if (r->label == label) {
        ++right;
      } else {
        misses += " " + name + " as " + r->label + ";";
      }
    }
    trained << "the demo's " << total << " clips of the " << character << " recognised " << right
            << " / " << total << (misses.empty() ? "" : " (missed:" + misses + ")") << ".\n";
  }

  std::ostringstream setups, table, curves, misses;
  table << "| experiment | character | constraint | success gen 0 | success gen 5 | success gen "
        << gens << " | recognised gen 0 | recognised gen 5 | recognised gen " << gens
        << " | mean best fitness gen 0 / 5 / " << gens << " |\n"
        << "|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, session::Experiment> kicks;
  // The kick, the kick whose arms may come from a punch, the walk.
  std::vector<core::Project> showcases(3, *project);
  for (const int variant : {0, 1, 2}) {
    const bool kick = variant < 2;
    session::ExperimentOptions eo = o.experiment;
    eo.arms_from_punch = variant == 1;
    for (const std::string& character : characters) {
      auto exp = kick ? session::KickExperiment(*project, character, eo)
                      : session::WalkExperiment(*project, character, eo);
      if (!exp.ok()) return Fail(kSelf, exp.message());
      if (variant == 0) kicks[character] = *exp;
      if (!o.showcase.empty()) {
        core::Status st = AddShowcase(showcases[static_cast<size_t>(variant)], *project, *exp,
                                      classifiers[character], o.classifier_weight, o.showcase_seed);
        if (!st.ok()) return Fail(kSelf, st.message());
      }
      const learn::MotionClassifier& judge = *classifiers[character];
      {
        auto setup = session::MakeExperimentSetup(*project, *exp, 1);
        if (!setup.ok()) return Fail(kSelf, setup.message());
        const evolve::Genome original = session::OriginalGenome(*setup);
        const bool base_success = session::Succeeded(*exp, *setup->problem, original);
        const bool base_recognised =
            session::RecognisedAs(judge, *setup->problem, original, exp->wanted_class);
        setups << "- **" << exp->title << ", " << character << "**: box centre ("
               << Fmt("%.2f", exp->box.center.x) << ", " << Fmt("%.2f", exp->box.center.y) << ", "
               << Fmt("%.2f", exp->box.center.z) << ") m, size " << Fmt("%.2f", exp->box.size.x)
               << " x " << Fmt("%.2f", exp->box.size.y) << " x " << Fmt("%.2f", exp->box.size.z)
               << " m; " << setup->limits.size() << " evolved DOFs; the original motion "
               << (base_success ? "already succeeds" : "fails") << " and is "
               << (base_recognised ? "" : "not ") << "recognised as a " << exp->wanted_class
               << ".\n";
      }
      for (const bool constrained : {false, true}) {
        session::ConstraintChoice constraint;
        if (constrained) {
          constraint.classifier = classifiers[character];
          constraint.weight = o.classifier_weight;
          if (kick && o.kick_on_leg) constraint.section = exp->kicking_leg_section;
        }
        auto runs = session::RunExperiment(*project, *exp, n, constraint, &judge);
        if (!runs.ok()) return Fail(kSelf, runs.message());
        using R = session::ExperimentRun;
        const std::vector<double> mean = MeanBest(*runs, gens);
        table << "| " << exp->title << " | " << character << " | "
              << (constrained ? (constraint.section.empty() ? "" : constraint.section + ": ") +
                                    "must be a " + exp->wanted_class + " (x" +
                                    Fmt("%g", o.classifier_weight) + ")"
                              : std::string("off"))
              << " | " << Count(CountAt(*runs, &R::success, 0), n) << " | "
              << Count(CountAt(*runs, &R::success, 5), n) << " | "
              << Count(CountAt(*runs, &R::success, gens), n) << " | "
              << Count(CountAt(*runs, &R::recognised, 0), n) << " | "
              << Count(CountAt(*runs, &R::recognised, 5), n) << " | "
              << Count(CountAt(*runs, &R::recognised, gens), n) << " | " << Fmt("%.3f", mean[0])
              << " / " << Fmt("%.3f", mean[5]) << " / " << Fmt("%.3f", mean.back()) << " |\n";
        std::string missed;
        for (size_t r = 0; r < runs->size(); ++r) {
          const std::vector<bool>& rec = (*runs)[r].recognised;
          if (!rec.empty() && !rec.back()) {
            missed += (missed.empty() ? "" : ", ") + std::to_string(r + 1);
          }
        }
        if (!missed.empty()) {
          misses << "- " << exp->title << ", " << character << ", constraint "
                 << (constrained ? "on" : "off") << ": seeds " << missed << "\n";
        }
        curves << "\n**" << exp->title << ", " << character << ", constraint "
               << (constrained ? "on" : "off")
               << "** — mean over seeds of the best fitness per generation\n\n"
               << AsciiPlot(mean);
        std::printf(
            "%s, %s, constraint %s: success %d/%d after 5, %d/%d after %d; recognised "
            "%d/%d after %d (%.0f s so far)\n",
            exp->title.c_str(), character.c_str(), constrained ? "on" : "off",
            CountAt(*runs, &R::success, 5), n, CountAt(*runs, &R::success, gens), n, gens,
            CountAt(*runs, &R::recognised, gens), n, gens, seconds_since(start));
        std::fflush(stdout);
      }
    }
  }

  if (!o.showcase.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.showcase, ec);
    const char* names[] = {"kick", "kick_punch_arms", "walk"};
    for (size_t v = 0; v < showcases.size(); ++v) {
      const std::string path = o.showcase + "/" + names[v] + ".kinevo";
      if (core::Status st = core::SaveProject(showcases[v], path); !st.ok()) {
        return Fail(kSelf, st.message());
      }
      std::printf("wrote %s\n", path.c_str());
    }
  }

  // The simulated user: ranking-only evolution of the kick's genome.
  std::ostringstream users;
  users << "| character | threshold (toe height) | the user ranks | median | min | max | "
           "failures (not within "
        << gens << ") |\n|---|---|---|---|---|---|---|\n";
  for (const std::string& character : characters) {
    const session::Experiment& exp = kicks[character];
    for (const int grid : {0, o.grid}) {
      session::SimulatedUserOptions user;
      user.grid = grid;
      user.max_generations = gens;
      user.threshold = exp.original_toe_peak + static_cast<float>(o.user_rise);
      std::vector<int> needed;
      int failures = 0;
      for (int seed = 1; seed <= n; ++seed) {
        auto run = session::RunSimulatedUser(*project, exp, static_cast<uint64_t>(seed), user);
        if (!run.ok()) return Fail(kSelf, run.message());
        if (run->generations_needed < 0) {
          ++failures;
        } else {
          needed.push_back(run->generations_needed);
        }
      }
      std::sort(needed.begin(), needed.end());
      auto median = [&]() {
        if (needed.empty()) return std::string("—");
        const size_t m = needed.size();
        return Fmt("%g", m % 2 ? needed[m / 2] : 0.5 * (needed[m / 2 - 1] + needed[m / 2]));
      };
      const std::string shown =
          grid == 0 ? "all " + std::to_string(o.experiment.population)
                    : std::to_string(grid) + " of " + std::to_string(o.experiment.population);
      users << "| " << character << " | " << Fmt("%.2f", user.threshold) << " m (original "
            << Fmt("%.2f", exp.original_toe_peak) << " m + " << Fmt("%.2f", o.user_rise) << ") | "
            << shown << " | " << median() << " | "
            << (needed.empty() ? std::string("—") : std::to_string(needed.front())) << " | "
            << (needed.empty() ? std::string("—") : std::to_string(needed.back())) << " | "
            << failures << " / " << n << " |\n";
      std::printf("simulated user, %s, ranks %s: median %s, failures %d/%d (%.0f s so far)\n",
                  character.c_str(), shown.c_str(), median().c_str(), failures, n,
                  seconds_since(start));
      std::fflush(stdout);
    }
  }

  const double seconds = seconds_since(start);
  std::ostringstream md;
  md << "# Evolution results: the paper's two experiments\n\n"
     << "Generated by `kinevo-cli evolve-experiments --out " << o.out << "` on " << o.project
     << " (" << n << " seeds per experiment, character and constraint, population "
     << o.experiment.population << ", " << gens << " generations, simple GA with elitism 1, "
     << "tournament selection of 2, " << o.experiment.threads << " evaluation threads; "
     << Fmt("%.0f", seconds)
     << " s in total, the classifiers' training included, on a 2-vCPU EPYC shared with other "
        "builds). The experiment definitions are in session/evolution/experiments.h. A "
        "documentation artefact; not part of the test suite.\n\n"
     << "Success: (1) kick — the best candidate's toe or ankle enters the raised box at least "
        "once; (2) walk — the best candidate has zero contact with the floor box (no joint or "
        "bone sample inside it) and its right toe gets past the box's far face. Recognised: the "
        "character's classifier's whole-motion arg-max for the best candidate is the wanted "
        "class (kick, walk), measured with and without the constraint.\n\n"
     << "## Setups\n\n"
     << "Model space, metres, +Y up. (1) Kick: base clip the character's kick; examples the "
        "kick and the jump, the kicking leg's thigh, knee and ankle (and, on the humanoid, "
        "hips.rx and spine.rx) marked interesting in both, so the initial population is their "
        "Cartesian product topped up or sampled to the population size. The box's underside is "
     << Fmt("%.2f", o.experiment.kick_box_rise)
     << " m above the highest point the original kick's toe reaches, centred over it. "
        "Fitness = 1 x box hits (toe tip or ankle entries) + 0.5 x (minus the closest distance "
        "of the toe tip to the box centre) + 1e-5 x jerk penalty. "
        "(1b) Kick, arms from a punch: the same, but the second example is the punch instead "
        "of the jump and both arms' upper-arm and elbow DOFs are marked too, so a candidate may "
        "take a punch's arms while its leg kicks (nothing in the fitness but the classifier "
        "cares what the arms do). "
        "(2) Walk: base clip the walk, made to travel by a hips.tz ramp at the speed of its "
        "stance foot (the demo's walks are in place); examples the walk and the run, both legs' "
        "thigh, knee and ankle marked. The box stands on the floor where the original right "
        "toe is highest in its swing, 3 cm taller than that toe height, so the original walk "
        "clips it. Fitness = 200 x box avoidance (minus the penetration in metre-seconds) + "
        "0.5 x (minus the closest distance of the right toe to a landing point 0.15 m past the "
        "box) + 1e-5 x jerk penalty.\n\n"
     << "The classifier constraint (\"must be a kick\" for the kick, \"must be a walk\" for "
        "the walk) adds "
     << Fmt("%g", o.classifier_weight) << " x p(wanted class) of "
     << (o.kick_on_leg ? "the kicking leg's section (kick) or the whole motion (walk)"
                       : "the whole motion")
     << " to that fitness. One classifier per "
        "character, trained inside the command from "
     << o.dataset << " with seed " << o.classifier_seed
     << " as `kinevo-cli train DATASET -o MODEL --seed " << o.classifier_seed
     << "` trains (for the walker the dataset's clips and captures are retargeted onto the "
        "walker and the walker's bundled sections are used):\n\n"
     << trained.str() << "\n"
     << setups.str() << "\n## Success and recognition\n\n"
     << table.str() << "\nSeeds whose best candidate after " << gens
     << " generations is not recognised as its class:\n\n"
     << (misses.str().empty() ? std::string("- none\n") : misses.str())
     << "\n## A simulated user: ranking-only evolution\n\n"
        "A script plays the user: each generation it ranks the candidates it sees by the "
        "highest point their kicking toe reaches (a criterion the GA is never given: the "
        "user's ranking, evolve::RankingTerm, is the only fitness term; unranked candidates "
        "score 0), calls SetRanking and GeneticAlgorithm::Reevaluate, then the GA breeds the "
        "next generation. The kick experiment's genome and initial population, no box. "
        "\"Ranks all\": the whole population is ranked; \"ranks 12 of 30\": only the first 12 "
        "of the population best first (the editor's grid) are seen and ranked. Generations "
        "needed: the first generation whose favourite reaches the threshold (0 = the initial "
        "population already holds one).\n\n"
     << users.str() << "\n## Fitness curves\n"
     << curves.str();
  if (core::Status st = core::WriteFileAtomic(o.out, md.str(), /*keep_backup=*/false); !st.ok()) {
    return Fail(kSelf, st.message());
  }
  std::printf("wrote %s (%.0f s)\n", o.out.c_str(), seconds);
  return 0;
}

}  // namespace kinevo::app
