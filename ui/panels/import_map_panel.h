// File > Import's second step when the clips are retargeted: the joint map
// as a table of the target's joints, each with a dropdown of the source's
// joints, filled by the automatic map (core::AutoMap through
// session::MapImport) with its confidence and reason per row. "Save map"
// writes the table as MAP.json (kinevo-cli import --map reads it back);
// "Import" hands the table to session::BuildImportCommand as the whole map.
// Anchors for UI scripts: "importmap:import", "importmap:cancel",
// "importmap:save", "importmap:row:<target joint>".
#pragma once

#include <string>

#include "core/io/retarget/retarget.h"
#include "session/import/import_command.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

class ImportMapPanel {
 public:
  // Shows the table for importing `file` onto `onto`; `mapping` is
  // session::MapImport's answer (its refusal, if any, is shown in red and the
  // table starts empty).
  void Open(std::string file, std::string onto, session::ImportMapping mapping);
  // Draws the modal while it is open; true in the frame the user pressed
  // Import (then file(), onto() and map() say what to import).
  bool Draw(EditorState& s);
  bool IsOpen() const { return open_; }
  const std::string& file() const { return file_; }
  const std::string& onto() const { return onto_; }
  const core::JointMap& map() const { return mapping_.map; }

 private:
  bool open_ = false;
  bool just_opened_ = false;
  std::string file_, onto_;
  session::ImportMapping mapping_;
  char save_path_[512] = {};
  std::string message_;
  bool message_is_error_ = false;
};

}  // namespace kinevo::ui
