#include "ui/panels/file_dialog.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "imgui.h"
#include "core/io/motion_file.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace fs = std::filesystem;
namespace {

char Lower(char c) {
  return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
}

std::string LowerText(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = Lower(c);
  return out;
}

// Absolute and without "." / ".." / trailing-slash noise, without touching
// the disk (no symlink resolution: the user sees the path they walked).
fs::path Normal(const fs::path& p) {
  std::error_code ec;
  fs::path a = p.is_absolute() ? p : fs::absolute(p, ec);
  if (ec) a = p;
  a = a.lexically_normal();
  std::string s = a.string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

std::string SizeText(uintmax_t bytes) {
  char text[32];
  if (bytes < 1024) {
    std::snprintf(text, sizeof(text), "%ju B", bytes);
  } else if (bytes < 1024 * 1024) {
    std::snprintf(text, sizeof(text), "%.1f KB", bytes / 1024.0);
  } else {
    std::snprintf(text, sizeof(text), "%.1f MB", bytes / (1024.0 * 1024.0));
  }
  return text;
}

std::string TypesText(FileDialogMode mode) {
  std::string text;
  for (const std::string& e : FileDialogExtensions(mode)) text += (text.empty() ? "*" : " *") + e;
  return text;
}

}  // namespace

const std::vector<std::string>& FileDialogExtensions(FileDialogMode mode) {
  static const std::vector<std::string> kProject = {".kinevo"};
  const std::vector<std::string>& kImport = core::MotionFileExtensions();
  static const std::vector<std::string> kExport = {".glb", ".gltf"};
  static const std::vector<std::string> kRender = {".png", ".exr"};
  switch (mode) {
    case FileDialogMode::kRender:
      return kRender;
    case FileDialogMode::kImport:
      return kImport;
    case FileDialogMode::kExport:
      return kExport;
    case FileDialogMode::kOpen:
    case FileDialogMode::kSave:
      break;
  }
  return kProject;
}

bool WritesFile(FileDialogMode mode) {
  return mode == FileDialogMode::kSave || mode == FileDialogMode::kExport ||
         mode == FileDialogMode::kRender;
}

bool HasExtension(std::string_view name, const std::vector<std::string>& extensions) {
  for (const std::string& e : extensions) {
    // ".kinevo" alone is a hidden file with no name, not a project.
    if (name.size() <= e.size()) continue;
    if (LowerText(name.substr(name.size() - e.size())) == e) return true;
  }
  return false;
}

bool IsHiddenName(std::string_view name) {
  return !name.empty() && name[0] == '.';
}

void SortEntries(std::vector<FolderEntry>& entries) {
  std::sort(entries.begin(), entries.end(), [](const FolderEntry& a, const FolderEntry& b) {
    if (a.folder != b.folder) return a.folder;
    const std::string la = LowerText(a.name), lb = LowerText(b.name);
    return la != lb ? la < lb : a.name < b.name;
  });
}

core::Expected<std::vector<FolderEntry>> ListFolder(const std::string& folder,
                                                    const std::vector<std::string>& extensions,
                                                    bool show_hidden) {
  std::error_code ec;
  const fs::file_status st = fs::status(folder, ec);
  if (ec || !fs::exists(st)) {
    return core::Status::Error("The folder " + folder + " does not exist");
  }
  if (!fs::is_directory(st)) return core::Status::Error(folder + " is not a folder");
  fs::directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec);
  if (ec) {
    return core::Status::Error("Cannot list the folder " + folder + ": " + ec.message());
  }
  std::vector<FolderEntry> entries;
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    if (!show_hidden && IsHiddenName(name)) continue;
    std::error_code entry_ec;
    // Follows symlinks: a link to a folder is browsed like a folder.
    const bool is_folder = it->is_directory(entry_ec);
    if (entry_ec) continue;
    if (is_folder) {
      entries.push_back({name, true, 0});
      continue;
    }
    if (!it->is_regular_file(entry_ec) || entry_ec) continue;
    if (!extensions.empty() && !HasExtension(name, extensions)) continue;
    const uintmax_t size = it->file_size(entry_ec);
    entries.push_back({name, false, entry_ec ? 0 : size});
  }
  if (ec) {
    return core::Status::Error("Cannot list the folder " + folder + ": " + ec.message());
  }
  SortEntries(entries);
  return entries;
}

std::vector<Breadcrumb> Breadcrumbs(const std::string& folder) {
  std::vector<Breadcrumb> crumbs;
  fs::path acc;
  for (const fs::path& part : Normal(folder)) {
    const std::string s = part.string();
    if (s.empty()) continue;
    acc /= part;
    crumbs.push_back({s, acc.string()});
  }
  return crumbs;
}

std::string ParentFolder(const std::string& folder) {
  const fs::path p = Normal(folder);
  return p.has_relative_path() ? p.parent_path().string() : p.string();
}

core::Expected<FileChoice> ValidateFileChoice(FileDialogMode mode, const std::string& folder,
                                              const std::string& name) {
  const std::vector<std::string>& exts = FileDialogExtensions(mode);
  if (name.empty()) {
    return core::Status::Error(WritesFile(mode) ? "Type a file name" : "Choose a file");
  }
  fs::path p = fs::path(name).is_absolute() ? fs::path(name) : fs::path(folder) / name;
  p = Normal(p);
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  const bool exists = !ec && fs::exists(st);
  FileChoice choice{p.string(), false};

  if (!WritesFile(mode)) {
    if (!exists) return core::Status::Error(choice.path + " does not exist");
    if (fs::is_directory(st)) return core::Status::Error(choice.path + " is a folder");
    if (!fs::is_regular_file(st)) return core::Status::Error(choice.path + " is not a file");
    if (!HasExtension(p.filename().string(), exts)) {
      return core::Status::Error(p.filename().string() + " is not a " + TypesText(mode) + " file");
    }
    if (::access(choice.path.c_str(), R_OK) != 0) {
      return core::Status::Error("Cannot read " + choice.path + ": " + std::strerror(errno));
    }
    return choice;
  }

  if (p.filename().empty() || name.back() == '/') return core::Status::Error("Type a file name");
  if (!HasExtension(p.filename().string(), exts)) {
    // "walk" -> "walk.kinevo"; "walk.txt" is refused rather than guessed at.
    if (p.has_extension() && mode == FileDialogMode::kExport) {
      return core::Status::Error(p.filename().string() + ": export writes .glb or .gltf");
    }
    p += exts.front();
    choice.path = p.string();
    return ValidateFileChoice(mode, folder, choice.path);
  }
  const fs::path parent = p.parent_path();
  const fs::file_status pst = fs::status(parent, ec);
  if (ec || !fs::is_directory(pst)) {
    return core::Status::Error("The folder " + parent.string() + " does not exist");
  }
  if (exists && fs::is_directory(st)) {
    return core::Status::Error(choice.path + " is a folder");
  }
  if (::access(parent.c_str(), W_OK) != 0) {
    return core::Status::Error("Cannot write in " + parent.string() + ": " + std::strerror(errno));
  }
  if (exists && ::access(choice.path.c_str(), W_OK) != 0) {
    return core::Status::Error(choice.path + " is read-only");
  }
  choice.exists = exists;
  return choice;
}

// ---- FileDialog -------------------------------------------------------------

void FileDialog::Open(FileDialogMode mode, std::string title, std::string folder,
                      std::string file_name, std::function<void()> extra) {
  mode_ = mode;
  title_ = std::move(title);
  extra_ = std::move(extra);
  error_.clear();
  confirm_overwrite_.clear();
  chosen_.clear();
  std::snprintf(name_, sizeof(name_), "%s", file_name.c_str());
  std::error_code ec;
  if (folder.empty() || !fs::is_directory(folder, ec)) folder = fs::current_path(ec).string();
  opened_in_ = Normal(folder).string();
  folder_.clear();
  Navigate(folder);
  open_ = true;
  open_popup_ = true;
  focus_name_ = true;
}

void FileDialog::Reopen() {
  open_ = true;
  open_popup_ = true;
}

namespace {
// Whether `path` is `folder` or below it (both normalised).
bool Inside(const std::string& path, const std::string& folder) {
  const fs::path rel = fs::path(path).lexically_relative(folder);
  return !rel.empty() && *rel.begin() != "..";
}
}  // namespace

void FileDialog::Navigate(std::string folder) {
  folder = Normal(folder).string();
  if (confined_ && !Inside(folder, opened_in_)) {
    error_ = "the monkey stays in " + opened_in_;
    return;
  }
  core::Expected<std::vector<FolderEntry>> listed =
      ListFolder(folder, FileDialogExtensions(mode_), show_hidden_);
  if (!listed) {
    // Stay where we were; say why we did not go there.
    error_ = listed.message();
    if (folder_.empty()) folder_ = folder;
    return;
  }
  folder_ = folder;
  entries_ = std::move(listed).value();
  selected_ = -1;
  error_.clear();
}

bool FileDialog::Accept() {
  const std::string name = name_;
  // A folder typed or picked: go into it rather than refusing it.
  std::error_code ec;
  const fs::path typed = fs::path(name).is_absolute() ? fs::path(name) : fs::path(folder_) / name;
  if (!name.empty() && fs::is_directory(typed, ec)) {
    Navigate(typed.string());
    name_[0] = '\0';
    return false;
  }
  core::Expected<FileChoice> choice = ValidateFileChoice(mode_, folder_, name);
  if (!choice) {
    error_ = choice.message();
    return false;
  }
  if (confined_ &&
      !Inside(Normal(fs::path(choice->path).parent_path().string()).string(), opened_in_)) {
    error_ = "the monkey stays in " + opened_in_;
    return false;
  }
  if (choice->exists && confirm_overwrite_ != choice->path) {
    confirm_overwrite_ = choice->path;
    return false;
  }
  chosen_ = choice->path;
  return true;
}

bool FileDialog::Draw(EditorState& s) {
  if (!open_) return false;
  confined_ = s.monkey_active;
  // The title shows in the title bar; "###" keeps one popup id for every title.
  const std::string id = title_ + "###file_dialog";
  if (open_popup_) {
    ImGui::OpenPopup(id.c_str());
    open_popup_ = false;
  }
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowSize(
      ImVec2(std::min(720.0f, display.x - 40), std::min(500.0f, display.y - 40)),
      ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImVec2(display.x * 0.5f, display.y * 0.5f), ImGuiCond_Appearing,
                          ImVec2(0.5f, 0.5f));
  bool accepted = false;
  ImVec4 panel_bg = ImGui::GetStyleColorVec4(ImGuiCol_WindowBg);
  panel_bg.w = 1.0f;  // the theme's WindowBg is transparent (see ApplyTheme); the dialog is not
  ImGui::PushStyleColor(ImGuiCol_PopupBg, panel_bg);
  const bool visible =
      ImGui::BeginPopupModal(id.c_str(), nullptr, ImGuiWindowFlags_NoSavedSettings);
  ImGui::PopStyleColor();
  if (!visible) {
    open_ = false;
    return false;
  }
  bool close = false;

  // Up and the breadcrumbs.
  if (ImGui::ArrowButton("##up", ImGuiDir_Up)) Navigate(ParentFolder(folder_));
  PublishItemAnchor(s, "filedialog:up");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Up to the parent folder (Backspace)");
  std::vector<Breadcrumb> crumbs = Breadcrumbs(folder_);
  for (size_t i = 0; i < crumbs.size(); ++i) {
    ImGui::SameLine(0, i == 0 ? 8.0f : 2.0f);
    if (i > 0) {
      ImGui::TextDisabled("/");
      ImGui::SameLine(0, 2.0f);
    }
    ImGui::PushID(static_cast<int>(i));
    const bool last = i + 1 == crumbs.size();
    if (last) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_Header));
    if (ImGui::SmallButton(crumbs[i].label.c_str())) Navigate(crumbs[i].path);
    if (last) ImGui::PopStyleColor();
    ImGui::PopID();
  }
  ImGui::SameLine(ImGui::GetWindowWidth() - 120);
  if (ImGui::Checkbox("Hidden files", &show_hidden_)) Navigate(folder_);

  // The listing.
  const float footer = ImGui::GetFrameHeightWithSpacing() * 4 + (extra_ ? 60.0f : 0.0f);
  ImGui::BeginChild("##entries", ImVec2(0, -footer), true);
  if (entries_.empty()) {
    ImGui::TextDisabled("No folders or %s files here", TypesText(mode_).c_str());
  }
  std::string go_into;
  for (int i = 0; i < static_cast<int>(entries_.size()); ++i) {
    const FolderEntry& e = entries_[i];
    ImGui::PushID(i);
    const std::string label = e.folder ? e.name + "/" : e.name;
    if (e.folder) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.62f, 0.78f, 1.0f, 1.0f));
    if (ImGui::Selectable(
            label.c_str(), selected_ == i,
            ImGuiSelectableFlags_AllowDoubleClick | ImGuiSelectableFlags_SpanAllColumns)) {
      selected_ = i;
      if (e.folder) {
        go_into = e.name;  // one click opens a folder, as in Blender's browser
      } else {
        std::snprintf(name_, sizeof(name_), "%s", e.name.c_str());
        confirm_overwrite_.clear();
        error_.clear();
        if (ImGui::IsMouseDoubleClicked(0)) accepted = Accept();
      }
    }
    PublishItemAnchor(s, "filedialog:entry:" + e.name);
    if (e.folder) ImGui::PopStyleColor();
    if (!e.folder) {
      ImGui::SameLine(ImGui::GetWindowWidth() - 90);
      ImGui::TextDisabled("%s", SizeText(e.size).c_str());
    }
    ImGui::PopID();
  }
  ImGui::EndChild();
  if (!go_into.empty()) Navigate(folder_ + "/" + go_into);

  if (extra_) extra_();

  // The name field, the types, the buttons.
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(WritesFile(mode_) ? "File name" : "File");
  ImGui::SameLine(80);
  ImGui::SetNextItemWidth(-200);
  if (focus_name_) {
    ImGui::SetKeyboardFocusHere();
    focus_name_ = false;
  }
  if (ImGui::InputText("##name", name_, sizeof(name_), ImGuiInputTextFlags_EnterReturnsTrue)) {
    accepted = Accept();
    focus_name_ = !accepted;
  }
  if (ImGui::IsItemEdited()) confirm_overwrite_.clear();
  PublishItemAnchor(s, "filedialog:name");
  ImGui::SameLine();
  ImGui::TextDisabled("%s", TypesText(mode_).c_str());

  if (!confirm_overwrite_.empty()) {
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.4f, 1.0f), "%s already exists. Replace it?",
                       fs::path(confirm_overwrite_).filename().c_str());
  } else if (!error_.empty()) {
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", error_.c_str());
  } else {
    ImGui::TextDisabled("%s", folder_.c_str());
  }

  const char* verbs[] = {"Open", "Save", "Import", "Export", "Choose"};  // by FileDialogMode
  const char* verb = confirm_overwrite_.empty() ? verbs[static_cast<int>(mode_)] : "Replace";
  ImGui::SetCursorPosX(ImGui::GetWindowWidth() - 180);
  if (ImGui::Button(verb, ImVec2(80, 0))) accepted = Accept();
  PublishItemAnchor(s, "filedialog:ok");
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(80, 0))) close = true;
  PublishItemAnchor(s, "filedialog:cancel");

  // Keys: Enter accepts (also the file picked in the list), Escape backs out
  // of the overwrite question first, then closes; Backspace goes up.
  if (!ImGui::GetIO().WantTextInput) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter), false)) accepted = Accept();
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Backspace)))
      Navigate(ParentFolder(folder_));
  }
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) {
    if (!confirm_overwrite_.empty()) {
      confirm_overwrite_.clear();
    } else {
      close = true;
    }
  }
  if (accepted || close) {
    open_ = false;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
  return accepted;
}

}  // namespace kinevo::ui
