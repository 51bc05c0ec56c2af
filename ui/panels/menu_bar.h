#pragma once

// The main menu bar (File, Edit, View) and everything about files in the
// editor: New / Open / Open Recent / Save / Save As / Import / Export / Quit
// through the in-ImGui file dialog, "Save changes?" before the current
// project is closed, the Preferences window, autosave and the recovery
// offer at startup. The file operations that need no window are the free
// functions below (unit-tested in tests/ui/panels/file_menu_test.cpp).

#include <memory>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/command/command.h"
#include "core/io/gltf/gltf_export.h"
#include "core/project/project.h"
#include "ui/autosave.h"
#include "ui/editor_state.h"
#include "ui/panels/file_dialog.h"
#include "ui/panels/import_map_panel.h"
#include "ui/panels/render_dialog.h"

namespace kinevo::ui {

// File > New: like Blender's default scene, not empty and not the demo: the
// bundled humanoid and one empty 2 s, 30 fps clip "action" of it, so I keys
// at once.
core::Project NewProject();

// File > Import is session::BuildImportCommand (session/import/), shared
// with `kinevo-cli import`.
// File > Export: `clip` by name, or every clip when it is empty, to a .glb /
// .gltf file (core::ExportGltf with its default tolerances).
core::Status ExportClips(const core::Project& project, const std::string& file,
                         const std::string& clip, core::GltfExportStats* stats = nullptr);

class MenuBar {
 public:
  // At startup: reads the preferences file ("" for the default place) into
  // s.preferences (a bad file is logged and the defaults used) and applies
  // them; autosaves of untitled projects go beside that file. With
  // `read_only` the file is never written (automated runs: scripts and
  // screenshots must not change the user's Open Recent).
  void Init(EditorState& s, const std::string& preferences_path, bool read_only = false);
  // Replaces the autosave interval for this run (--autosave-seconds).
  void SetAutosaveOverride(float seconds) { autosave_.SetIntervalOverride(seconds); }
  // The project given on the command line was opened: remember it in Open
  // Recent, and offer a newer recovery file if one exists.
  void ProjectOpened(EditorState& s);

  // The menu bar; call first in the frame.
  void Draw(EditorState& s);
  // The dialogs, questions and the Preferences window; call last in the
  // frame, after every other window: Dear ImGui 1.86 asserts when a window
  // first appears after a modal popup in the same frame (its issue #4920).
  void DrawModals(EditorState& s);
  // Once per frame, `now` in seconds on a monotonic clock: autosave.
  void Tick(EditorState& s, double now);
  // True while a dialog or question is up: global shortcuts stay off.
  bool ModalOpen() const;

  // Menu actions, also from shortcuts. Those that close the project ask
  // "Save changes?" first when it is dirty.
  void RequestNew(EditorState& s);
  void RequestOpen(EditorState& s);
  void RequestOpenFile(EditorState& s, const std::string& path);
  void RequestSave(EditorState& s);
  void RequestSaveAs(EditorState& s);
  void RequestImport(EditorState& s);
  void RequestExport(EditorState& s);
  void RequestQuit(EditorState& s);
  // At exit (after the loop): waits for an autosave in flight; a clean
  // project leaves no recovery file behind.
  void Shutdown(EditorState& s);

  // The view options (s.preferences.view) changed: saves the preferences
  // file (shortcuts, the View Options window).
  void ViewOptionsChanged(EditorState& s) { SavePreferencesNow(s); }

  Autosave& autosave() { return autosave_; }
  // The Render menu, its dialog and the render job (ui/panels/render_dialog.h).
  RenderDialog& render() { return render_; }

 private:
  enum class Pending { kNone, kNew, kOpenDialog, kOpenFile, kQuit };
  enum class Dialog { kNone, kOpen, kSaveAs, kImport, kExport };

  void Guard(EditorState& s, Pending action, std::string path = "");
  void Perform(EditorState& s);
  bool OpenFile(EditorState& s, const std::string& path);
  bool SaveFile(EditorState& s, const std::string& path);
  void Remember(EditorState& s, const std::string& path);
  void SavePreferencesNow(EditorState& s);
  void AfterNewDocument(EditorState& s);
  void OfferRecovery(EditorState& s);
  void AnswerRecovery(EditorState& s, bool recover);
  std::string StartFolder(const EditorState& s) const;

  void DrawFileMenu(EditorState& s);
  void DrawRecentMenu(EditorState& s);
  void DrawDialog(EditorState& s);
  void DrawUnsavedQuestion(EditorState& s);
  void DrawRecoveryQuestion(EditorState& s);
  void DrawPreferences(EditorState& s);
  void DrawWorkspaceTabs(EditorState& s);

  std::string preferences_path_;
  bool preferences_read_only_ = false;
  Autosave autosave_;
  RenderDialog render_;
  FileDialog dialog_;
  ImportMapPanel import_map_;  // the second step of a retargeting import
  Dialog dialog_kind_ = Dialog::kNone;
  Pending pending_ = Pending::kNone;
  std::string pending_path_;
  bool ask_unsaved_ = false;
  bool unsaved_open_ = false;
  std::optional<RecoveryOffer> recovery_;
  std::string recovery_for_;  // the project path the offer belongs to
  bool ask_recovery_ = false;
  bool preferences_open_ = false;
  int import_target_ = 0;  // index into characters; == size: as new characters
  // "Reduce keys" in the Import dialog: session::ImportOptions::reduce_tolerance
  // (degrees / millimetres) when on.
  bool import_reduce_ = false;
  float import_reduce_tolerance_ = 0.5f;
  // "Lock feet" when retargeting: session::ImportOptions::foot_lock.
  bool import_foot_lock_ = true;
  bool export_all_ = false;
};

}  // namespace kinevo::ui
