#pragma once

// Keyboard queries for panels and the editor in Kinevo's key names
// (ui/input/keys.h), over the current ImGui frame. Panels and editor.cpp ask
// these instead of ImGui::IsKeyPressed(PLATFORM_KEY): ImGui 1.86 indexes
// io.KeysDown by the platform's key codes, and only the backend glue
// (key_input_glfw.cpp) knows them.

#include <cstdint>

#include "ui/input/keymap.h"

namespace kinevo::ui {

// The io.KeysDown index the platform backend sets for `key` (UI scripts
// synthesise input through it); -1 for Key::kNone.
int ImGuiKeyIndex(Key key);

// ImGui::IsKeyPressed for `key`: true on the frame it goes down and, with
// `repeat`, again at the key-repeat rate while it is held.
bool KeyPressed(Key key, bool repeat = true);
bool KeyDown(Key key);

// The modifiers held this frame (io.KeyCtrl / KeyShift / KeyAlt) as Mods bits.
uint8_t HeldMods();

// True when a chord bound to `action` was pressed this frame with exactly its
// modifiers (repeating while held when the binding repeats).
bool ActionPressed(const Keymap& keymap, Action action);

}  // namespace kinevo::ui
