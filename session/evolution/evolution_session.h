// One evolution session, as `kinevo-cli evolve` and the editor's Evolve
// panel drive it: a validated EvolveSetup, the GA stepped one generation at
// a time (a panel shows progress between steps and may stop), the current
// population best first, and "keep": chosen candidates written as clips by
// one undoable command.
//
// Contract: deterministic for setup.ga.seed whatever the thread count;
// stepping generation by generation gives the same population as Run().
// Step() and Run() block; a front end that must stay responsive calls them
// on a worker thread and, each frame, reads Latest() (a copy published
// after every generation) and may call RequestCancel(): those two are the
// calls that are safe from another thread while Step or Run is going.
//
// History: the session keeps its EvolutionDocument (evolution_document.h):
// one record per generation it evaluated, each with its population, the
// user's ranking and parent picks. Step() breeds from the current record
// and appends the child; stepping from a record that already has a child
// starts a new branch, whose breeding streams are salted by the branch
// number (GeneticAlgorithm::SetStreamSalt), so a branch with the same
// ranking is a different draw, not a copy; branch 0 is the unsalted run.
// FromDocument + Step continue exactly as the uninterrupted run would.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "core/base/status.h"
#include "core/command/command.h"
#include "core/project/project.h"
#include "core/clip/clip.h"
#include "evolve/ga/ga.h"
#include "session/evolution/evolution_document.h"
#include "session/evolution/evolve_setup.h"

namespace kinevo::session {

// What the classifier recognises in one candidate (RecognizeCandidate).
struct CandidateRecognition {
  std::string whole_label;         // the whole motion's best label
  double whole_probability = 0.0;  // its probability
  // Per section of the classifier: "left_leg: kick".
  std::vector<std::string> section_labels;
  // The mean score of the setup's classifier terms (must_be: p, must_not_be:
  // 1 - p); NaN when the setup has no classifier term.
  double class_score = 0.0;
};

// What a panel shows of a generation.
struct EvolutionProgress {
  evolve::GenerationStats stats;               // of the generation below
  std::vector<evolve::Individual> best_first;  // its population, best first
};

class EvolutionSession {
 public:
  explicit EvolutionSession(EvolveSetup setup);

  // A session of an evolve config (the CLI's format) against `project`
  // (MakeEvolveSetup); the config goes into document().config. Not started.
  static core::Expected<EvolutionSession> FromConfig(const core::Project& project,
                                                     const nlohmann::json& config,
                                                     const std::string& source);
  // Rebuilds the session a document describes (its config against
  // `project`) and restores record `record` (-1: document.current) exactly:
  // population, ids, fitness, generation, next id, ranking. Started on
  // return. Errors name `source` (EvolutionDocumentSource) and the path.
  static core::Expected<EvolutionSession> FromDocument(const core::Project& project,
                                                       EvolutionDocument document,
                                                       const std::string& source, int record = -1);
  ~EvolutionSession();
  EvolutionSession(EvolutionSession&&) noexcept;
  EvolutionSession& operator=(EvolutionSession&&) noexcept;

  // Whether the setup can run: a problem, at least 2 initial genomes of one
  // gene per limit, elitism smaller than the population, keep >= 1,
  // generations >= 0, a name prefix. Messages say which value is wrong.
  core::Status Validate() const;

  // Validates, builds the GA and evaluates the initial population
  // (generation 0). Call once, before anything below.
  core::Status Start();
  bool started() const { return ga_ != nullptr; }

  // Breeds one generation; returns its statistics. Start() must have
  // succeeded.
  evolve::GenerationStats Step();
  // Steps until generation() == setup().generations, calling `progress`
  // after each; stops early when it returns false or on RequestCancel().
  // Returns the generations stepped.
  int Run(const evolve::ProgressCallback& progress = {});
  // Thread-safe: Run stops after the generation in progress; a cancel
  // requested before Run stops that Run before its first step (the flag is
  // consumed by the run it stops, or cleared by ClearCancel).
  void RequestCancel();
  void ClearCancel();
  // Thread-safe: the last generation published by Start, Step or Run (empty
  // before Start).
  EvolutionProgress Latest() const;

  int generation() const;
  evolve::GenerationStats Stats() const;
  // The GA itself (its Best(), population), for callers that need more.
  const evolve::GeneticAlgorithm& ga() const { return *ga_; }
  const EvolveSetup& setup() const { return setup_; }

  // The current population, best first; non-finite fitness last; equal
  // fitness by id, so the order is deterministic.
  std::vector<evolve::Individual> SortedPopulation() const;

  // ---- history (not thread-safe: between steps) ------------------------------
  const EvolutionDocument& document() const { return document_; }
  // EvolutionDocumentToText(document()), re-formatting only the records
  // that changed since the last call (a ranking edit at generation 30 of
  // 100 x 30 DOFs formats one record, not 31).
  std::string DocumentText() const;
  int current_record() const { return document_.current; }
  // Restores record `record` of the history into the GA (no evaluation:
  // the stored fitness is exact); the next Step breeds from it.
  core::Status GoTo(int record);

  // ---- the user's ranking (between steps) -------------------------------------
  // Whether the setup has a {"term": "ranking"} term.
  bool HasRankingTerm() const { return setup_.ranking != nullptr; }
  // Replaces the current record's ranking (ids best first; unknown ids and
  // repeats are errors), re-evaluates the population so fitness, and the
  // next generation's parent selection, follow it. Without a ranking term
  // the ranking is recorded but changes no fitness.
  core::Status SetRanking(std::span<const uint64_t> best_first);
  // Thumbs up: `id` to the top of the ranking; down: to the bottom (after
  // every ranked candidate). Then as SetRanking.
  core::Status ThumbsUp(uint64_t id);
  core::Status ThumbsDown(uint64_t id);
  const std::vector<uint64_t>& ranking() const;
  // "Pick as parent": the next Step breeds only from these ids (and its
  // elites are the fittest of them); empty clears. Recorded in the record.
  core::Status SetParents(std::span<const uint64_t> ids);
  const std::vector<uint64_t>& parents() const;

  // ---- the classifier ---------------------------------------------------------
  // Whether the setup has a classifier term (RecognizeCandidate works).
  bool HasClassifier() const { return !setup_.classifier_terms.empty(); }
  // Bakes `individual` over the base motion and classifies it with the
  // first classifier term's model; const and thread-safe (its own baker).
  // Costs one bake + one classification (about a millisecond).
  core::Expected<CandidateRecognition> RecognizeCandidate(
      const evolve::Individual& individual) const;
  // Stores the current record's classifier score for the history plot (the
  // Evolve workspace passes the mean of RecognizeCandidate's class_score
  // over the population, which it computes for the grid anyway). NaN until
  // then.
  void RecordClassScore(double score);
  // The candidate's DOF values, frame-major (frame_count x DOF count), and
  // the frame rate; thread-safe. For drawing the grid.
  core::BakedClip BakeCandidate(const evolve::Individual& individual) const;

  // One undoable command adding, for each of `chosen` (in that order), its
  // clip "<prefix>_<k>" (k from 1) animating setup().character; a name the
  // project already has becomes "<name> (2)", ... (UniqueName). Undo removes
  // them all. Fails when a genome cannot be built into a clip.
  core::Expected<std::unique_ptr<core::Command>> KeepCommand(
      const core::Project& project, std::span<const evolve::Individual> chosen) const;

 private:
  // Copies the GA's current generation into latest_, on the stepping thread.
  void Publish();
  // Appends the GA's generation as a record, child of `parent`.
  void RecordGeneration(int parent, int branch);
  // Writes the current ranking to the ranking term and re-evaluates.
  void ApplyRanking();

  struct Published {
    mutable std::mutex mutex;
    EvolutionProgress progress;
  };

  EvolveSetup setup_;
  std::unique_ptr<evolve::GeneticAlgorithm> ga_;
  std::unique_ptr<Published> latest_ = std::make_unique<Published>();
  EvolutionDocument document_;
  // DocumentText's cache: each record's text, and which are stale.
  void Touch(int record) const;
  mutable std::vector<std::string> record_text_;
  mutable std::vector<bool> record_stale_;
};

// Orders `population` best first, as SortedPopulation does.
std::vector<evolve::Individual> SortBestFirst(std::vector<evolve::Individual> population);

}  // namespace kinevo::session
