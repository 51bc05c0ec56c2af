#include "ui/panels/menu_bar.h"

#include <cstdio>

#include "ui/panels/panel.h"

namespace kinevo::ui {

void MenuBar::RequestOpen(EditorState& s) {
  OpenPathPopup(s, false);
}
void MenuBar::RequestSaveAs(EditorState& s) {
  OpenPathPopup(s, true);
}

void MenuBar::Draw(EditorState& s) {
  if (ImGui::BeginMainMenuBar()) {
    if (ImGui::BeginMenu("File")) {
      if (ImGui::MenuItem("Open...", "Ctrl+O")) RequestOpen(s);
      if (ImGui::MenuItem("Save", "Ctrl+S", false, !s.path.empty())) s.Save(s.path);
      if (ImGui::MenuItem("Save As...")) RequestSaveAs(s);
      ImGui::Separator();
      if (ImGui::MenuItem("Quit", "Ctrl+Q")) s.quit_requested = true;
      ImGui::EndMenu();
    }
    PublishItemAnchor(s, "menu:File");
    if (ImGui::BeginMenu("Edit")) {
      std::string undo = "Undo " + s.undo.UndoLabel(), redo = "Redo " + s.undo.RedoLabel();
      if (ImGui::MenuItem(undo.c_str(), "Ctrl+Z", false, s.undo.CanUndo())) s.Undo();
      if (ImGui::MenuItem(redo.c_str(), "Ctrl+Shift+Z", false, s.undo.CanRedo())) s.Redo();
      ImGui::EndMenu();
    }
    PublishItemAnchor(s, "menu:Edit");
    if (ImGui::BeginMenu("View")) {
      if (ImGui::MenuItem("Frame scene", "Home")) s.camera = OrbitCamera{};
      ImGui::EndMenu();
    }
    PublishItemAnchor(s, "menu:View");
    std::string title =
        s.project.name + (s.path.empty() ? "" : "  —  " + s.path) + (s.Dirty() ? "  *" : "");
    ImGui::SameLine(ImGui::GetWindowWidth() * 0.5f - ImGui::CalcTextSize(title.c_str()).x * 0.5f);
    ImGui::TextDisabled("%s", title.c_str());
    ImGui::EndMainMenuBar();
  }
  DrawPopups(s);
}

void MenuBar::OpenPathPopup(EditorState& s, bool save_as) {
  popup_save_as_ = save_as;
  std::snprintf(path_buffer_, sizeof(path_buffer_), "%s", s.path.c_str());
  popup_error_.clear();
  open_popup_ = true;
}

void MenuBar::DrawPopups(EditorState& s) {
  if (open_popup_) {
    ImGui::OpenPopup("Path");
    open_popup_ = false;
  }
  if (ImGui::BeginPopupModal("Path", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted(popup_save_as_ ? "Save the project as (.kinevo):"
                                          : "Open a project (.kinevo):");
    ImGui::SetNextItemWidth(480);
    bool enter = ImGui::InputText("##path", path_buffer_, sizeof(path_buffer_),
                                  ImGuiInputTextFlags_EnterReturnsTrue);
    if (!popup_error_.empty()) {
      ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", popup_error_.c_str());
    }
    if (ImGui::Button(popup_save_as_ ? "Save" : "Open") || enter) {
      std::string p = path_buffer_;
      bool ok = popup_save_as_ ? s.Save(p) : s.Open(p);
      if (ok) {
        ImGui::CloseCurrentPopup();
      } else {
        popup_error_ = s.status;
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
}

}  // namespace kinevo::ui
