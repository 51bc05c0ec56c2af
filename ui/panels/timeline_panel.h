#pragma once

// The bottom panel: transport (play, step, loop, labels, clip, frame, frame
// rate) and the tabs Dope sheet (Tracks without a current clip), Curves,
// Metrics and Log. With Labels on, the dope sheet shows the label track above
// its ruler: what the project's classifier recognises over the clip, as
// coloured ranges with the label and its probability (ui/learn/label_track.h).

#include "ui/editor_state.h"
#include "ui/learn/label_track.h"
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
  void DrawLabelTrack(EditorState& s);

  DopeSheet dope_sheet_;
  CurveEditor curve_editor_;
  MetricsPanel metrics_;
  bool resizing_ = false;  // dragging the panel's top edge
  LabelTrack label_track_;
};

}  // namespace kinevo::ui
