#pragma once

// The editor's shared state: the open project and its undo stack, what is
// selected, the playhead and the unkeyed pose edits. Every panel reads it each
// frame and changes the project only through Execute() (core commands), so
// every edit is undoable. Panels keep their own interaction state (a drag in
// progress, a zoom) in their own classes; what two panels must agree on (the
// selected joint, the selected keys, the current clip) lives here.

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/base/status.h"
#include "core/command/command.h"
#include "core/project/project.h"
#include "ui/input/keymap.h"
#include "ui/pad/draw_ahead_pad.h"
#include "ui/pad/pad_drive.h"
#include "ui/pose/live_springs.h"
#include "ui/pose/pose_pipeline.h"
#include "ui/scene_mesh.h"
#include "ui/view/motion_path.h"
#include "ui/view/view_options.h"

namespace kinevo::ui {

class EvolveWorkspace;  // ui/evolve/evolve_workspace.h
class MogenWorkspace;   // ui/mogen/mogen_workspace.h
class DirectTool;       // ui/direct/direct_tool.h
class CrowdPlayer;      // ui/crowd/crowd_player.h

inline constexpr float kRadToDeg = 57.29577951308232f;

// Screen rectangles of the fixed layout, in ImGui (window) pixels. Computed
// once per frame by the editor before any panel draws.
struct EditorLayout {
  float menu_h = 20, status_h = 24, left_w = 240, right_w = 300, timeline_h = 180;
  // > 0 once the animator dragged the timeline panel's top edge: its height
  // from then on (ComputeLayout clamps it to the window).
  float timeline_user_h = 0;
  glm::vec2 view_pos{0, 0}, view_size{1, 1};
};

// The editor's workspaces, as Blender's tabs: Layout (viewport, inspector,
// timeline), Evolve (the grid of candidates, the evolution setup, the
// history; ui/panels/evolve/evolve_panel.h) and MoGen (the viewport with the
// draw-ahead ghosts, the driven / completed DOFs, the plots;
// ui/panels/mogen/mogen_panel.h). Switching keeps each one's state.
enum class Workspace { kLayout, kEvolve, kMogen };
inline constexpr int kWorkspaceCount = 3;

struct LogLine {
  std::string text;
  bool error = false;
};

// Preferences that persist between runs (see ui/preferences.h for the file).
struct EditorPreferences {
  float autosave_seconds = 60.0f;  // 0 turns autosave off
  int undo_depth = 1000;
  float ui_scale = 1.0f;
  std::vector<std::string> recent;  // most recent first, at most 10
  // The start screen (ui/panels/start_screen.h) opens when kinevo starts
  // without a project; its "Don't show at start" clears this.
  bool show_start_screen = true;
  // View > Onion Skin / Motion Paths and their settings (ui/view/): view
  // state, kept here rather than in the project so it never enters undo.
  ViewOptions view;
};

class EditorState {
 public:
  // ---- the document ---------------------------------------------------------
  core::Project project;
  std::string path;  // where the project was loaded from or saved to; "" if never
  core::UndoStack undo;
  uint64_t saved_revision = 0;  // undo.revision() at the last save or load
  // Counts SetProject calls (Open, New, recover): a background job started on
  // one project can tell that another replaced it before it finished.
  uint64_t project_serial = 0;

  // ---- what the animator is looking at --------------------------------------
  int current_clip = -1;  // index into project.clips; -1 shows the whole timeline
  float time = 0.0f;      // playhead, seconds, within [TimeStart(), TimeEnd()]
  bool playing = false;
  bool loop = true;
  Workspace workspace = Workspace::kLayout;
  Selection selection;               // the selected joint, if any
  bool scroll_to_selection = false;  // the outliner scrolls to it once
  // Keys selected in the dope sheet / curve editor, in the current clip.
  // Indices are (channel, key); ValidateKeySelection() drops stale ones after
  // every edit, undo and redo.
  std::vector<core::KeyRef> selected_keys;
  // Unkeyed pose edits (character, dof) → value, as Blender's: they last
  // until the frame changes, an undo, or a key is inserted.
  std::map<std::pair<int, int>, float> overrides;
  // Values the user drives live from a channel, (character, dof) → value:
  // the pose pipeline's stage 3, written each frame by UpdateLiveDrive
  // (ui/pad/live_drive.h) from the pad's pen or a gamepad's stick through
  // pad_drive, kept while the point holds still, cleared when the driver
  // lets go. Not project data (no undo); MoGen's Record makes keys of it.
  std::map<std::pair<int, int>, float> live_drive;
  // The blend-space window's live preview, (character, dof) -> value: the
  // mix at the pad's parameter and the playhead's phase, written each frame
  // by BlendPanel while it previews, empty otherwise. Enters the pose
  // pipeline as driven DOFs (stage 3, after live_drive). Not project data.
  std::map<std::pair<int, int>, float> blend_preview;
  // What the pad's pen or the gamepad drives (ui/pad/pad_drive.h).
  PadDrive pad_drive;
  // Where the drive point comes from: the pad's pen (and its autopilot) or
  // the gamepad's left stick.
  enum class DriveSource : uint8_t { kPen, kGamepad };
  DriveSource drive_source = DriveSource::kPen;
  // The drive point in canvas units, and whether it has driven since the
  // target was chosen (before that the clip shows through).
  glm::vec2 drive_point{0.5f, 0.5f};
  bool drive_started = false;
  // The first gamepad as GLFW reports it (filled by the window's backend
  // each frame, or by the `gamepad` script command, which then wins until
  // `gamepad off`): sticks in [-1, 1], y down.
  struct Gamepad {
    bool connected = false;
    bool scripted = false;
    glm::vec2 left{0.0f}, right{0.0f};
  };
  Gamepad gamepad;
  std::vector<std::vector<float>> poses;  // poses[c]: DOF values of character c now
  // pose_stages[c][d]: which stage of character c's pose pipeline set DOF d
  // (source, override, driven, completed; docs/POSE_PIPELINE.md).
  std::vector<std::vector<PoseStage>> pose_stages;
  // One pose pipeline per character: what EvaluatePoses shows goes through it,
  // so driven and completed DOFs (MoGen) plug in here.
  std::vector<PosePipeline> pose_pipelines;
  // The spring chains of the "secondary" document drawn live over each
  // character's pipeline result (ui/pose/live_springs.h), until baked; the
  // Secondary Motion window's "Live" turns them off.
  std::vector<LiveSprings> live_springs;
  bool springs_live = true;
  OrbitCamera camera;
  // Ghosts and motion paths the viewport draws over the scene this frame
  // (onion skinning, MoGen's prediction); cleared at the start of each frame,
  // filled by their producers after the poses are evaluated.
  ViewportOverlays overlays;
  // The selected joint's motion path, recomputed only when the undo
  // revision, the clip, the selection or the range changes
  // (ui/view/view_overlays.h fills overlays from it).
  MotionPathCache motion_paths;
  // The View Options window (View > Onion Skin & Motion Path Settings...,
  // ui/panels/view_options.h) is shown.
  bool view_options_open = false;
  // Set by Home, View > Frame all and opening a project; the viewport then
  // fits the camera to every character over the whole time range and clears
  // it. frame_selected_requested (F, numpad period) frames the selection.
  bool frame_all_requested = true;
  bool frame_selected_requested = false;
  // A prop's node picked in the viewport (-1: none); the inspector edits its
  // transform. A selected joint takes precedence.
  int selected_node = -1;
  int curve_dof = -1;        // the DOF last touched in the inspector
  bool show_curves = false;  // select the Curves tab on the next frame
  // Set while drawing by a key panel under the mouse (dope sheet, track
  // view); cleared by the timeline panel each frame. The global Delete / X
  // leaves the keys to that panel, which deletes its selection instead.
  bool keys_panel_hovered = false;
  // The mouse was over the curve editor last frame: Home, T, Ctrl+E and A
  // belong to it then (Blender's keys act on the area under the mouse), so the
  // global shortcuts skip Home and Ctrl+E.
  bool curve_editor_hovered = false;

  // ---- messages and frame -----------------------------------------------------
  std::deque<LogLine> log;
  std::string status = "Ready";
  std::deque<float> frame_ms;  // the last 120 frame times
  EditorLayout layout;
  EditorPreferences preferences;
  std::string device_name;
  bool quit_requested = false;
  // A UI script's monkey is running (ui/script/monkey.h): New, Open and Quit
  // are refused, so undo can always walk back to the opened project, and the
  // file dialog stays inside the folder it opened in.
  bool monkey_active = false;
  // The global shortcuts: the editor dispatches them, menus show them.
  Keymap keymap = Keymap::Default();
  // Named screen points (ImGui pixels) published by panels while drawing
  // this frame, for UI scripts: "joint:l_knee", "curve.key:3", "menu:File".
  // Cleared at the start of every frame.
  std::map<std::string, glm::vec2> anchors;
  // ---- files (ui/panels/menu_bar.h) ----
  // The recovery file offered at startup while "Recover unsaved changes?" is
  // up, "" otherwise. A UI script answers it by setting recovery_answer
  // (1: Recover, -1: Discard); the menu bar acts on it in the next frame.
  std::string recovery_offer;
  int recovery_answer = 0;
  // Set by the `start_screen` script command: the start screen opens on the
  // next frame even in a scripted run (ui/panels/start_screen.h).
  bool start_screen_requested = false;
  bool start_screen_open = false;  // kept up to date by the start screen, for scripts
  // The Learn window (Learn > Classifier..., ui/panels/learn_panel.h) is shown.
  bool learn_panel_open = false;
  // The draw-ahead pad window (Window > Draw-ahead pad..., ui/panels/pad_panel.h)
  // is shown.
  bool pad_open = false;
  // The Direct window (Window > Direct..., ui/panels/direct_panel.h) is shown.
  bool direct_open = false;
  // The Secondary Motion window (Window > Secondary Motion...,
  // ui/panels/secondary_panel.h) is shown.
  bool secondary_open = false;
  // The viewport's Direct tool and the Direct window share it (created on
  // first use).
  DirectTool& direct_tool();
  // The Rules window (Window > Rules..., ui/panels/rules_panel.h) is shown.
  bool rules_open = false;
  // The Crowd window (Window > Crowd..., ui/panels/crowd_panel.h) is shown.
  bool crowd_open = false;
  // The crowd playing the project's "crowd" document (view state, made on
  // first use; it follows the document by itself: undo, redo, Open).
  CrowdPlayer& crowd();
  // The blend-space window (Window > Blend spaces..., ui/panels/blend_panel.h)
  // is shown.
  bool blend_open = false;
  // The pad's strokes, completer and autopilot (ui/pad/draw_ahead_pad.h):
  // made on first use, kept while the window is closed and across projects
  // (the pad is not project data; docs/PAD.md).
  DrawAheadPad& pad() {
    if (pad_ == nullptr) pad_ = std::make_shared<DrawAheadPad>();
    return *pad_;
  }

  // ---- evolution (ui/evolve/evolve_workspace.h) ----
  // The Evolve workspace: setup, generation jobs, grid, ranking, history,
  // keep. Made on first use; it follows the project's evolution document
  // by itself (undo, redo, Open), so SetProject needs not touch it.
  EvolveWorkspace& evolve();
  // ---- MoGen (ui/mogen/mogen_workspace.h) ----
  // The MoGen mode: driven set, Train / Supervise / Autopilot, record. Made
  // on first use; it follows project.extensions["mogen"] by itself.
  MogenWorkspace& mogen();

  // ---- document operations ---------------------------------------------------
  // Replaces the project (after Open or New): clears undo, selection, edits.
  void SetProject(core::Project p, std::string from_path);
  // Loads `file`; on failure logs the error (naming the file and place) and
  // keeps the current project.
  bool Open(const std::string& file);
  // Atomic save (core::SaveProject); on success the project is clean.
  bool Save(const std::string& file);
  bool Dirty() const { return undo.revision() != saved_revision; }

  void Log(std::string message);
  void LogError(std::string message);

  // ---- selection -------------------------------------------------------------
  bool SelectJointByName(const std::string& name);
  bool SelectClipByName(const std::string& name);
  void SwitchClip(int clip);
  // The selected joint's DOFs, translations first; empty without a selection.
  std::vector<int> SelectedDofs() const;
  void ValidateKeySelection();
  // What must hold between frames whatever the user did: the project
  // validates; the current clip, selection, selected node, selected keys and
  // playhead are in range. The error names the first broken one (the editor
  // monkey checks it after every step). Poses are not checked: the next
  // frame evaluates them anew.
  core::Status CheckInvariants() const;

  // ---- time --------------------------------------------------------------------
  const core::Clip* CurrentClip() const;
  float TimeStart() const;
  float TimeEnd() const;
  float FrameRate() const;
  int Frame() const;
  int FrameCount() const;
  float SnapTime(float t) const;
  // Moves the playhead by dt, looping or stopping at the end.
  void Advance(float dt);
  // Sets the playhead (clamped); a new frame drops the unkeyed edits.
  void ChangeTime(float t);
  // Fills poses (and pose_stages) through each character's pose pipeline:
  // the current clip (or the timeline), then the overrides.
  void EvaluatePoses();

  // ---- edits (all through core commands) ---------------------------------------
  // Runs the command on the undo stack; logs its label or its error.
  // `merge` folds it into the previous step (continuous drags).
  bool Execute(std::unique_ptr<core::Command> command, bool merge = false);
  void Undo();
  void Redo();
  // The clip keys go into: the current clip when it animates the selected
  // character; otherwise -1 after logging what to do.
  int KeyClip();
  bool HasKeyAt(int dof) const;
  void KeyDof(int dof);
  void KeySelectedJoint();
  // Deletes the keys at the current frame on the selected joint's DOFs.
  void DeleteKeysAtFrame();

 private:
  // shared_ptr: the workspace's type stays incomplete here (this header is
  // included everywhere; the workspace pulls in the session layer).
  std::shared_ptr<EvolveWorkspace> evolve_;
  std::shared_ptr<MogenWorkspace> mogen_;
  std::shared_ptr<DirectTool> direct_tool_;
  std::shared_ptr<DrawAheadPad> pad_;
  std::shared_ptr<CrowdPlayer> crowd_;
};

}  // namespace kinevo::ui
