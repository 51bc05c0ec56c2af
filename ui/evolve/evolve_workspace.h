// The editor's Evolve workspace, headless (kinevo_editor): everything of
// interactive evolution that is not drawing. The Evolve panel
// (ui/panels/evolve_panel.*) owns nothing but its widgets' state; each frame
// it edits `setup`, calls the actions below and Poll(), and reads the grid,
// the history and the progress back. Zakaria §3 (the interface, ranking,
// keep), DESIGN §5, docs/SESSION.md ("The Evolve workspace").
//
// Threads: every call here is made on the UI thread. The expensive work (a
// generation's breeding and evaluation, baking the candidates for the
// grid, classifying them) runs on one core::BackgroundJob; while it runs the
// calls that would touch the session (ranking edits, GoTo, Keep, another
// step) refuse with a message and return false, and Poll() returns at once.
// Grid(), CandidatePose() and History() read the last published generation
// and never wait for the worker.
//
// Undo: every change of the evolution (a generation, a ranking edit, GoTo,
// a new setup) is ONE core::SetExtensionCommand("evolution", document,
// label) executed through EditorState::Execute, so the document in
// project.extensions["evolution"] is always what the workspace shows. When
// that text changes under the workspace (undo, redo, opening a project),
// Poll() notices (it compares the size and hash of the text with the one it
// last wrote or read, only after the undo stack moved) and rebuilds its
// session from the document on the worker (Busy() meanwhile). Opening another project
// (EditorState::path changes) cancels a running job and drops what it made.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "core/base/background_job.h"
#include "core/base/status.h"
#include "core/project/project.h"
#include "session/evolution/evolution_document.h"
#include "session/evolution/evolution_session.h"

namespace kinevo::ui {

class EditorState;

// One fitness term as the panel edits it: scene references by NAME (joints
// of the character, props of the scene), so the setup survives edits of the
// scene and reads like the panel. ToConfig turns it into the config's term
// object (docs/EVOLUTION.md, "The evolve command"); a prop is written as
// {"prop": NAME}, which the config reader resolves to the prop's box (or
// position, for a target) in the character's model space.
struct EvolveTermSetup {
  // "max_height", "target_distance", "box_hits", "box_avoidance",
  // "kick_duration", "joint_limits", "jerk", "classifier" (the ranking is
  // EvolveWorkspaceSetup::ranking_weight, not a term here).
  std::string term = "max_height";
  double weight = 1.0;
  // The end effector (max_height, target_distance, kick_duration): a joint
  // of the character and an offset in that joint's space.
  std::string joint;
  glm::vec3 offset{0.0f};
  // box_hits: the joints that hit (each with offset 0); empty: `joint`.
  std::vector<std::string> joints;
  // The prop (box_hits, box_avoidance: its box; target_distance: its
  // position). Empty: `box_center` / `box_size` / `target` below, in the
  // character's model space (metres, +Y up).
  std::string prop;
  glm::vec3 box_center{0.0f, 0.5f, 0.5f};
  glm::vec3 box_size{0.2f, 0.2f, 0.2f};
  glm::vec3 target{0.0f, 1.0f, 0.5f};
  std::string aggregate = "mean";  // target_distance: "mean", "min", "final"
  float height = 0.5f;             // kick_duration: metres above the ground
  int bone_samples = 3;            // box_avoidance
  std::vector<std::string> dofs;   // joint_limits (empty: every DOF), jerk (empty: the evolved)
  // classifier: the class, "must_be" / "must_not_be", the section ("" =
  // the whole motion) and the model: "project" (the classifier saved in the
  // project, project.extensions["classifier"]) or a model file.
  std::string label;
  bool must_not_be = false;
  std::string section;
  std::string model = "project";
  bool operator==(const EvolveTermSetup&) const = default;
};

// What the panel's setup page edits; one-to-one with the CLI's JSON config.
struct EvolveWorkspaceSetup {
  std::string character;
  std::string base_clip;
  struct Example {
    std::string clip;
    std::vector<std::string> dofs;  // DOF names marked interesting in it
    bool operator==(const Example&) const = default;
  };
  std::vector<Example> examples;
  std::vector<std::string> evolved_dofs;  // empty: every example's DOFs, first mention order
  struct RootMotion {
    std::string dof;
    double rate = 0.0;
    bool operator==(const RootMotion&) const = default;
  };
  std::vector<RootMotion> root_motion;
  int population = 12;
  int max_points = 8;
  double mutation_sigma = 0.05;       // mutation.value_sigma
  double mutation_probability = 0.1;  // mutation.point_probability
  double time_sigma = 0.02;           // mutation.time_sigma
  bool pin_endpoints = true;
  // "single_point" (genes exchanged at a slot) or "within_curve" (also
  // crossed inside curves with curve_crossover_probability).
  std::string crossover = "single_point";
  double crossover_probability = 0.9;
  double curve_crossover_probability = 0.5;  // used by "within_curve" only
  std::string variant = "simple";            // or "steady_state"
  double replacement_fraction = 0.25;
  std::string selection = "tournament";  // or "roulette", "rank"
  int tournament_size = 2;
  double rank_pressure = 1.7;
  int elitism = 1;
  uint64_t seed = 1;
  int threads = 0;
  int run_generations = 5;  // what "Run N" steps
  std::string name_prefix = "evolved";
  std::vector<EvolveTermSetup> terms;
  // The user's ranking as a fitness term ({"term": "ranking"}); 0 leaves it
  // out (then ranking edits change nothing the GA reads).
  double ranking_weight = 1.0;
  bool operator==(const EvolveWorkspaceSetup&) const = default;

  // The CLI's evolve config (docs/EVOLUTION.md); `generations` is
  // run_generations. Pure: no check (ValidateEvolveSetup and the config
  // reader do that).
  nlohmann::json ToConfig() const;
  // Reads a config back (what ToConfig wrote, or any CLI config: literal
  // boxes and targets stay literal). Errors name `source` and the JSON path.
  static core::Expected<EvolveWorkspaceSetup> FromConfig(const nlohmann::json& config,
                                                         const std::string& source);
};

// Every problem of `setup` against `project`, each naming the field first
// ("population: must be >= 2", "terms/1 (box_hits): no prop \"crate\" in the
// scene", "examples/0/dofs: no DOF \"r_knee.rz\" in walker"); empty when
// Start would succeed. Builds the session's setup once (cost: the Cartesian
// product and the problem's base bake, milliseconds).
std::vector<std::string> ValidateEvolveSetup(const core::Project& project,
                                             const EvolveWorkspaceSetup& setup);

// The number of combinations of the examples' interesting curves (the
// ordered Cartesian product, saturating at UINT64_MAX); 0 when the setup
// does not name a character, clip or DOF that exists. Cost: the examples'
// genes (GeneFromClip per slot and example), well under a millisecond.
uint64_t CartesianSize(const core::Project& project, const EvolveWorkspaceSetup& setup);

// What generation 0 will be: per candidate, per gene slot, where its curve
// comes from. Exactly the population Start() evaluates (same seed).
struct PreviewSlot {
  std::string dof;       // the slot's DOF name
  std::string source;    // an example clip's name, or the base clip's
  bool mutated = false;  // a mutant of that combination (the product was smaller)
};
struct PreviewCandidate {
  std::vector<PreviewSlot> slots;
};
// Cost: builds the whole setup (MakeEvolveSetup: the product, its
// mutants, the problem's base bake), milliseconds: call it when the setup
// changed, not every frame.
core::Expected<std::vector<PreviewCandidate>> FirstPopulationPreview(
    const core::Project& project, const EvolveWorkspaceSetup& setup);

// "Mark curves interesting" from the curve editor's selection: adds `dofs`
// (DOF indices of the setup's character) to the example of `clip` (adding
// the example), keeping the order of first mention. `interesting` false
// removes them (and the example once it has none). Fails on a DOF the
// character lacks or a clip of another character.
core::Status MarkInteresting(const core::Project& project, EvolveWorkspaceSetup& setup,
                             const std::string& clip, const std::vector<int>& dofs,
                             bool interesting = true);

// One tile of the grid.
struct EvolveTile {
  // Index into the generation's population in the GA's order (elites
  // first, then the children as bred): ranking edits change fitness, not
  // this order, so tiles stay put, and a reopened project shows the same.
  int index = 0;
  uint64_t id = 0;           // the candidate's id (rankings refer to it)
  double fitness = 0.0;      // NaN when non-finite
  int rank = -1;             // 0-based position in the user's ranking; -1 unranked
  int thumbs = 0;            // +1 thumbs up, -1 thumbs down, 0 none
  bool parent_pick = false;  // chosen with "pick as parent"
  // The classifier's recognition (empty without a classifier): the label of
  // the whole motion and per section "section: label", its probability.
  std::string whole_label;
  double whole_probability = 0.0;
  std::vector<std::string> section_labels;
};

// One record of the history, for the plot and the navigator.
struct EvolveHistoryPoint {
  int record = 0;      // index into the document's generations
  int parent = -1;     // the record it was bred from
  int generation = 0;  // GA generation number
  int branch = 0;
  double best = 0.0, mean = 0.0;  // fitness (NaN if none finite)
  // Mean classifier score over the population (RecognizeCandidate's
  // class_score); NaN without a classifier term.
  double class_score = 0.0;
  bool current = false;
};

// What a long job is doing, for the progress bar.
struct EvolveProgress {
  bool running = false;
  int done = 0;      // generations finished by this job
  int total = 0;     // generations this job steps (0 while starting)
  std::string what;  // "Generation 3 of 5", "Starting", ""
};

class EvolveWorkspace {
 public:
  EvolveWorkspace();
  ~EvolveWorkspace();  // cancels and waits for a running job
  EvolveWorkspace(const EvolveWorkspace&) = delete;
  EvolveWorkspace& operator=(const EvolveWorkspace&) = delete;

  // The setup the panel edits; read by Start(). Restored from the document's
  // config whenever the session is rebuilt from it (open, undo, redo).
  EvolveWorkspaceSetup setup;
  int page = 0;             // grid page: tiles [page * tiles_per_page, ...)
  int tiles_per_page = 12;  // 9 .. 16

  // ---- jobs (UI thread; never block) ----------------------------------------
  // Validates setup, then on the worker builds the session and evaluates
  // generation 0; Poll records it as "Evolve: new session". False (message
  // in `error()` and the log) when invalid or a job runs.
  bool Start(EditorState& state);
  // Steps one generation from the current record (a record that has a child
  // already branches). Poll records "Evolve generation G".
  bool NextGeneration(EditorState& state);
  // Steps `n` generations (n <= 0: setup.run_generations), recorded one
  // command per generation as each finishes.
  bool RunGenerations(EditorState& state, int n = 0);
  // Asks a running job to stop after the generation in progress.
  void Cancel();
  bool Busy() const;
  EvolveProgress Progress() const;
  // Each frame, UI thread: publishes progress; records finished generations
  // as undoable commands; rebuilds the session when the document in the
  // project differs from the one it knows (undo / redo / open). Returns at
  // once while a job runs (except to record what it finished).
  void Poll(EditorState& state);

  // ---- the session -------------------------------------------------------------
  bool HasSession() const;
  int CurrentRecord() const;  // -1 without a session
  int Generation() const;     // the current record's GA generation; -1 without
  const std::string& error() const { return error_; }  // the last refusal / failure

  // ---- the grid (cheap; reads the last published generation) ------------------
  int CandidateCount() const;            // the whole population
  std::vector<EvolveTile> Grid() const;  // the current page's tiles
  std::vector<EvolveTile> AllTiles() const;
  // DOF values of the character for candidate `index` (tile order) at
  // time t (seconds, looped over the clip's duration), from the motion baked
  // once per generation: a copy and an interpolation, no FK. False when
  // index is out of range or there is no session.
  bool CandidatePose(int index, float t, std::vector<float>& out) const;
  float CandidateDuration() const;       // the base clip's duration, 0 without session
  const std::string& Character() const;  // the session's character

  // ---- ranking (undoable; recorded in the document; refused while busy) -----
  // Moves candidate `id` to position `to` (0 = best) of the ranking; an
  // unranked candidate joins it there. Consecutive edits merge into one undo
  // step.
  bool MoveCandidate(EditorState& state, uint64_t id, int to);
  // Number key: `rank` 1-based; the same as MoveCandidate(id, rank - 1).
  bool SetRank(EditorState& state, uint64_t id, int rank);
  bool ThumbsUp(EditorState& state, uint64_t id);    // to the top of the ranking
  bool ThumbsDown(EditorState& state, uint64_t id);  // to the bottom
  bool ClearRanking(EditorState& state);
  // "Pick as parent": toggles id among the next generation's only parents.
  bool TogglePickParent(EditorState& state, uint64_t id);
  std::vector<uint64_t> Ranking() const;  // best first

  // ---- history -----------------------------------------------------------------
  std::vector<EvolveHistoryPoint> History() const;
  // Makes `record` current (undoable "Evolve: go to generation G"); stepping
  // from it then branches.
  bool GoTo(EditorState& state, int record);

  // ---- keep ----------------------------------------------------------------------
  // Candidate `id` of the current generation -> a new clip of ordinary keys
  // (EvolutionSession::KeepCommand, one undo step) labelled `label` (may be
  // empty), then makes it the editor's current clip. Returns the clip's name
  // or "" (error() says why).
  std::string Keep(EditorState& state, uint64_t id, const std::string& label = "");

  // ---- teach ---------------------------------------------------------------------
  // "Teach the classifier from my ranking" (Zakaria's incremental mode, issue
  // 11): the first `top_k` candidates of the user's ranking (ranked ones
  // only, best first) -> clips labelled `label`, named like Keep's, in ONE
  // undo step ("Teach classifier: 3 clips labelled 'kick'"). The examples
  // become project data, so `kinevo-cli train` on the saved project learns
  // the same. Does not switch the current clip. Returns the clip names in
  // rank order, or {} (error() says why: no ranking, busy, empty label).
  std::vector<std::string> Teach(EditorState& state, int top_k, const std::string& label);
  // The label Teach proposes: the label of setup's first must_be classifier
  // term; "" when there is none.
  std::string DefaultTeachLabel() const;

  // ---- tests ------------------------------------------------------------------------
  // Called on the worker thread before each generation the job steps (and
  // before the start evaluation); a test blocks in it to prove Poll does not
  // wait. Set before Start/NextGeneration.
  void SetWorkerHookForTest(std::function<void()> hook);

 private:
  // Records what a finished job left (Poll) before an action edits.
  void Settle(EditorState& state);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string error_;
};

}  // namespace kinevo::ui
