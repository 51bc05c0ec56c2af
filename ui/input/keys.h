#pragma once

// Keys in Kinevo's own names, so the headless editor, the keymap and UI
// scripts never name a platform's key codes. The window layer translates its
// platform's codes to Key in one place (ui/backend/glfw_keys.cpp).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace kinevo::ui {

// Letters and digits are contiguous, so Key(int(Key::kA) + i) is the i-th
// letter. kCount is not a key: it sizes tables indexed by Key.
// One row per group of keys, not one key per line:
// clang-format off
enum class Key : uint8_t {
  kNone,
  kA, kB, kC, kD, kE, kF, kG, kH, kI, kJ, kK, kL, kM,
  kN, kO, kP, kQ, kR, kS, kT, kU, kV, kW, kX, kY, kZ,
  k0, k1, k2, k3, k4, k5, k6, k7, k8, k9,
  kF1, kF2, kF3, kF4, kF5, kF6, kF7, kF8, kF9, kF10, kF11, kF12,
  kSpace, kEscape, kEnter, kTab, kBackspace, kDelete, kInsert,
  kHome, kEnd, kPageUp, kPageDown, kLeft, kRight, kUp, kDown,
  kKeypadDecimal,
  kLeftCtrl, kLeftShift, kLeftAlt,
  kCount,
};
// clang-format on

// Modifier bits of a chord; they combine with |.
enum Mods : uint8_t {
  kModNone = 0,
  kModCtrl = 1 << 0,
  kModShift = 1 << 1,
  kModAlt = 1 << 2,
};

// A key with the exact set of modifiers held with it ("Ctrl+Shift+Z").
struct Chord {
  Key key = Key::kNone;
  uint8_t mods = kModNone;  // Mods bits
  friend bool operator==(const Chord&, const Chord&) = default;
};

// The name menus and tooltips show: "Z", "F12", "Space", "Delete", "Left".
std::string_view KeyName(Key key);

// "Ctrl+Shift+Z": modifiers in the order Ctrl, Shift, Alt, then the key.
std::string ChordName(const Chord& chord);

// The key a UI script names, lower case: "a".."z", "0".."9", "f1".."f12",
// "space", "escape" / "esc", "enter" / "return", "tab", "backspace",
// "delete" / "del", "insert", "home", "end", "pageup", "pagedown", "left",
// "right", "up", "down". Anything else: nullopt.
std::optional<Key> KeyFromScriptName(std::string_view name);

}  // namespace kinevo::ui
