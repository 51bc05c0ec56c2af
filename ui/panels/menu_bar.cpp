#include "ui/panels/menu_bar.h"

// Section index: New / Export (window-free; Import is session::BuildImportCommand);
// MenuBar: startup and preferences, the actions and "Save changes?", the
// menus, the dialogs.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <system_error>

#include "assets/characters/humanoid.h"
#include "core/project/project_io.h"
#include "session/import/import_command.h"
#include "ui/panels/panel.h"
#include "ui/preferences.h"

namespace kinevo::ui {
namespace fs = std::filesystem;
namespace {

std::string FileName(const std::string& path) {
  return fs::path(path).filename().string();
}

void CenterNextWindow() {
  const ImVec2 d = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(d.x * 0.5f, d.y * 0.5f), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
}

}  // namespace

// ---- New / Export ----------------------------------------------------------------

core::Project NewProject() {
  core::Project p;
  p.name = "untitled";
  p.scene.AddCharacter(assets::kHumanoidName, assets::MakeHumanoid());
  core::Clip clip;
  clip.name = "action";
  clip.character = assets::kHumanoidName;
  clip.duration = 2.0f;
  clip.frame_rate = 30.0f;
  p.clips.push_back(std::move(clip));
  p.timeline.end = 2.0f;
  return p;
}

core::Status ExportClips(const core::Project& project, const std::string& file,
                         const std::string& clip, core::GltfExportStats* stats) {
  if (!HasExtension(file, FileDialogExtensions(FileDialogMode::kExport))) {
    return core::Status::Error(file + ": export writes .glb or .gltf");
  }
  if (project.clips.empty()) return core::Status::Error("Export: the project has no clips");
  core::GltfExportOptions options;
  if (!clip.empty()) {
    if (project.FindClip(clip) < 0)
      return core::Status::Error("Export: no clip named '" + clip + "'");
    options.clips.push_back(clip);
  }
  return core::ExportGltf(project, options, file, stats);
}

// ---- MenuBar: startup and preferences ----------------------------------------------

void MenuBar::Init(EditorState& s, const std::string& preferences_path, bool read_only) {
  preferences_path_ = preferences_path.empty() ? DefaultPreferencesPath() : preferences_path;
  preferences_read_only_ = read_only;
  autosave_.SetUntitledFolder(
      preferences_path_.empty() ? "" : fs::path(preferences_path_).parent_path().string());
  if (!preferences_path_.empty()) {
    core::Expected<EditorPreferences> p = LoadPreferences(preferences_path_);
    if (p) {
      s.preferences = std::move(p).value();
    } else {
      s.LogError("Preferences: " + p.message() + "; using the defaults");
    }
  }
  if (s.undo.size() == 0) AfterNewDocument(s);
}

void MenuBar::SavePreferencesNow(EditorState& s) {
  if (preferences_path_.empty() || preferences_read_only_) return;
  if (core::Status st = SavePreferences(s.preferences, preferences_path_); !st) {
    s.LogError("Preferences: " + st.message());
  }
}

void MenuBar::Remember(EditorState& s, const std::string& path) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  AddRecentFile(s.preferences, (ec ? fs::path(path) : abs).lexically_normal().string());
  SavePreferencesNow(s);
}

// A new document (New, Open, Recover): the undo depth preference applies from
// here, with an empty history, so nothing is lost by replacing the stack.
void MenuBar::AfterNewDocument(EditorState& s) {
  s.undo = core::UndoStack(static_cast<size_t>(s.preferences.undo_depth));
  s.saved_revision = s.undo.revision();
}

void MenuBar::ProjectOpened(EditorState& s) {
  if (!s.path.empty()) Remember(s, s.path);
  OfferRecovery(s);
}

void MenuBar::OfferRecovery(EditorState& s) {
  recovery_ = FindRecovery(s.path, autosave_.untitled_folder());
  if (!recovery_) return;
  recovery_for_ = s.path;
  s.recovery_offer = recovery_->recovery_path;
  s.recovery_answer = 0;
  ask_recovery_ = true;
}

void MenuBar::AnswerRecovery(EditorState& s, bool recover) {
  const RecoveryOffer offer = *recovery_;
  recovery_.reset();
  s.recovery_offer.clear();
  s.recovery_answer = 0;
  if (!recover) {
    std::error_code ec;
    fs::remove(offer.recovery_path, ec);
    s.Log("Discarded the autosave " + offer.recovery_path);
    return;
  }
  core::Expected<core::Project> p = core::LoadProject(offer.recovery_path);
  if (!p) {
    // The file stays: it may be the only copy of the work.
    s.LogError("Recover failed: " + p.message());
    return;
  }
  s.SetProject(std::move(p).value(), recovery_for_);
  AfterNewDocument(s);
  // Not saved anywhere yet: dirty until the animator saves.
  s.saved_revision = std::numeric_limits<uint64_t>::max();
  autosave_.Adopt(offer.recovery_path);
  s.Log("Recovered the changes autosaved at " + FormatLocalTime(offer.written) +
        "; save to keep them");
}

void MenuBar::Tick(EditorState& s, double now) {
  if (recovery_) return;  // the offered file is not ours to touch until answered
  autosave_.Tick(s, now);
}

void MenuBar::Shutdown(EditorState& s) {
  autosave_.Wait();
  if (!s.Dirty()) autosave_.Discard(s);
}

bool MenuBar::ModalOpen() const {
  return dialog_.IsOpen() || ask_unsaved_ || unsaved_open_ || recovery_.has_value() ||
         render_.ModalOpen();
}

std::string MenuBar::StartFolder(const EditorState& s) const {
  if (!s.path.empty()) return fs::path(s.path).parent_path().string();
  if (!s.preferences.recent.empty())
    return fs::path(s.preferences.recent[0]).parent_path().string();
  return "";
}

// ---- MenuBar: actions and "Save changes?" ------------------------------------------------

void MenuBar::Guard(EditorState& s, Pending action, std::string path) {
  if (s.monkey_active) {  // see EditorState::monkey_active
    s.Log(action == Pending::kQuit ? "monkey: Quit refused" : "monkey: New / Open refused");
    return;
  }
  pending_ = action;
  pending_path_ = std::move(path);
  if (s.Dirty()) {
    ask_unsaved_ = true;
  } else {
    Perform(s);
  }
}

void MenuBar::Perform(EditorState& s) {
  const Pending action = pending_;
  pending_ = Pending::kNone;
  switch (action) {
    case Pending::kNone:
      break;
    case Pending::kNew:
      autosave_.Discard(s);
      s.SetProject(NewProject(), "");
      AfterNewDocument(s);
      s.SwitchClip(0);
      s.Log("New project: the humanoid and an empty clip 'action'");
      break;
    case Pending::kOpenDialog:
      dialog_kind_ = Dialog::kOpen;
      dialog_.Open(FileDialogMode::kOpen, "Open a project", StartFolder(s));
      break;
    case Pending::kOpenFile:
      OpenFile(s, pending_path_);
      break;
    case Pending::kQuit:
      s.quit_requested = true;
      break;
  }
}

bool MenuBar::OpenFile(EditorState& s, const std::string& path) {
  autosave_.Wait();
  if (!s.Open(path)) return false;
  AfterNewDocument(s);
  Remember(s, path);
  OfferRecovery(s);
  return true;
}

bool MenuBar::SaveFile(EditorState& s, const std::string& path) {
  if (!s.Save(path)) return false;
  Remember(s, path);
  return true;
}

void MenuBar::RequestNew(EditorState& s) {
  Guard(s, Pending::kNew);
}
void MenuBar::RequestOpen(EditorState& s) {
  Guard(s, Pending::kOpenDialog);
}
void MenuBar::RequestOpenFile(EditorState& s, const std::string& path) {
  Guard(s, Pending::kOpenFile, path);
}
void MenuBar::RequestQuit(EditorState& s) {
  Guard(s, Pending::kQuit);
}

void MenuBar::RequestSave(EditorState& s) {
  if (s.path.empty()) {
    RequestSaveAs(s);
  } else {
    SaveFile(s, s.path);
  }
}

void MenuBar::RequestSaveAs(EditorState& s) {
  dialog_kind_ = Dialog::kSaveAs;
  const std::string name = s.path.empty() ? s.project.name + ".kinevo" : FileName(s.path);
  dialog_.Open(FileDialogMode::kSave, "Save the project as", StartFolder(s), name);
}

void MenuBar::RequestImport(EditorState& s) {
  const auto& chars = s.project.scene.characters;
  import_target_ = static_cast<int>(chars.size());
  for (size_t i = 0; i < chars.size(); ++i) {
    if (chars[i].name == assets::kHumanoidName ||
        import_target_ == static_cast<int>(chars.size())) {
      import_target_ = static_cast<int>(i);
      if (chars[i].name == assets::kHumanoidName) break;
    }
  }
  dialog_kind_ = Dialog::kImport;
  dialog_.Open(FileDialogMode::kImport, "Import motion (glTF, GLB, BVH, FBX, Collada, ...)",
               StartFolder(s), "", [this, &s]() {
                 const auto& c = s.project.scene.characters;
                 const int n = static_cast<int>(c.size());
                 import_target_ = std::min(import_target_, n);
                 const std::string current = import_target_ < n
                                                 ? "Retarget onto '" + c[import_target_].name + "'"
                                                 : std::string("Add as new characters");
                 ImGui::AlignTextToFramePadding();
                 ImGui::TextUnformatted("Character");
                 ImGui::SameLine(80);
                 ImGui::SetNextItemWidth(260);
                 const bool combo = ImGui::BeginCombo("##character", current.c_str());
                 PublishItemAnchor(s, "import:character");
                 if (combo) {
                   for (int i = 0; i <= n; ++i) {
                     const std::string label =
                         i < n ? "Retarget onto '" + c[i].name + "'" : "Add as new characters";
                     if (ImGui::Selectable(label.c_str(), i == import_target_)) import_target_ = i;
                   }
                   ImGui::EndCombo();
                 }
                 ImGui::SameLine();
                 ImGui::TextDisabled(
                     import_target_ < n ? "joints mapped automatically; the next step shows the map"
                                        : "with the file's own skeletons");
                 ImGui::Checkbox("Reduce keys", &import_reduce_);
                 PublishItemAnchor(s, "import:reduce");
                 ImGui::SameLine();
                 ImGui::BeginDisabled(!import_reduce_);
                 ImGui::SetNextItemWidth(120);
                 ImGui::DragFloat("##reduce_tolerance", &import_reduce_tolerance_, 0.01f, 0.01f,
                                  10.0f, "within %.2f");
                 import_reduce_tolerance_ = std::clamp(import_reduce_tolerance_, 0.01f, 10.0f);
                 ImGui::SameLine();
                 ImGui::TextDisabled("degrees / mm (a capture keeps a key per frame otherwise)");
                 ImGui::EndDisabled();
                 // Foot locking belongs to retargeting: a file's own skeletons
                 // come in as the file has them.
                 ImGui::BeginDisabled(import_target_ >= n);
                 ImGui::Checkbox("Lock feet", &import_foot_lock_);
                 PublishItemAnchor(s, "import:foot_lock");
                 ImGui::SameLine();
                 ImGui::TextDisabled(import_foot_lock_
                                         ? "feet planted while they stand (no skating)"
                                         : "feet as the capture has them, slide included");
                 ImGui::EndDisabled();
               });
}

void MenuBar::RequestExport(EditorState& s) {
  if (s.project.clips.empty()) {
    s.LogError("Export: the project has no clips");
    return;
  }
  const core::Clip* clip = s.CurrentClip();
  export_all_ = clip == nullptr;
  dialog_kind_ = Dialog::kExport;
  const std::string name = (clip ? clip->name : s.project.name) + ".glb";
  dialog_.Open(FileDialogMode::kExport, "Export to glTF", StartFolder(s), name, [this, &s]() {
    const core::Clip* c = s.CurrentClip();
    if (c == nullptr) export_all_ = true;
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted("Export");
    ImGui::SameLine(80);
    ImGui::BeginDisabled(c == nullptr);
    const std::string one = c ? "Clip '" + c->name + "'" : std::string("Clip (none chosen)");
    if (ImGui::RadioButton(one.c_str(), !export_all_)) export_all_ = false;
    ImGui::EndDisabled();
    ImGui::SameLine();
    const std::string all = "All " + std::to_string(s.project.clips.size()) + " clips";
    if (ImGui::RadioButton(all.c_str(), export_all_)) export_all_ = true;
    ImGui::SameLine();
    ImGui::TextDisabled(".glb: one file; .gltf: with a .bin beside it");
  });
}

// ---- MenuBar: the menus -------------------------------------------------------------

void MenuBar::Draw(EditorState& s) {
  ImGui::GetIO().FontGlobalScale = s.preferences.ui_scale;
  if (ImGui::BeginMainMenuBar()) {
    if (ImGui::BeginMenu("File")) {
      DrawFileMenu(s);
      ImGui::EndMenu();
    }
    PublishItemAnchor(s, "menu:File");
    if (ImGui::BeginMenu("Edit")) {
      std::string undo = "Undo " + s.undo.UndoLabel(), redo = "Redo " + s.undo.RedoLabel();
      if (ImGui::MenuItem(undo.c_str(), s.keymap.Label(Action::kUndo).c_str(), false,
                          s.undo.CanUndo()))
        s.Undo();
      if (ImGui::MenuItem(redo.c_str(), s.keymap.Label(Action::kRedo).c_str(), false,
                          s.undo.CanRedo()))
        s.Redo();
      ImGui::Separator();
      if (ImGui::MenuItem("Preferences...")) preferences_open_ = true;
      PublishItemAnchor(s, "edit:preferences");
      ImGui::EndMenu();
    }
    PublishItemAnchor(s, "menu:Edit");
    if (ImGui::BeginMenu("View")) {
      if (ImGui::MenuItem("Frame all", "Home")) s.frame_all_requested = true;
      if (ImGui::MenuItem("Frame selected", "F", false,
                          s.selection.character >= 0 || s.selected_node >= 0)) {
        s.frame_selected_requested = true;
      }
      ImGui::Separator();
      ViewOptions& view = s.preferences.view;
      if (ImGui::MenuItem("Onion Skin", s.keymap.Label(Action::kToggleOnionSkin).c_str(),
                          &view.onion.enabled)) {
        SavePreferencesNow(s);
      }
      PublishItemAnchor(s, "view:onion_skin");
      if (ImGui::MenuItem("Motion Paths", s.keymap.Label(Action::kToggleMotionPaths).c_str(),
                          &view.paths.enabled)) {
        SavePreferencesNow(s);
      }
      PublishItemAnchor(s, "view:motion_paths");
      ImGui::MenuItem("Onion Skin & Motion Path Settings...", nullptr, &s.view_options_open);
      PublishItemAnchor(s, "view:options");
      ImGui::EndMenu();
    }
    PublishItemAnchor(s, "menu:View");
    if (ImGui::BeginMenu("Render")) {
      render_.DrawMenu(s);
      ImGui::EndMenu();
    }
    PublishItemAnchor(s, "menu:Render");
    if (ImGui::BeginMenu("Learn")) {
      ImGui::MenuItem("Classifier...", nullptr, &s.learn_panel_open);
      PublishItemAnchor(s, "learn:classifier");
      ImGui::EndMenu();
    }
    PublishItemAnchor(s, "menu:Learn");
    if (ImGui::BeginMenu("Window")) {
      ImGui::MenuItem("Draw-ahead pad...", nullptr, &s.pad_open);
      PublishItemAnchor(s, "window:pad");
      ImGui::MenuItem("Direct...", nullptr, &s.direct_open);
      PublishItemAnchor(s, "window:direct");
      ImGui::MenuItem("Secondary Motion...", nullptr, &s.secondary_open);
      PublishItemAnchor(s, "window:secondary");
      ImGui::MenuItem("Rules...", nullptr, &s.rules_open);
      PublishItemAnchor(s, "window:rules");
      ImGui::MenuItem("Crowd...", nullptr, &s.crowd_open);
      PublishItemAnchor(s, "window:crowd");
      ImGui::MenuItem("Blend spaces...", nullptr, &s.blend_open);
      PublishItemAnchor(s, "window:blend");
      ImGui::EndMenu();
    }
    PublishItemAnchor(s, "menu:Window");
    DrawWorkspaceTabs(s);
    // The title centred, but never over the workspace tabs: right of them,
    // and a long path shortened from its start (".../build/demo.kinevo"; the
    // font has no ellipsis glyph).
    const float after_tabs = ImGui::GetItemRectMax().x - ImGui::GetWindowPos().x + 24.0f;
    const float room = ImGui::GetWindowWidth() - after_tabs - 8.0f;
    const std::string tail = s.Dirty() ? "  *" : "";
    std::string path = s.path;
    auto make_title = [&] {
      return s.project.name + (s.path.empty() ? "  (not saved)" : "  —  " + path) + tail;
    };
    std::string title = make_title();
    while (!path.empty() && ImGui::CalcTextSize(title.c_str()).x > room) {
      const size_t slash = path.find('/', path.rfind("...", 0) == 0 ? 4 : 1);
      if (slash == std::string::npos) break;
      path = "..." + path.substr(slash);
      title = make_title();
    }
    const float width = ImGui::CalcTextSize(title.c_str()).x;
    ImGui::SameLine(std::max(after_tabs, ImGui::GetWindowWidth() * 0.5f - width * 0.5f));
    ImGui::TextDisabled("%s", title.c_str());
    if (s.Dirty() && ImGui::IsItemHovered()) ImGui::SetTooltip("Unsaved changes");
    ImGui::EndMainMenuBar();
  }
}

// "Layout | Evolve | MoGen" after the menus, as Blender's workspace tabs; the
// active one highlighted. Anchors workspace:Layout, workspace:Evolve and
// workspace:MoGen.
void MenuBar::DrawWorkspaceTabs(EditorState& s) {
  static constexpr const char* kNames[kWorkspaceCount] = {"Layout", "Evolve", "MoGen"};
  ImGui::SameLine(0.0f, 24.0f);
  for (int i = 0; i < kWorkspaceCount; ++i) {
    const bool active = static_cast<int>(s.workspace) == i;
    if (active) ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_CheckMark));
    if (ImGui::Selectable(kNames[i], active, 0, ImGui::CalcTextSize(kNames[i]))) {
      s.workspace = static_cast<Workspace>(i);
    }
    if (active) ImGui::PopStyleColor();
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip("%s workspace (%s switches)", kNames[i],
                        s.keymap.Label(Action::kSwitchWorkspace).c_str());
    }
    PublishItemAnchor(s, std::string("workspace:") + kNames[i]);
    ImGui::SameLine(0.0f, 12.0f);
  }
  ImGui::NewLine();
}

void MenuBar::DrawModals(EditorState& s) {
  DrawPreferences(s);  // a plain window: before the modals (see the header)
  render_.Draw(s);     // plain windows too
  if (s.recovery_answer != 0 && recovery_) AnswerRecovery(s, s.recovery_answer > 0);
  DrawRecoveryQuestion(s);
  DrawUnsavedQuestion(s);
  DrawDialog(s);
  render_.DrawModals(s);
}

void MenuBar::DrawFileMenu(EditorState& s) {
  if (ImGui::MenuItem("New", s.keymap.Label(Action::kNew).c_str())) RequestNew(s);
  PublishItemAnchor(s, "file:new");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The humanoid and an empty clip");
  if (ImGui::MenuItem("Open...", s.keymap.Label(Action::kOpen).c_str())) RequestOpen(s);
  PublishItemAnchor(s, "file:open");
  const bool recent = ImGui::BeginMenu("Open Recent", !s.preferences.recent.empty());
  PublishItemAnchor(s, "file:recent");
  if (recent) {
    DrawRecentMenu(s);
    ImGui::EndMenu();
  }
  ImGui::Separator();
  if (ImGui::MenuItem("Save", s.keymap.Label(Action::kSave).c_str())) RequestSave(s);
  PublishItemAnchor(s, "file:save");
  if (ImGui::MenuItem("Save As...", s.keymap.Label(Action::kSaveAs).c_str())) RequestSaveAs(s);
  PublishItemAnchor(s, "file:save_as");
  ImGui::Separator();
  if (ImGui::MenuItem("Import...", "Ctrl+I")) RequestImport(s);
  PublishItemAnchor(s, "file:import");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("glTF / GLB / BVH motion, as new clips");
  if (ImGui::MenuItem("Export...", s.keymap.Label(Action::kExport).c_str(), false,
                      !s.project.clips.empty()))
    RequestExport(s);
  PublishItemAnchor(s, "file:export");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The current clip or all clips to .glb / .gltf");
  ImGui::Separator();
  if (ImGui::MenuItem("Quit", s.keymap.Label(Action::kQuit).c_str())) RequestQuit(s);
  PublishItemAnchor(s, "file:quit");
}

void MenuBar::DrawRecentMenu(EditorState& s) {
  std::string open;
  for (size_t i = 0; i < s.preferences.recent.size(); ++i) {
    const std::string& path = s.preferences.recent[i];
    std::error_code ec;
    const bool exists = fs::is_regular_file(path, ec);
    const fs::path p(path);
    ImGui::PushID(static_cast<int>(i));
    // The folder shows dimmed where a shortcut would, so equal names differ.
    if (ImGui::MenuItem(p.filename().c_str(), p.parent_path().c_str(), false, exists)) open = path;
    PublishItemAnchor(s, "recent:" + std::to_string(i));
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
      ImGui::SetTooltip(exists ? "%s" : "%s\nnot found: moved or deleted", path.c_str());
    }
    ImGui::PopID();
  }
  ImGui::Separator();
  if (ImGui::MenuItem("Clear Recent")) {
    s.preferences.recent.clear();
    SavePreferencesNow(s);
  }
  if (!open.empty()) RequestOpenFile(s, open);
}

// ---- MenuBar: the dialogs ------------------------------------------------------------

void MenuBar::DrawDialog(EditorState& s) {
  if (import_map_.Draw(s)) {
    session::ImportOptions options;
    options.onto_character = import_map_.onto();
    options.joint_map = import_map_.map();
    options.auto_map = false;  // the table is the whole map
    if (import_reduce_) options.reduce_tolerance = import_reduce_tolerance_;
    options.foot_lock = import_foot_lock_;
    std::vector<std::string> warnings;
    core::Expected<std::unique_ptr<core::Command>> command =
        session::BuildImportCommand(s.project, import_map_.file(), options, &warnings);
    for (const std::string& w : warnings) s.log.push_back({"Import warning: " + w, false});
    if (!command) {
      s.LogError("Import failed: " + command.message());
    } else {
      const int first_new = static_cast<int>(s.project.clips.size());
      if (s.Execute(std::move(command).value()) &&
          first_new < static_cast<int>(s.project.clips.size())) {
        s.SwitchClip(first_new);
      }
    }
  }
  if (!dialog_.Draw(s)) {
    if (!dialog_.IsOpen() && dialog_kind_ == Dialog::kSaveAs) pending_ = Pending::kNone;
    if (!dialog_.IsOpen()) dialog_kind_ = Dialog::kNone;
    return;
  }
  const std::string path = dialog_.path();
  const Dialog kind = dialog_kind_;
  dialog_kind_ = Dialog::kNone;
  auto refuse = [&](const std::string& message) {
    // Keep the dialog up with the reason, as well as in the log.
    dialog_kind_ = kind;
    dialog_.SetError(message);
    dialog_.Reopen();
  };
  switch (kind) {
    case Dialog::kNone:
      break;
    case Dialog::kOpen:
      if (!OpenFile(s, path)) refuse(s.status);
      break;
    case Dialog::kSaveAs:
      if (!SaveFile(s, path)) {
        refuse(s.status);
      } else if (pending_ != Pending::kNone) {
        Perform(s);  // the Save of "Save changes?" for an untitled project
      }
      break;
    case Dialog::kImport: {
      const auto& chars = s.project.scene.characters;
      session::ImportOptions options;
      if (import_reduce_) options.reduce_tolerance = import_reduce_tolerance_;
      if (import_target_ < static_cast<int>(chars.size())) {
        // Retargeting: show the joint map first (the second step imports).
        core::Expected<session::ImportMapping> mapping =
            session::MapImport(s.project, path, chars[import_target_].name);
        if (!mapping) {
          s.LogError("Import failed: " + mapping.message());
          refuse(mapping.message());
          break;
        }
        import_map_.Open(path, chars[import_target_].name, std::move(mapping).value());
        break;
      }
      std::vector<std::string> warnings;
      core::Expected<std::unique_ptr<core::Command>> command =
          session::BuildImportCommand(s.project, path, options, &warnings);
      for (const std::string& w : warnings) s.log.push_back({"Import warning: " + w, false});
      if (!command) {
        s.LogError("Import failed: " + command.message());
        refuse(command.message());
        break;
      }
      const int first_new = static_cast<int>(s.project.clips.size());
      if (!s.Execute(std::move(command).value())) {
        refuse(s.status);
        break;
      }
      if (first_new < static_cast<int>(s.project.clips.size())) s.SwitchClip(first_new);
      break;
    }
    case Dialog::kExport: {
      const core::Clip* clip = s.CurrentClip();
      const std::string name = export_all_ || clip == nullptr ? "" : clip->name;
      core::GltfExportStats stats;
      if (core::Status st = ExportClips(s.project, path, name, &stats); !st) {
        s.LogError("Export failed: " + st.message());
        refuse(st.message());
        break;
      }
      char text[160];
      std::snprintf(text, sizeof(text),
                    "Exported %d animation%s, %lld keys to %s (largest error %.3f°)",
                    stats.animations, stats.animations == 1 ? "" : "s", stats.keys,
                    FileName(path).c_str(), stats.max_rotation_error * 57.29577951308232);
      s.Log(text);
      break;
    }
  }
}

void MenuBar::DrawUnsavedQuestion(EditorState& s) {
  const char* id = "Unsaved changes";
  if (ask_unsaved_) {
    ImGui::OpenPopup(id);
    ask_unsaved_ = false;
    unsaved_open_ = true;
  }
  CenterNextWindow();
  if (!ImGui::BeginPopupModal(id, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    unsaved_open_ = false;
    return;
  }
  const std::string name = s.path.empty() ? s.project.name : FileName(s.path);
  const char* before = pending_ == Pending::kQuit  ? "quitting"
                       : pending_ == Pending::kNew ? "starting a new project"
                                                   : "opening another project";
  ImGui::Text("Save the changes to %s before %s?", name.c_str(), before);
  ImGui::TextDisabled("Unsaved changes are lost if you don't save them.");
  ImGui::Spacing();
  bool close = false;
  if (ImGui::Button("Save", ImVec2(100, 0)) ||
      ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter), false)) {
    close = true;
    if (s.path.empty()) {
      RequestSaveAs(s);  // pending_ runs once it is saved
    } else if (SaveFile(s, s.path)) {
      Perform(s);
    } else {
      pending_ = Pending::kNone;
    }
  }
  PublishItemAnchor(s, "unsaved:save");
  ImGui::SameLine();
  if (ImGui::Button("Don't save", ImVec2(100, 0))) {
    close = true;
    autosave_.Discard(s);
    Perform(s);
  }
  PublishItemAnchor(s, "unsaved:discard");
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(100, 0)) ||
      ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) {
    close = true;
    pending_ = Pending::kNone;
  }
  PublishItemAnchor(s, "unsaved:cancel");
  if (close) {
    unsaved_open_ = false;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
}

void MenuBar::DrawRecoveryQuestion(EditorState& s) {
  const char* id = "Recover unsaved changes?";
  if (ask_recovery_) {
    ImGui::OpenPopup(id);
    ask_recovery_ = false;
  }
  if (!recovery_) return;
  CenterNextWindow();
  if (!ImGui::BeginPopupModal(id, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  const std::string when = FormatLocalTime(recovery_->written);
  ImGui::Text("Recover unsaved changes from %s?", when.c_str());
  ImGui::TextDisabled(
      "%s was autosaved after it was last saved: the editor was closed",
      recovery_for_.empty() ? "An untitled project" : FileName(recovery_for_).c_str());
  ImGui::TextDisabled("without saving, probably by a crash. Autosave: %s",
                      recovery_->recovery_path.c_str());
  ImGui::Spacing();
  int answer = 0;
  if (ImGui::Button("Recover", ImVec2(110, 0))) answer = 1;
  PublishItemAnchor(s, "recovery:recover");
  ImGui::SameLine();
  if (ImGui::Button("Discard", ImVec2(110, 0))) answer = -1;
  PublishItemAnchor(s, "recovery:discard");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Deletes the autosave and keeps the saved file");
  if (answer != 0) {
    ImGui::CloseCurrentPopup();
    AnswerRecovery(s, answer > 0);
  }
  ImGui::EndPopup();
}

void MenuBar::DrawPreferences(EditorState& s) {
  if (!preferences_open_) return;
  CenterNextWindow();
  ImGui::SetNextWindowBgAlpha(1.0f);  // the theme's WindowBg is transparent (see ApplyTheme)
  if (!ImGui::Begin("Preferences", &preferences_open_,
                    ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
    ImGui::End();
    return;
  }
  EditorPreferences& p = s.preferences;
  bool changed = false;
  ImGui::SetNextItemWidth(160);
  ImGui::DragFloat("Autosave every", &p.autosave_seconds, 1.0f, 0.0f, kMaxAutosaveSeconds,
                   p.autosave_seconds > 0.0f ? "%.0f s" : "off", ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::IsItemDeactivatedAfterEdit();
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Seconds of unsaved work between autosaves; 0 is off");
  ImGui::SetNextItemWidth(160);
  ImGui::DragInt("Undo steps", &p.undo_depth, 10.0f, kMinUndoDepth, kMaxUndoDepth, "%d",
                 ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::IsItemDeactivatedAfterEdit();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Applies from the next project opened or created");
  ImGui::SetNextItemWidth(160);
  ImGui::SliderFloat("UI scale", &p.ui_scale, kMinUiScale, kMaxUiScale, "%.2f",
                     ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::IsItemDeactivatedAfterEdit();
  ImGui::BeginDisabled(p.recent.empty());
  if (ImGui::Button("Clear recent files")) {
    p.recent.clear();
    changed = true;
  }
  ImGui::EndDisabled();
  ImGui::Separator();
  if (preferences_path_.empty()) {
    ImGui::TextDisabled("Not saved: neither XDG_CONFIG_HOME nor HOME is set");
  } else {
    ImGui::TextDisabled("%s%s", preferences_path_.c_str(),
                        preferences_read_only_ ? "  (not written in this automated run)" : "");
  }
  if (changed) SavePreferencesNow(s);
  ImGui::End();
}

}  // namespace kinevo::ui
