#include "ui/evolve/evolve_workspace.h"

// Section index: the setup (config both ways, validation, the Cartesian
// size and the first population's preview, marking curves); the workspace's
// snapshot of a generation (what the grid draws); jobs and Poll; ranking,
// history and keep.

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string_view>

#include "core/base/json_reader.h"
#include "core/base/status_try.h"
#include "core/command/command.h"
#include "evolve/genome/genome_clip.h"
#include "evolve/population/examples.h"
#include "evolve/population/initial.h"
#include "ui/editor_state.h"

namespace kinevo::ui {
namespace {

using core::Expected;
using core::JsonCursor;
using core::Status;
using nlohmann::json;

constexpr const char* kExtension = "evolution";
constexpr const char* kSetupSource = "evolve setup";

json Vec3(const glm::vec3& v) {
  return json::array({v.x, v.y, v.z});
}

Status ReadVec3(const JsonCursor& obj, std::string_view key, glm::vec3* out) {
  if (!obj.Has(key)) return Status::Ok();
  const JsonCursor v = *obj.Member(key);
  if (!v.value().is_array() || v.size() != 3) return v.Error("expected an array of 3 numbers");
  for (size_t i = 0; i < 3; ++i) {
    auto x = v.Element(i).Number();
    if (!x.ok()) return x.status();
    (*out)[static_cast<glm::length_t>(i)] = static_cast<float>(*x);
  }
  return Status::Ok();
}

Status ReadNames(const JsonCursor& obj, std::string_view key, std::vector<std::string>* out) {
  if (!obj.Has(key)) return Status::Ok();
  const JsonCursor v = *obj.Member(key);
  KINEVO_TRY(v.ExpectArray());
  out->clear();
  for (size_t i = 0; i < v.size(); ++i) {
    auto s = v.Element(i).String();
    if (!s.ok()) return s.status();
    out->push_back(*s);
  }
  return Status::Ok();
}

const core::Character* FindCharacter(const core::Project& project, const std::string& name) {
  const int c = project.scene.FindCharacter(name);
  return c < 0 ? nullptr : &project.scene.characters[static_cast<size_t>(c)];
}

// The evolved DOF names: evolved_dofs, or the examples' in order of first mention.
std::vector<std::string> EvolvedDofNames(const EvolveWorkspaceSetup& setup) {
  if (!setup.evolved_dofs.empty()) return setup.evolved_dofs;
  std::vector<std::string> out;
  for (const auto& e : setup.examples) {
    for (const std::string& d : e.dofs) {
      if (std::find(out.begin(), out.end(), d) == out.end()) out.push_back(d);
    }
  }
  return out;
}

}  // namespace

// ---- the setup ---------------------------------------------------------------------

json EvolveWorkspaceSetup::ToConfig() const {
  json c = json::object();
  c["character"] = character;
  c["base_clip"] = base_clip;
  json ex = json::array();
  for (const Example& e : examples) ex.push_back(json{{"clip", e.clip}, {"dofs", e.dofs}});
  c["examples"] = std::move(ex);
  if (!evolved_dofs.empty()) c["evolved_dofs"] = evolved_dofs;
  if (!root_motion.empty()) {
    json rm = json::array();
    for (const RootMotion& r : root_motion) rm.push_back(json{{"dof", r.dof}, {"rate", r.rate}});
    c["root_motion"] = std::move(rm);
  }
  c["max_points"] = max_points;
  c["population"] = population;
  c["generations"] = run_generations;
  c["variant"] = variant;
  c["selection"] = json{{"method", selection},
                        {"tournament_size", tournament_size},
                        {"rank_pressure", rank_pressure}};
  c["crossover_probability"] = crossover_probability;
  c["curve_crossover_probability"] =
      crossover == "within_curve" ? curve_crossover_probability : 0.0;
  c["mutation"] = json{{"point_probability", mutation_probability},
                       {"value_sigma", mutation_sigma},
                       {"time_sigma", time_sigma},
                       {"pin_endpoints", pin_endpoints}};
  c["elitism"] = elitism;
  c["replacement_fraction"] = replacement_fraction;
  c["seed"] = seed;
  c["threads"] = threads;
  c["name_prefix"] = name_prefix;
  json fitness = json::array();
  for (const EvolveTermSetup& t : terms) {
    json j = json{{"term", t.term}, {"weight", t.weight}};
    const bool effector =
        t.term == "max_height" || t.term == "target_distance" || t.term == "kick_duration";
    if (effector) {
      j["joint"] = t.joint;
      j["offset"] = Vec3(t.offset);
    }
    if (t.term == "target_distance") {
      if (t.prop.empty()) {
        j["target"] = Vec3(t.target);
      } else {
        j["prop"] = t.prop;
      }
      j["aggregate"] = t.aggregate;
    } else if (t.term == "box_hits" || t.term == "box_avoidance") {
      if (t.prop.empty()) {
        j["box"] = json{{"center", Vec3(t.box_center)}, {"size", Vec3(t.box_size)}};
      } else {
        j["prop"] = t.prop;
      }
      if (t.term == "box_hits") {
        j["joints"] = t.joints.empty() ? json::array({t.joint}) : json(t.joints);
      } else {
        j["bone_samples"] = t.bone_samples;
      }
    } else if (t.term == "kick_duration") {
      j["height"] = t.height;
    } else if (t.term == "joint_limits" || t.term == "jerk") {
      j["dofs"] = t.dofs;
    } else if (t.term == "classifier") {
      j["model"] = t.model;
      j["label"] = t.label;
      j["mode"] = t.must_not_be ? "must_not_be" : "must_be";
      if (!t.section.empty()) j["section"] = t.section;
    }
    fitness.push_back(std::move(j));
  }
  if (ranking_weight != 0.0)
    fitness.push_back(json{{"term", "ranking"}, {"weight", ranking_weight}});
  c["fitness"] = std::move(fitness);
  return c;
}

Expected<EvolveWorkspaceSetup> EvolveWorkspaceSetup::FromConfig(const json& config,
                                                                const std::string& source) {
  const JsonCursor c(config, source);
  KINEVO_TRY(c.ExpectObject());
  EvolveWorkspaceSetup s;
  s.ranking_weight = 0.0;  // only a ranking term in the config turns it on
  // A member the config leaves out means what it means to the CLI's reader
  // (EvolveSettings' defaults), not the panel's defaults.
  s.population = session::EvolveSettings{}.population;
  s.run_generations = session::EvolveSettings{}.generations;
  s.max_points = session::EvolveSettings{}.max_points;
  KINEVO_TRY(c.OptionalString("character", &s.character));
  KINEVO_TRY(c.OptionalString("base_clip", &s.base_clip));
  if (c.Has("examples")) {
    const JsonCursor ex = *c.Member("examples");
    KINEVO_TRY(ex.ExpectArray());
    for (size_t i = 0; i < ex.size(); ++i) {
      const JsonCursor e = ex.Element(i);
      Example example;
      auto clip = e.StringAt("clip");
      if (!clip.ok()) return clip.status();
      example.clip = *clip;
      KINEVO_TRY(ReadNames(e, "dofs", &example.dofs));
      s.examples.push_back(std::move(example));
    }
  }
  KINEVO_TRY(ReadNames(c, "evolved_dofs", &s.evolved_dofs));
  if (c.Has("root_motion")) {
    const JsonCursor rm = *c.Member("root_motion");
    KINEVO_TRY(rm.ExpectArray());
    for (size_t i = 0; i < rm.size(); ++i) {
      RootMotion r;
      auto dof = rm.Element(i).StringAt("dof");
      if (!dof.ok()) return dof.status();
      r.dof = *dof;
      KINEVO_TRY(rm.Element(i).OptionalNumber("rate", -1e9, 1e9, &r.rate));
      s.root_motion.push_back(r);
    }
  }
  KINEVO_TRY(c.OptionalInteger("max_points", 2, 1000, &s.max_points));
  KINEVO_TRY(c.OptionalInteger("population", 2, 1000000, &s.population));
  KINEVO_TRY(c.OptionalInteger("generations", 0, 1000000, &s.run_generations));
  KINEVO_TRY(c.OptionalString("variant", &s.variant));
  if (c.Has("selection")) {
    const JsonCursor sel = *c.Member("selection");
    KINEVO_TRY(sel.OptionalString("method", &s.selection));
    KINEVO_TRY(sel.OptionalInteger("tournament_size", 1, 1000, &s.tournament_size));
    KINEVO_TRY(sel.OptionalNumber("rank_pressure", 1, 2, &s.rank_pressure));
  }
  KINEVO_TRY(c.OptionalNumber("crossover_probability", 0, 1, &s.crossover_probability));
  double curve = 0.0;
  KINEVO_TRY(c.OptionalNumber("curve_crossover_probability", 0, 1, &curve));
  s.crossover = curve > 0.0 ? "within_curve" : "single_point";
  if (curve > 0.0) s.curve_crossover_probability = curve;
  if (c.Has("mutation")) {
    const JsonCursor m = *c.Member("mutation");
    KINEVO_TRY(m.OptionalNumber("point_probability", 0, 1, &s.mutation_probability));
    KINEVO_TRY(m.OptionalNumber("value_sigma", 0, 10, &s.mutation_sigma));
    KINEVO_TRY(m.OptionalNumber("time_sigma", 0, 1, &s.time_sigma));
    KINEVO_TRY(m.OptionalBool("pin_endpoints", &s.pin_endpoints));
  }
  KINEVO_TRY(c.OptionalInteger("elitism", 0, 1000000, &s.elitism));
  KINEVO_TRY(c.OptionalNumber("replacement_fraction", 0, 1, &s.replacement_fraction));
  double seed = 1;
  KINEVO_TRY(c.OptionalNumber("seed", 0, 9007199254740992.0, &seed));
  s.seed = static_cast<uint64_t>(seed);
  KINEVO_TRY(c.OptionalInteger("threads", 0, 1024, &s.threads));
  KINEVO_TRY(c.OptionalString("name_prefix", &s.name_prefix));
  if (c.Has("fitness")) {
    const JsonCursor f = *c.Member("fitness");
    KINEVO_TRY(f.ExpectArray());
    for (size_t i = 0; i < f.size(); ++i) {
      const JsonCursor t = f.Element(i);
      EvolveTermSetup term;
      auto kind = t.StringAt("term");
      if (!kind.ok()) return kind.status();
      term.term = *kind;
      KINEVO_TRY(t.OptionalNumber("weight", -1e300, 1e300, &term.weight));
      if (term.term == "ranking") {
        s.ranking_weight = term.weight;
        continue;
      }
      KINEVO_TRY(t.OptionalString("joint", &term.joint));
      KINEVO_TRY(ReadVec3(t, "offset", &term.offset));
      KINEVO_TRY(t.OptionalString("prop", &term.prop));
      KINEVO_TRY(ReadVec3(t, "target", &term.target));
      if (t.Has("box")) {
        const JsonCursor b = *t.Member("box");
        KINEVO_TRY(ReadVec3(b, "center", &term.box_center));
        KINEVO_TRY(ReadVec3(b, "size", &term.box_size));
      }
      KINEVO_TRY(t.OptionalString("aggregate", &term.aggregate));
      KINEVO_TRY(t.OptionalNumber("height", -1e9, 1e9, &term.height));
      KINEVO_TRY(t.OptionalInteger("bone_samples", 0, 100, &term.bone_samples));
      KINEVO_TRY(ReadNames(t, "dofs", &term.dofs));
      if (t.Has("joints")) {
        // Joints given as {"joint", "offset"} keep only the name here.
        const JsonCursor js = *t.Member("joints");
        KINEVO_TRY(js.ExpectArray());
        for (size_t k = 0; k < js.size(); ++k) {
          const JsonCursor j = js.Element(k);
          if (j.value().is_string()) {
            term.joints.push_back(j.value().get<std::string>());
          } else {
            auto name = j.StringAt("joint");
            if (!name.ok()) return name.status();
            term.joints.push_back(*name);
          }
        }
        if (term.term == "box_hits" && term.joints.size() == 1 && term.joint.empty()) {
          term.joint = term.joints.front();
          term.joints.clear();
        }
      }
      KINEVO_TRY(t.OptionalString("model", &term.model));
      KINEVO_TRY(t.OptionalString("label", &term.label));
      std::string mode = "must_be";
      KINEVO_TRY(t.OptionalString("mode", &mode));
      term.must_not_be = mode == "must_not_be";
      KINEVO_TRY(t.OptionalString("section", &term.section));
      s.terms.push_back(std::move(term));
    }
  }
  return s;
}

std::vector<std::string> ValidateEvolveSetup(const core::Project& project,
                                             const EvolveWorkspaceSetup& setup) {
  std::vector<std::string> problems;
  const core::Character* ch = FindCharacter(project, setup.character);
  if (ch == nullptr) {
    problems.push_back(setup.character.empty()
                           ? "character: none chosen"
                           : "character: no character \"" + setup.character + "\" in the scene");
    return problems;
  }
  const core::Skeleton& sk = ch->skeleton;
  auto clip_problem = [&](const std::string& field, const std::string& name) {
    if (name.empty()) {
      problems.push_back(field + ": none chosen");
      return;
    }
    const int i = project.FindClip(name);
    if (i < 0) {
      problems.push_back(field + ": no clip \"" + name + "\" in the project");
    } else if (project.clips[static_cast<size_t>(i)].character != setup.character) {
      problems.push_back(field + ": clip \"" + name + "\" animates \"" +
                         project.clips[static_cast<size_t>(i)].character + "\", not \"" +
                         setup.character + "\"");
    }
  };
  auto dof_problem = [&](const std::string& field, const std::string& dof) {
    if (sk.FindDof(dof) < 0) {
      problems.push_back(field + ": no DOF \"" + dof + "\" in " + setup.character);
    }
  };
  auto joint_problem = [&](const std::string& field, const std::string& joint) {
    if (joint.empty()) {
      problems.push_back(field + ": no joint chosen");
    } else if (sk.FindJoint(joint) < 0) {
      problems.push_back(field + ": no joint \"" + joint + "\" in " + setup.character);
    }
  };
  clip_problem("base clip", setup.base_clip);
  if (setup.examples.empty()) problems.push_back("examples: add at least one example clip");
  for (size_t i = 0; i < setup.examples.size(); ++i) {
    const std::string f = "examples/" + std::to_string(i);
    clip_problem(f + " (clip)", setup.examples[i].clip);
    for (const std::string& d : setup.examples[i].dofs) dof_problem(f + "/dofs", d);
  }
  for (const std::string& d : setup.evolved_dofs) dof_problem("evolved DOFs", d);
  if (EvolvedDofNames(setup).empty()) {
    problems.push_back("examples: no curve is marked interesting");
  }
  for (const auto& rm : setup.root_motion) dof_problem("root motion", rm.dof);
  if (setup.population < 2) problems.push_back("population: must be >= 2");
  if (setup.max_points < 2) problems.push_back("max points: must be >= 2");
  if (setup.elitism < 0 || setup.elitism >= setup.population) {
    problems.push_back("elitism: must be >= 0 and smaller than the population (" +
                       std::to_string(setup.population) + ")");
  }
  if (!(setup.mutation_sigma >= 0 && setup.mutation_sigma <= 10)) {
    problems.push_back("mutation sigma: must be in [0, 10]");
  }
  if (!(setup.mutation_probability >= 0 && setup.mutation_probability <= 1)) {
    problems.push_back("mutation probability: must be in [0, 1]");
  }
  if (!(setup.crossover_probability >= 0 && setup.crossover_probability <= 1)) {
    problems.push_back("crossover probability: must be in [0, 1]");
  }
  if (setup.crossover != "single_point" && setup.crossover != "within_curve") {
    problems.push_back("crossover: expected \"single_point\" or \"within_curve\"");
  }
  if (setup.run_generations < 1) problems.push_back("run generations: must be >= 1");
  if (setup.terms.empty() && setup.ranking_weight == 0.0) {
    problems.push_back("fitness: add a term or give the ranking a weight");
  }
  for (size_t i = 0; i < setup.terms.size(); ++i) {
    const EvolveTermSetup& t = setup.terms[i];
    const std::string f = "terms/" + std::to_string(i) + " (" + t.term + ")";
    if (t.term == "max_height" || t.term == "target_distance" || t.term == "kick_duration") {
      joint_problem(f + " joint", t.joint);
    }
    if (t.term == "box_hits") {
      if (t.joints.empty()) joint_problem(f + " joint", t.joint);
      for (const std::string& j : t.joints) joint_problem(f + " joints", j);
    }
    if ((t.term == "box_hits" || t.term == "box_avoidance" || t.term == "target_distance") &&
        !t.prop.empty()) {
      auto box = session::PropInModelSpace(project, setup.character, t.prop);
      if (!box.ok()) problems.push_back(f + " prop: " + box.message());
    }
    for (const std::string& d : t.dofs) dof_problem(f + " dofs", d);
    if (t.term == "classifier") {
      if (t.label.empty()) problems.push_back(f + " label: none chosen");
      if (t.model == "project" && project.extensions.count("classifier") == 0) {
        problems.push_back(f +
                           " model: the project has no trained classifier (train one in the "
                           "Learn panel or with kinevo-cli train)");
      }
    }
  }
  if (!problems.empty()) return problems;
  // What is left is what the config reader checks (the classifier's labels
  // and sections, ranges): its message carries the config path.
  auto built = session::MakeEvolveSetup(project, setup.ToConfig(), kSetupSource);
  if (!built.ok()) problems.push_back(built.message());
  return problems;
}

namespace {

// The slot choices of the setup's initial population (what MakeEvolveSetup
// builds) and, per slot, the clip each choice came from.
struct Choices {
  evolve::SlotChoices choices;
  std::vector<std::vector<std::string>> sources;
  std::vector<std::string> slot_dofs;
};

Expected<Choices> MakeChoices(const core::Project& project, const EvolveWorkspaceSetup& setup) {
  const core::Character* ch = FindCharacter(project, setup.character);
  if (ch == nullptr) return Status::Error("character: no character \"" + setup.character + "\"");
  const core::Skeleton& sk = ch->skeleton;
  const int base_index = project.FindClip(setup.base_clip);
  if (base_index < 0) return Status::Error("base clip: no clip \"" + setup.base_clip + "\"");
  core::Clip base = project.clips[static_cast<size_t>(base_index)];
  for (const auto& rm : setup.root_motion) {
    const int d = sk.FindDof(rm.dof);
    if (d < 0) return Status::Error("root motion: no DOF \"" + rm.dof + "\"");
    session::ApplyRootMotion(sk, {d, rm.rate}, base);
  }
  Choices out;
  std::vector<evolve::ExampleMotion> examples;
  std::vector<int> evolved;
  for (const std::string& name : EvolvedDofNames(setup)) {
    const int d = sk.FindDof(name);
    if (d < 0) return Status::Error("evolved DOFs: no DOF \"" + name + "\"");
    evolved.push_back(d);
    out.slot_dofs.push_back(name);
  }
  for (const auto& e : setup.examples) {
    const int i = project.FindClip(e.clip);
    if (i < 0) return Status::Error("examples: no clip \"" + e.clip + "\"");
    evolve::ExampleMotion ex;
    ex.clip = &project.clips[static_cast<size_t>(i)];
    for (const std::string& name : e.dofs) {
      const int d = sk.FindDof(name);
      if (d < 0) return Status::Error("examples: no DOF \"" + name + "\"");
      ex.interesting_dofs.push_back(d);
    }
    examples.push_back(std::move(ex));
  }
  out.choices = evolve::MakeSlotChoices(sk, base, examples, evolved, setup.max_points);
  // MakeSlotChoices' order: the examples marking the slot's DOF, in example
  // order; the base curve when none does.
  for (size_t s = 0; s < evolved.size(); ++s) {
    std::vector<std::string> src;
    for (const auto& ex : examples) {
      if (std::find(ex.interesting_dofs.begin(), ex.interesting_dofs.end(), evolved[s]) !=
          ex.interesting_dofs.end()) {
        src.push_back(ex.clip->name);
      }
    }
    if (src.empty()) src.push_back(setup.base_clip);
    out.sources.push_back(std::move(src));
  }
  return out;
}

}  // namespace

uint64_t CartesianSize(const core::Project& project, const EvolveWorkspaceSetup& setup) {
  auto c = MakeChoices(project, setup);
  if (!c.ok() || c->choices.empty()) return 0;
  return evolve::ProductSize(c->choices);
}

Expected<std::vector<PreviewCandidate>> FirstPopulationPreview(const core::Project& project,
                                                               const EvolveWorkspaceSetup& setup) {
  auto choices = MakeChoices(project, setup);
  if (!choices.ok()) return choices.status();
  auto built = session::MakeEvolveSetup(project, setup.ToConfig(), kSetupSource);
  if (!built.ok()) return built.status();
  const uint64_t product = evolve::ProductSize(choices->choices);
  std::vector<PreviewCandidate> out;
  for (size_t i = 0; i < built->initial.size(); ++i) {
    const evolve::Genome& g = built->initial[i];
    // A mutant (the product was smaller than the population) is combination
    // (j mod P) mutated, j counting the mutants (evolve/population/initial.h).
    const bool mutant = product < built->initial.size() && i >= product;
    uint64_t combination = mutant ? (i - product) % product : 0;
    // Lexicographic, first slot slowest: the last slot's choice is the
    // lowest "digit".
    std::vector<size_t> digits(choices->choices.size(), 0);
    for (size_t s = choices->choices.size(); s-- > 0;) {
      const uint64_t n = choices->choices[s].size();
      digits[s] = static_cast<size_t>(combination % n);
      combination /= n;
    }
    PreviewCandidate pc;
    for (size_t s = 0; s < g.genes.size(); ++s) {
      PreviewSlot slot;
      slot.dof = choices->slot_dofs[s];
      const auto& options = choices->choices[s];
      const auto it = std::find(options.begin(), options.end(), g.genes[s]);
      if (it != options.end()) {
        slot.source = choices->sources[s][static_cast<size_t>(it - options.begin())];
      } else {
        slot.mutated = true;
        slot.source = choices->sources[s][digits[s]];
      }
      pc.slots.push_back(std::move(slot));
    }
    out.push_back(std::move(pc));
  }
  return out;
}

Status MarkInteresting(const core::Project& project, EvolveWorkspaceSetup& setup,
                       const std::string& clip, const std::vector<int>& dofs, bool interesting) {
  const core::Character* ch = FindCharacter(project, setup.character);
  if (ch == nullptr) return Status::Error("mark interesting: choose the character first");
  const int ci = project.FindClip(clip);
  if (ci < 0) return Status::Error("mark interesting: no clip \"" + clip + "\"");
  if (project.clips[static_cast<size_t>(ci)].character != setup.character) {
    return Status::Error("mark interesting: clip \"" + clip + "\" animates \"" +
                         project.clips[static_cast<size_t>(ci)].character + "\", not \"" +
                         setup.character + "\"");
  }
  std::vector<std::string> names;
  for (int d : dofs) {
    if (d < 0 || d >= ch->skeleton.DofCount()) {
      return Status::Error("mark interesting: DOF " + std::to_string(d) + " is not a DOF of \"" +
                           setup.character + "\"");
    }
    names.push_back(ch->skeleton.Dofs()[static_cast<size_t>(d)].name);
  }
  auto it = std::find_if(setup.examples.begin(), setup.examples.end(),
                         [&](const auto& e) { return e.clip == clip; });
  if (interesting) {
    if (it == setup.examples.end()) {
      setup.examples.push_back({clip, {}});
      it = setup.examples.end() - 1;
    }
    for (const std::string& n : names) {
      if (std::find(it->dofs.begin(), it->dofs.end(), n) == it->dofs.end()) it->dofs.push_back(n);
    }
  } else if (it != setup.examples.end()) {
    for (const std::string& n : names) {
      it->dofs.erase(std::remove(it->dofs.begin(), it->dofs.end(), n), it->dofs.end());
    }
    if (it->dofs.empty()) setup.examples.erase(it);
  }
  return Status::Ok();
}

// ---- the workspace ----------------------------------------------------------------------

namespace {

// What the grid shows of one generation: made on the worker (bakes,
// classification), installed by Poll on the UI thread.
struct Snapshot {
  int record = -1;
  int generation = -1;
  std::string character;
  float duration = 0.0f;
  // The record's population in the GA's order (elites first, then the
  // children as bred): a function of the record alone, so ranking edits
  // never move a tile under the mouse and a reopened project shows the
  // same grid.
  std::vector<evolve::Individual> order;
  std::vector<core::BakedClip> baked;
  std::vector<session::CandidateRecognition> recognition;  // empty without classifier
  std::vector<uint64_t> ranking, parents;
  std::vector<EvolveHistoryPoint> history;
};

std::vector<EvolveHistoryPoint> MakeHistory(const session::EvolutionDocument& doc) {
  std::vector<EvolveHistoryPoint> out;
  for (size_t r = 0; r < doc.records.size(); ++r) {
    const session::EvolutionRecord& rec = doc.records[r];
    EvolveHistoryPoint p;
    p.record = static_cast<int>(r);
    p.parent = rec.parent;
    p.generation = rec.generation;
    p.branch = rec.branch;
    p.best = rec.stats.best;
    p.mean = rec.stats.mean;
    p.class_score = rec.class_score;
    p.current = static_cast<int>(r) == doc.current;
    out.push_back(p);
  }
  return out;
}

// Bakes (and classifies) the session's current generation: the expensive
// part of a snapshot, on the worker.
Snapshot MakeSnapshot(const session::EvolutionSession& s) {
  Snapshot snap;
  snap.record = s.current_record();
  snap.generation = s.generation();
  snap.character = s.setup().character;
  snap.duration = s.setup().problem->base().duration;
  snap.order = s.ga().population();
  snap.baked.reserve(snap.order.size());
  for (const evolve::Individual& ind : snap.order) snap.baked.push_back(s.BakeCandidate(ind));
  if (s.HasClassifier()) {
    for (const evolve::Individual& ind : snap.order) {
      auto r = s.RecognizeCandidate(ind);
      snap.recognition.push_back(r.ok() ? *r : session::CandidateRecognition{});
    }
  }
  snap.ranking = s.ranking();
  snap.parents = s.parents();
  snap.history = MakeHistory(s.document());
  return snap;
}

// The history plot's classifier score of the current record: the mean
// over the population of what MakeSnapshot recognised.
void RecordClassScore(session::EvolutionSession& s, Snapshot& snap) {
  if (snap.recognition.empty()) return;
  double sum = 0.0;
  for (const auto& r : snap.recognition) sum += r.class_score;
  const double mean = sum / static_cast<double>(snap.recognition.size());
  s.RecordClassScore(mean);
  if (snap.record >= 0 && static_cast<size_t>(snap.record) < snap.history.size()) {
    snap.history[static_cast<size_t>(snap.record)].class_score = mean;
  }
}

// The cheap part again after a ranking edit on the UI thread: fitness,
// ranking, picks and history, keeping the order and the bakes.
void RefreshSnapshot(const session::EvolutionSession& s, Snapshot& snap) {
  const std::vector<evolve::Individual>& pop = s.ga().population();
  for (evolve::Individual& ind : snap.order) {
    for (const evolve::Individual& p : pop) {
      if (p.id == ind.id) ind.fitness = p.fitness;
    }
  }
  snap.ranking = s.ranking();
  snap.parents = s.parents();
  snap.history = MakeHistory(s.document());
}

// Which document text the workspace last wrote or read.
struct Fingerprint {
  size_t size = 0;
  size_t hash = 0;
  bool operator==(const Fingerprint&) const = default;
  static Fingerprint Of(const std::string& text) {
    return {text.size(), std::hash<std::string_view>{}(text)};
  }
};

}  // namespace

struct EvolveWorkspace::Impl {
  std::unique_ptr<session::EvolutionSession> session;  // the worker's while a job runs
  Snapshot snap;
  // The document text last written or read; nullopt: no document.
  // Kept as a fingerprint (size and hash), not a copy: a long session's
  // document is megabytes.
  std::optional<Fingerprint> known;
  // EditorState::path of the project the session belongs to.
  std::string path;
  // What Poll last compared: the undo revision and the document's buffer.
  struct Seen {
    uint64_t revision = std::numeric_limits<uint64_t>::max();
    const char* data = nullptr;
    size_t size = 0;
    bool operator==(const Seen&) const = default;
  };
  Seen seen;
  // After the workspace wrote the document itself: nothing to compare.
  void MarkSeen(const EditorState& state) {
    const auto it = state.project.extensions.find(kExtension);
    seen = it == state.project.extensions.end()
               ? Seen{state.undo.revision(), nullptr, 0}
               : Seen{state.undo.revision(), it->second.data(), it->second.size()};
  }
  core::BackgroundJob job;
  std::function<void()> hook;
  // Where the last ranking edit left the undo stack: the next one merges
  // into it when nothing happened in between.
  uint64_t rank_revision = std::numeric_limits<uint64_t>::max();

  // What the worker hands Poll, under `mutex`.
  struct Finished {
    std::string text;   // the document after the step
    std::string label;  // the undo label; "" for a job that only bakes (GoTo, reopen)
    Snapshot snap;
  };
  mutable std::mutex mutex;
  std::vector<Finished> finished;
  std::string job_error;
  // The session a job built (Start) or rebuilt, handed back with its first result.
  std::unique_ptr<session::EvolutionSession> built;
  // A rebuild from the document: the setup its config describes, or failure.
  std::optional<EvolveWorkspaceSetup> restored;
  bool rebuild_failed = false;
  std::atomic<int> done{0};
  std::atomic<int> total{0};
};

EvolveWorkspace::EvolveWorkspace() : impl_(std::make_unique<Impl>()) {}

EvolveWorkspace::~EvolveWorkspace() {
  impl_->job.Cancel();
  impl_->job.Wait();
}

void EvolveWorkspace::SetWorkerHookForTest(std::function<void()> hook) {
  impl_->hook = std::move(hook);
}

bool EvolveWorkspace::Busy() const {
  return impl_->job.Running();
}

void EvolveWorkspace::Cancel() {
  // The job checks its stop flag before each generation.
  impl_->job.Cancel();
}

EvolveProgress EvolveWorkspace::Progress() const {
  EvolveProgress p;
  p.running = Busy();
  p.done = impl_->done.load();
  p.total = impl_->total.load();
  if (p.running) {
    p.what = p.total == 0 ? "Starting"
                          : "Generation " + std::to_string(std::min(p.done + 1, p.total)) + " of " +
                                std::to_string(p.total);
  }
  return p;
}

bool EvolveWorkspace::HasSession() const {
  return impl_->session != nullptr;
}
int EvolveWorkspace::CurrentRecord() const {
  return impl_->snap.record;
}
int EvolveWorkspace::Generation() const {
  return impl_->snap.generation;
}
const std::string& EvolveWorkspace::Character() const {
  return impl_->snap.character;
}
float EvolveWorkspace::CandidateDuration() const {
  return impl_->snap.duration;
}
int EvolveWorkspace::CandidateCount() const {
  return static_cast<int>(impl_->snap.order.size());
}

bool EvolveWorkspace::Start(EditorState& state) {
  Settle(state);
  if (Busy()) {
    error_ = "Evolve: a generation is running; cancel it first";
    return false;
  }
  const std::vector<std::string> problems = ValidateEvolveSetup(state.project, setup);
  if (!problems.empty()) {
    error_ = "Evolve setup: " + problems.front();
    state.LogError(error_);
    return false;
  }
  // The setup reads the project: built here on the UI thread (milliseconds);
  // generation 0's evaluation runs on the worker.
  auto s = session::EvolutionSession::FromConfig(state.project, setup.ToConfig(), kSetupSource);
  if (!s.ok()) {
    error_ = s.message();
    state.LogError(error_);
    return false;
  }
  auto owned = std::make_unique<session::EvolutionSession>(std::move(s).value());
  session::EvolutionSession* raw = owned.release();
  Impl* impl = impl_.get();
  impl->done = 0;
  impl->total = 0;
  error_.clear();
  return impl->job.Start([impl, raw](const std::atomic<bool>&) {
    std::unique_ptr<session::EvolutionSession> session(raw);
    if (impl->hook) impl->hook();
    Status st = session->Start();
    std::lock_guard<std::mutex> lock(impl->mutex);
    if (!st.ok()) {
      impl->job_error = st.message();
      return;
    }
    Snapshot snap = MakeSnapshot(*session);
    RecordClassScore(*session, snap);
    impl->finished.push_back({session->DocumentText(), "Evolve: new session", std::move(snap)});
    impl->built = std::move(session);
  });
}

bool EvolveWorkspace::NextGeneration(EditorState& state) {
  return RunGenerations(state, 1);
}

bool EvolveWorkspace::RunGenerations(EditorState& state, int n) {
  if (n <= 0) n = setup.run_generations;
  Settle(state);
  if (Busy()) {
    error_ = "Evolve: a generation is running";
    return false;
  }
  if (impl_->session == nullptr) {
    error_ = "Evolve: start a session first";
    state.LogError(error_);
    return false;
  }
  Impl* impl = impl_.get();
  impl->done = 0;
  impl->total = n;
  impl->session->ClearCancel();
  error_.clear();
  session::EvolutionSession* s = impl->session.get();
  return impl->job.Start([impl, s, n](const std::atomic<bool>& stop) {
    for (int i = 0; i < n && !stop.load(); ++i) {
      if (impl->hook) impl->hook();
      if (stop.load()) break;
      const evolve::GenerationStats stats = s->Step();
      Snapshot snap = MakeSnapshot(*s);
      RecordClassScore(*s, snap);
      Impl::Finished f{s->DocumentText(), "Evolve generation " + std::to_string(stats.generation),
                       std::move(snap)};
      std::lock_guard<std::mutex> lock(impl->mutex);
      impl->finished.push_back(std::move(f));
      impl->done = i + 1;
    }
  });
}

void EvolveWorkspace::Settle(EditorState& state) {
  // Results a finished job left must be recorded before the next edit, in
  // order; Poll does that (and nothing else) while no job runs.
  if (!Busy()) Poll(state);
}

void EvolveWorkspace::Poll(EditorState& state) {
  Impl& m = *impl_;
  // Another project was opened: what the session and a running job hold
  // belongs to the old one. Stop, drop, rebuild below. (A Save As of the
  // same document only renames: nothing runs and the text is the same.)
  if (state.path != m.path && !Busy() && m.finished.empty()) {
    const auto doc_it = state.project.extensions.find(kExtension);
    const bool same_text = doc_it == state.project.extensions.end()
                               ? !m.known.has_value()
                               : m.known == Fingerprint::Of(doc_it->second);
    if (same_text) m.path = state.path;
  }
  if (state.path != m.path) {
    m.job.Cancel();
    if (Busy()) return;
    {
      std::lock_guard<std::mutex> lock(m.mutex);
      m.finished.clear();
      m.built.reset();
      m.job_error.clear();
      m.restored.reset();
      m.rebuild_failed = false;
    }
    m.session.reset();
    m.snap = Snapshot{};
    m.known = Fingerprint{};  // matches no document: the check below rebuilds
    m.seen = Impl::Seen{};
    m.path = state.path;
  }
  std::vector<Impl::Finished> finished;
  std::unique_ptr<session::EvolutionSession> built;
  std::string job_error;
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    finished.swap(m.finished);
    built = std::move(m.built);
    job_error.swap(m.job_error);
    if (m.restored) {
      setup = std::move(*m.restored);
      m.restored.reset();
    }
    if (m.rebuild_failed) {
      m.rebuild_failed = false;
      m.snap = Snapshot{};
    }
  }
  if (!job_error.empty()) {
    error_ = job_error;
    state.LogError(job_error);
  }
  if (built != nullptr && !Busy()) {
    m.session = std::move(built);
  } else if (built != nullptr) {
    // The start job hands its session over as it ends; wait for that.
    std::lock_guard<std::mutex> lock(m.mutex);
    m.built = std::move(built);
  }
  for (Impl::Finished& f : finished) {
    // A bake-only job (label "") leaves `known` alone: it is the text that
    // was read, which another writer (the project file's) may have spelt
    // differently from ours.
    if (!f.label.empty()) {
      m.known = Fingerprint::Of(f.text);
      state.Execute(core::SetExtensionCommand(kExtension, std::move(f.text), f.label));
      m.MarkSeen(state);
    }
    m.snap = std::move(f.snap);
  }
  if (Busy()) return;
  if (m.session == nullptr) {
    std::lock_guard<std::mutex> lock(m.mutex);
    if (m.built != nullptr) m.session = std::move(m.built);
  }
  // Undo, redo or Open changed the document under the workspace: rebuild.
  const auto it = state.project.extensions.find(kExtension);
  const std::string* now = it == state.project.extensions.end() ? nullptr : &it->second;
  // The document only changes through the undo stack or a new project: when
  // neither moved and it is the same string, skip comparing megabytes each
  // frame.
  const Impl::Seen seen{state.undo.revision(), now != nullptr ? now->data() : nullptr,
                        now != nullptr ? now->size() : 0};
  const bool unchanged = seen == m.seen;
  m.seen = seen;
  if (unchanged) return;
  const std::optional<Fingerprint> print =
      now == nullptr ? std::nullopt : std::optional(Fingerprint::Of(*now));
  if (print == m.known) return;
  m.known = print;
  m.rank_revision = std::numeric_limits<uint64_t>::max();
  if (!now) {
    m.session.reset();
    m.snap = Snapshot{};
    return;
  }
  // Parsing and rebuilding a long session takes long (a 10 MB document
  // parses in most of a second): on the worker, from copies of the text and
  // the project, so the UI keeps drawing and editing. The old session no
  // longer matches the document; the grid keeps its tiles until the new
  // ones arrive, and actions wait (Busy) until then.
  m.session.reset();
  m.done = 0;
  m.total = 0;
  auto text = std::make_shared<const std::string>(*now);
  auto project = std::make_shared<const core::Project>(state.project);
  const std::string source = session::EvolutionDocumentSource(state.path);
  Impl* impl = impl_.get();
  m.job.Start([impl, text, project, source](const std::atomic<bool>&) {
    auto fail = [&](const std::string& message) {
      std::lock_guard<std::mutex> lock(impl->mutex);
      impl->job_error = message;
      impl->rebuild_failed = true;
    };
    auto doc = session::EvolutionDocumentFromText(*text, source);
    if (!doc.ok()) return fail(doc.message());
    auto restored = EvolveWorkspaceSetup::FromConfig(doc->config, source + " /config");
    auto s = session::EvolutionSession::FromDocument(*project, std::move(doc).value(), source);
    if (!s.ok()) return fail(s.message());
    auto built = std::make_unique<session::EvolutionSession>(std::move(s).value());
    Snapshot snap = MakeSnapshot(*built);
    std::lock_guard<std::mutex> lock(impl->mutex);
    impl->built = std::move(built);
    if (restored.ok()) impl->restored = std::move(restored).value();
    impl->finished.push_back({"", "", std::move(snap)});  // label "": records nothing
  });
}

// ---- the grid --------------------------------------------------------------------------------

std::vector<EvolveTile> EvolveWorkspace::AllTiles() const {
  const Snapshot& s = impl_->snap;
  std::vector<EvolveTile> tiles;
  for (size_t i = 0; i < s.order.size(); ++i) {
    const evolve::Individual& ind = s.order[i];
    EvolveTile t;
    t.index = static_cast<int>(i);
    t.id = ind.id;
    t.fitness = std::isfinite(ind.fitness) ? ind.fitness : std::numeric_limits<double>::quiet_NaN();
    const auto r = std::find(s.ranking.begin(), s.ranking.end(), ind.id);
    if (r != s.ranking.end()) t.rank = static_cast<int>(r - s.ranking.begin());
    // Thumbs: the top and the bottom of a ranking of more than one.
    if (t.rank == 0) t.thumbs = 1;
    if (t.rank >= 1 && t.rank == static_cast<int>(s.ranking.size()) - 1) t.thumbs = -1;
    t.parent_pick = std::find(s.parents.begin(), s.parents.end(), ind.id) != s.parents.end();
    if (i < s.recognition.size()) {
      t.whole_label = s.recognition[i].whole_label;
      t.whole_probability = s.recognition[i].whole_probability;
      t.section_labels = s.recognition[i].section_labels;
    }
    tiles.push_back(std::move(t));
  }
  return tiles;
}

std::vector<EvolveTile> EvolveWorkspace::Grid() const {
  std::vector<EvolveTile> all = AllTiles();
  const int per = std::clamp(tiles_per_page, 9, 16);
  const int pages = std::max(1, (static_cast<int>(all.size()) + per - 1) / per);
  const int p = std::clamp(page, 0, pages - 1);
  const size_t begin = static_cast<size_t>(p * per);
  const size_t end = std::min(all.size(), begin + static_cast<size_t>(per));
  if (begin >= all.size()) return {};
  return std::vector<EvolveTile>(all.begin() + static_cast<std::ptrdiff_t>(begin),
                                 all.begin() + static_cast<std::ptrdiff_t>(end));
}

bool EvolveWorkspace::CandidatePose(int index, float t, std::vector<float>& out) const {
  const Snapshot& s = impl_->snap;
  if (index < 0 || static_cast<size_t>(index) >= s.baked.size()) return false;
  const core::BakedClip& b = s.baked[static_cast<size_t>(index)];
  if (b.frame_count() == 0) return false;
  const float d = s.duration > 0.0f ? s.duration : 1.0f;
  float u = std::fmod(t, d);
  if (u < 0.0f) u += d;
  const float f = std::min(u * b.frame_rate(), static_cast<float>(b.frame_count() - 1));
  const int f0 = static_cast<int>(std::floor(f));
  const int f1 = std::min(f0 + 1, b.frame_count() - 1);
  const float w = f - static_cast<float>(f0);
  out.resize(static_cast<size_t>(b.dof_count()));
  const std::span<const float> a = b.Frame(f0), c = b.Frame(f1);
  for (int k = 0; k < b.dof_count(); ++k) {
    out[static_cast<size_t>(k)] =
        a[static_cast<size_t>(k)] + w * (c[static_cast<size_t>(k)] - a[static_cast<size_t>(k)]);
  }
  return true;
}

// ---- ranking
// -------------------------------------------------------------------------------------

namespace {

bool Refuse(EvolveWorkspace& w, std::string& error, EditorState& state, const std::string& why) {
  (void)w;
  error = why;
  state.LogError(why);
  return false;
}

}  // namespace

std::vector<uint64_t> EvolveWorkspace::Ranking() const {
  return impl_->snap.ranking;
}

bool EvolveWorkspace::MoveCandidate(EditorState& state, uint64_t id, int to) {
  Settle(state);
  if (Busy()) return Refuse(*this, error_, state, "Evolve: wait for the generation to finish");
  if (impl_->session == nullptr) return Refuse(*this, error_, state, "Evolve: no session");
  std::vector<uint64_t> order = impl_->session->ranking();
  order.erase(std::remove(order.begin(), order.end(), id), order.end());
  const int at = std::clamp(to, 0, static_cast<int>(order.size()));
  order.insert(order.begin() + at, id);
  if (Status st = impl_->session->SetRanking(order); !st.ok()) {
    return Refuse(*this, error_, state, st.message());
  }
  RefreshSnapshot(*impl_->session, impl_->snap);
  std::string text = impl_->session->DocumentText();
  // Consecutive ranking edits of one generation are one undo step.
  const bool merge = impl_->rank_revision == state.undo.revision();
  impl_->known = Fingerprint::Of(text);
  const bool ok = state.Execute(
      core::SetExtensionCommand(kExtension, std::move(text),
                                "Evolve: rank generation " + std::to_string(Generation())),
      merge);
  impl_->rank_revision = state.undo.revision();
  impl_->MarkSeen(state);
  return ok;
}

bool EvolveWorkspace::SetRank(EditorState& state, uint64_t id, int rank) {
  return MoveCandidate(state, id, rank - 1);
}

bool EvolveWorkspace::ThumbsUp(EditorState& state, uint64_t id) {
  return MoveCandidate(state, id, 0);
}

bool EvolveWorkspace::ThumbsDown(EditorState& state, uint64_t id) {
  return MoveCandidate(state, id, std::numeric_limits<int>::max());
}

namespace {

// Records the session's document as one undoable step.
bool Record(EditorState& state, std::optional<Fingerprint>& known,
            const session::EvolutionSession& s, std::string label) {
  std::string text = s.DocumentText();
  known = Fingerprint::Of(text);
  return state.Execute(core::SetExtensionCommand(kExtension, std::move(text), std::move(label)));
}

}  // namespace

bool EvolveWorkspace::ClearRanking(EditorState& state) {
  Settle(state);
  if (Busy()) return Refuse(*this, error_, state, "Evolve: wait for the generation to finish");
  if (impl_->session == nullptr) return Refuse(*this, error_, state, "Evolve: no session");
  if (Status st = impl_->session->SetRanking({}); !st.ok()) {
    return Refuse(*this, error_, state, st.message());
  }
  RefreshSnapshot(*impl_->session, impl_->snap);
  impl_->rank_revision = std::numeric_limits<uint64_t>::max();
  const bool ok = Record(state, impl_->known, *impl_->session, "Evolve: clear the ranking");
  impl_->MarkSeen(state);
  return ok;
}

bool EvolveWorkspace::TogglePickParent(EditorState& state, uint64_t id) {
  Settle(state);
  if (Busy()) return Refuse(*this, error_, state, "Evolve: wait for the generation to finish");
  if (impl_->session == nullptr) return Refuse(*this, error_, state, "Evolve: no session");
  std::vector<uint64_t> picks = impl_->session->parents();
  const auto it = std::find(picks.begin(), picks.end(), id);
  if (it == picks.end()) {
    picks.push_back(id);
  } else {
    picks.erase(it);
  }
  if (Status st = impl_->session->SetParents(picks); !st.ok()) {
    return Refuse(*this, error_, state, st.message());
  }
  RefreshSnapshot(*impl_->session, impl_->snap);
  impl_->rank_revision = std::numeric_limits<uint64_t>::max();
  const bool ok = Record(state, impl_->known, *impl_->session, "Evolve: pick parents");
  impl_->MarkSeen(state);
  return ok;
}

// ---- history
// ----------------------------------------------------------------------------------------

std::vector<EvolveHistoryPoint> EvolveWorkspace::History() const {
  return impl_->snap.history;
}

bool EvolveWorkspace::GoTo(EditorState& state, int record) {
  Settle(state);
  if (Busy()) return Refuse(*this, error_, state, "Evolve: wait for the generation to finish");
  if (impl_->session == nullptr) return Refuse(*this, error_, state, "Evolve: no session");
  if (Status st = impl_->session->GoTo(record); !st.ok()) {
    return Refuse(*this, error_, state, st.message());
  }
  impl_->rank_revision = std::numeric_limits<uint64_t>::max();
  const int generation = impl_->session->generation();
  if (!Record(state, impl_->known, *impl_->session,
              "Evolve: go to generation " + std::to_string(generation))) {
    return false;
  }
  impl_->MarkSeen(state);
  // The other record's bakes on the worker; the grid keeps the old tiles
  // until Poll installs them.
  Impl* impl = impl_.get();
  impl->done = 0;
  impl->total = 0;
  session::EvolutionSession* raw = impl->session.get();
  impl->job.Start([impl, raw](const std::atomic<bool>&) {
    Snapshot snap = MakeSnapshot(*raw);
    std::lock_guard<std::mutex> lock(impl->mutex);
    impl->finished.push_back({"", "", std::move(snap)});  // label "": records nothing
  });
  return true;
}

// ---- keep
// ----------------------------------------------------------------------------------------------

std::string EvolveWorkspace::Keep(EditorState& state, uint64_t id, const std::string& label) {
  Settle(state);
  if (Busy()) {
    Refuse(*this, error_, state, "Evolve: wait for the generation to finish");
    return "";
  }
  if (impl_->session == nullptr) {
    Refuse(*this, error_, state, "Evolve: no session");
    return "";
  }
  const auto& pop = impl_->session->ga().population();
  const auto it = std::find_if(pop.begin(), pop.end(), [&](const auto& i) { return i.id == id; });
  if (it == pop.end()) {
    Refuse(*this, error_, state,
           "Keep: no candidate " + std::to_string(id) + " in the current generation");
    return "";
  }
  auto keep = impl_->session->KeepCommand(state.project, std::span(&*it, 1));
  if (!keep.ok()) {
    Refuse(*this, error_, state, keep.message());
    return "";
  }
  // AddClip appends: the kept clip's index is the clip count now.
  const int index = static_cast<int>(state.project.clips.size());
  std::unique_ptr<core::Command> command = std::move(keep).value();
  if (!label.empty()) {
    std::vector<std::unique_ptr<core::Command>> both;
    both.push_back(std::move(command));
    both.push_back(core::SetClipLabelCommand(index, label));
    command = core::MacroCommand("Keep evolved clip (" + label + ")", std::move(both));
  }
  if (!state.Execute(std::move(command))) return "";
  state.SwitchClip(index);
  return state.project.clips[static_cast<size_t>(index)].name;
}

// ---- teach
// ---------------------------------------------------------------------------------------------

std::vector<std::string> EvolveWorkspace::Teach(EditorState& state, int top_k,
                                                const std::string& label) {
  Settle(state);
  if (Busy()) {
    Refuse(*this, error_, state, "Evolve: wait for the generation to finish");
    return {};
  }
  if (impl_->session == nullptr) {
    Refuse(*this, error_, state, "Evolve: no session");
    return {};
  }
  if (label.empty()) {
    Refuse(*this, error_, state, "Teach: give the class label the ranked candidates show");
    return {};
  }
  if (top_k < 1) {
    Refuse(*this, error_, state, "Teach: top k must be at least 1");
    return {};
  }
  // The session's ranking is the authority (the snapshot may lag a job).
  const std::vector<uint64_t>& ranking = impl_->session->ranking();
  const auto& pop = impl_->session->ga().population();
  std::vector<evolve::Individual> chosen;
  for (uint64_t id : ranking) {
    if (static_cast<int>(chosen.size()) == top_k) break;
    const auto it = std::find_if(pop.begin(), pop.end(), [&](const auto& i) { return i.id == id; });
    if (it != pop.end()) chosen.push_back(*it);
  }
  if (chosen.empty()) {
    Refuse(*this, error_, state, "Teach: rank some candidates first");
    return {};
  }
  auto keep = impl_->session->KeepCommand(state.project, chosen);
  if (!keep.ok()) {
    Refuse(*this, error_, state, keep.message());
    return {};
  }
  // AddClip appends: the clips land at the current count onwards.
  const int first = static_cast<int>(state.project.clips.size());
  const int n = static_cast<int>(chosen.size());
  std::vector<std::unique_ptr<core::Command>> commands;
  commands.push_back(std::move(keep).value());
  for (int k = 0; k < n; ++k) commands.push_back(core::SetClipLabelCommand(first + k, label));
  const std::string what = "Teach classifier: " + std::to_string(n) +
                           (n == 1 ? " clip" : " clips") + " labelled '" + label + "'";
  if (!state.Execute(core::MacroCommand(what, std::move(commands)))) return {};
  std::vector<std::string> names;
  for (int k = 0; k < n; ++k)
    names.push_back(state.project.clips[static_cast<size_t>(first + k)].name);
  return names;
}

std::string EvolveWorkspace::DefaultTeachLabel() const {
  for (const EvolveTermSetup& t : setup.terms)
    if (t.term == "classifier" && !t.must_not_be && !t.label.empty()) return t.label;
  return "";
}

}  // namespace kinevo::ui
