#pragma once

// UI scripts: `kinevo --script FILE` drives the real window one step per
// frame — select a joint, set a DOF, insert a key, change the frame, play,
// save, take a screenshot, assert on state — and the editor exits non-zero
// on the first failing line. The command list is in docs/EDITOR.md.

#include <string>
#include <vector>

#include "core/base/status.h"
#include "imgui.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

class UiScript {
 public:
  // Reads the script; an unreadable file is an error naming it.
  core::Status Load(const std::string& file);
  bool Done() const { return next_ >= lines_.size(); }
  // 1-based number of the line run last, for error messages.
  size_t LineNumber() const { return next_; }
  const std::string& file() const { return file_; }

  // Runs the next line against the editor state (called once per frame,
  // before the frame is drawn). A `screenshot PATH` line sets *screenshot
  // so the caller captures this frame into PATH.
  core::Status Step(EditorState& s, std::string* screenshot);
  // Called between the platform backend's NewFrame and ImGui::NewFrame: lets
  // script input (mouse, keys) replace the real devices for this frame.
  void ApplyInput(ImGuiIO& io);

  // One line, for tests and for Step.
  core::Status RunLine(EditorState& s, const std::string& line, std::string* screenshot);

 private:
  std::string file_;
  std::vector<std::string> lines_;
  size_t next_ = 0;
};

}  // namespace kinevo::ui
