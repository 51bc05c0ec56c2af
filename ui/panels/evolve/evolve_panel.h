#pragma once

// The Evolve workspace's window side (docs/EVOLVE_PANEL.md): the setup in
// the right-hand panel, the grid of live candidates where the viewport is,
// the history plot where the timeline is. All state of the evolution lives
// in the headless ui::EvolveWorkspace (ui/evolve/evolve_workspace.h,
// EditorState::evolve()); this
// class keeps only its widgets' state (a drag in progress, the enlarged
// tile, the grid's clock and camera) and the per-tile scene geometry the
// renderer draws as one view per tile (Renderer::DrawFrame with SceneViews).
//
// Section index, by file:
//   evolve_panel.cpp          frame order, Poll, the toolbar, Teach, views
//   evolve_setup_panel.cpp    the setup (character, clips, the clip x DOF
//                             table, GA settings, fitness terms, validation)
//   evolve_grid_panel.cpp     tiles: geometry, camera, labels, ranking input
//   evolve_history_panel.cpp  the best / mean / classifier plot, GoTo

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "ui/editor_state.h"
#include "ui/evolve/evolve_workspace.h"
#include "ui/panels/evolve/grid_layout.h"
#include "ui/renderer.h"

namespace kinevo::ui {

class ClassifierTraining;  // ui/learn/classifier_training.h

class EvolvePanel {
 public:
  // Every frame, in either workspace: the workspace's Poll (a job finishing
  // while the animator keys in the Layout workspace is still recorded).
  void Poll(EditorState& s);
  // The Evolve workspace's three panels and its keys; call instead of the
  // inspector, timeline and viewport while s.workspace is kEvolve. `dt` is
  // the frame's seconds (the grid's candidates play on their own clock).
  void Draw(EditorState& s, float dt);
  // The scene views Draw prepared (one per visible tile, or one enlarged),
  // in framebuffer pixels scaled by `fb_scale`; valid until the next Draw.
  std::span<const SceneView> Views(float fb_scale_x, float fb_scale_y);
  // The Learn window's training, which "Teach classifier..." retrains after
  // adding the ranked candidates as labelled clips (the editor owns both).
  void SetTraining(ClassifierTraining* training) { training_ = training; }

 private:
  // evolve_panel.cpp
  void DrawToolbar(EditorState& s, const GridRect& bar);
  // "Teach classifier...": the popup's label, top k and Teach and retrain.
  void DrawTeachPopup(EditorState& s);

  // evolve_setup_panel.cpp
  void DrawSetup(EditorState& s);
  void DrawExamples(EditorState& s);
  void DrawGaSettings(EditorState& s);
  void DrawTerms(EditorState& s);
  // The validation messages that name `field` (their text starts with it),
  // in red under the widget just drawn.
  void ShowProblems(const std::string& field);
  void RefreshChecks(const EditorState& s);

  // evolve_grid_panel.cpp
  void DrawGrid(EditorState& s, const GridRect& area);
  void DrawTile(EditorState& s, const EvolveTile& tile, int position, const GridRect& r,
                bool enlarged);
  void BuildTileGeometry(const EditorState& s, const std::vector<EvolveTile>& tiles);
  void FrameCandidates(const EditorState& s, const std::vector<EvolveTile>& tiles, float aspect);
  void HandleGridInput(EditorState& s, const GridRect& area);
  void DrawPager(EditorState& s, const GridRect& area);

  // evolve_history_panel.cpp
  void DrawHistory(EditorState& s);

  // EditorState::evolve(), set by Poll and Draw each frame.
  EvolveWorkspace* ws_ = nullptr;

  // Setup checks, recomputed only when the setup or the project changes.
  EvolveWorkspaceSetup checked_setup_;
  uint64_t checked_revision_ = UINT64_MAX;
  bool checked_once_ = false;
  std::vector<std::string> problems_;
  uint64_t cartesian_ = 0;
  std::string preview_;         // "12 candidates: 4 combinations + 8 mutants"
  int add_term_ = 0;            // the "Add term" list's choice
  bool scroll_to_end_ = false;  // a term was added: show it
  // The longest frame (dt, ms) since the current job started; logged when it
  // ends, so an animator (and the bench) can see the UI did not stall.
  float job_longest_ms_ = 0.0f;
  float job_longest_poll_ms_ = 0.0f;  // the longest EvolveWorkspace::Poll meanwhile
  bool job_was_running_ = false;

  // The grid: tiles in display order (ranked first, in ranking order, then
  // the rest best first), their geometry and the shared camera.
  std::vector<EvolveTile> tiles_;
  std::vector<SceneGeometry> geometry_;
  std::vector<GridRect> rects_;  // ImGui pixels, parallel to geometry_ / the views
  std::vector<SceneView> views_;
  std::vector<std::vector<float>> poses_;
  OrbitCamera camera_;
  std::vector<uint64_t> framed_ids_;  // the tiles the camera was framed for
  float framed_aspect_ = 0.0f;
  std::vector<GridRect> rects_for_input_;  // every tile's rectangle, even while one is enlarged
  float clock_ = 0.0f;                     // the grid's time, seconds; tiles loop it over the clip
  bool grid_playing_ = true;               // false: paused, the slider scrubs every tile at once
  float setup_w_ = 300.0f;                 // the setup panel's width, ImGui pixels
  int hovered_ = -1;                       // display position under the mouse, -1 none
  int pressed_ = -1;                       // display position where the left button went down
  bool dragging_ = false;
  uint64_t enlarged_ = 0;  // candidate id shown over the whole grid; 0 none
  bool has_enlarged_ = false;

  // "Teach classifier..." (evolve_panel.cpp).
  ClassifierTraining* training_ = nullptr;
  char teach_label_[64] = "";
  int teach_k_ = 3;
};

}  // namespace kinevo::ui
