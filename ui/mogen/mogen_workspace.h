#pragma once

// The MoGen mode's logic (issue 12; docs/MOGEN_PANEL.md): for one character,
// which DOFs the user drives and which the system completes, the modes
// Train / Supervise / Autopilot run at a fixed step ΔT = 1/30 s whatever the
// display rate, the draw-ahead ghosts, the plots' data, Record, and the
// trained memory saved with the project. Headless: the panel
// (ui/panels/mogen/mogen_panel.h) only draws what this says and calls it.
//
// Per frame the editor calls Update(state, dt) after EvaluatePoses: the
// pose EvaluatePoses made for the character (its source clip plus the
// user's gizmo / IK overrides) is the user's input; the workspace steps its
// completer as many times as dt covers (at most kMaxStepsPerFrame) and
// replaces state.poses[character] by the run's pose: driven DOFs the user's
// values exactly, completed DOFs the completer's (interpolated inside the
// step), and pushes the ghosts into state.overlays.
//
// The document: project.extensions["mogen"] (kExtension), compact JSON
//   {"format": "kinevo-mogen-mode", "version": 1, "character": "humanoid",
//    "completer": "mogen", "driven": ["hips.tx", ...], "pen": "relation",
//    "memory": {...}}
// "memory" is the trained generator (learn/mogen/memory_file.h), absent
// before the first training. "pen" (absent: "ik") says how the pad moves
// the DOFs it drives in Supervise (see SetPenOnly).
//
// The pad's pen (issue 12, D = E ∪ C): a memory first trained while the pad
// drives this character gets two environment channels after the DOFs,
// "pad x" and "pad y" (canvas units, EditorState::drive_point), always
// driven by the user in Train and Supervise. A memory without them (older,
// or trained with the pad off) keeps its DOF-only channels. Every change — a training run, a
// driven-set change, another completer or character — is one SetExtensionCommand, so undo, save,
// autosave and reopening cover it; the workspace follows the document by itself (undo, redo, Open),
// as the Evolve workspace does.
//
// Runs never write the trained memory: Supervise and Autopilot step a copy,
// so what was learned stays what the last training made.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "core/base/background_job.h"
#include "core/base/status.h"
#include "learn/mogen/completer.h"
#include "learn/mogen/generator.h"
#include "learn/mogen/pose_channels.h"

namespace kinevo::ui {

class EditorState;

enum class MogenMode : uint8_t {
  kIdle,       // nothing runs; the editor shows its own pose
  kTrain,      // every DOF driven by the shown pose; the memory learns
  kSupervise,  // the driven DOFs follow the shown pose, the rest is completed
  kAutopilot,  // no input: the completer runs on its own
};
// "idle", "train", "supervise", "autopilot".
const char* MogenModeName(MogenMode mode);

// One ST3 group, named for the panel.
struct MogenGroup {
  double steps_ago = 0.0;  // Tc - T_j in steps
  float area = 0.0f;
  std::vector<int> dofs;  // the character's DOF indices
};

class MogenWorkspace {
 public:
  static constexpr const char* kExtension = "mogen";
  static constexpr double kStep = 1.0 / 30.0;  // ΔT, seconds
  // Steps one Update may make: a long frame (a stall, a breakpoint) is not
  // made up with a burst of steps that would stall the next frame too.
  static constexpr int kMaxStepsPerFrame = 4;
  // A run's steps kept for Record and the trail: 10 minutes at 30 Hz.
  static constexpr int kMaxRecordSteps = 18000;
  // Training frames kept for the nearest-neighbour baseline (20 minutes).
  static constexpr int kMaxTrainingFrames = 36000;
  static constexpr int kPredictSteps = 30;  // the draw-ahead second
  // The completers the combo offers: "mogen" (ours), "mogen-paper" (the
  // paper's rules as written), "hold", "linear", "nearest".
  static std::vector<std::string> CompleterNames();
  // Presets of the driven set, by name: "hips", "hips + right arm",
  // "legs", "everything", "nothing".
  static std::vector<std::string> PresetNames();

  MogenWorkspace();
  ~MogenWorkspace();
  MogenWorkspace(const MogenWorkspace&) = delete;
  MogenWorkspace& operator=(const MogenWorkspace&) = delete;

  // ---- following the document ------------------------------------------------
  // Reads project.extensions["mogen"] when it changed since the last call
  // (undo, redo, Open, another helper's command). A damaged document is
  // refused: error() names the project file and the JSON path, the
  // workspace keeps no memory, and nothing in the project changes.
  void Sync(EditorState& state);

  // ---- setup (each one SetExtensionCommand; false + state's log on error) ----
  int character() const { return character_; }  // -1: the project has none
  bool SetCharacter(EditorState& state, int character);
  // driven()[d]: 1 where the user drives DOF d of character().
  const std::vector<uint8_t>& driven() const { return driven_; }
  // Drives (1) or releases (0) the listed DOFs, one undo step named `label`.
  bool SetDriven(EditorState& state, const std::vector<int>& dofs, bool drive,
                 const std::string& label);
  // A preset of PresetNames().
  bool ApplyPreset(EditorState& state, const std::string& preset);
  const std::string& completer() const { return completer_; }
  bool SetCompleter(EditorState& state, const std::string& name);
  // ---- the pad's pen as two DIM channels ---------------------------------------
  static constexpr const char* kPadX = "pad x";
  static constexpr const char* kPadY = "pad y";
  // The environment channels of the DIM space after the DOFs: 0, or 2 (the
  // pen) when the memory has them.
  int env_channels() const { return env_; }
  // DIM channels in all (DOFs + environment).
  int channel_count() const { return dim_layout_.size(); }
  // A DIM channel's name ("l_knee.rx", "pad x"); "?" out of range.
  std::string ChannelName(int channel) const;
  // True when the pad drives this character, so a new memory gets the pen.
  bool PadDrivesCharacter(const EditorState& state) const;
  // Pen only: in Supervise the pad's pen is the user's only input for the
  // DOFs the pad drives (released to MoGen, which completes them through
  // what it learned with the pen: relation, not IK); off, those DOFs are
  // driven again and follow the pad's IK (the default). Refused with a
  // message without the pad channels or with the pad driving nothing here.
  // One undo step.
  bool pen_only() const { return pen_only_; }
  bool SetPenOnly(EditorState& state, bool on);

  // The character's sections as the classifier reads them
  // (session::CharacterSections), then "other" for the DOFs none of them
  // reads: name and DOF indices; every DOF is in exactly one.
  struct Section {
    std::string name;
    std::vector<int> dofs;
  };
  const std::vector<Section>& sections() const { return sections_; }

  // ---- modes -------------------------------------------------------------------
  MogenMode mode() const { return mode_; }
  // Starts a mode (stopping the current one first). Refused with a message
  // in error() and the log: Supervise / Autopilot without a trained memory
  // ("train first: the memory is empty"), Supervise with no DOF completed
  // ("no DOF is completed"), Autopilot before any frame was seen. Train and
  // Supervise start the playhead when a clip is current (the clip drives).
  bool Start(EditorState& state, MogenMode mode);
  // Stops the run. A training run that saw steps becomes one undo step
  // ("Train MoGen (N steps)") holding the new memory.
  void Stop(EditorState& state);
  // Trains on `clip` (of character()) at once: its frames resampled at ΔT,
  // `loops` times over (1..50), one undo step. False with a message when
  // the clip is not the character's or does not bake.
  bool TrainOnClip(EditorState& state, int clip, int loops);
  // Forgets the memory (one undo step).
  bool ClearMemory(EditorState& state);

  // ---- per frame ------------------------------------------------------------------
  // Steps the run by dt seconds of display time and puts its pose and
  // ghosts into `state` (see the file comment). Idle: only Sync.
  void Update(EditorState& state, float dt);
  // The same steps with a given user input instead of state.poses, for tests:
  // `input` is the character's pose the user shows now.
  void Advance(EditorState& state, const std::vector<float>& input, float dt);

  // ---- take-over and give-back (Supervise) --------------------------------------
  // A DOF the user touches (an override appears on it) while it is
  // completed becomes driven (one undo step, "Take over l_knee.rx"). Called
  // by Update; public for tests.
  void TakeOverTouched(EditorState& state);

  // ---- record --------------------------------------------------------------------
  // Stops the run and makes its committed steps a new clip of the character
  // (one linear key per step on every DOF, ClipFromPoses), named
  // "<character>_mogen" made unique ("humanoid_mogen (2)"); one undo step. Returns the clip's
  // index, -1 with a message when nothing was run.
  int Record(EditorState& state);
  // The steps Record would write (each a pose of the character).
  int recorded_steps() const { return static_cast<int>(recorded_.size()); }
  const std::vector<float>& recorded_pose(int k) const { return recorded_[static_cast<size_t>(k)]; }

  // ---- what the panel shows --------------------------------------------------------
  const std::string& error() const { return error_; }
  bool has_memory() const { return trained_ != nullptr && trained_->step_count() > 0; }
  int64_t trained_steps() const { return trained_ ? trained_->step_count() : 0; }
  int pattern_count() const;    // stored segments over every channel
  size_t memory_bytes() const;  // Generator::MemoryBytes
  int64_t run_steps() const { return run_steps_; }
  // Steps of display time not yet stepped (in [0, ΔT)), for the tests.
  double pending_time() const { return accumulator_; }
  // The pose of the last committed step (empty before one).
  const std::vector<float>& last_pose() const { return last_out_; }
  // The ghosts' poses ahead (the last finished prediction), nearest first.
  const std::vector<std::vector<float>>& ahead() const { return ahead_; }
  // The sideways distance between neighbouring ghosts, metres along the
  // root's x (0: every ghost where its pose puts it). Not saved.
  float ghost_spread() const { return ghost_spread_; }
  void set_ghost_spread(float metres) { ghost_spread_ = metres; }
  // True while the draw-ahead prediction runs on its background job.
  bool predicting() const { return predict_job_.Running(); }
  // Waits for a running prediction and takes its result (tests, benches).
  void FinishPrediction();
  // Plots, from the running generator (or the trained one when idle):
  // ST2 over the last `window` steps, oldest first; empty for a baseline.
  std::vector<float> St2History(int window) const;
  // att of DOF d over the last `window` steps at the key points' times
  // (steps ago, value); empty for a baseline.
  std::vector<std::pair<float, float>> Attention(int dof, int window) const;
  // Tc - T_d for DOF d, -1 when none.
  double SelectedStepsAgo(int dof) const;
  std::vector<MogenGroup> Groups() const;
  // The memory as saved (MemoryToJson), "" without one: for the tests' bit-for-bit check.
  std::string MemoryText() const;

 private:
  const learn::mogen::Generator* PlotGenerator() const;
  // The setup of a fresh character (-1: the one the first clip animates):
  // the hips driven, no memory.
  void ResetSetup(EditorState& state, int character);
  bool Commit(EditorState& state, std::string label, bool with_new_memory);
  std::string DocumentText(bool with_new_memory) const;
  core::Status Load(EditorState& state, const std::string& text);
  std::unique_ptr<learn::mogen::Completer> MakeRunCompleter(std::string* why) const;
  void DimFrame(const std::vector<float>& pose, const std::vector<float>& before,
                std::vector<float>& out) const;
  void StepOnce(const std::vector<float>& input);
  void StartPrediction();
  void TakePrediction();
  void AheadFromPrediction();  // predict_frames_ -> ahead_
  void Show(EditorState& state, const std::vector<float>& input);
  bool Fail(EditorState& state, std::string message);

  int character_ = -1;
  std::string character_name_;
  std::vector<uint8_t> driven_;
  std::string completer_ = "mogen";
  std::vector<Section> sections_;
  learn::mogen::PoseChannels layout_;      // the character's DOFs
  learn::mogen::PoseChannels dim_layout_;  // layout_ + env_ environment channels
  int env_ = 0;
  bool pen_only_ = false;
  glm::vec2 pen_{0.5f};  // the pen's point the next step sees
  void SetEnv(int env);
  std::vector<uint8_t> DimMask(const std::vector<uint8_t>& dofs, bool env) const;
  std::vector<std::string>
      dof_names_;  // the character's DOFs (layout_ renames the root's velocities)
  // The trained memory (ALL(t)), with the document's settings; null before
  // the first training.
  std::shared_ptr<learn::mogen::Generator> trained_;
  std::string memory_text_;  // the document's "memory" as loaded or saved, compact
  std::string synced_text_;  // the whole extension text last seen ("" = absent)
  bool synced_once_ = false;
  uint64_t synced_serial_ = 0;
  std::vector<std::vector<float>> training_frames_;  // DIM frames, for "nearest"

  MogenMode mode_ = MogenMode::kIdle;
  std::unique_ptr<learn::mogen::Completer> run_;
  int64_t run_steps_ = 0;
  double accumulator_ = 0.0;
  std::vector<float> last_in_, last_out_, prev_out_;
  std::vector<uint8_t> run_driven_;  // the mask the last step used
  std::vector<std::vector<float>> recorded_;
  std::vector<float> dim_, mask_dim_;
  std::string error_;

  // Draw-ahead: Predict(30) on a copy of the running generator, off the UI
  // thread; ahead_ holds the last finished one as poses.
  core::BackgroundJob predict_job_;
  std::unique_ptr<learn::mogen::Completer> predict_copy_;
  std::vector<float> predict_frames_;
  std::vector<float> predict_start_;
  std::vector<std::vector<float>> ahead_;
  float ghost_spread_ = 0.28f;
  int RootX() const;  // the root's x translation DOF, -1 when it has none
};

}  // namespace kinevo::ui
