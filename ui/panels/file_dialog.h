#pragma once

// A file dialog inside ImGui: the current folder with breadcrumbs and Up,
// folders first then the files of the mode's types, a file name field, and
// the checks that keep the editor from trying a path that cannot work
// (unreadable, missing, a folder, the wrong type, a folder that cannot be
// written) with a message saying why. Enter accepts, Escape cancels,
// Backspace (outside the name field) goes up, a click opens a folder, a
// double click accepts a file. Saving over an existing file asks first.
//
// The listing, filtering, sorting and validation are plain functions below,
// unit-tested in tests/ui/panels/file_dialog_test.cpp; FileDialog only draws them.
// Nothing here throws: std::filesystem is used with std::error_code.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/status.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

enum class FileDialogMode {
  kOpen,
  kSave,
  kImport,
  kExport,
  kRender,  // Render > Render Animation's Browse...: an image (sequence) to write
};

// Lower-case extensions with the dot, the first one the default for writing:
// .kinevo (Open, Save), .gltf .glb .bvh (Import), .glb .gltf (Export),
// .png .exr (Render).
const std::vector<std::string>& FileDialogExtensions(FileDialogMode mode);
// Save and Export write a file; Open and Import read one.
bool WritesFile(FileDialogMode mode);
// Case-insensitive: "Walk.BVH" has ".bvh".
bool HasExtension(std::string_view name, const std::vector<std::string>& extensions);
// Names starting with '.' (as ls and GTK dialogs do).
bool IsHiddenName(std::string_view name);

struct FolderEntry {
  std::string name;
  bool folder = false;
  uintmax_t size = 0;  // bytes, files only
  bool operator==(const FolderEntry&) const = default;
};

// Folders first, then files; each group by name ignoring case (ties by exact
// name, so the order is total and stable across runs).
void SortEntries(std::vector<FolderEntry>& entries);
// The folder's folders and its files with one of `extensions` (every file
// when `extensions` is empty), hidden names only with `show_hidden`, sorted.
// Entries that vanish or cannot be examined while listing are skipped. A
// folder that does not exist, is not a folder or cannot be listed is an
// error naming it and the reason.
core::Expected<std::vector<FolderEntry>> ListFolder(const std::string& folder,
                                                    const std::vector<std::string>& extensions,
                                                    bool show_hidden);

struct Breadcrumb {
  std::string label;  // "/" for the root, else one path component
  std::string path;   // the folder to go to
};
// "/home/me/walk" -> "/", "home", "me", "walk" with their paths. Relative
// input is made absolute first.
std::vector<Breadcrumb> Breadcrumbs(const std::string& folder);
// The parent folder; the root's parent is the root.
std::string ParentFolder(const std::string& folder);

struct FileChoice {
  std::string path;     // absolute, normalised
  bool exists = false;  // writing modes: a file would be replaced (ask first)
};
// Checks what the user picked: `name` is a file name in `folder`, or a path
// (absolute, or relative to `folder`). Reading modes need an existing,
// readable regular file of the mode's types. Writing modes need a file name
// (the default extension is appended when it has none of the mode's types)
// in an existing folder that can be written, and not a folder or a read-only
// file. Errors say what is wrong in the animator's words.
core::Expected<FileChoice> ValidateFileChoice(FileDialogMode mode, const std::string& folder,
                                              const std::string& name);

// The dialog itself. Call Open() once, then Draw() every frame; Draw returns
// true in the frame the user accepted a path (then path() holds it and the
// dialog has closed). `extra` draws mode-specific options under the list
// (the character to import onto, the clips to export). Draw publishes
// anchors for UI scripts: "filedialog:name", "filedialog:ok",
// "filedialog:cancel", "filedialog:up", "filedialog:entry:<name>".
class FileDialog {
 public:
  void Open(FileDialogMode mode, std::string title, std::string folder, std::string file_name = "",
            std::function<void()> extra = nullptr);
  bool Draw(EditorState& s);
  bool IsOpen() const { return open_; }
  const std::string& path() const { return chosen_; }
  const std::string& folder() const { return folder_; }
  // Shows an error under the list (the caller could not use the path).
  void SetError(std::string message) { error_ = std::move(message); }
  // Re-opens with the same settings after the caller refused the path.
  void Reopen();

 private:
  void Navigate(std::string folder);
  bool Accept();

  FileDialogMode mode_ = FileDialogMode::kOpen;
  std::string title_;
  std::string folder_;
  // While the editor monkey runs (EditorState::monkey_active) the dialog
  // stays inside the folder it opened in: confined_ is that folder then.
  std::string opened_in_;
  bool confined_ = false;
  std::function<void()> extra_;
  std::vector<FolderEntry> entries_;
  std::string error_;
  std::string chosen_;
  std::string confirm_overwrite_;  // a path awaiting "Replace?"
  char name_[512] = {};
  int selected_ = -1;
  bool show_hidden_ = false;
  bool open_ = false;
  bool open_popup_ = false;
  bool focus_name_ = false;
};

}  // namespace kinevo::ui
