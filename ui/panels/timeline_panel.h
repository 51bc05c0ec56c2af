#pragma once

// The bottom panel: transport (play, step, loop, clip, frame) and the tabs
// Dope sheet, Curves and Log.

#include "ui/editor_state.h"
#include "ui/panels/curve_editor.h"
#include "ui/panels/dope_sheet.h"

namespace kinevo::ui {

class TimelinePanel {
 public:
  void Draw(EditorState& s);

  DopeSheet& dope_sheet() { return dope_sheet_; }
  CurveEditor& curve_editor() { return curve_editor_; }

 private:
  void DrawTransport(EditorState& s);
  void DrawLog(EditorState& s);

  DopeSheet dope_sheet_;
  CurveEditor curve_editor_;
};

}  // namespace kinevo::ui
