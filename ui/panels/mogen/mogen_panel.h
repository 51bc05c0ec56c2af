#pragma once

// The MoGen workspace's window side (docs/MOGEN_PANEL.md): the Layout
// viewport stays (with the draw-ahead ghosts), the right-hand panel holds
// the setup — character, modes, training, the completer, the learned
// amount, Record, and the driven / completed tree (character → section →
// joint → DOF) — and the bottom strip, where the timeline is, plots ST2 and
// the selected DOF's attention over the recent history beside the current
// ST3 groups. Everything it shows and does is the headless
// ui::MogenWorkspace (ui/mogen/mogen_workspace.h, EditorState::mogen());
// this class keeps only the widgets' state.
//
// Anchors for UI scripts: mogen.character(:NAME), mogen.mode:train,
// mogen.mode:supervise, mogen.mode:autopilot, mogen.stop, mogen.train_clip(:NAME),
// mogen.loops, mogen.learn_clip, mogen.forget, mogen.completer(:NAME),
// mogen.preset(:NAME), mogen.play, mogen.record, mogen.section:NAME,
// mogen.joint:NAME, mogen.dof:NAME (the checkbox), mogen.plot:DOF (the
// label: plots that DOF), mogen.plots.

#include <string>

#include "ui/editor_state.h"

namespace kinevo::ui {

class MogenWorkspace;

class MogenPanel {
 public:
  // Every frame after EvaluatePoses: in the MoGen workspace the run steps
  // (MogenWorkspace::Update); elsewhere a run stops (a training run is
  // committed), since its pose would fight the Layout's.
  void Poll(EditorState& s, float dt);
  // The side panel and the bottom strip; call instead of the inspector and
  // the timeline while s.workspace is kMogen.
  void Draw(EditorState& s);

 private:
  void DrawSide(EditorState& s, MogenWorkspace& ws);
  void DrawTree(EditorState& s, MogenWorkspace& ws);
  void DrawPlots(EditorState& s, MogenWorkspace& ws);

  std::string train_clip_;
  int loops_ = 10;
  int plot_dof_ = -1;  // the DOF whose attention is plotted; -1: the first completed
};

}  // namespace kinevo::ui
