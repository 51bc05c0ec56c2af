#pragma once

// The editor monkey (`monkey SEED STEPS` in a UI script): random clicks,
// drags, keys, wheel steps and typing over the real window, as Android's
// monkey does to an app, with the editor's invariants checked after every
// step (EditorState::CheckInvariants) and the project's autosave written and
// read back every so often.
//
// Reproducible: the actions come from one core::Rng stream of the seed, and
// while the monkey runs the editor advances by a fixed 1/60 s per frame
// (UiScript::FixedFrameSeconds), so a seed replays the same input into the
// same states. Only background jobs (evolution, training, rendering, which
// finish on other threads) can make two runs differ, and they only change
// when a result appears, never what it is.
//
// Half the points are aimed at what a panel published this frame (buttons,
// menu items, joints, keys: EditorState::anchors), the rest anywhere in the
// window; keys are the editor's shortcuts, letters, digits and the editing
// keys, with and without modifiers. While it runs, New, Open and Quit are
// refused (EditorState::monkey_active) so that undo can always walk back to
// the opened project, and the file dialog stays inside the folder it opened
// in, so the monkey cannot write over anything outside the test's folder.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "core/base/random.h"
#include "ui/script/ui_script.h"

namespace kinevo::ui {

struct MonkeyAction {
  std::string description;  // "drag 312,80 -> 640,410 right", for the failure message
  std::vector<UiScript::InputFrame> frames;
};

class Monkey {
 public:
  explicit Monkey(uint64_t seed) : rng_(core::Rng::Stream(seed, 0x6d6f6e6b6579)) {}

  // The next action for a window of `window` pixels, aiming at `anchors`
  // half the time.
  MonkeyAction Next(glm::vec2 window, const std::map<std::string, glm::vec2>& anchors);

 private:
  glm::vec2 Point(glm::vec2 window, const std::map<std::string, glm::vec2>& anchors,
                  std::string* name);
  KeyChord Chord();

  core::Rng rng_;
};

}  // namespace kinevo::ui
