#pragma once

// The draw-ahead pad window (Window > Draw-ahead pad...): a canvas the user
// draws on with the mouse or a pen, the completer's prediction of the next
// second drawn ahead of the pen in cyan, the autopilot's own strokes in
// orange, old lines fading to grey and away; a toolbar with Autopilot,
// Clear, Train (forget), the completer and how much was learned. What it
// shows and does is ui/pad/draw_ahead_pad.h (headless, EditorState::pad());
// this file hands it the pen and draws it. docs/PAD.md.
//
// Anchors for UI scripts: pad.canvas (its centre), pad.ring:K (K = 0..15:
// points on a circle of radius 0.3 about the centre, for scripted drags),
// pad.autopilot, pad.clear, pad.train, pad.completer, pad.completer:NAME;
// and the pad's published values: pad.prediction (the draw-ahead's end,
// while it has at least 5 pen-down points), pad.prediction.near:N (every
// pen-down point of it within N % of the canvas of the user's drawing; N in
// 2, 5, 10, 20), pad.autopilot.pen (while the autopilot draws),
// pad.autopilot.seconds:K (it has drawn for at least K whole seconds, K up
// to 10), pad.autopilot.drawn:K (it drew at least K points with the pen down
// since it took over; K in 10, 30, 60), pad.autopilot.near:N (all its points
// of this run within N % of the user's drawing). What the pen drives
// (ui/pad/pad_drive.h): pad.drive, pad.drive:NAME (none, right_hand,
// left_hand, hips_path), pad.drive.character[:NAME] (with several characters),
// pad.drive.pen, pad.drive.gamepad, pad.drive.reached (a driven hand is on
// its target within 1 cm).

#include "ui/editor_state.h"

namespace kinevo::ui {

class PadPanel {
 public:
  // Ticks the pad by dt (the frame's seconds) and draws the window while
  // s.pad_open (its close button clears it). Closed, the pad does not tick:
  // its clock, fading and autopilot pause.
  void Draw(EditorState& s, float dt);

 private:
  void DrawToolbar(EditorState& s);
  void DrawDriveBar(EditorState& s);
  void DrawCanvas(EditorState& s, float dt);

  float tick_ms_ = 0.0f;  // the pad's Tick (steps and Predict), smoothed, for the toolbar
};

}  // namespace kinevo::ui
