#include "ui/edit/modifier_edits.h"

#include <cctype>
#include <cmath>
#include <utility>
#include <vector>

namespace kinevo::ui {
namespace {

std::string Title(std::string_view name) {
  std::string s(name);
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

bool ValidChannel(const core::Clip& clip, int channel, std::string* error) {
  if (channel < 0 || channel >= static_cast<int>(clip.channels.size())) {
    *error = "Key this DOF first: modifiers go on a channel of the clip";
    return false;
  }
  return true;
}

}  // namespace

std::string ModifierTitle(const core::Modifier& modifier) {
  return Title(core::ModifierKindName(modifier));
}

ModifierEdit EditModifiers(const core::Clip& clip, int clip_index, int channel,
                           ModifierAction action, int index, int kind) {
  ModifierEdit out;
  if (!ValidChannel(clip, channel, &out.error)) return out;
  const core::Channel& ch = clip.channels[channel];
  std::vector<core::Modifier> stack = ch.modifiers;
  const int n = static_cast<int>(stack.size());
  if (action == ModifierAction::kBake) {
    if (stack.empty()) {
      out.error = "Nothing to bake: " + ch.target + " has no modifiers";
      return out;
    }
    out.command = core::BakeModifiersCommand(clip_index, channel);
    return out;
  }
  if (action == ModifierAction::kAdd) {
    if (kind < 0 || kind >= core::kModifierKindCount) {
      out.error = "No such modifier kind";
      return out;
    }
    stack.push_back(core::MakeModifier(kind));
    out.command =
        core::SetModifiersCommand(clip_index, channel, std::move(stack),
                                  "Add " + Title(core::ModifierKindName(kind)) + " Modifier");
    return out;
  }
  if (index < 0 || index >= n) {
    out.error = "No modifier " + std::to_string(index + 1) + " on " + ch.target;
    return out;
  }
  std::string label;
  switch (action) {
    case ModifierAction::kRemove:
      label = "Remove " + ModifierTitle(stack[index]) + " Modifier";
      stack.erase(stack.begin() + index);
      break;
    case ModifierAction::kMoveUp:
    case ModifierAction::kMoveDown: {
      const int to = action == ModifierAction::kMoveUp ? index - 1 : index + 1;
      if (to < 0 || to >= n) return out;  // already at the end: nothing to do
      label = "Move " + ModifierTitle(stack[index]) + " Modifier";
      std::swap(stack[index], stack[to]);
      break;
    }
    case ModifierAction::kToggleMute:
      stack[index].muted = !stack[index].muted;
      label =
          (stack[index].muted ? "Mute " : "Unmute ") + ModifierTitle(stack[index]) + " Modifier";
      break;
    default:
      return out;
  }
  out.command = core::SetModifiersCommand(clip_index, channel, std::move(stack), label);
  return out;
}

ModifierEdit SetModifier(const core::Clip& clip, int clip_index, int channel, int index,
                         core::Modifier modifier) {
  ModifierEdit out;
  if (!ValidChannel(clip, channel, &out.error)) return out;
  std::vector<core::Modifier> stack = clip.channels[channel].modifiers;
  if (index < 0 || index >= static_cast<int>(stack.size())) {
    out.error = "No modifier " + std::to_string(index + 1);
    return out;
  }
  if (stack[index] == modifier) return out;
  const std::string label = "Edit " + ModifierTitle(modifier);
  stack[index] = std::move(modifier);
  out.command = core::SetModifiersCommand(clip_index, channel, std::move(stack), label);
  return out;
}

bool KeyIsModified(const core::Clip& clip, int channel, int k, float tolerance) {
  if (channel < 0 || channel >= static_cast<int>(clip.channels.size())) return false;
  const core::Channel& ch = clip.channels[channel];
  if (ch.modifiers.empty() || k < 0 || k >= ch.curve.KeyCount()) return false;
  const core::Key& key = ch.curve.key(k);
  return std::fabs(core::EvaluateChannel(ch, clip.frame_rate, key.time) - key.value) > tolerance;
}

}  // namespace kinevo::ui
