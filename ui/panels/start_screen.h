#pragma once

// The start screen, like Blender's splash: when kinevo starts without a
// project it shows, centred over the editor, "New project", "Open...", the
// recent files (missing ones greyed, with a tooltip saying so), "Open the
// demo project" (when the bundled demo is found) and a "Don't show at start"
// checkbox kept in the preferences file (EditorPreferences::show_start_screen).
// Esc or a click outside it closes it; while it is up the editor behind does
// not react to the mouse. Every action goes through the menu bar, so a dirty
// project still asks "Save changes?" first.
//
// Automated runs (--script, --screenshot) do not show it unless asked: the
// `--start-screen` option or the `start_screen` script command
// (EditorState::start_screen_requested).
//
// Anchors for UI scripts: start:new, start:open, start:demo, start:recent:I
// (I from 0, most recent first), start:dont_show.

#include <filesystem>
#include <string>
#include <vector>

#include "ui/editor_state.h"

namespace kinevo::ui {

class MenuBar;

// Where the bundled demo project is: assets/demo/demo.kinevo in the folder
// of `executable` or any folder above it (a build tree inside the source
// tree), share/kinevo/demo/demo.kinevo above it (an installed tree), then
// assets/demo/demo.kinevo under `cwd` (how kinevo-cli finds it). "" when
// none exists.
std::string FindDemoProject(const std::filesystem::path& executable,
                            const std::filesystem::path& cwd);
// FindDemoProject(/proc/self/exe, the current folder).
std::string FindDemoProject();

struct RecentEntry {
  std::string path;
  std::string name;    // the file name without its folder
  std::string folder;  // the folder, with $HOME shortened to ~
  bool exists = false;
};
// The recent list as the start screen shows it; `home` shortens folders
// (null or empty: no shortening).
std::vector<RecentEntry> ListRecentFiles(const std::vector<std::string>& recent, const char* home);

class StartScreen {
 public:
  // `preferences_path` is where "Don't show at start" is saved; with
  // `read_only` (automated runs without --preferences) it is never written.
  void Init(std::string preferences_path, bool read_only);
  // Shows the start screen from the next frame (lists the recent files and
  // looks for the demo project now).
  void Open(EditorState& s);
  bool IsOpen() const { return open_; }
  // Call after the panels and the viewport, before MenuBar::DrawModals (Dear
  // ImGui 1.86 asserts when a window first appears after a modal popup in
  // the same frame). Opens on s.start_screen_requested.
  void Draw(EditorState& s, MenuBar& menu);

 private:
  void Close(EditorState& s);
  void SaveShowAtStart(EditorState& s);

  bool open_ = false;
  int frames_open_ = 0;  // a click outside only closes from the second frame on
  std::string preferences_path_;
  bool read_only_ = true;
  std::string demo_;
  std::vector<RecentEntry> recent_;
};

}  // namespace kinevo::ui
