#include "session/evolution/evolve_setup.h"

// Section index: Reader (values with their JSON path), MakeTerm (the fitness
// term factory), ReadGa (the GA settings); settings -> setup (the checks
// shared with the JSON reader, the root-motion ramp, MakeEvolveSetup from
// EvolveSettings); JSON -> settings (MakeEvolveSetup from JSON,
// LoadEvolveSetup).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/project/project_io.h"
#include "evolve/fitness/terms.h"
#include "evolve/genome/genome_clip.h"
#include "evolve/population/examples.h"
#include "evolve/population/initial.h"
#include "session/evolution/classifier_term.h"

namespace kinevo::session {
namespace {

using core::Expected;
using core::Status;
using nlohmann::json;

// Reads values out of the config, building messages "FILE /a/2/b: ...".
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  Status Fail(const std::string& path, const std::string& what) const {
    return Status::Error(source_ + " " + (path.empty() ? "/" : path) + ": " + what);
  }

  static std::string TypeName(const json& v) { return v.type_name(); }

  // An optional member: absent leaves *out unchanged.
  Status Number(const json& obj, const std::string& path, const char* key, double* out,
                double lo = -1e300, double hi = 1e300) const {
    if (!obj.contains(key)) return Status::Ok();
    const json& v = obj[key];
    const std::string p = path + "/" + key;
    if (!v.is_number()) return Fail(p, "expected a number, got " + TypeName(v));
    const double d = v.get<double>();
    if (!(d >= lo && d <= hi)) {
      std::ostringstream s;
      s << "expected a number in [" << lo << ", " << hi << "], got " << d;
      return Fail(p, s.str());
    }
    *out = d;
    return Status::Ok();
  }
  Status Int(const json& obj, const std::string& path, const char* key, int* out, int lo,
             int hi) const {
    if (!obj.contains(key)) return Status::Ok();
    const json& v = obj[key];
    const std::string p = path + "/" + key;
    if (!v.is_number_integer()) return Fail(p, "expected an integer, got " + TypeName(v));
    const long long i = v.get<long long>();
    if (i < lo || i > hi) {
      return Fail(p, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                         "], got " + std::to_string(i));
    }
    *out = static_cast<int>(i);
    return Status::Ok();
  }
  Status String(const json& obj, const std::string& path, const char* key, std::string* out,
                bool required) const {
    if (!obj.contains(key)) {
      return required ? Fail(path, std::string("missing \"") + key + "\"") : Status::Ok();
    }
    const json& v = obj[key];
    if (!v.is_string()) return Fail(path + "/" + key, "expected a string, got " + TypeName(v));
    *out = v.get<std::string>();
    return Status::Ok();
  }
  Status Bool(const json& obj, const std::string& path, const char* key, bool* out) const {
    if (!obj.contains(key)) return Status::Ok();
    const json& v = obj[key];
    if (!v.is_boolean())
      return Fail(path + "/" + key, "expected true or false, got " + TypeName(v));
    *out = v.get<bool>();
    return Status::Ok();
  }
  Status Vec3(const json& obj, const std::string& path, const char* key, glm::vec3* out,
              bool required) const {
    if (!obj.contains(key)) {
      return required ? Fail(path, std::string("missing \"") + key + "\"") : Status::Ok();
    }
    const json& v = obj[key];
    const std::string p = path + "/" + key;
    if (!v.is_array() || v.size() != 3) return Fail(p, "expected an array of 3 numbers");
    for (int i = 0; i < 3; ++i) {
      if (!v[i].is_number()) {
        return Fail(p + "/" + std::to_string(i), "expected a number, got " + TypeName(v[i]));
      }
      (*out)[i] = v[i].get<float>();
    }
    return Status::Ok();
  }
  Status Object(const json& v, const std::string& path) const {
    return v.is_object() ? Status::Ok() : Fail(path, "expected an object, got " + TypeName(v));
  }
  // Rejects members not in `known`, so a misspelt key is not silently ignored.
  Status Keys(const json& obj, const std::string& path,
              std::initializer_list<std::string_view> known) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (std::find(known.begin(), known.end(), it.key()) == known.end()) {
        return Fail(path + "/" + it.key(), "unknown key");
      }
    }
    return Status::Ok();
  }

  Status Dof(const json& v, const std::string& path, const core::Skeleton& s, int* out) const {
    if (!v.is_string()) return Fail(path, "expected a DOF name, got " + TypeName(v));
    *out = s.FindDof(v.get<std::string>());
    if (*out < 0) return Fail(path, "no DOF \"" + v.get<std::string>() + "\" in the character");
    return Status::Ok();
  }
  Status DofList(const json& obj, const std::string& path, const char* key, const core::Skeleton& s,
                 std::vector<int>* out) const {
    if (!obj.contains(key)) return Status::Ok();
    const json& v = obj[key];
    const std::string p = path + "/" + key;
    if (!v.is_array()) return Fail(p, "expected an array of DOF names");
    out->clear();
    for (size_t i = 0; i < v.size(); ++i) {
      int d = -1;
      if (Status st = Dof(v[i], p + "/" + std::to_string(i), s, &d); !st.ok()) return st;
      out->push_back(d);
    }
    return Status::Ok();
  }
  // {"joint": NAME, "offset": [x, y, z]} members of a term.
  Status Effector(const json& v, const std::string& path, const core::Skeleton& s,
                  evolve::EffectorPoint* out) const {
    std::string name;
    if (Status st = String(v, path, "joint", &name, true); !st.ok()) return st;
    out->joint = s.FindJoint(name);
    if (out->joint < 0) return Fail(path + "/joint", "no joint \"" + name + "\" in the character");
    return Vec3(v, path, "offset", &out->offset, false);
  }
  Status BoxOf(const json& v, const std::string& path, evolve::Box* out) const {
    if (!v.contains("box")) return Fail(path, "missing \"box\"");
    const json& b = v["box"];
    const std::string p = path + "/box";
    if (Status st = Object(b, p); !st.ok()) return st;
    if (Status st = Keys(b, p, {"center", "size"}); !st.ok()) return st;
    if (Status st = Vec3(b, p, "center", &out->center, true); !st.ok()) return st;
    if (Status st = Vec3(b, p, "size", &out->size, true); !st.ok()) return st;
    if (!(out->size.x > 0 && out->size.y > 0 && out->size.z > 0)) {
      return Fail(p + "/size", "every extent must be > 0");
    }
    return Status::Ok();
  }

 private:
  std::string source_;
};

#define KINEVO_TRY(expr)                            \
  do {                                              \
    if (Status st_ = (expr); !st_.ok()) return st_; \
  } while (0)

Expected<std::shared_ptr<const evolve::FitnessTerm>> MakeTerm(
    const Reader& r, const json& v, const std::string& path, const std::string& character,
    const core::Skeleton& s, std::span<const int> evolved,
    const std::filesystem::path& config_dir) {
  std::string kind;
  KINEVO_TRY(r.String(v, path, "term", &kind, true));
  const glm::vec3 default_up{0.0f, 1.0f, 0.0f};
  if (kind == "max_height") {
    KINEVO_TRY(r.Keys(v, path, {"term", "weight", "joint", "offset", "up"}));
    evolve::EffectorPoint e;
    glm::vec3 up = default_up;
    KINEVO_TRY(r.Effector(v, path, s, &e));
    KINEVO_TRY(r.Vec3(v, path, "up", &up, false));
    return std::shared_ptr<const evolve::FitnessTerm>(
        std::make_shared<evolve::MaxHeightTerm>(e, up));
  }
  if (kind == "target_distance") {
    KINEVO_TRY(r.Keys(v, path, {"term", "weight", "joint", "offset", "target", "aggregate"}));
    evolve::EffectorPoint e;
    glm::vec3 target{0.0f};
    std::string agg = "mean";
    KINEVO_TRY(r.Effector(v, path, s, &e));
    KINEVO_TRY(r.Vec3(v, path, "target", &target, true));
    KINEVO_TRY(r.String(v, path, "aggregate", &agg, false));
    using A = evolve::TargetDistanceTerm::Aggregate;
    A a = A::kMean;
    if (agg == "min") {
      a = A::kMin;
    } else if (agg == "final") {
      a = A::kFinal;
    } else if (agg != "mean") {
      return r.Fail(path + "/aggregate",
                    "expected \"mean\", \"min\" or \"final\", got \"" + agg + "\"");
    }
    return std::shared_ptr<const evolve::FitnessTerm>(
        std::make_shared<evolve::TargetDistanceTerm>(e, target, a));
  }
  if (kind == "box_hits") {
    KINEVO_TRY(r.Keys(v, path, {"term", "weight", "joints", "box"}));
    if (!v.contains("joints") || !v["joints"].is_array() || v["joints"].empty()) {
      return r.Fail(path + "/joints", "expected a non-empty array of joints");
    }
    std::vector<evolve::EffectorPoint> foot;
    for (size_t i = 0; i < v["joints"].size(); ++i) {
      const json& j = v["joints"][i];
      const std::string p = path + "/joints/" + std::to_string(i);
      evolve::EffectorPoint e;
      if (j.is_string()) {
        e.joint = s.FindJoint(j.get<std::string>());
        if (e.joint < 0) return r.Fail(p, "no joint \"" + j.get<std::string>() + "\"");
      } else {
        KINEVO_TRY(r.Object(j, p));
        KINEVO_TRY(r.Effector(j, p, s, &e));
      }
      foot.push_back(e);
    }
    evolve::Box box;
    KINEVO_TRY(r.BoxOf(v, path, &box));
    return std::shared_ptr<const evolve::FitnessTerm>(
        std::make_shared<evolve::BoxHitsTerm>(std::move(foot), box));
  }
  if (kind == "box_avoidance") {
    KINEVO_TRY(r.Keys(v, path, {"term", "weight", "box", "bone_samples"}));
    evolve::Box box;
    int samples = 3;
    KINEVO_TRY(r.BoxOf(v, path, &box));
    KINEVO_TRY(r.Int(v, path, "bone_samples", &samples, 0, 100));
    return std::shared_ptr<const evolve::FitnessTerm>(
        std::make_shared<evolve::BoxAvoidanceTerm>(box, samples));
  }
  if (kind == "kick_duration") {
    KINEVO_TRY(r.Keys(v, path, {"term", "weight", "joint", "offset", "height", "up"}));
    evolve::EffectorPoint e;
    double height = 0.0;
    glm::vec3 up = default_up;
    KINEVO_TRY(r.Effector(v, path, s, &e));
    if (!v.contains("height")) return r.Fail(path, "missing \"height\"");
    KINEVO_TRY(r.Number(v, path, "height", &height));
    KINEVO_TRY(r.Vec3(v, path, "up", &up, false));
    return std::shared_ptr<const evolve::FitnessTerm>(
        std::make_shared<evolve::KickDurationTerm>(e, static_cast<float>(height), up));
  }
  if (kind == "joint_limits" || kind == "jerk") {
    KINEVO_TRY(r.Keys(v, path, {"term", "weight", "dofs"}));
    std::vector<int> dofs;
    KINEVO_TRY(r.DofList(v, path, "dofs", s, &dofs));
    if (kind == "jerk" && dofs.empty()) dofs.assign(evolved.begin(), evolved.end());
    if (kind == "jerk") {
      return std::shared_ptr<const evolve::FitnessTerm>(std::make_shared<evolve::JerkTerm>(dofs));
    }
    return std::shared_ptr<const evolve::FitnessTerm>(
        std::make_shared<evolve::JointLimitTerm>(dofs));
  }
  if (kind == "classifier") {
    KINEVO_TRY(r.Keys(v, path, {"term", "weight", "model", "label", "mode", "section"}));
    std::string model, label, mode = "must_be", section;
    KINEVO_TRY(r.String(v, path, "model", &model, true));
    KINEVO_TRY(r.String(v, path, "label", &label, true));
    KINEVO_TRY(r.String(v, path, "mode", &mode, false));
    KINEVO_TRY(r.String(v, path, "section", &section, false));
    if (mode != "must_be" && mode != "must_not_be") {
      return r.Fail(path + "/mode",
                    "expected \"must_be\" or \"must_not_be\", got \"" + mode + "\"");
    }
    // A relative model path is relative to the config file.
    std::filesystem::path model_path(model);
    if (model_path.is_relative() && !config_dir.empty()) model_path = config_dir / model_path;
    auto term = ClassifierTerm::Load(
        model_path.string(), label,
        mode == "must_be" ? ClassifierTerm::Mode::kMustBe : ClassifierTerm::Mode::kMustNotBe,
        section, character, s);
    if (!term.ok()) return r.Fail(path, term.message());
    return std::shared_ptr<const evolve::FitnessTerm>(std::move(term.value()));
  }
  return r.Fail(path + "/term", "unknown term \"" + kind +
                                    "\" (max_height, target_distance, box_hits, box_avoidance, "
                                    "kick_duration, joint_limits, jerk, classifier)");
}

Status ReadGa(const Reader& r, const json& c, evolve::GaConfig* ga) {
  std::string variant = "simple";
  KINEVO_TRY(r.String(c, "", "variant", &variant, false));
  if (variant == "simple") {
    ga->variant = evolve::GaVariant::kSimple;
  } else if (variant == "steady_state") {
    ga->variant = evolve::GaVariant::kSteadyState;
  } else {
    return r.Fail("/variant", "expected \"simple\" or \"steady_state\", got \"" + variant + "\"");
  }
  if (c.contains("selection")) {
    const json& sel = c["selection"];
    KINEVO_TRY(r.Object(sel, "/selection"));
    KINEVO_TRY(r.Keys(sel, "/selection", {"method", "tournament_size", "rank_pressure"}));
    std::string method = "tournament";
    KINEVO_TRY(r.String(sel, "/selection", "method", &method, false));
    if (method == "tournament") {
      ga->selection.method = evolve::SelectionMethod::kTournament;
    } else if (method == "roulette") {
      ga->selection.method = evolve::SelectionMethod::kRoulette;
    } else if (method == "rank") {
      ga->selection.method = evolve::SelectionMethod::kRank;
    } else {
      return r.Fail("/selection/method",
                    "expected \"tournament\", \"roulette\" or \"rank\", got \"" + method + "\"");
    }
    KINEVO_TRY(
        r.Int(sel, "/selection", "tournament_size", &ga->selection.tournament_size, 1, 1000));
    KINEVO_TRY(r.Number(sel, "/selection", "rank_pressure", &ga->selection.rank_pressure, 1, 2));
  }
  KINEVO_TRY(r.Number(c, "", "crossover_probability", &ga->crossover_probability, 0, 1));
  KINEVO_TRY(
      r.Number(c, "", "curve_crossover_probability", &ga->curve_crossover_probability, 0, 1));
  if (c.contains("mutation")) {
    const json& m = c["mutation"];
    KINEVO_TRY(r.Object(m, "/mutation"));
    KINEVO_TRY(r.Keys(m, "/mutation",
                      {"point_probability", "value_sigma", "time_sigma", "pin_endpoints",
                       "insert_probability", "remove_probability"}));
    KINEVO_TRY(
        r.Number(m, "/mutation", "point_probability", &ga->mutation.point_probability, 0, 1));
    KINEVO_TRY(r.Number(m, "/mutation", "value_sigma", &ga->mutation.value_sigma, 0, 10));
    KINEVO_TRY(r.Number(m, "/mutation", "time_sigma", &ga->mutation.time_sigma, 0, 1));
    KINEVO_TRY(r.Bool(m, "/mutation", "pin_endpoints", &ga->mutation.pin_endpoints));
    KINEVO_TRY(
        r.Number(m, "/mutation", "insert_probability", &ga->mutation.insert_probability, 0, 1));
    KINEVO_TRY(
        r.Number(m, "/mutation", "remove_probability", &ga->mutation.remove_probability, 0, 1));
  }
  KINEVO_TRY(r.Int(c, "", "elitism", &ga->elitism, 0, 1000000));
  KINEVO_TRY(r.Number(c, "", "replacement_fraction", &ga->replacement_fraction, 0, 1));
  double seed = 1;
  KINEVO_TRY(r.Number(c, "", "seed", &seed, 0, 9007199254740992.0));
  if (seed != std::floor(seed)) return r.Fail("/seed", "expected a whole number");
  ga->seed = static_cast<uint64_t>(seed);
  KINEVO_TRY(r.Int(c, "", "threads", &ga->threads, 0, 1024));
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
    base.channels.push_back({dof_name, core::ChannelKind::kDof, {}});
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

Expected<EvolveSetup> MakeEvolveSetup(const core::Project& project, const json& c,
                                      const std::string& source) {
  const Reader r(source);
  KINEVO_TRY(r.Object(c, ""));
  KINEVO_TRY(r.Keys(c, "",
                    {"character",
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
  KINEVO_TRY(r.String(c, "", "character", &settings.character, true));
  if (std::string w = CharacterProblem(project, settings.character); !w.empty()) {
    return r.Fail("/character", w);
  }
  const core::Skeleton& skeleton =
      project.scene.characters[static_cast<size_t>(project.scene.FindCharacter(settings.character))]
          .skeleton;
  auto clip_of = [&](const std::string& name, const std::string& path) -> Status {
    const core::Clip* clip = nullptr;
    const std::string w = ClipProblem(project, name, settings.character, &clip);
    return w.empty() ? Status::Ok() : r.Fail(path, w);
  };
  KINEVO_TRY(r.String(c, "", "base_clip", &settings.base_clip, true));
  KINEVO_TRY(clip_of(settings.base_clip, "/base_clip"));

  if (c.contains("root_motion")) {
    const json& rm = c["root_motion"];
    if (!rm.is_array()) return r.Fail("/root_motion", "expected an array");
    for (size_t i = 0; i < rm.size(); ++i) {
      const std::string p = "/root_motion/" + std::to_string(i);
      KINEVO_TRY(r.Object(rm[i], p));
      KINEVO_TRY(r.Keys(rm[i], p, {"dof", "rate"}));
      if (!rm[i].contains("dof")) return r.Fail(p, "missing \"dof\"");
      EvolveSettings::RootMotion ramp;
      KINEVO_TRY(r.Dof(rm[i]["dof"], p + "/dof", skeleton, &ramp.dof));
      KINEVO_TRY(r.Number(rm[i], p, "rate", &ramp.rate));
      settings.root_motion.push_back(ramp);
    }
  }

  KINEVO_TRY(r.Int(c, "", "max_points", &settings.max_points, 2, 1000));
  if (!c.contains("examples") || !c["examples"].is_array() || c["examples"].empty()) {
    return r.Fail("/examples", "expected a non-empty array of {\"clip\", \"dofs\"}");
  }
  for (size_t i = 0; i < c["examples"].size(); ++i) {
    const json& e = c["examples"][i];
    const std::string p = "/examples/" + std::to_string(i);
    KINEVO_TRY(r.Object(e, p));
    KINEVO_TRY(r.Keys(e, p, {"clip", "dofs"}));
    EvolveSettings::Example ex;
    KINEVO_TRY(r.String(e, p, "clip", &ex.clip, true));
    KINEVO_TRY(clip_of(ex.clip, p + "/clip"));
    if (!e.contains("dofs")) return r.Fail(p, "missing \"dofs\"");
    KINEVO_TRY(r.DofList(e, p, "dofs", skeleton, &ex.dofs));
    settings.examples.push_back(std::move(ex));
  }
  if (c.contains("evolved_dofs")) {
    KINEVO_TRY(r.DofList(c, "", "evolved_dofs", skeleton, &settings.evolved_dofs));
  }
  const std::vector<int> evolved = EvolvedDofs(settings);
  if (evolved.empty()) return r.Fail("/examples", "no DOF is marked interesting");

  KINEVO_TRY(r.Int(c, "", "population", &settings.population, 2, 1000000));
  KINEVO_TRY(r.Int(c, "", "generations", &settings.generations, 0, 1000000));
  KINEVO_TRY(ReadGa(r, c, &settings.ga));
  if (std::string w = ElitismProblem(settings.ga.elitism, settings.population); !w.empty()) {
    return r.Fail("/elitism", w);
  }
  KINEVO_TRY(r.Int(c, "", "keep", &settings.keep, 1, settings.population));
  KINEVO_TRY(r.String(c, "", "name_prefix", &settings.name_prefix, false));
  if (settings.name_prefix.empty()) return r.Fail("/name_prefix", "must not be empty");

  if (!c.contains("fitness") || !c["fitness"].is_array() || c["fitness"].empty()) {
    return r.Fail("/fitness", "expected a non-empty array of terms");
  }
  for (size_t i = 0; i < c["fitness"].size(); ++i) {
    const json& t = c["fitness"][i];
    const std::string p = "/fitness/" + std::to_string(i);
    KINEVO_TRY(r.Object(t, p));
    double weight = 1.0;
    KINEVO_TRY(r.Number(t, p, "weight", &weight));
    auto term = MakeTerm(r, t, p, settings.character, skeleton, evolved,
                         std::filesystem::path(source).parent_path());
    if (!term.ok()) return core::Status::Error(term.message());
    settings.fitness.Add(std::move(term.value()), weight);
  }

  // Everything the builder checks was checked above with its JSON path; what
  // is left is the problem's own validation (a term against the skeleton).
  auto setup = MakeEvolveSetup(project, settings);
  if (!setup.ok()) return r.Fail("", setup.message());
  return setup;
}

Expected<EvolveSetup> LoadEvolveSetup(const core::Project& project, const std::string& path) {
  auto text = core::ReadFile(path, size_t{16} << 20);
  if (!text.ok()) return text.status();
  json config = json::parse(text.value(), nullptr, /*allow_exceptions=*/false);
  if (config.is_discarded()) return Status::Error(path + ": not valid JSON");
  return MakeEvolveSetup(project, config, path);
}

}  // namespace kinevo::session
