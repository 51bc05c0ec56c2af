#pragma once

// UI scripts: `kinevo --script FILE` drives the real window one step per
// frame — select a joint, set a DOF, insert a key, change the frame, play,
// click / drag / press keys like a user, save, take a screenshot, assert on
// state and pixels — and the editor exits non-zero on the first failing line.
// The command list is in docs/EDITOR.md ("UI scripts").
//
// Input commands (click, move, drag, press, wheel, wait) take several frames:
// RunLine queues one synthetic input state per frame, Step hands them out one
// per call before it reads the next line, and ApplyInput puts the current one
// into ImGui's IO. Points are `X Y` (ImGui pixels) or `@anchor`, a named
// point a panel published while drawing the previous frame (EditorState::anchors).

#include <array>
#include <chrono>
#include <deque>
#include <istream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/base/status.h"
#include "imgui.h"
#include "ui/editor_state.h"
#include "ui/input/keys.h"

namespace kinevo::ui {

// A key with modifiers, as written in scripts: "ctrl+z", "shift+ctrl+z",
// "home", "t", "f5".
struct KeyChord {
  Key key = Key::kNone;
  bool ctrl = false, shift = false, alt = false;
};
// Parses a chord; with `modifiers_only`, a chord of modifiers alone ("shift",
// "ctrl+alt") is accepted and key stays Key::kNone.
core::Status ParseKeyChord(const std::string& text, KeyChord* chord, bool modifiers_only = false);

// The anchors whose names are closest to `name` (shared prefix, then edit
// distance), at most `count`, for "no anchor" messages.
std::vector<std::string> NearAnchors(const std::map<std::string, glm::vec2>& anchors,
                                     const std::string& name, size_t count = 5);

class Monkey;  // ui/script/monkey.h

class UiScript {
 public:
  UiScript();
  ~UiScript();
  // One frame of synthetic input.
  struct InputFrame {
    bool move = false;  // the mouse goes to `mouse` (else it stays)
    glm::vec2 mouse{0, 0};
    std::string anchor;  // when set, the mouse goes to this anchor (resolved when handed out)
    std::array<bool, 3> buttons{};  // left, right, middle held
    KeyChord key;                   // a key held this frame (Key::kNone: modifiers only)
    float wheel = 0.0f;
    std::string text;  // characters typed this frame (into the focused text field)
  };

  // Reads the script; an unreadable file is an error naming it.
  core::Status Load(const std::string& file);
  bool Done() const {
    return next_ >= lines_.size() && pending_.empty() && wait_anchor_.empty() && !monkey_;
  }
  // > 0 while the frames must advance by a fixed step instead of the clock
  // (during `monkey`, so that a seed replays exactly); 0 otherwise.
  float FixedFrameSeconds() const { return monkey_ ? 1.0f / 60.0f : 0.0f; }
  // 1-based number of the line run last, for error messages.
  size_t LineNumber() const { return next_; }
  const std::string& file() const { return file_; }

  // Runs the next line against the editor state (called once per frame,
  // before the frame is drawn), or, while an input command is in progress,
  // hands out its next frame of input. A `screenshot PATH` line sets
  // *screenshot so the caller captures this frame into PATH.
  core::Status Step(EditorState& s, std::string* screenshot);
  // Called between the platform backend's NewFrame and ImGui::NewFrame: lets
  // script input (mouse, keys) replace the real devices for this frame. Once
  // a script has used the mouse it owns it (the pointer stays where the
  // script left it); keys are released the frame after they were pressed.
  void ApplyInput(ImGuiIO& io);

  // One line, for tests and for Step.
  core::Status RunLine(EditorState& s, const std::string& line, std::string* screenshot);

  // For tests: the input frames still queued, and the mouse position now.
  const std::deque<InputFrame>& pending() const { return pending_; }
  glm::vec2 mouse() const { return mouse_; }

 private:
  // Reads a point (`X Y` or `@anchor`) from the stream.
  core::Status ReadPoint(const EditorState& s, std::istream& in, glm::vec2* p,
                         std::string* anchor) const;
  core::Status ResolveAnchor(const EditorState& s, const std::string& name, glm::vec2* p) const;

  // `monkey SEED STEPS`: hands out the next random action when the last one
  // is done, after checking the editor's invariants.
  core::Status MonkeyStep(EditorState& s);

  std::string file_;
  std::vector<std::string> lines_;
  size_t next_ = 0;
  std::deque<InputFrame> pending_;
  InputFrame current_;
  bool has_current_ = false;
  bool owns_mouse_ = false, owns_keys_ = false;
  int held_key_ = -1;  // released on the next ApplyInput
  glm::vec2 mouse_{0, 0};
  std::string last_screenshot_;
  // `wait_anchor NAME SECONDS`: Step lets frames pass until the anchor is on
  // screen, failing at the deadline (a background job that never finishes).
  std::string wait_anchor_;
  double wait_seconds_ = 0.0;
  std::chrono::steady_clock::time_point wait_deadline_;
  std::unique_ptr<Monkey> monkey_;
  uint64_t monkey_seed_ = 0;
  int64_t monkey_steps_ = 0, monkey_done_ = 0;
  std::string monkey_last_;  // the action just run, for the failure message
  // `path_snapshot`: the motion path's points, for `assert_path_changed`.
  std::vector<glm::vec3> path_snapshot_;
  // `curve_snapshot DOF`: the channel's values at every frame (keys and
  // modifiers), for `assert_curve_changed`.
  std::vector<float> curve_snapshot_;
};

}  // namespace kinevo::ui
