#pragma once

// The bottom panel: transport (play, step, loop, clip, frame, frame rate) and
// the tabs Dope sheet (Tracks without a current clip), Curves, Metrics and Log.

#include "ui/editor_state.h"
#include "ui/panels/curve_editor.h"
#include "ui/panels/dope_sheet.h"
#include "ui/panels/metrics_panel.h"

namespace kinevo::ui {

class TimelinePanel {
 public:
  void Draw(EditorState& s);

  DopeSheet& dope_sheet() { return dope_sheet_; }
  CurveEditor& curve_editor() { return curve_editor_; }

 private:
  void DrawTransport(EditorState& s);
  void DrawFrameRate(EditorState& s);
  void DrawSplitter(EditorState& s);
  void DrawLog(EditorState& s);

  DopeSheet dope_sheet_;
  CurveEditor curve_editor_;
  MetricsPanel metrics_;
  bool resizing_ = false;  // dragging the panel's top edge
};

}  // namespace kinevo::ui
