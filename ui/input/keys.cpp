#include "ui/input/keys.h"

#include <array>
#include <utility>

namespace kinevo::ui {
namespace {

// Display names of the keys that are neither letters, digits nor F keys.
constexpr std::array<std::pair<Key, std::string_view>, 19> kNamedKeys = {{
    {Key::kSpace, "Space"},
    {Key::kEscape, "Escape"},
    {Key::kEnter, "Enter"},
    {Key::kTab, "Tab"},
    {Key::kBackspace, "Backspace"},
    {Key::kDelete, "Delete"},
    {Key::kInsert, "Insert"},
    {Key::kHome, "Home"},
    {Key::kEnd, "End"},
    {Key::kPageUp, "Page Up"},
    {Key::kPageDown, "Page Down"},
    {Key::kLeft, "Left"},
    {Key::kRight, "Right"},
    {Key::kUp, "Up"},
    {Key::kDown, "Down"},
    {Key::kKeypadDecimal, "Keypad ."},
    {Key::kLeftCtrl, "Ctrl"},
    {Key::kLeftShift, "Shift"},
    {Key::kLeftAlt, "Alt"},
}};

int Offset(Key key, Key first) {
  return static_cast<int>(key) - static_cast<int>(first);
}

}  // namespace

std::string_view KeyName(Key key) {
  static constexpr std::string_view kLetters = "ABCDEFGHIJKLMNOPQRSTUVWXYZ";
  static constexpr std::string_view kDigits = "0123456789";
  static constexpr std::array<std::string_view, 12> kFunction = {
      "F1", "F2", "F3", "F4", "F5", "F6", "F7", "F8", "F9", "F10", "F11", "F12"};
  if (key >= Key::kA && key <= Key::kZ) return kLetters.substr(Offset(key, Key::kA), 1);
  if (key >= Key::k0 && key <= Key::k9) return kDigits.substr(Offset(key, Key::k0), 1);
  if (key >= Key::kF1 && key <= Key::kF12) return kFunction[Offset(key, Key::kF1)];
  for (const auto& [k, name] : kNamedKeys) {
    if (k == key) return name;
  }
  return "";
}

std::string ChordName(const Chord& chord) {
  std::string name;
  if (chord.mods & kModCtrl) name += "Ctrl+";
  if (chord.mods & kModShift) name += "Shift+";
  if (chord.mods & kModAlt) name += "Alt+";
  name += KeyName(chord.key);
  return name;
}

std::optional<Key> KeyFromScriptName(std::string_view name) {
  auto nth = [](Key first, int i) { return static_cast<Key>(static_cast<int>(first) + i); };
  if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z') return nth(Key::kA, name[0] - 'a');
  if (name.size() == 1 && name[0] >= '0' && name[0] <= '9') return nth(Key::k0, name[0] - '0');
  if (name.size() >= 2 && name.size() <= 3 && name[0] == 'f') {
    int n = 0;
    for (char c : name.substr(1)) {
      if (c < '0' || c > '9') return std::nullopt;
      n = n * 10 + (c - '0');
    }
    if (n >= 1 && n <= 12) return nth(Key::kF1, n - 1);
    return std::nullopt;
  }
  static constexpr std::array<std::pair<std::string_view, Key>, 18> kScriptNames = {{
      {"home", Key::kHome},
      {"end", Key::kEnd},
      {"delete", Key::kDelete},
      {"del", Key::kDelete},
      {"backspace", Key::kBackspace},
      {"escape", Key::kEscape},
      {"esc", Key::kEscape},
      {"enter", Key::kEnter},
      {"return", Key::kEnter},
      {"space", Key::kSpace},
      {"tab", Key::kTab},
      {"left", Key::kLeft},
      {"right", Key::kRight},
      {"up", Key::kUp},
      {"down", Key::kDown},
      {"pageup", Key::kPageUp},
      {"pagedown", Key::kPageDown},
      {"insert", Key::kInsert},
  }};
  for (const auto& [n, key] : kScriptNames) {
    if (n == name) return key;
  }
  return std::nullopt;
}

}  // namespace kinevo::ui
