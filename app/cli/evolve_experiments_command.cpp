#include "app/cli/evolve_experiments_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/project/project_io.h"
#include "evolve/fitness/terms.h"
#include "evolve/genome/genome_clip.h"
#include "session/evolution/evolution_session.h"

namespace kinevo::app {
namespace {

using nlohmann::json;

struct Options {
  std::string project = "assets/demo/demo.kinevo";
  std::string out = "docs/EVOLUTION_RESULTS.md";
  int seeds = 20;
  int population = 30;
  int generations = 30;
};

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

// One experiment on one character: its config (seed filled per run) and how
// to tell success from the best individual's motion.
struct Experiment {
  std::string title;
  std::string character;
  json config;
  evolve::Box box;
  std::vector<evolve::EffectorPoint> foot;  // kick: the kicking foot
  int progress_joint = -1;                  // walk: must get past the box
  float forward = 1.0f;                     // +1 or -1 along z
  bool kick = true;
  double baseline = 0.0;  // the base motion's fitness measure (hits or contact)
};

struct RunRecord {
  std::vector<double> best;  // per generation
  bool success0 = false, success5 = false, success30 = false;
};

bool Succeeded(const Experiment& e, const evolve::MotionProblem& problem,
               const evolve::Genome& genome) {
  evolve::CandidateBaker baker(std::shared_ptr<const evolve::MotionProblem>(
      std::shared_ptr<const evolve::MotionProblem>{}, &problem));
  const evolve::Candidate& c = baker.Bake(genome, 0);
  if (e.kick) return evolve::BoxHitsTerm(e.foot, e.box).Evaluate(c) >= 1.0;
  if (evolve::BoxAvoidanceTerm(e.box).Evaluate(c) < 0.0) return false;
  float reach = -1e9f;
  for (int f = 0; f < c.FrameCount(); ++f) {
    reach = std::max(reach, e.forward * c.Position(f, e.progress_joint).z);
  }
  return reach > e.forward * e.box.center.z + e.box.size.z * 0.5f;
}

std::vector<std::string> Names(const core::Skeleton& s, std::initializer_list<const char*> names) {
  std::vector<std::string> out;
  for (const char* n : names) {
    if (s.FindDof(n) >= 0) out.emplace_back(n);
  }
  return out;
}

core::Expected<Experiment> KickExperiment(const core::Project& p, const std::string& character,
                                          const Options& o) {
  const bool walker = character == "walker";
  const std::string kick = walker ? "walker_kick" : "kick";
  const std::string other = walker ? "walker_jump" : "jump";
  const core::Skeleton& s = p.scene.characters[p.scene.FindCharacter(character)].skeleton;
  const core::Clip& clip = p.clips[p.FindClip(kick)];
  auto fk = RunFk(clip, s);
  if (!fk.ok()) return core::Status::Error(fk.message());
  // The kicking foot is the toe that rises highest.
  int toe = -1, frame = 0;
  float top = -1e9f;
  for (const char* name : {"l_toe_tip", "r_toe_tip"}) {
    const int j = s.FindJoint(name);
    for (int f = 0; f < fk->frames; ++f) {
      if (fk->Pos(f, j).y > top) top = fk->Pos(f, j).y, toe = j, frame = f;
    }
  }
  const std::string side = s.Joints()[toe].name.substr(0, 2);  // "l_" or "r_"
  Experiment e;
  e.title = "kick a raised box";
  e.character = character;
  e.kick = true;
  const glm::vec3 peak = fk->Pos(frame, toe);
  // The box's underside 0.20 m above the original kick's highest toe point.
  e.box.size = glm::vec3(0.25f, 0.2f, 0.25f);
  e.box.center = peak + glm::vec3(0.0f, 0.20f + 0.5f * e.box.size.y, 0.0f);
  const int ankle = s.FindJoint(side + "ankle");
  e.foot = {{toe, {}}, {ankle, {}}};
  const std::vector<std::string> dofs =
      Names(s, {(side + "thigh.rx").c_str(), (side + "thigh.rz").c_str(),
                (side + "knee.rx").c_str(), (side + "ankle.rx").c_str(), "hips.rx", "spine.rx"});
  json box = {{"center", Vec(e.box.center)}, {"size", Vec(e.box.size)}};
  e.config = {{"character", character},
              {"base_clip", kick},
              {"examples",
               json::array({{{"clip", kick}, {"dofs", dofs}}, {{"clip", other}, {"dofs", dofs}}})},
              {"population", o.population},
              {"generations", o.generations},
              {"selection", {{"method", "tournament"}, {"tournament_size", 2}}},
              {"mutation", {{"point_probability", 0.3}, {"value_sigma", 0.08}}},
              {"elitism", 1},
              {"threads", 2},
              {"fitness", json::array({{{"term", "box_hits"},
                                        {"weight", 1.0},
                                        {"joints", json::array({side + "toe_tip", side + "ankle"})},
                                        {"box", box}},
                                       {{"term", "target_distance"},
                                        {"weight", 0.5},
                                        {"joint", side + "toe_tip"},
                                        {"target", Vec(e.box.center)},
                                        {"aggregate", "min"}},
                                       {{"term", "jerk"}, {"weight", 1e-5}}})}};
  e.baseline = 0.0;
  return e;
}

core::Expected<Experiment> WalkExperiment(const core::Project& p, const std::string& character,
                                          const Options& o) {
  const bool walker = character == "walker";
  const std::string walk = walker ? "walker_walk" : "walk";
  const std::string run = walker ? "walker_run" : "run";
  const core::Skeleton& s = p.scene.characters[p.scene.FindCharacter(character)].skeleton;
  core::Clip clip = p.clips[p.FindClip(walk)];
  auto fk = RunFk(clip, s);
  if (!fk.ok()) return core::Status::Error(fk.message());
  const int toe = s.FindJoint("r_toe_tip"), heel = s.FindJoint("r_heel");
  const float forward = fk->Pos(0, toe).z >= fk->Pos(0, heel).z ? 1.0f : -1.0f;
  float zmin = 1e9f, zmax = -1e9f;
  for (int f = 0; f < fk->frames; ++f) {
    zmin = std::min(zmin, fk->Pos(f, toe).z);
    zmax = std::max(zmax, fk->Pos(f, toe).z);
  }
  // The demo's walks are in place: a ramp on hips.tz makes the character
  // travel, at about the speed its stance foot slides back (a stance of
  // ~55 % of the cycle covers the stride).
  const float rate = forward * (zmax - zmin) / (0.55f * clip.duration);
  json config = {{"character", character},
                 {"base_clip", walk},
                 {"root_motion", json::array({{{"dof", "hips.tz"}, {"rate", rate}}})}};
  Experiment e;
  e.title = "walk past a box on the floor";
  e.character = character;
  e.kick = false;
  e.forward = forward;
  e.progress_joint = toe;
  // Where the travelling right toe is highest in its swing: a low box there
  // that the original swing clips.
  {
    core::Clip moving = clip;
    session::ApplyRootMotion(s, {s.FindDof("hips.tz"), rate}, moving);
    auto mfk = RunFk(moving, s);
    if (!mfk.ok()) return core::Status::Error(mfk.message());
    int frame = 0;
    float top = -1e9f;
    for (int f = 0; f < mfk->frames; ++f) {
      if (mfk->Pos(f, toe).y > top) top = mfk->Pos(f, toe).y, frame = f;
    }
    const glm::vec3 t = mfk->Pos(frame, toe);
    const float h = top + 0.03f;
    e.box.size = glm::vec3(0.12f, h, 0.06f);
    e.box.center = glm::vec3(t.x, 0.5f * h, t.z);
  }
  const std::vector<std::string> dofs =
      Names(s, {"l_thigh.rx", "l_knee.rx", "l_ankle.rx", "r_thigh.rx", "r_knee.rx", "r_ankle.rx"});
  json box = {{"center", Vec(e.box.center)}, {"size", Vec(e.box.size)}};
  config["examples"] =
      json::array({{{"clip", walk}, {"dofs", dofs}}, {{"clip", run}, {"dofs", dofs}}});
  config["population"] = o.population;
  config["generations"] = o.generations;
  config["selection"] = {{"method", "tournament"}, {"tournament_size", 2}};
  config["mutation"] = {{"point_probability", 0.3}, {"value_sigma", 0.05}};
  config["elitism"] = 1;
  config["threads"] = 2;
  // Contact is in metre-seconds (small numbers): weighted up. The final toe
  // position target keeps the stride (the foot must still land past the box).
  glm::vec3 land = e.box.center + glm::vec3(0.0f, -e.box.center.y, forward * 0.15f);
  config["fitness"] = json::array({{{"term", "box_avoidance"}, {"weight", 200.0}, {"box", box}},
                                   {{"term", "target_distance"},
                                    {"weight", 0.5},
                                    {"joint", "r_toe_tip"},
                                    {"target", Vec(land)},
                                    {"aggregate", "min"}},
                                   {{"term", "jerk"}, {"weight", 1e-5}}});
  e.config = std::move(config);
  return e;
}

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

int RunEvolveExperimentsCommand(std::span<const std::string_view> args) {
  Options o;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    auto next = [&]() { return i + 1 < args.size() ? std::string(args[++i]) : std::string(); };
    if (a == "--out" || a == "-o") {
      o.out = next();
    } else if (a == "--project") {
      o.project = next();
    } else if (a == "--seeds") {
      o.seeds = std::max(1, std::atoi(next().c_str()));
    } else if (a == "--population") {
      o.population = std::max(4, std::atoi(next().c_str()));
    } else if (a == "--generations") {
      o.generations = std::max(5, std::atoi(next().c_str()));
    } else {
      std::fprintf(stderr, "kinevo-cli evolve-experiments: unexpected argument '%.*s'\n",
                   static_cast<int>(a.size()), a.data());
      return 1;
    }
  }
  auto project = core::LoadProject(o.project);
  if (!project.ok()) {
    std::fprintf(stderr, "kinevo-cli evolve-experiments: %s\n", project.message().c_str());
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  std::ostringstream table, curves, setups;
  table << "| experiment | character | initial population | success after 5 generations | "
           "success after "
        << o.generations << " | mean best fitness gen 0 / 5 / " << o.generations << " |\n"
        << "|---|---|---|---|---|---|\n";
  for (const bool kick : {true, false}) {
    for (const std::string character : {"walker", "humanoid"}) {
      auto exp = kick ? KickExperiment(project.value(), character, o)
                      : WalkExperiment(project.value(), character, o);
      if (!exp.ok()) {
        std::fprintf(stderr, "kinevo-cli evolve-experiments: %s\n", exp.message().c_str());
        return 1;
      }
      std::vector<RunRecord> runs;
      int base_success = -1;
      for (int seed = 1; seed <= o.seeds; ++seed) {
        json config = exp->config;
        config["seed"] = seed;
        auto setup = session::MakeEvolveSetup(project.value(), config, "<" + exp->title + ">");
        if (!setup.ok()) {
          std::fprintf(stderr, "kinevo-cli evolve-experiments: %s\n", setup.message().c_str());
          return 1;
        }
        if (base_success < 0) {
          // The base clip's own curves, as genes.
          std::vector<int> dofs;
          for (const evolve::Gene& g : setup->initial.front().genes) dofs.push_back(g.dof);
          const evolve::Genome base_genome =
              evolve::GenomeFromClip(setup->problem->base(), setup->problem->skeleton(), dofs,
                                     setup->limits[0].max_points);
          base_success = Succeeded(*exp, *setup->problem, base_genome) ? 1 : 0;
          setups << "- **" << exp->title << ", " << character << "**: box centre ("
                 << Fmt("%.2f", exp->box.center.x) << ", " << Fmt("%.2f", exp->box.center.y) << ", "
                 << Fmt("%.2f", exp->box.center.z) << ") m, size " << Fmt("%.2f", exp->box.size.x)
                 << " x " << Fmt("%.2f", exp->box.size.y) << " x " << Fmt("%.2f", exp->box.size.z)
                 << " m; " << setup->limits.size() << " evolved DOFs; the original motion "
                 << (base_success ? "already succeeds" : "fails") << ".\n";
        }
        RunRecord rec;
        session::EvolutionSession evolution(std::move(setup).value());
        const evolve::MotionProblem& problem = *evolution.setup().problem;
        auto record = [&](const evolve::GenerationStats& st) {
          const evolve::Genome& best = evolution.ga().Best().genome;
          rec.best.push_back(st.best);
          if (st.generation == 0) rec.success0 = Succeeded(*exp, problem, best);
          if (st.generation == 5) rec.success5 = Succeeded(*exp, problem, best);
          if (st.generation == o.generations) rec.success30 = Succeeded(*exp, problem, best);
          return true;
        };
        if (core::Status st = evolution.Start(); !st.ok()) {
          std::fprintf(stderr, "kinevo-cli evolve-experiments: %s\n", st.message().c_str());
          return 1;
        }
        record(evolution.Stats());
        evolution.Run(record);
        runs.push_back(std::move(rec));
      }
      int s0 = 0, s5 = 0, s30 = 0;
      std::vector<double> mean(static_cast<size_t>(o.generations + 1), 0.0);
      for (const RunRecord& r : runs) {
        s0 += r.success0;
        s5 += r.success5;
        s30 += r.success30;
        for (size_t g = 0; g < mean.size() && g < r.best.size(); ++g) {
          mean[g] += r.best[g] / static_cast<double>(runs.size());
        }
      }
      const int n = static_cast<int>(runs.size());
      table << "| " << exp->title << " | " << character << " | " << s0 << " / " << n << " | " << s5
            << " / " << n << " (" << Fmt("%.0f", 100.0 * s5 / n) << " %) | " << s30 << " / " << n
            << " (" << Fmt("%.0f", 100.0 * s30 / n) << " %) | " << Fmt("%.3f", mean[0]) << " / "
            << Fmt("%.3f", mean[5]) << " / " << Fmt("%.3f", mean.back()) << " |\n";
      // An ASCII plot of the mean best fitness per generation.
      const double lo = *std::min_element(mean.begin(), mean.end());
      const double hi = *std::max_element(mean.begin(), mean.end());
      curves << "\n**" << exp->title << ", " << character
             << "** — mean over seeds of the best fitness per generation\n\n```\n";
      for (size_t g = 0; g < mean.size(); ++g) {
        const int w =
            hi > lo ? static_cast<int>(std::lround(50.0 * (mean[g] - lo) / (hi - lo))) : 0;
        curves << Fmt("%3.0f ", static_cast<double>(g)) << Fmt("%9.4f ", mean[g])
               << std::string(static_cast<size_t>(w), '#') << "\n";
      }
      curves << "```\n";
      std::printf("%s, %s: success %d/%d after 5, %d/%d after %d generations\n", exp->title.c_str(),
                  character.c_str(), s5, n, s30, n, o.generations);
      std::fflush(stdout);
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream md;
  md << "# Evolution results: the paper's two experiments\n\n"
     << "Generated by `kinevo-cli evolve-experiments --out " << o.out << "` on " << o.project
     << " (" << o.seeds << " seeds per experiment and character, population " << o.population
     << ", " << o.generations << " generations, simple GA with elitism 1, "
     << "tournament selection of 2; " << Fmt("%.0f", seconds)
     << " s in total on a loaded 2-core machine). A documentation artefact; not part of the "
        "test suite.\n\n"
     << "Success: (1) kick — the best candidate's toe or ankle enters the raised box at least "
        "once; (2) walk — the best candidate has zero contact with the floor box (no joint or "
        "bone sample inside it) and its right toe gets past the box's far face.\n\n"
     << "## Setups\n\n"
     << "Model space, metres, +Y up. (1) Kick: base clip the character's kick; examples the "
        "kick and the jump, the kicking leg's thigh, knee and ankle (and, on the humanoid, "
        "hips.rx and spine.rx) marked interesting in both, so the initial population is their "
        "Cartesian product topped up or sampled to the population size. The box's underside is "
        "0.20 m above the highest point the original kick's toe reaches, centred over it. "
        "Fitness = 1 x box hits (toe tip or ankle entries) + 0.5 x (minus the closest distance "
        "of the toe tip to the box centre) + 1e-5 x jerk penalty. "
        "(2) Walk: base clip the walk, made to travel by a hips.tz ramp at the speed of its "
        "stance foot (the demo's walks are in place); examples the walk and the run, both legs' "
        "thigh, knee and ankle marked. The box stands on the floor where the original right "
        "toe is highest in its swing, 3 cm taller than that toe height, so the original walk "
        "clips it. Fitness = 200 x box avoidance (minus the penetration in metre-seconds) + "
        "0.5 x (minus the closest distance of the right toe to a landing point 0.15 m past the "
        "box) + 1e-5 x jerk penalty. The classifier constraint of the paper (\"must be a "
        "kick\" / \"must be a walk\") is not used in these runs (the demo ships no trained model; "
        "kinevo-cli evolve accepts one as a classifier term).\n\n"
     << setups.str() << "\n## Success rates\n\n"
     << table.str() << "\n## Fitness curves\n"
     << curves.str();
  auto st = core::WriteFileAtomic(o.out, md.str(), /*keep_backup=*/false);
  if (!st.ok()) {
    std::fprintf(stderr, "kinevo-cli evolve-experiments: %s\n", st.message().c_str());
    return 1;
  }
  std::printf("wrote %s (%.0f s)\n", o.out.c_str(), seconds);
  return 0;
}

}  // namespace kinevo::app
