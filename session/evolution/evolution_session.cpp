#include "session/evolution/evolution_session.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "core/base/unique_name.h"
#include "evolve/genome/genome_clip.h"
#include "learn/classifier/motion_classifier.h"
#include "session/evolution/classifier_term.h"

namespace kinevo::session {

std::vector<evolve::Individual> SortBestFirst(std::vector<evolve::Individual> population) {
  auto key = [](double f) { return std::isfinite(f) ? f : -INFINITY; };
  std::stable_sort(population.begin(), population.end(), [&](const auto& a, const auto& b) {
    if (key(a.fitness) != key(b.fitness)) return key(a.fitness) > key(b.fitness);
    return a.id < b.id;
  });
  return population;
}

EvolutionSession::EvolutionSession(EvolveSetup setup) : setup_(std::move(setup)) {
  document_.config = setup_.config;
}

core::Expected<EvolutionSession> EvolutionSession::FromConfig(const core::Project& project,
                                                              const nlohmann::json& config,
                                                              const std::string& source) {
  auto setup = MakeEvolveSetup(project, config, source);
  if (!setup.ok()) return setup.status();
  return EvolutionSession(std::move(setup).value());
}

core::Expected<EvolutionSession> EvolutionSession::FromDocument(const core::Project& project,
                                                                EvolutionDocument document,
                                                                const std::string& source,
                                                                int record) {
  if (document.records.empty()) return core::Status::Error(source + ": no generation recorded");
  if (record < 0) record = document.current;
  if (record < 0 || static_cast<size_t>(record) >= document.records.size()) {
    return core::Status::Error(source + ": no record " + std::to_string(record) + " (it holds " +
                               std::to_string(document.records.size()) + ")");
  }
  // Model files in a document are absolute (MakeEvolveSetup stores them so);
  // one written by hand relative is taken from the working directory, not
  // from the made-up folder of `source`.
  for (auto& term : document.config["fitness"]) {
    if (!term.is_object() || !term.contains("model") || !term["model"].is_string()) continue;
    const std::filesystem::path model(term["model"].get<std::string>());
    if (term["model"] != "project" && model.is_relative()) {
      term["model"] = std::filesystem::absolute(model).lexically_normal().string();
    }
  }
  auto setup = MakeEvolveSetup(project, document.config, source + " /config");
  if (!setup.ok()) return setup.status();
  EvolutionSession session(std::move(setup).value());
  if (core::Status st = session.Validate(); !st.ok())
    return core::Status::Error(source + ": " + st.message());
  // The genes' DOFs must be the config's evolved DOFs, slot by slot.
  const EvolveSetup& s = session.setup();
  for (size_t r = 0; r < document.records.size(); ++r) {
    const evolve::Genome& g = document.records[r].population.front().genome;
    bool same = g.genes.size() == s.initial.front().genes.size();
    for (size_t k = 0; same && k < g.genes.size(); ++k) {
      same = g.genes[k].dof == s.initial.front().genes[k].dof;
    }
    if (!same) {
      return core::Status::Error(source + " /generations/" + std::to_string(r) +
                                 ": its genes do not animate the config's evolved DOFs");
    }
  }
  session.ga_ = std::make_unique<evolve::GeneticAlgorithm>(s.ga, s.limits,
                                                           evolve::MakeEvaluatorFactory(s.problem));
  session.document_ = std::move(document);
  session.document_.config = s.config;
  for (size_t r = 0; r < session.document_.records.size(); ++r) {
    const EvolutionRecord& rec = session.document_.records[r];
    std::vector<evolve::Individual> population = rec.population;
    if (core::Status st = session.ga_->Restore(std::move(population), rec.generation, rec.next_id);
        !st.ok()) {
      return core::Status::Error(source + " /generations/" + std::to_string(r) + ": " +
                                 st.message());
    }
  }
  if (core::Status st = session.GoTo(record); !st.ok()) return st;
  return session;
}
EvolutionSession::~EvolutionSession() = default;
EvolutionSession::EvolutionSession(EvolutionSession&&) noexcept = default;
EvolutionSession& EvolutionSession::operator=(EvolutionSession&&) noexcept = default;

core::Status EvolutionSession::Validate() const {
  const EvolveSetup& s = setup_;
  auto fail = [](const std::string& what) {
    return core::Status::Error("evolution setup: " + what);
  };
  if (s.character.empty()) return fail("no character");
  if (s.problem == nullptr) return fail("no motion problem (skeleton, base motion, fitness)");
  if (s.limits.empty()) return fail("no evolved DOF");
  if (s.initial.size() < 2) {
    return fail("the initial population holds " + std::to_string(s.initial.size()) +
                " genome(s), at least 2 are needed");
  }
  for (size_t i = 0; i < s.initial.size(); ++i) {
    if (s.initial[i].genes.size() != s.limits.size()) {
      return fail("initial genome " + std::to_string(i) + " has " +
                  std::to_string(s.initial[i].genes.size()) +
                  " genes, expected one per evolved DOF (" + std::to_string(s.limits.size()) + ")");
    }
  }
  if (s.ga.elitism < 0 || static_cast<size_t>(s.ga.elitism) >= s.initial.size()) {
    return fail("elitism " + std::to_string(s.ga.elitism) +
                " must be >= 0 and smaller than the population (" +
                std::to_string(s.initial.size()) + ")");
  }
  if (s.generations < 0) return fail("generations must be >= 0");
  if (s.keep < 1) return fail("keep must be >= 1");
  if (s.name_prefix.empty()) return fail("the clip name prefix must not be empty");
  return core::Status::Ok();
}

core::Status EvolutionSession::Start() {
  if (core::Status st = Validate(); !st.ok()) return st;
  auto ga = std::make_unique<evolve::GeneticAlgorithm>(
      setup_.ga, setup_.limits, evolve::MakeEvaluatorFactory(setup_.problem));
  if (setup_.ranking != nullptr) setup_.ranking->Clear();
  if (core::Status st = ga->Initialize(setup_.initial); !st.ok()) return st;
  ga_ = std::move(ga);
  document_.records.clear();
  document_.current = -1;
  record_text_.clear();
  record_stale_.clear();
  RecordGeneration(-1, 0);
  Publish();
  return core::Status::Ok();
}

evolve::GenerationStats EvolutionSession::Step() {
  const int from = document_.current;
  const int branch = BranchForStep(document_, from);
  // Branch 0 is the plain run; branch b breeds from the seed's salted
  // streams, so two branches of one record differ even with equal rankings.
  ga_->SetStreamSalt(static_cast<uint64_t>(branch));
  ga_->SetParents(document_.records[static_cast<size_t>(from)].parents);
  ga_->Step();
  // The new children are unranked; the ranking term forgets the old ids
  // (no re-evaluation: the carried-over elites keep the fitness they had).
  if (setup_.ranking != nullptr) setup_.ranking->Clear();
  RecordGeneration(from, branch);
  Publish();
  return ga_->Stats();
}

int EvolutionSession::Run(const evolve::ProgressCallback& progress) {
  int done = 0;
  while (ga_->generation() < setup_.generations) {
    // As GeneticAlgorithm::Run: the run that stops consumes the request.
    if (ga_->CancelRequested()) {
      ga_->ClearCancel();
      break;
    }
    const evolve::GenerationStats stats = Step();
    ++done;
    if (progress && !progress(stats)) break;
  }
  return done;
}

void EvolutionSession::Publish() {
  EvolutionProgress progress{ga_->Stats(), SortedPopulation()};
  std::lock_guard<std::mutex> lock(latest_->mutex);
  latest_->progress = std::move(progress);
}

EvolutionProgress EvolutionSession::Latest() const {
  std::lock_guard<std::mutex> lock(latest_->mutex);
  return latest_->progress;
}

void EvolutionSession::RequestCancel() {
  if (ga_ != nullptr) ga_->RequestCancel();
}

void EvolutionSession::ClearCancel() {
  if (ga_ != nullptr) ga_->ClearCancel();
}

void EvolutionSession::RecordGeneration(int parent, int branch) {
  EvolutionRecord r;
  r.parent = parent;
  r.generation = ga_->generation();
  r.next_id = ga_->next_id();
  r.branch = branch;
  r.population = ga_->population();
  r.stats = ga_->Stats();
  // Filled by RecordClassScore: a second classification pass here would
  // double a classifier-constrained generation's cost for every front end.
  r.class_score = std::numeric_limits<double>::quiet_NaN();
  document_.records.push_back(std::move(r));
  document_.current = static_cast<int>(document_.records.size()) - 1;
}

core::Status EvolutionSession::GoTo(int record) {
  if (ga_ == nullptr) return core::Status::Error("evolution session: not started");
  if (record < 0 || static_cast<size_t>(record) >= document_.records.size()) {
    return core::Status::Error("evolution session: no record " + std::to_string(record));
  }
  const EvolutionRecord& r = document_.records[static_cast<size_t>(record)];
  if (core::Status st = ga_->Restore(r.population, r.generation, r.next_id); !st.ok()) return st;
  document_.current = record;
  // The stored fitness already holds the record's ranking; the term gets it
  // back for the candidates a later re-ranking re-evaluates.
  if (setup_.ranking != nullptr) setup_.ranking->SetRanking(r.ranking);
  Publish();
  return core::Status::Ok();
}

void EvolutionSession::RecordClassScore(double score) {
  if (document_.current >= 0) {
    document_.records[static_cast<size_t>(document_.current)].class_score = score;
    Touch(document_.current);
  }
}

void EvolutionSession::Touch(int record) const {
  if (record >= 0 && static_cast<size_t>(record) < record_stale_.size()) {
    record_stale_[static_cast<size_t>(record)] = true;
  }
}

std::string EvolutionSession::DocumentText() const {
  const size_t n = document_.records.size();
  if (record_text_.size() > n) {
    record_text_.clear();
    record_stale_.clear();
  }
  record_text_.resize(n);
  record_stale_.resize(n, true);
  for (size_t r = 0; r < n; ++r) {
    if (!record_stale_[r]) continue;
    record_text_[r] = EvolutionRecordToText(document_.records[r]);
    record_stale_[r] = false;
  }
  return EvolutionDocumentToText(document_, record_text_);
}

const std::vector<uint64_t>& EvolutionSession::ranking() const {
  static const std::vector<uint64_t> kNone;
  if (document_.current < 0) return kNone;
  return document_.records[static_cast<size_t>(document_.current)].ranking;
}

const std::vector<uint64_t>& EvolutionSession::parents() const {
  static const std::vector<uint64_t> kNone;
  if (document_.current < 0) return kNone;
  return document_.records[static_cast<size_t>(document_.current)].parents;
}

namespace {

// Every id is a candidate of `population`, none twice; names the bad one.
core::Status CheckIds(std::span<const uint64_t> ids,
                      const std::vector<evolve::Individual>& population, const char* what) {
  std::set<uint64_t> seen;
  for (uint64_t id : ids) {
    const bool known = std::any_of(population.begin(), population.end(),
                                   [&](const evolve::Individual& i) { return i.id == id; });
    if (!known) {
      return core::Status::Error(std::string(what) + ": no candidate " + std::to_string(id) +
                                 " in the current generation");
    }
    if (!seen.insert(id).second) {
      return core::Status::Error(std::string(what) + ": candidate " + std::to_string(id) +
                                 " listed twice");
    }
  }
  return core::Status::Ok();
}

}  // namespace

core::Status EvolutionSession::SetRanking(std::span<const uint64_t> best_first) {
  if (ga_ == nullptr) return core::Status::Error("ranking: the session is not started");
  if (core::Status st = CheckIds(best_first, ga_->population(), "ranking"); !st.ok()) return st;
  EvolutionRecord& r = document_.records[static_cast<size_t>(document_.current)];
  r.ranking.assign(best_first.begin(), best_first.end());
  Touch(document_.current);
  ApplyRanking();
  return core::Status::Ok();
}

void EvolutionSession::ApplyRanking() {
  EvolutionRecord& r = document_.records[static_cast<size_t>(document_.current)];
  if (setup_.ranking != nullptr) {
    setup_.ranking->SetRanking(r.ranking);
    ga_->Reevaluate();
    r.population = ga_->population();
    r.stats = ga_->Stats();
  }
  Publish();
}

core::Status EvolutionSession::ThumbsUp(uint64_t id) {
  std::vector<uint64_t> order{id};
  for (uint64_t x : ranking()) {
    if (x != id) order.push_back(x);
  }
  return SetRanking(order);
}

core::Status EvolutionSession::ThumbsDown(uint64_t id) {
  std::vector<uint64_t> order;
  for (uint64_t x : ranking()) {
    if (x != id) order.push_back(x);
  }
  order.push_back(id);
  return SetRanking(order);
}

core::Status EvolutionSession::SetParents(std::span<const uint64_t> ids) {
  if (ga_ == nullptr) return core::Status::Error("pick as parent: the session is not started");
  if (core::Status st = CheckIds(ids, ga_->population(), "pick as parent"); !st.ok()) return st;
  document_.records[static_cast<size_t>(document_.current)].parents.assign(ids.begin(), ids.end());
  Touch(document_.current);
  return core::Status::Ok();
}

core::Expected<CandidateRecognition> EvolutionSession::RecognizeCandidate(
    const evolve::Individual& individual) const {
  if (setup_.classifier_terms.empty()) {
    return core::Status::Error("recognise: the setup has no classifier term");
  }
  evolve::CandidateBaker baker(setup_.problem);
  const evolve::Candidate& c = baker.Bake(individual.genome, individual.id);
  const learn::MotionClassifier& model = setup_.classifier_terms.front()->classifier();
  auto cls = model.Classify(*c.motion);
  if (!cls.ok()) return cls.status();
  CandidateRecognition out;
  out.whole_label = cls->label;
  if (cls->best >= 0) out.whole_probability = cls->probabilities[static_cast<size_t>(cls->best)];
  for (const learn::SectionClassification& sec : cls->sections) {
    const std::string label = sec.best >= 0 && static_cast<size_t>(sec.best) < model.labels().size()
                                  ? model.labels()[static_cast<size_t>(sec.best)]
                                  : std::string("?");
    out.section_labels.push_back(sec.section + ": " + label);
  }
  double sum = 0.0;
  for (const auto& t : setup_.classifier_terms) sum += t->Evaluate(c);
  out.class_score = sum / static_cast<double>(setup_.classifier_terms.size());
  return out;
}

core::BakedClip EvolutionSession::BakeCandidate(const evolve::Individual& individual) const {
  evolve::CandidateBaker baker(setup_.problem);
  return *baker.Bake(individual.genome, individual.id).motion;
}

int EvolutionSession::generation() const {
  return ga_->generation();
}

evolve::GenerationStats EvolutionSession::Stats() const {
  return ga_->Stats();
}

std::vector<evolve::Individual> EvolutionSession::SortedPopulation() const {
  return SortBestFirst(ga_->population());
}

core::Expected<std::unique_ptr<core::Command>> EvolutionSession::KeepCommand(
    const core::Project& project, std::span<const evolve::Individual> chosen) const {
  if (chosen.empty()) return core::Status::Error("Keep: no candidate chosen");
  std::set<std::string> names;
  for (const core::Clip& c : project.clips) names.insert(c.name);
  std::vector<std::unique_ptr<core::Command>> commands;
  for (size_t k = 0; k < chosen.size(); ++k) {
    auto clip =
        evolve::BuildClip(setup_.problem->base(), chosen[k].genome, setup_.problem->skeleton());
    if (!clip.ok()) return core::Status::Error(clip.message());
    clip->name = core::UniqueName(setup_.name_prefix + "_" + std::to_string(k + 1), names);
    names.insert(clip->name);
    clip->character = setup_.character;
    commands.push_back(core::AddClipCommand(std::move(clip.value())));
  }
  const size_t n = chosen.size();
  return core::MacroCommand(
      "Keep " + std::to_string(n) + (n == 1 ? " evolved clip" : " evolved clips"),
      std::move(commands));
}

}  // namespace kinevo::session
