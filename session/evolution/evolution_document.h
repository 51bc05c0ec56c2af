// The evolution document: an evolution session's whole history, saved with
// the project in project.extensions["evolution"] (compact JSON, one
// document; docs/SESSION.md "The evolution document" has the layout).
// EvolutionSession (evolution_session.h) keeps one up to date as it steps;
// the editor's Evolve workspace writes it through core::SetExtensionCommand
// so every generation is one undo step, and `kinevo-cli evolve --session`
// writes it into the output project.
//
// Exactness: genes are floats and fitness doubles, both written in the
// shortest form that reads back to the same bits (non-finite fitness as the
// strings "nan", "inf", "-inf"), so a resumed session continues
// bit-identically.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/base/status.h"
#include "evolve/ga/ga.h"

namespace kinevo::session {

inline constexpr int kEvolutionDocumentVersion = 1;
// Bounds the reader enforces before allocating (a damaged or hostile
// document must not make it allocate without limit).
inline constexpr size_t kMaxEvolutionRecords = 100000;
inline constexpr size_t kMaxEvolutionPopulation = 100000;
inline constexpr size_t kMaxEvolutionGenes = 4096;
inline constexpr size_t kMaxEvolutionPoints = 4096;

// One generation as it was shown: the population with ids and fitness, the
// user's ranking of it, the parents picked for the next generation.
struct EvolutionRecord {
  int parent = -1;       // index of the record it was bred from; -1 for a start
  int generation = 0;    // the GA's generation number
  uint64_t next_id = 0;  // the GA's next individual id after this generation
  int branch = 0;        // 0: the first line; stepping from a record with a child makes a new one
  std::vector<evolve::Individual> population;  // in the GA's order (not sorted)
  std::vector<uint64_t> ranking;               // ids, best first
  std::vector<uint64_t> parents;               // "pick as parent": the next step's only parents
  evolve::GenerationStats stats;
  double class_score = 0.0;  // mean classifier-term score over the population; NaN: none
  bool operator==(const EvolutionRecord&) const;
};

struct EvolutionDocument {
  int version = kEvolutionDocumentVersion;
  nlohmann::json config;  // the evolve config, exactly the CLI's format (docs/EVOLUTION.md)
  std::vector<EvolutionRecord> records;  // "generations" in the JSON
  int current = -1;                      // the record shown; -1 when there is none
  bool operator==(const EvolutionDocument&) const;
};

// Compact JSON text (what goes into project.extensions["evolution"]).
std::string EvolutionDocumentToText(const EvolutionDocument& document);
// The same text from each record's text made beforehand
// (record_texts[i] == EvolutionRecordToText(document.records[i])), so a
// session that changed one record re-formats only that one.
std::string EvolutionDocumentToText(const EvolutionDocument& document,
                                    std::span<const std::string> record_texts);
std::string EvolutionRecordToText(const EvolutionRecord& record);
nlohmann::json EvolutionDocumentToJson(const EvolutionDocument& document);

// Reads a document, validating every field with core::JsonCursor and
// bounding every count before allocating. `source` names where it is, and
// errors carry the JSON path inside the document: "demo.kinevo
// extensions/evolution /generations/2/population/5/genes/0: ...". Checks
// records' parents (earlier records), `current`, unique ids per record, and
// that every record's genomes have the same gene count.
core::Expected<EvolutionDocument> EvolutionDocumentFromText(std::string_view text,
                                                            const std::string& source);
core::Expected<EvolutionDocument> EvolutionDocumentFromJson(const nlohmann::json& value,
                                                            const std::string& source);

// The branch a step from record `from` creates: from's own branch when it has
// no child yet, otherwise a new branch (1 + the largest branch in use).
int BranchForStep(const EvolutionDocument& document, int from);

// The source name of the document of project file `project_path` in
// messages: "demo.kinevo extensions/evolution" (file name only).
std::string EvolutionDocumentSource(const std::string& project_path);

}  // namespace kinevo::session
