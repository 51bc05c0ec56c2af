#pragma once

// The main menu bar (File, Edit, View) and the dialogs it opens.

#include <string>

#include "ui/editor_state.h"

namespace kinevo::ui {

class MenuBar {
 public:
  void Draw(EditorState& s);
  // Opens the Open / Save As dialog (also from Ctrl+O / Ctrl+Shift+S).
  void RequestOpen(EditorState& s);
  void RequestSaveAs(EditorState& s);

 private:
  void OpenPathPopup(EditorState& s, bool save_as);
  void DrawPopups(EditorState& s);

  bool open_popup_ = false;
  bool popup_save_as_ = false;
  char path_buffer_[1024] = {};
  std::string popup_error_;
};

}  // namespace kinevo::ui
