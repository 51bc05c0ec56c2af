// The one place that maps Kinevo's keys to GLFW key codes: the ImGui GLFW
// backend stores key state in io.KeysDown by GLFW code (ImGui 1.86).

#include <array>

#include "imgui.h"
#include "ui/backend/key_input.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace kinevo::ui {
namespace {

// Indexed by Key; letters, digits and F keys are contiguous in both.
constexpr std::array<int, static_cast<size_t>(Key::kCount)> MakeGlfwCodes() {
  std::array<int, static_cast<size_t>(Key::kCount)> codes{};
  codes[0] = -1;  // Key::kNone
  auto at = [&codes](Key k) -> int& { return codes[static_cast<size_t>(k)]; };
  for (int i = 0; i < 26; ++i) codes[static_cast<size_t>(Key::kA) + i] = GLFW_KEY_A + i;
  for (int i = 0; i < 10; ++i) codes[static_cast<size_t>(Key::k0) + i] = GLFW_KEY_0 + i;
  for (int i = 0; i < 12; ++i) codes[static_cast<size_t>(Key::kF1) + i] = GLFW_KEY_F1 + i;
  at(Key::kSpace) = GLFW_KEY_SPACE;
  at(Key::kEscape) = GLFW_KEY_ESCAPE;
  at(Key::kEnter) = GLFW_KEY_ENTER;
  at(Key::kTab) = GLFW_KEY_TAB;
  at(Key::kBackspace) = GLFW_KEY_BACKSPACE;
  at(Key::kDelete) = GLFW_KEY_DELETE;
  at(Key::kInsert) = GLFW_KEY_INSERT;
  at(Key::kHome) = GLFW_KEY_HOME;
  at(Key::kEnd) = GLFW_KEY_END;
  at(Key::kPageUp) = GLFW_KEY_PAGE_UP;
  at(Key::kPageDown) = GLFW_KEY_PAGE_DOWN;
  at(Key::kLeft) = GLFW_KEY_LEFT;
  at(Key::kRight) = GLFW_KEY_RIGHT;
  at(Key::kUp) = GLFW_KEY_UP;
  at(Key::kDown) = GLFW_KEY_DOWN;
  at(Key::kKeypadDecimal) = GLFW_KEY_KP_DECIMAL;
  at(Key::kLeftCtrl) = GLFW_KEY_LEFT_CONTROL;
  at(Key::kLeftShift) = GLFW_KEY_LEFT_SHIFT;
  at(Key::kLeftAlt) = GLFW_KEY_LEFT_ALT;
  return codes;
}
constexpr auto kGlfwCodes = MakeGlfwCodes();

}  // namespace

int ImGuiKeyIndex(Key key) {
  return key < Key::kCount ? kGlfwCodes[static_cast<size_t>(key)] : -1;
}

bool KeyPressed(Key key, bool repeat) {
  const int index = ImGuiKeyIndex(key);
  return index >= 0 && ImGui::IsKeyPressed(index, repeat);
}

bool KeyDown(Key key) {
  const int index = ImGuiKeyIndex(key);
  return index >= 0 && ImGui::IsKeyDown(index);
}

uint8_t HeldMods() {
  const ImGuiIO& io = ImGui::GetIO();
  return static_cast<uint8_t>((io.KeyCtrl ? kModCtrl : 0) | (io.KeyShift ? kModShift : 0) |
                              (io.KeyAlt ? kModAlt : 0));
}

bool ActionPressed(const Keymap& keymap, Action action) {
  const uint8_t mods = HeldMods();
  for (const Shortcut& s : keymap.shortcuts()) {
    if (s.action == action && s.chord.mods == mods && KeyPressed(s.chord.key, s.repeat)) {
      return true;
    }
  }
  return false;
}

}  // namespace kinevo::ui
