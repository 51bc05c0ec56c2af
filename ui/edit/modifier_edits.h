// The curve editor's Modifiers section, headless: each action on a channel's
// modifier stack as one undo step (core::SetModifiersCommand, or
// core::BakeModifiersCommand for Bake), and the samples of the modified
// curve the graph draws over the keys. tests/ui/edit/modifier_edits_test.cpp
// checks them without a window.
#pragma once

#include <memory>
#include <string>

#include "core/clip/clip.h"
#include "core/command/command.h"

namespace kinevo::ui {

// What a Modifiers action asks for. `channel` indexes clip.channels; `index`
// the stack (ignored by kAdd and kBake).
enum class ModifierAction { kAdd, kRemove, kMoveUp, kMoveDown, kToggleMute, kBake };

struct ModifierEdit {
  std::unique_ptr<core::Command> command;  // null when refused or a no-op
  std::string error;                       // why it was refused, for the log
};

// kAdd appends MakeModifier(kind) ("Add Noise Modifier"); kRemove, kMoveUp,
// kMoveDown and kToggleMute change stack[index]; kBake bakes the channel at
// the clip's frame rate. Moving the first up or the last down is a no-op.
ModifierEdit EditModifiers(const core::Clip& clip, int clip_index, int channel,
                           ModifierAction action, int index = 0, int kind = 0);

// Replaces stack[index] (a parameter edited in the panel): "Edit Noise"
// merges while dragging one parameter (execute with merge = true).
ModifierEdit SetModifier(const core::Clip& clip, int clip_index, int channel, int index,
                         core::Modifier modifier);

// True when the channel's modifiers change its value at key k's time by more
// than `tolerance` (the editor dims such keys: they no longer show the value
// that plays).
bool KeyIsModified(const core::Clip& clip, int channel, int k, float tolerance = 1e-4f);

// "Noise" for "noise".
std::string ModifierTitle(const core::Modifier& modifier);

}  // namespace kinevo::ui
