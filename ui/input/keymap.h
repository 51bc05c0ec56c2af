#pragma once

// The editor's shortcut table as data: which chord triggers which action,
// Blender's keys where they apply. The editor asks "which action does this
// chord trigger"; menus show ChordName(ChordFor(action)), so a menu never
// names a key the table does not bind. Panel-local keys (the dope sheet's A,
// the viewport's R / G / F) stay in their panels: they only act while the
// panel is hovered and may share a key with a global action.

#include <optional>
#include <span>
#include <string>

#include "core/base/status.h"
#include "ui/input/keys.h"

namespace kinevo::ui {

enum class Action {
  kPlayPause,          // Space
  kInsertKey,          // I: key the selected joint at the playhead
  kDeleteKeys,         // Delete, X: keys at the playhead (or the panel's selection)
  kUndo,               // Ctrl+Z
  kRedo,               // Ctrl+Shift+Z
  kNew,                // Ctrl+N
  kOpen,               // Ctrl+O
  kSave,               // Ctrl+S
  kSaveAs,             // Ctrl+Shift+S
  kImport,             // Ctrl+I
  kExport,             // Ctrl+E (over the curve editor: its easing menu instead)
  kQuit,               // Ctrl+Q
  kRenderImage,        // F12
  kRenderAnimation,    // Ctrl+F12: the Render Animation dialog
  kPreviousFrame,      // Left, repeats while held
  kNextFrame,          // Right, repeats while held
  kFrameAll,           // Home: frame every character in the viewport
  kSwitchWorkspace,    // Ctrl+PageDown, Ctrl+PageUp: Layout <-> Evolve (Blender's keys)
  kToggleOnionSkin,    // Alt+O: View > Onion Skin (Blender binds none by default)
  kToggleMotionPaths,  // Alt+P: View > Motion Paths of the selected joint
};

// One binding. An action may have several (Delete and X); a chord has at most
// one action.
struct Shortcut {
  Action action;
  Chord chord;
  // True: the action fires again while the key is held (key repeat).
  bool repeat = false;
};

class Keymap {
 public:
  // The editor's default bindings (the table in keymap.cpp); Validate() holds.
  static Keymap Default();

  // Reads `shortcuts` in place (it must outlive the keymap); call Validate()
  // before use.
  explicit Keymap(std::span<const Shortcut> shortcuts);

  // Ok when no chord is bound twice and every binding has a key; else the
  // message names both bindings ("Ctrl+Z is bound to Undo and to Redo").
  core::Status Validate() const;

  // The action `chord` triggers (modifiers must match exactly), if any.
  std::optional<Action> Lookup(const Chord& chord) const;
  // The binding of that chord, for its repeat flag; nullptr when unbound.
  const Shortcut* Find(const Chord& chord) const;
  // The first chord bound to `action` (menus show it); Key::kNone if unbound.
  Chord ChordFor(Action action) const;
  // ChordName(ChordFor(action)) for a menu item's shortcut text; "" if unbound.
  std::string Label(Action action) const;

  std::span<const Shortcut> shortcuts() const { return shortcuts_; }

 private:
  std::span<const Shortcut> shortcuts_;
};

// "Undo", "Render Animation": the action as menus and errors name it.
const char* ActionName(Action action);

}  // namespace kinevo::ui
