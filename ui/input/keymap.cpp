#include "ui/input/keymap.h"

#include <array>
#include <string>

namespace kinevo::ui {
namespace {

constexpr Chord Plain(Key key) {
  return {key, kModNone};
}
constexpr Chord Ctrl(Key key) {
  return {key, kModCtrl};
}
constexpr Chord Alt(Key key) {
  return {key, kModAlt};
}
constexpr Chord CtrlShift(Key key) {
  return {key, static_cast<uint8_t>(kModCtrl | kModShift)};
}

constexpr std::array<Shortcut, 23> kDefaultShortcuts = {{
    {Action::kPlayPause, Plain(Key::kSpace)},
    {Action::kInsertKey, Plain(Key::kI)},
    {Action::kDeleteKeys, Plain(Key::kDelete)},
    {Action::kDeleteKeys, Plain(Key::kX)},
    {Action::kUndo, Ctrl(Key::kZ)},
    {Action::kRedo, CtrlShift(Key::kZ)},
    {Action::kRedo, Ctrl(Key::kY)},  // Maya's and most Windows tools' redo; menus show the first
    {Action::kNew, Ctrl(Key::kN)},
    {Action::kOpen, Ctrl(Key::kO)},
    {Action::kSave, Ctrl(Key::kS)},
    {Action::kSaveAs, CtrlShift(Key::kS)},
    {Action::kImport, Ctrl(Key::kI)},
    {Action::kExport, Ctrl(Key::kE)},
    {Action::kQuit, Ctrl(Key::kQ)},
    {Action::kRenderImage, Plain(Key::kF12)},
    {Action::kRenderAnimation, Ctrl(Key::kF12)},
    {Action::kPreviousFrame, Plain(Key::kLeft), true},
    {Action::kNextFrame, Plain(Key::kRight), true},
    {Action::kFrameAll, Plain(Key::kHome)},
    {Action::kSwitchWorkspace, Ctrl(Key::kPageDown)},
    {Action::kSwitchWorkspace, Ctrl(Key::kPageUp)},
    {Action::kToggleOnionSkin, Alt(Key::kO)},
    {Action::kToggleMotionPaths, Alt(Key::kP)},
}};

}  // namespace

Keymap Keymap::Default() {
  return Keymap(kDefaultShortcuts);
}

Keymap::Keymap(std::span<const Shortcut> shortcuts) : shortcuts_(shortcuts) {}

core::Status Keymap::Validate() const {
  for (size_t i = 0; i < shortcuts_.size(); ++i) {
    const Shortcut& a = shortcuts_[i];
    if (a.chord.key == Key::kNone || a.chord.key >= Key::kCount) {
      return core::Status::Error(std::string("keymap: ") + ActionName(a.action) +
                                 " is bound to no key");
    }
    for (size_t j = i + 1; j < shortcuts_.size(); ++j) {
      const Shortcut& b = shortcuts_[j];
      if (a.chord == b.chord) {
        return core::Status::Error("keymap: " + ChordName(a.chord) + " is bound to " +
                                   ActionName(a.action) + " and to " + ActionName(b.action));
      }
    }
  }
  return core::Status::Ok();
}

const Shortcut* Keymap::Find(const Chord& chord) const {
  for (const Shortcut& s : shortcuts_) {
    if (s.chord == chord) return &s;
  }
  return nullptr;
}

std::optional<Action> Keymap::Lookup(const Chord& chord) const {
  const Shortcut* s = Find(chord);
  if (s == nullptr) return std::nullopt;
  return s->action;
}

Chord Keymap::ChordFor(Action action) const {
  for (const Shortcut& s : shortcuts_) {
    if (s.action == action) return s.chord;
  }
  return {};
}

std::string Keymap::Label(Action action) const {
  const Chord chord = ChordFor(action);
  return chord.key == Key::kNone ? std::string() : ChordName(chord);
}

const char* ActionName(Action action) {
  switch (action) {
    case Action::kPlayPause:
      return "Play / Pause";
    case Action::kInsertKey:
      return "Insert Key";
    case Action::kDeleteKeys:
      return "Delete Keys";
    case Action::kUndo:
      return "Undo";
    case Action::kRedo:
      return "Redo";
    case Action::kNew:
      return "New";
    case Action::kOpen:
      return "Open";
    case Action::kSave:
      return "Save";
    case Action::kSaveAs:
      return "Save As";
    case Action::kImport:
      return "Import";
    case Action::kExport:
      return "Export";
    case Action::kQuit:
      return "Quit";
    case Action::kRenderImage:
      return "Render Image";
    case Action::kRenderAnimation:
      return "Render Animation";
    case Action::kPreviousFrame:
      return "Previous Frame";
    case Action::kNextFrame:
      return "Next Frame";
    case Action::kFrameAll:
      return "Frame All";
    case Action::kSwitchWorkspace:
      return "Switch Workspace";
    case Action::kToggleOnionSkin:
      return "Onion Skin";
    case Action::kToggleMotionPaths:
      return "Motion Paths";
  }
  return "?";
}

}  // namespace kinevo::ui
