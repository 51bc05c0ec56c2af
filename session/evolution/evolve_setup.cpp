#include "session/evolution/evolve_setup.h"

// Section index: readers of the config's own value kinds over core::JsonCursor
// (points, DOF and joint names, boxes), MakeTerm (the fitness term factory),
// ReadGa (the GA settings); settings -> setup (the checks shared with the
// JSON reader, the root-motion ramp, MakeEvolveSetup from EvolveSettings);
// JSON -> settings (MakeEvolveSetup from JSON, LoadEvolveSetup).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/matrix.hpp>

#include "core/base/json_reader.h"
#include "core/base/status_try.h"
#include "core/project/project_io.h"
#include "evolve/fitness/terms.h"
#include "evolve/genome/genome_clip.h"
#include "evolve/population/examples.h"
#include "evolve/population/initial.h"
#include "session/evolution/classifier_term.h"

namespace kinevo::session {
namespace {

using core::Expected;
using core::JsonCursor;
using core::Status;
using nlohmann::json;

// Bounds for OptionalNumber that accept every finite number (the cursor
// refuses non-finite ones itself).
constexpr double kAnyLow = std::numeric_limits<double>::lowest();
constexpr double kAnyHigh = std::numeric_limits<double>::max();

// The config's readers of its own value kinds, over core::JsonCursor: a
// point [x, y, z], a DOF or joint name of the character, a box.

// Member `key` of `obj` as [x, y, z]; an absent optional one leaves *out.
Status ReadVec3(const JsonCursor& obj, std::string_view key, bool required, glm::vec3* out) {
  if (!required && !obj.Has(key)) return Status::Ok();
  auto v = obj.Member(key);
  if (!v.ok()) return v.status();
  if (!v->value().is_array() || v->size() != 3) return v->Error("expected an array of 3 numbers");
  for (size_t i = 0; i < 3; ++i) {
    auto x = v->Element(i).Number();
    if (!x.ok()) return x.status();
    (*out)[static_cast<glm::length_t>(i)] = static_cast<float>(*x);
  }
  return Status::Ok();
}

Status ReadDof(const JsonCursor& v, const core::Skeleton& s, int* out) {
  if (!v.value().is_string()) {
    return v.Error("expected a DOF name, got " + core::JsonTypeName(v.value()));
  }
  const std::string name = v.value().get<std::string>();
  *out = s.FindDof(name);
  if (*out < 0) return v.Error("no DOF \"" + name + "\" in the character");
  return Status::Ok();
}

// Member `key` of `obj` as DOF names; an absent one leaves *out.
Status ReadDofList(const JsonCursor& obj, std::string_view key, const core::Skeleton& s,
                   std::vector<int>* out) {
  if (!obj.Has(key)) return Status::Ok();
  const JsonCursor v = *obj.Member(key);
  if (!v.value().is_array()) return v.Error("expected an array of DOF names");
  out->clear();
  for (size_t i = 0; i < v.size(); ++i) {
    int d = -1;
    KINEVO_TRY(ReadDof(v.Element(i), s, &d));
    out->push_back(d);
  }
  return Status::Ok();
}

// {"joint": NAME, "offset": [x, y, z]} members of a term.
Status ReadEffector(const JsonCursor& v, const core::Skeleton& s, evolve::EffectorPoint* out) {
  auto name = v.StringAt("joint");
  if (!name.ok()) return name.status();
  out->joint = s.FindJoint(*name);
  if (out->joint < 0) return v.ErrorAt("joint", "no joint \"" + *name + "\" in the character");
  return ReadVec3(v, "offset", /*required=*/false, &out->offset);
}

Status ReadBox(const JsonCursor& v, evolve::Box* out) {
  auto b = v.Member("box");
  if (!b.ok()) return b.status();
  KINEVO_TRY(b->ExpectKeys({"center", "size"}));
  KINEVO_TRY(ReadVec3(*b, "center", /*required=*/true, &out->center));
  KINEVO_TRY(ReadVec3(*b, "size", /*required=*/true, &out->size));
  if (!(out->size.x > 0 && out->size.y > 0 && out->size.z > 0)) {
    return b->ErrorAt("size", "every extent must be > 0");
  }
  return Status::Ok();
}

// Member "prop" of a term: the prop's box in the character's model space.
Status ReadProp(const JsonCursor& v, const core::Project& project, const std::string& character,
                ModelSpaceBox* out) {
  auto name = v.StringAt("prop");
  if (!name.ok()) return name.status();
  auto box = PropInModelSpace(project, character, *name);
  if (!box.ok()) return v.ErrorAt("prop", box.message());
  *out = *box;
  return Status::Ok();
}

// A term's box: a scene prop ("prop") or a literal one ("box").
Status ReadBoxOrProp(const JsonCursor& v, const core::Project& project,
                     const std::string& character, evolve::Box* out) {
  if (v.Has("prop")) {
    if (v.Has("box")) return v.ErrorAt("prop", "give either \"prop\" or \"box\", not both");
    ModelSpaceBox b;
    KINEVO_TRY(ReadProp(v, project, character, &b));
    out->center = b.center;
    out->size = b.size;
    if (!(b.size.x > 0 && b.size.y > 0 && b.size.z > 0)) {
      return v.ErrorAt("prop", "the prop's box has an extent <= 0");
    }
    return Status::Ok();
  }
  return ReadBox(v, out);
}

Expected<std::shared_ptr<const evolve::FitnessTerm>> MakeTerm(
    const JsonCursor& v, const core::Project& project, const std::string& character,
    const core::Skeleton& s, std::span<const int> evolved,
    const std::filesystem::path& config_dir) {
  auto kind_or = v.StringAt("term");
  if (!kind_or.ok()) return kind_or.status();
  const std::string kind = *kind_or;
  const glm::vec3 default_up{0.0f, 1.0f, 0.0f};
  if (kind == "max_height") {
    KINEVO_TRY(v.ExpectKeys({"term", "weight", "joint", "offset", "up"}));
    evolve::EffectorPoint e;
    glm::vec3 up = default_up;
    KINEVO_TRY(ReadEffector(v, s, &e));
    KINEVO_TRY(ReadVec3(v, "up", /*required=*/false, &up));
    return std::shared_ptr<const evolve::FitnessTerm>(
        std::make_shared<evolve::MaxHeightTerm>(e, up));
  }
  if (kind == "target_distance") {
    KINEVO_TRY(v.ExpectKeys({"term", "weight", "joint", "offset", "target", "prop", "aggregate"}));
    evolve::EffectorPoint e;
    glm::vec3 target{0.0f};
    std::string agg = "mean";
    KINEVO_TRY(ReadEffector(v, s, &e));
    if (v.Has("prop")) {
      if (v.Has("target")) {
        return v.ErrorAt("prop", "give either \"prop\" or \"target\", not both");
      }
      ModelSpaceBox b;
      KINEVO_TRY(ReadProp(v, project, character, &b));
      target = b.center;
    } else {
      KINEVO_TRY(ReadVec3(v, "target", /*required=*/true, &target));
    }
    KINEVO_TRY(v.OptionalString("aggregate", &agg));
    using A = evolve::TargetDistanceTerm::Aggregate;
    A a = A::kMean;
    if (agg == "min") {
      a = A::kMin;
    } else if (agg == "final") {
      a = A::kFinal;
    } else if (agg != "mean") {
      return v.ErrorAt("aggregate", "expected \"mean\", \"min\" or \"final\", got \"" + agg + "\"");
    }
    return std::shared_ptr<const evolve::FitnessTerm>(
        std::make_shared<evolve::TargetDistanceTerm>(e, target, a));
  }
  if (kind == "box_hits") {
    KINEVO_TRY(v.ExpectKeys({"term", "weight", "joints", "box", "prop"}));
    if (!v.Has("joints") || !v.value()["joints"].is_array() || v.value()["joints"].empty()) {
      return v.ErrorAt("joints", "expected a non-empty array of joints");
    }
    const JsonCursor joints = *v.Member("joints");
    std::vector<evolve::EffectorPoint> foot;
    for (size_t i = 0; i < joints.size(); ++i) {
      const JsonCursor j = joints.Element(i);
      evolve::EffectorPoint e;
      if (j.value().is_string()) {
        const std::string name = j.value().get<std::string>();
        e.joint = s.FindJoint(name);
        if (e.joint < 0) return j.Error("no joint \"" + name + "\"");
      } else {
        KINEVO_TRY(j.ExpectObject());
        KINEVO_TRY(ReadEffector(j, s, &e));
      }
      foot.push_back(e);
    }
    evolve::Box box;
    KINEVO_TRY(ReadBoxOrProp(v, project, character, &box));
    return std::shared_ptr<const evolve::FitnessTerm>(
        std::make_shared<evolve::BoxHitsTerm>(std::move(foot), box));
  }
  if (kind == "box_avoidance") {
    KINEVO_TRY(v.ExpectKeys({"term", "weight", "box", "prop", "bone_samples"}));
    evolve::Box box;
    int samples = 3;
    KINEVO_TRY(ReadBoxOrProp(v, project, character, &box));
    KINEVO_TRY(v.OptionalInteger("bone_samples", 0, 100, &samples));
    return std::shared_ptr<const evolve::FitnessTerm>(
        std::make_shared<evolve::BoxAvoidanceTerm>(box, samples));
  }
  if (kind == "kick_duration") {
    KINEVO_TRY(v.ExpectKeys({"term", "weight", "joint", "offset", "height", "up"}));
    evolve::EffectorPoint e;
    glm::vec3 up = default_up;
    KINEVO_TRY(ReadEffector(v, s, &e));
    auto height = v.NumberAt("height");
    if (!height.ok()) return height.status();
    KINEVO_TRY(ReadVec3(v, "up", /*required=*/false, &up));
    return std::shared_ptr<const evolve::FitnessTerm>(
        std::make_shared<evolve::KickDurationTerm>(e, static_cast<float>(*height), up));
  }
  if (kind == "joint_limits" || kind == "jerk") {
    KINEVO_TRY(v.ExpectKeys({"term", "weight", "dofs"}));
    std::vector<int> dofs;
    KINEVO_TRY(ReadDofList(v, "dofs", s, &dofs));
    if (kind == "jerk" && dofs.empty()) dofs.assign(evolved.begin(), evolved.end());
    if (kind == "jerk") {
      return std::shared_ptr<const evolve::FitnessTerm>(std::make_shared<evolve::JerkTerm>(dofs));
    }
    return std::shared_ptr<const evolve::FitnessTerm>(
        std::make_shared<evolve::JointLimitTerm>(dofs));
  }
  if (kind == "classifier") {
    KINEVO_TRY(v.ExpectKeys({"term", "weight", "model", "label", "mode", "section"}));
    auto model = v.StringAt("model");
    if (!model.ok()) return model.status();
    auto label = v.StringAt("label");
    if (!label.ok()) return label.status();
    std::string mode = "must_be", section;
    KINEVO_TRY(v.OptionalString("mode", &mode));
    KINEVO_TRY(v.OptionalString("section", &section));
    if (mode != "must_be" && mode != "must_not_be") {
      return v.ErrorAt("mode", "expected \"must_be\" or \"must_not_be\", got \"" + mode + "\"");
    }
    const ClassifierTerm::Mode m =
        mode == "must_be" ? ClassifierTerm::Mode::kMustBe : ClassifierTerm::Mode::kMustNotBe;
    // "project": the classifier the Learn panel or `kinevo-cli train` saved
    // in the project, in learn::SaveClassifier's text.
    const auto saved = project.extensions.find("classifier");
    if (*model == "project" && saved == project.extensions.end()) {
      return v.ErrorAt("model",
                       "the project has no trained classifier (train one in the Learn panel or "
                       "with kinevo-cli train)");
    }
    auto load = [&]() -> Expected<std::shared_ptr<const ClassifierTerm>> {
      if (*model == "project") {
        return ClassifierTerm::FromText(saved->second, "the project's classifier", *label, m,
                                        section, character, s);
      }
      // A relative model path is relative to the config file.
      std::filesystem::path model_path(*model);
      if (model_path.is_relative() && !config_dir.empty()) model_path = config_dir / model_path;
      return ClassifierTerm::Load(model_path.string(), *label, m, section, character, s);
    };
    auto term = load();
    if (!term.ok()) return v.Error(term.message());
    return std::shared_ptr<const evolve::FitnessTerm>(std::move(term.value()));
  }
  return v.ErrorAt("term", "unknown term \"" + kind +
                               "\" (max_height, target_distance, box_hits, box_avoidance, "
                               "kick_duration, joint_limits, jerk, classifier, ranking)");
}

// The GA settings: members of the config's root object `c`.
Status ReadGa(const JsonCursor& c, evolve::GaConfig* ga) {
  std::string variant = "simple";
  KINEVO_TRY(c.OptionalString("variant", &variant));
  if (variant == "simple") {
    ga->variant = evolve::GaVariant::kSimple;
  } else if (variant == "steady_state") {
    ga->variant = evolve::GaVariant::kSteadyState;
  } else {
    return c.ErrorAt("variant", "expected \"simple\" or \"steady_state\", got \"" + variant + "\"");
  }
  if (c.Has("selection")) {
    const JsonCursor sel = *c.Member("selection");
    KINEVO_TRY(sel.ExpectKeys({"method", "tournament_size", "rank_pressure"}));
    std::string method = "tournament";
    KINEVO_TRY(sel.OptionalString("method", &method));
    if (method == "tournament") {
      ga->selection.method = evolve::SelectionMethod::kTournament;
    } else if (method == "roulette") {
      ga->selection.method = evolve::SelectionMethod::kRoulette;
    } else if (method == "rank") {
      ga->selection.method = evolve::SelectionMethod::kRank;
    } else {
      return sel.ErrorAt(
          "method", "expected \"tournament\", \"roulette\" or \"rank\", got \"" + method + "\"");
    }
    KINEVO_TRY(sel.OptionalInteger("tournament_size", 1, 1000, &ga->selection.tournament_size));
    KINEVO_TRY(sel.OptionalNumber("rank_pressure", 1, 2, &ga->selection.rank_pressure));
  }
  KINEVO_TRY(c.OptionalNumber("crossover_probability", 0, 1, &ga->crossover_probability));
  KINEVO_TRY(
      c.OptionalNumber("curve_crossover_probability", 0, 1, &ga->curve_crossover_probability));
  if (c.Has("mutation")) {
    const JsonCursor m = *c.Member("mutation");
    KINEVO_TRY(m.ExpectKeys({"point_probability", "value_sigma", "time_sigma", "pin_endpoints",
                             "insert_probability", "remove_probability"}));
    KINEVO_TRY(m.OptionalNumber("point_probability", 0, 1, &ga->mutation.point_probability));
    KINEVO_TRY(m.OptionalNumber("value_sigma", 0, 10, &ga->mutation.value_sigma));
    KINEVO_TRY(m.OptionalNumber("time_sigma", 0, 1, &ga->mutation.time_sigma));
    KINEVO_TRY(m.OptionalBool("pin_endpoints", &ga->mutation.pin_endpoints));
    KINEVO_TRY(m.OptionalNumber("insert_probability", 0, 1, &ga->mutation.insert_probability));
    KINEVO_TRY(m.OptionalNumber("remove_probability", 0, 1, &ga->mutation.remove_probability));
  }
  KINEVO_TRY(c.OptionalInteger("elitism", 0, 1000000, &ga->elitism));
  KINEVO_TRY(c.OptionalNumber("replacement_fraction", 0, 1, &ga->replacement_fraction));
  // A whole number up to 2^53, the range in which a double holds every
  // whole number exactly.
  double seed = 1;
  KINEVO_TRY(c.OptionalNumber("seed", 0, 9007199254740992.0, &seed));
  if (seed != std::floor(seed)) return c.ErrorAt("seed", "expected a whole number");
  ga->seed = static_cast<uint64_t>(seed);
  KINEVO_TRY(c.OptionalInteger("threads", 0, 1024, &ga->threads));
  return Status::Ok();
}

}  // namespace

// ---- Settings -> setup: the checks a panel's settings need too ----------------

namespace {

// "" when `name` is a clip of the project animating `character`, else what
// is wrong (the JSON reader prefixes the path, the builder its own name).
std::string ClipProblem(const core::Project& project, const std::string& name,
                        const std::string& character, const core::Clip** out) {
  const int i = project.FindClip(name);
  if (i < 0) return "no clip \"" + name + "\" in the project";
  *out = &project.clips[static_cast<size_t>(i)];
  if ((*out)->character != character) {
    return "clip \"" + name + "\" animates \"" + (*out)->character + "\", not \"" + character +
           "\"";
  }
  return "";
}

std::string CharacterProblem(const core::Project& project, const std::string& character) {
  return project.scene.FindCharacter(character) < 0
             ? "no character \"" + character + "\" in the project"
             : "";
}

std::string ElitismProblem(int elitism, int population) {
  return elitism >= population
             ? "must be smaller than the population (" + std::to_string(population) + ")"
             : "";
}

}  // namespace

void ApplyRootMotion(const core::Skeleton& skeleton, const EvolveSettings::RootMotion& rm,
                     core::Clip& base) {
  const std::string& dof_name = skeleton.Dofs()[static_cast<size_t>(rm.dof)].name;
  auto it = std::find_if(base.channels.begin(), base.channels.end(), [&](const auto& ch) {
    return ch.kind == core::ChannelKind::kDof && ch.target == dof_name;
  });
  if (it == base.channels.end()) {
    base.channels.push_back({dof_name, core::ChannelKind::kDof, {}, {}});
    it = base.channels.end() - 1;
  }
  it->curve.Clear();
  it->curve.set_extrapolation(core::Extrapolation::kLinear);
  it->curve.InsertKey(core::MakeKey(0.0f, 0.0f, core::Interpolation::kLinear));
  it->curve.InsertKey(core::MakeKey(base.duration, static_cast<float>(rm.rate) * base.duration,
                                    core::Interpolation::kLinear));
}

std::vector<int> EvolvedDofs(const EvolveSettings& settings) {
  if (!settings.evolved_dofs.empty()) return settings.evolved_dofs;
  std::vector<int> evolved;
  for (const EvolveSettings::Example& e : settings.examples) {
    for (int d : e.dofs) {
      if (std::find(evolved.begin(), evolved.end(), d) == evolved.end()) evolved.push_back(d);
    }
  }
  return evolved;
}

Expected<EvolveSetup> MakeEvolveSetup(const core::Project& project,
                                      const EvolveSettings& settings) {
  auto fail = [](const std::string& what) { return Status::Error("evolution settings: " + what); };
  if (std::string w = CharacterProblem(project, settings.character); !w.empty()) return fail(w);
  const core::Skeleton& skeleton =
      project.scene.characters[static_cast<size_t>(project.scene.FindCharacter(settings.character))]
          .skeleton;
  auto dof_problem = [&](int d) {
    return d < 0 || d >= skeleton.DofCount()
               ? "DOF " + std::to_string(d) + " is not a DOF of \"" + settings.character + "\""
               : std::string();
  };
  const core::Clip* base_ptr = nullptr;
  if (std::string w = ClipProblem(project, settings.base_clip, settings.character, &base_ptr);
      !w.empty()) {
    return fail("base clip: " + w);
  }
  core::Clip base = *base_ptr;
  for (const EvolveSettings::RootMotion& rm : settings.root_motion) {
    if (std::string w = dof_problem(rm.dof); !w.empty()) return fail("root motion: " + w);
    ApplyRootMotion(skeleton, rm, base);
  }
  if (settings.max_points < 2) return fail("max_points must be >= 2");
  if (settings.examples.empty()) return fail("no example motion");
  std::vector<evolve::ExampleMotion> examples;
  for (const EvolveSettings::Example& e : settings.examples) {
    evolve::ExampleMotion ex;
    if (std::string w = ClipProblem(project, e.clip, settings.character, &ex.clip); !w.empty()) {
      return fail("example: " + w);
    }
    for (int d : e.dofs) {
      if (std::string w = dof_problem(d); !w.empty())
        return fail("example \"" + e.clip + "\": " + w);
    }
    ex.interesting_dofs = e.dofs;
    examples.push_back(std::move(ex));
  }
  const std::vector<int> evolved = EvolvedDofs(settings);
  for (int d : evolved) {
    if (std::string w = dof_problem(d); !w.empty()) return fail("evolved DOFs: " + w);
  }
  if (evolved.empty()) return fail("no DOF is marked interesting");
  if (settings.population < 2) return fail("the population must be >= 2");
  if (std::string w = ElitismProblem(settings.ga.elitism, settings.population); !w.empty()) {
    return fail("elitism " + w);
  }
  if (settings.keep < 1 || settings.keep > settings.population) {
    return fail("keep must be in [1, the population]");
  }
  if (settings.name_prefix.empty()) return fail("the clip name prefix must not be empty");
  if (settings.fitness.empty()) return fail("no fitness term");

  EvolveSetup setup;
  setup.character = settings.character;
  setup.ga = settings.ga;
  setup.generations = settings.generations;
  setup.keep = settings.keep;
  setup.name_prefix = settings.name_prefix;
  setup.ranking = settings.ranking;
  setup.classifier_terms = settings.classifier_terms;
  setup.limits = evolve::GeneLimitsFor(skeleton, evolved, settings.max_points);
  const evolve::SlotChoices choices =
      evolve::MakeSlotChoices(skeleton, base, examples, evolved, settings.max_points);
  evolve::InitialPopulationConfig init;
  init.size = settings.population;
  init.seed = setup.ga.seed;
  setup.initial = evolve::InitialPopulation(choices, setup.limits, init);
  auto problem = evolve::MotionProblem::Make(skeleton, std::move(base), settings.fitness);
  if (!problem.ok()) return problem.status();
  setup.problem = std::move(problem.value());
  return setup;
}

// ---- JSON -> settings ------------------------------------------------------------

Expected<EvolveSetup> MakeEvolveSetup(const core::Project& project, const json& config,
                                      const std::string& source) {
  const JsonCursor c(config, source);
  KINEVO_TRY(c.ExpectKeys({"character",
                           "base_clip",
                           "examples",
                           "evolved_dofs",
                           "max_points",
                           "population",
                           "generations",
                           "variant",
                           "selection",
                           "crossover_probability",
                           "curve_crossover_probability",
                           "mutation",
                           "elitism",
                           "replacement_fraction",
                           "seed",
                           "threads",
                           "keep",
                           "name_prefix",
                           "root_motion",
                           "fitness"}));
  EvolveSettings settings;
  {
    auto character = c.StringAt("character");
    if (!character.ok()) return character.status();
    settings.character = std::move(character).value();
  }
  if (std::string w = CharacterProblem(project, settings.character); !w.empty()) {
    return c.ErrorAt("character", w);
  }
  const core::Skeleton& skeleton =
      project.scene.characters[static_cast<size_t>(project.scene.FindCharacter(settings.character))]
          .skeleton;
  // Member `key` of `obj`: a clip of the character, read into *out.
  auto read_clip = [&](const JsonCursor& obj, std::string_view key, std::string* out) -> Status {
    auto name = obj.StringAt(key);
    if (!name.ok()) return name.status();
    *out = std::move(name).value();
    const core::Clip* clip = nullptr;
    const std::string w = ClipProblem(project, *out, settings.character, &clip);
    return w.empty() ? Status::Ok() : obj.ErrorAt(key, w);
  };
  KINEVO_TRY(read_clip(c, "base_clip", &settings.base_clip));

  if (c.Has("root_motion")) {
    const JsonCursor rm = *c.Member("root_motion");
    KINEVO_TRY(rm.ExpectArray());
    for (size_t i = 0; i < rm.size(); ++i) {
      const JsonCursor ramp_json = rm.Element(i);
      KINEVO_TRY(ramp_json.ExpectKeys({"dof", "rate"}));
      auto dof = ramp_json.Member("dof");
      if (!dof.ok()) return dof.status();
      EvolveSettings::RootMotion ramp;
      KINEVO_TRY(ReadDof(*dof, skeleton, &ramp.dof));
      KINEVO_TRY(ramp_json.OptionalNumber("rate", kAnyLow, kAnyHigh, &ramp.rate));
      settings.root_motion.push_back(ramp);
    }
  }

  KINEVO_TRY(c.OptionalInteger("max_points", 2, 1000, &settings.max_points));
  if (!c.Has("examples") || !config["examples"].is_array() || config["examples"].empty()) {
    return c.ErrorAt("examples", "expected a non-empty array of {\"clip\", \"dofs\"}");
  }
  const JsonCursor examples = *c.Member("examples");
  for (size_t i = 0; i < examples.size(); ++i) {
    const JsonCursor e = examples.Element(i);
    KINEVO_TRY(e.ExpectKeys({"clip", "dofs"}));
    EvolveSettings::Example ex;
    KINEVO_TRY(read_clip(e, "clip", &ex.clip));
    if (auto dofs = e.Member("dofs"); !dofs.ok()) return dofs.status();
    KINEVO_TRY(ReadDofList(e, "dofs", skeleton, &ex.dofs));
    settings.examples.push_back(std::move(ex));
  }
  KINEVO_TRY(ReadDofList(c, "evolved_dofs", skeleton, &settings.evolved_dofs));
  const std::vector<int> evolved = EvolvedDofs(settings);
  if (evolved.empty()) return c.ErrorAt("examples", "no DOF is marked interesting");

  KINEVO_TRY(c.OptionalInteger("population", 2, 1000000, &settings.population));
  KINEVO_TRY(c.OptionalInteger("generations", 0, 1000000, &settings.generations));
  KINEVO_TRY(ReadGa(c, &settings.ga));
  if (std::string w = ElitismProblem(settings.ga.elitism, settings.population); !w.empty()) {
    return c.ErrorAt("elitism", w);
  }
  KINEVO_TRY(c.OptionalInteger("keep", 1, settings.population, &settings.keep));
  KINEVO_TRY(c.OptionalString("name_prefix", &settings.name_prefix));
  if (settings.name_prefix.empty()) return c.ErrorAt("name_prefix", "must not be empty");

  if (!c.Has("fitness") || !config["fitness"].is_array() || config["fitness"].empty()) {
    return c.ErrorAt("fitness", "expected a non-empty array of terms");
  }
  const JsonCursor fitness = *c.Member("fitness");
  for (size_t i = 0; i < fitness.size(); ++i) {
    const JsonCursor t = fitness.Element(i);
    KINEVO_TRY(t.ExpectObject());
    double weight = 1.0;
    KINEVO_TRY(t.OptionalNumber("weight", kAnyLow, kAnyHigh, &weight));
    if (t.value().contains("term") && t.value()["term"] == "ranking") {
      // The user's ranking: one object the session re-ranks between steps.
      KINEVO_TRY(t.ExpectKeys({"term", "weight"}));
      if (settings.ranking != nullptr) return t.Error("a second ranking term");
      settings.ranking = std::make_shared<evolve::RankingTerm>();
      settings.fitness.Add(settings.ranking, weight);
      continue;
    }
    auto term = MakeTerm(t, project, settings.character, skeleton, evolved,
                         std::filesystem::path(source).parent_path());
    if (!term.ok()) return term.status();
    if (auto c = std::dynamic_pointer_cast<const ClassifierTerm>(term.value())) {
      settings.classifier_terms.push_back(std::move(c));
    }
    settings.fitness.Add(std::move(term.value()), weight);
  }

  // Everything the builder checks was checked above with its JSON path; what
  // is left is the problem's own validation (a term against the skeleton).
  auto setup = MakeEvolveSetup(project, settings);
  if (!setup.ok()) return c.Error(setup.message());
  // The config as the evolution document keeps it: a relative model file
  // made absolute, since the document is later read from the project, not
  // from beside the config.
  setup->config = config;
  const std::filesystem::path config_dir = std::filesystem::path(source).parent_path();
  for (auto& term : setup->config["fitness"]) {
    if (term.value("term", "") != "classifier" || !term.contains("model")) continue;
    const std::filesystem::path model(term["model"].get<std::string>());
    if (term["model"] != "project" && model.is_relative() && !config_dir.empty()) {
      term["model"] = std::filesystem::absolute(config_dir / model).lexically_normal().string();
    }
  }
  return setup;
}

Expected<EvolveSetup> LoadEvolveSetup(const core::Project& project, const std::string& path) {
  auto text = core::ReadFile(path, size_t{16} << 20);
  if (!text.ok()) return text.status();
  auto config = core::ParseJson(text.value(), path);
  if (!config.ok()) return config.status();
  return MakeEvolveSetup(project, *config, path);
}

}  // namespace kinevo::session

namespace kinevo::session {

Expected<ModelSpaceBox> PropInModelSpace(const core::Project& project, const std::string& character,
                                         const std::string& prop) {
  const core::Scene& scene = project.scene;
  const int c = scene.FindCharacter(character);
  if (c < 0) return Status::Error("no character \"" + character + "\" in the scene");
  const core::Prop* found = nullptr;
  for (const core::Prop& p : scene.props) {
    if (p.name == prop) found = &p;
  }
  if (found == nullptr) return Status::Error("no prop \"" + prop + "\" in the scene");
  const std::vector<glm::mat4> world = scene.WorldMatrices();
  const int cn = scene.characters[static_cast<size_t>(c)].node;
  const glm::mat4 to_model =
      cn >= 0 ? glm::inverse(world[static_cast<size_t>(cn)]) : glm::mat4(1.0f);
  if (found->node < 0) return Status::Error("prop \"" + prop + "\" has no node");
  const glm::mat4 m = to_model * world[static_cast<size_t>(found->node)];
  ModelSpaceBox box;
  box.center = glm::vec3(m[3]);
  // Boxes are axis-aligned in the fitness terms: the extents scale with the
  // node's (and character's) scale; a rotation of the prop is not followed.
  const glm::vec3 scale(glm::length(glm::vec3(m[0])), glm::length(glm::vec3(m[1])),
                        glm::length(glm::vec3(m[2])));
  box.size = found->size * scale;
  return box;
}

}  // namespace kinevo::session
