#include "session/evolution/evolution_document.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <unordered_set>

#include "core/base/json_reader.h"
#include "core/base/status_try.h"

namespace kinevo::session {
namespace {

using core::Expected;
using core::JsonCursor;
using core::Status;
using nlohmann::json;

// Ids are whole numbers a double holds exactly, so any JSON tool keeps them.
constexpr int64_t kMaxId = int64_t{1} << 53;

// Equal bits, so NaN equals NaN: a document compares as text would.
bool SameDouble(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// JSON has no NaN or infinity: those become strings, everything else the
// shortest text that reads back to the same bits (nlohmann's dump).
json Real(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

Expected<double> ReadReal(const JsonCursor& v) {
  if (v.value().is_string()) {
    const std::string s = v.value().get<std::string>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    return v.Error("expected a number, \"nan\", \"inf\" or \"-inf\", got \"" + s + "\"");
  }
  return v.Number();
}

Expected<double> ReadRealAt(const JsonCursor& obj, std::string_view key) {
  auto m = obj.Member(key);
  if (!m.ok()) return m.status();
  return ReadReal(*m);
}

// An array member of at most `max` elements (checked before anything is
// allocated for it).
Expected<JsonCursor> ArrayAt(const JsonCursor& obj, std::string_view key, size_t max) {
  auto m = obj.Member(key);
  if (!m.ok()) return m.status();
  KINEVO_TRY(m->ExpectArray());
  if (m->size() > max) {
    return m->Error("holds " + std::to_string(m->size()) + " elements, at most " +
                    std::to_string(max) + " are allowed");
  }
  return m;
}

Status ReadIds(const JsonCursor& obj, std::string_view key, size_t max,
               std::vector<uint64_t>* out) {
  auto a = ArrayAt(obj, key, max);
  if (!a.ok()) return a.status();
  out->reserve(a->size());
  for (size_t i = 0; i < a->size(); ++i) {
    auto id = a->Element(i).Integer(0, kMaxId);
    if (!id.ok()) return id.status();
    out->push_back(static_cast<uint64_t>(*id));
  }
  return Status::Ok();
}

json GenomeToJson(const evolve::Genome& genome) {
  json genes = json::array();
  for (const evolve::Gene& g : genome.genes) {
    json flat = json::array();
    for (const evolve::ControlPoint& p : g.points) {
      // A float widened to double prints in the shortest form that reads
      // back to that double, hence to the same float.
      flat.push_back(static_cast<double>(p.time));
      flat.push_back(static_cast<double>(p.value));
    }
    genes.push_back(std::move(flat));
  }
  return genes;
}

Status ReadIndividual(const JsonCursor& v, std::span<const int> dofs, evolve::Individual* out) {
  KINEVO_TRY(v.ExpectKeys({"id", "fitness", "genes"}));
  auto id = v.IntegerAt("id", 0, kMaxId);
  if (!id.ok()) return id.status();
  out->id = static_cast<uint64_t>(*id);
  auto fitness = ReadRealAt(v, "fitness");
  if (!fitness.ok()) return fitness.status();
  out->fitness = *fitness;
  auto genes = ArrayAt(v, "genes", kMaxEvolutionGenes);
  if (!genes.ok()) return genes.status();
  if (genes->size() != dofs.size()) {
    return genes->Error("holds " + std::to_string(genes->size()) + " genes, the document has " +
                        std::to_string(dofs.size()) + " evolved DOFs");
  }
  out->genome.genes.resize(genes->size());
  for (size_t s = 0; s < genes->size(); ++s) {
    const JsonCursor g = genes->Element(s);
    KINEVO_TRY(g.ExpectArray());
    if (g.size() > 2 * kMaxEvolutionPoints) {
      return g.Error("holds " + std::to_string(g.size() / 2) + " points, at most " +
                     std::to_string(kMaxEvolutionPoints) + " are allowed");
    }
    if (g.size() % 2 != 0 || g.size() == 0) {
      return g.Error("expected [t0, v0, t1, v1, ...]: a non-empty even count of numbers");
    }
    evolve::Gene& gene = out->genome.genes[s];
    gene.dof = dofs[s];
    gene.points.resize(g.size() / 2);
    for (size_t k = 0; k < g.size(); ++k) {
      auto x = g.Element(k).Number();
      if (!x.ok()) return x.status();
      const float f = static_cast<float>(*x);
      if (!std::isfinite(f)) return g.Element(k).Error("out of the float range");
      (k % 2 == 0 ? gene.points[k / 2].time : gene.points[k / 2].value) = f;
    }
    for (size_t k = 0; k < gene.points.size(); ++k) {
      const float t = gene.points[k].time;
      if (t < 0.0f || t > 1.0f) {
        return g.Element(2 * k).Error("a control point's time must be in [0, 1]");
      }
      if (k > 0 && !(t > gene.points[k - 1].time)) {
        return g.Element(2 * k).Error("control point times must increase");
      }
    }
  }
  return Status::Ok();
}

Status ReadStats(const JsonCursor& v, evolve::GenerationStats* out) {
  KINEVO_TRY(v.ExpectKeys({"best", "mean", "worst", "best_id", "evaluations"}));
  auto best = ReadRealAt(v, "best");
  if (!best.ok()) return best.status();
  auto mean = ReadRealAt(v, "mean");
  if (!mean.ok()) return mean.status();
  auto worst = ReadRealAt(v, "worst");
  if (!worst.ok()) return worst.status();
  auto best_id = v.IntegerAt("best_id", 0, kMaxId);
  if (!best_id.ok()) return best_id.status();
  auto evaluations = v.IntegerAt("evaluations", 0, std::numeric_limits<int>::max());
  if (!evaluations.ok()) return evaluations.status();
  out->best = *best;
  out->mean = *mean;
  out->worst = *worst;
  out->best_id = static_cast<uint64_t>(*best_id);
  out->evaluations = static_cast<int>(*evaluations);
  return Status::Ok();
}

Status ReadRecord(const JsonCursor& v, size_t index, std::span<const int> dofs,
                  EvolutionRecord* out) {
  KINEVO_TRY(v.ExpectKeys({"parent", "generation", "next_id", "branch", "population", "ranking",
                           "parents", "stats", "class_score"}));
  auto parent = v.IntegerAt("parent", -1, static_cast<int64_t>(index) - 1);
  if (!parent.ok()) return parent.status();
  out->parent = static_cast<int>(*parent);
  auto generation = v.IntegerAt("generation", 0, std::numeric_limits<int>::max());
  if (!generation.ok()) return generation.status();
  out->generation = static_cast<int>(*generation);
  auto next_id = v.IntegerAt("next_id", 0, kMaxId);
  if (!next_id.ok()) return next_id.status();
  out->next_id = static_cast<uint64_t>(*next_id);
  KINEVO_TRY(v.OptionalInteger("branch", 0, static_cast<int>(kMaxEvolutionRecords), &out->branch));
  auto population = ArrayAt(v, "population", kMaxEvolutionPopulation);
  if (!population.ok()) return population.status();
  if (population->size() < 2) return population->Error("expected at least 2 individuals");
  out->population.resize(population->size());
  std::unordered_set<uint64_t> ids;
  for (size_t i = 0; i < population->size(); ++i) {
    const JsonCursor ind = population->Element(i);
    KINEVO_TRY(ReadIndividual(ind, dofs, &out->population[i]));
    if (!ids.insert(out->population[i].id).second) {
      return ind.ErrorAt(
          "id", "id " + std::to_string(out->population[i].id) + " appears twice in the population");
    }
    if (out->population[i].id >= out->next_id) {
      return ind.ErrorAt("id", "not below the record's next_id " + std::to_string(out->next_id));
    }
  }
  // Rankings and picks refer to this record's candidates.
  auto ids_of = [&](std::string_view key, std::vector<uint64_t>* list) -> Status {
    if (!v.Has(key)) return Status::Ok();
    KINEVO_TRY(ReadIds(v, key, out->population.size(), list));
    std::unordered_set<uint64_t> seen;
    for (size_t i = 0; i < list->size(); ++i) {
      const JsonCursor e = v.Member(key)->Element(i);
      if (ids.count((*list)[i]) == 0) return e.Error("no candidate has this id");
      if (!seen.insert((*list)[i]).second) return e.Error("id listed twice");
    }
    return Status::Ok();
  };
  KINEVO_TRY(ids_of("ranking", &out->ranking));
  KINEVO_TRY(ids_of("parents", &out->parents));
  auto stats = v.Member("stats");
  if (!stats.ok()) return stats.status();
  KINEVO_TRY(ReadStats(*stats, &out->stats));
  out->stats.generation = out->generation;
  out->class_score = std::numeric_limits<double>::quiet_NaN();
  if (v.Has("class_score")) {
    auto cs = ReadRealAt(v, "class_score");
    if (!cs.ok()) return cs.status();
    out->class_score = *cs;
  }
  return Status::Ok();
}

}  // namespace

bool EvolutionRecord::operator==(const EvolutionRecord& o) const {
  if (parent != o.parent || generation != o.generation || next_id != o.next_id ||
      branch != o.branch || ranking != o.ranking || parents != o.parents ||
      population.size() != o.population.size() || !SameDouble(class_score, o.class_score)) {
    return false;
  }
  const evolve::GenerationStats& a = stats;
  const evolve::GenerationStats& b = o.stats;
  if (a.generation != b.generation || !SameDouble(a.best, b.best) || !SameDouble(a.mean, b.mean) ||
      !SameDouble(a.worst, b.worst) || a.best_id != b.best_id || a.evaluations != b.evaluations) {
    return false;
  }
  for (size_t i = 0; i < population.size(); ++i) {
    const evolve::Individual& x = population[i];
    const evolve::Individual& y = o.population[i];
    if (x.id != y.id || !SameDouble(x.fitness, y.fitness) || !(x.genome == y.genome)) return false;
  }
  return true;
}

bool EvolutionDocument::operator==(const EvolutionDocument& o) const {
  return version == o.version && config == o.config && records == o.records && current == o.current;
}

json EvolutionDocumentToJson(const EvolutionDocument& document) {
  json doc = json::object();
  doc["version"] = document.version;
  doc["config"] = document.config;
  json dofs = json::array();
  if (!document.records.empty()) {
    for (const evolve::Gene& g : document.records.front().population.front().genome.genes) {
      dofs.push_back(g.dof);
    }
  }
  doc["dofs"] = std::move(dofs);
  json records = json::array();
  for (const EvolutionRecord& r : document.records) {
    json rec = json::object();
    rec["parent"] = r.parent;
    rec["generation"] = r.generation;
    rec["next_id"] = r.next_id;
    rec["branch"] = r.branch;
    json population = json::array();
    for (const evolve::Individual& ind : r.population) {
      population.push_back(json{
          {"id", ind.id}, {"fitness", Real(ind.fitness)}, {"genes", GenomeToJson(ind.genome)}});
    }
    rec["population"] = std::move(population);
    rec["ranking"] = r.ranking;
    rec["parents"] = r.parents;
    rec["stats"] = json{{"best", Real(r.stats.best)},
                        {"mean", Real(r.stats.mean)},
                        {"worst", Real(r.stats.worst)},
                        {"best_id", r.stats.best_id},
                        {"evaluations", r.stats.evaluations}};
    rec["class_score"] = Real(r.class_score);
    records.push_back(std::move(rec));
  }
  doc["generations"] = std::move(records);
  doc["current"] = document.current;
  return doc;
}

namespace {

// The text writer: the same document EvolutionDocumentToJson makes, written
// straight into one string with std::to_chars (nlohmann's tree of a long
// session is tens of megabytes of small allocations; this is ~10x faster).

void AppendDouble(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += std::isnan(x) ? "\"nan\"" : x > 0 ? "\"inf\"" : "\"-inf\"";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest that reads back exactly
  out.append(buf, r.ptr);
}

// A gene value: the float's shortest decimal when reading it as a double
// and rounding to float gives the float back (the reader's path), else the
// double's exact shortest form; both read back to the same bits.
void AppendFloat(std::string& out, float x) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  double back = 0.0;
  std::from_chars(buf, r.ptr, back);  // the reader's path, locale-free
  if (static_cast<float>(back) != x) {
    r = std::to_chars(buf, buf + sizeof buf, static_cast<double>(x));
  }
  out.append(buf, r.ptr);
}

void AppendInt(std::string& out, uint64_t x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

void AppendSigned(std::string& out, int64_t x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

void AppendIds(std::string& out, const std::vector<uint64_t>& ids) {
  out += '[';
  for (size_t i = 0; i < ids.size(); ++i) {
    if (i > 0) out += ',';
    AppendInt(out, ids[i]);
  }
  out += ']';
}

}  // namespace

// Members are written in sorted order, the canonical form of
// nlohmann::json::dump that core keeps a project's extensions in
// (core::Project::extensions): the text equals
// EvolutionDocumentToJson(document).dump(), so a saved and reopened project
// gives back these exact bytes.
std::string EvolutionRecordToText(const EvolutionRecord& rec) {
  std::string out;
  out += "{\"branch\":";
  AppendSigned(out, rec.branch);
  out += ",\"class_score\":";
  AppendDouble(out, rec.class_score);
  out += ",\"generation\":";
  AppendSigned(out, rec.generation);
  out += ",\"next_id\":";
  AppendInt(out, rec.next_id);
  out += ",\"parent\":";
  AppendSigned(out, rec.parent);
  out += ",\"parents\":";
  AppendIds(out, rec.parents);
  out += ",\"population\":[";
  for (size_t i = 0; i < rec.population.size(); ++i) {
    const evolve::Individual& ind = rec.population[i];
    if (i > 0) out += ',';
    out += "{\"fitness\":";
    AppendDouble(out, ind.fitness);
    out += ",\"genes\":[";
    for (size_t k = 0; k < ind.genome.genes.size(); ++k) {
      if (k > 0) out += ',';
      out += '[';
      bool first = true;
      for (const evolve::ControlPoint& p : ind.genome.genes[k].points) {
        if (!first) out += ',';
        first = false;
        AppendFloat(out, p.time);
        out += ',';
        AppendFloat(out, p.value);
      }
      out += ']';
    }
    out += "],\"id\":";
    AppendInt(out, ind.id);
    out += '}';
  }
  out += "],\"ranking\":";
  AppendIds(out, rec.ranking);
  out += ",\"stats\":{\"best\":";
  AppendDouble(out, rec.stats.best);
  out += ",\"best_id\":";
  AppendInt(out, rec.stats.best_id);
  out += ",\"evaluations\":";
  AppendSigned(out, rec.stats.evaluations);
  out += ",\"mean\":";
  AppendDouble(out, rec.stats.mean);
  out += ",\"worst\":";
  AppendDouble(out, rec.stats.worst);
  out += "}}";
  return out;
}

std::string EvolutionDocumentToText(const EvolutionDocument& document,
                                    std::span<const std::string> record_texts) {
  std::string out;
  size_t total = 256;
  for (const std::string& t : record_texts) total += t.size() + 1;
  out.reserve(total);
  out += "{\"config\":";
  out += document.config.is_null() ? std::string("{}") : document.config.dump();
  out += ",\"current\":";
  AppendSigned(out, document.current);
  out += ",\"dofs\":[";
  if (!document.records.empty()) {
    const auto& genes = document.records.front().population.front().genome.genes;
    for (size_t g = 0; g < genes.size(); ++g) {
      if (g > 0) out += ',';
      AppendSigned(out, genes[g].dof);
    }
  }
  out += "],\"generations\":[";
  for (size_t r = 0; r < record_texts.size(); ++r) {
    if (r > 0) out += ',';
    out += record_texts[r];
  }
  out += "],\"version\":";
  AppendSigned(out, document.version);
  out += '}';
  return out;
}

std::string EvolutionDocumentToText(const EvolutionDocument& document) {
  std::vector<std::string> records;
  records.reserve(document.records.size());
  for (const EvolutionRecord& r : document.records) records.push_back(EvolutionRecordToText(r));
  return EvolutionDocumentToText(document, records);
}

Expected<EvolutionDocument> EvolutionDocumentFromJson(const json& value,
                                                      const std::string& source) {
  const JsonCursor c(value, source);
  KINEVO_TRY(c.ExpectKeys({"version", "config", "dofs", "generations", "current"}));
  EvolutionDocument doc;
  auto version = c.IntegerAt("version", 1, 1000);
  if (!version.ok()) return version.status();
  if (*version != kEvolutionDocumentVersion) {
    return c.ErrorAt("version", "version " + std::to_string(*version) +
                                    " is newer than this Kinevo reads (" +
                                    std::to_string(kEvolutionDocumentVersion) + ")");
  }
  doc.version = static_cast<int>(*version);
  auto config = c.Member("config");
  if (!config.ok()) return config.status();
  KINEVO_TRY(config->ExpectObject());
  doc.config = config->value();
  auto dofs_json = ArrayAt(c, "dofs", kMaxEvolutionGenes);
  if (!dofs_json.ok()) return dofs_json.status();
  std::vector<int> dofs;
  dofs.reserve(dofs_json->size());
  for (size_t i = 0; i < dofs_json->size(); ++i) {
    auto d = dofs_json->Element(i).Integer(0, 1 << 20);
    if (!d.ok()) return d.status();
    dofs.push_back(static_cast<int>(*d));
  }
  auto records = ArrayAt(c, "generations", kMaxEvolutionRecords);
  if (!records.ok()) return records.status();
  if (records->size() > 0 && dofs.empty()) {
    return c.ErrorAt("dofs", "expected the evolved DOFs of the generations' genes");
  }
  doc.records.resize(records->size());
  for (size_t i = 0; i < records->size(); ++i) {
    KINEVO_TRY(ReadRecord(records->Element(i), i, dofs, &doc.records[i]));
  }
  auto current = c.IntegerAt("current", -1, static_cast<int64_t>(doc.records.size()) - 1);
  if (!current.ok()) return current.status();
  doc.current = static_cast<int>(*current);
  if (doc.current < 0 && !doc.records.empty()) {
    return c.ErrorAt("current", "expected a record index when there are generations");
  }
  return doc;
}

Expected<EvolutionDocument> EvolutionDocumentFromText(std::string_view text,
                                                      const std::string& source) {
  auto value = core::ParseJson(text, source);
  if (!value.ok()) return value.status();
  return EvolutionDocumentFromJson(*value, source);
}

int BranchForStep(const EvolutionDocument& document, int from) {
  if (from < 0 || static_cast<size_t>(from) >= document.records.size()) return 0;
  int largest = 0;
  bool has_child = false;
  for (const EvolutionRecord& r : document.records) {
    largest = std::max(largest, r.branch);
    if (r.parent == from) has_child = true;
  }
  return has_child ? largest + 1 : document.records[static_cast<size_t>(from)].branch;
}

std::string EvolutionDocumentSource(const std::string& project_path) {
  const std::string file = project_path.empty()
                               ? "the project"
                               : std::filesystem::path(project_path).filename().string();
  return file + " extensions/evolution";
}

}  // namespace kinevo::session
