#pragma once

// What the viewport shows besides the scene: onion skinning (ghosts of the
// animation before and after the playhead) and motion paths (a joint's
// trajectory). These are view state, as in Blender's overlay popover: they
// live in EditorPreferences (ui/editor_state.h), are saved in the
// preferences file (ui/preferences.h, member "view") and never touch the
// project or its undo stack. Headless: core and GLM only.

#include <string>

#include <glm/vec3.hpp>

#include "core/base/json_reader.h"
#include "core/base/status.h"
#include "nlohmann/json.hpp"

namespace kinevo::ui {

// Ranges the settings window offers and the preferences reader accepts.
inline constexpr int kMaxGhostsPerSide = 20;
inline constexpr int kMaxGhostStep = 60;          // frames between ghosts
inline constexpr int kMaxPathFramesAround = 600;  // frames before / after the playhead

struct OnionSkinOptions {
  bool enabled = false;  // View > Onion Skin
  // Ghosts before and after the playhead, 0..kMaxGhostsPerSide each.
  int before = 3;
  int after = 3;
  // Frames between two ghosts (1..kMaxGhostStep); unused with `keyed`.
  int step = 3;
  // Ghosts at the keyed frames before / after the playhead (Blender's
  // "Keyframes" mode, Maya's "key frames" ghosting) instead of every `step`
  // frames.
  bool keyed = false;
  // Only the selected joint's character gets ghosts (none while nothing is
  // selected); otherwise every character does.
  bool selected_only = false;
  // Alpha of the ghosts nearest the playhead, in (0, 1]; farther ones fade
  // linearly (OnionSkinTimes).
  float opacity = 0.6f;
  // Blender's Grease Pencil defaults, close enough: the past red-ish, the
  // future green-blue.
  glm::vec3 past_color{0.95f, 0.32f, 0.28f};
  glm::vec3 future_color{0.25f, 0.85f, 0.55f};
  bool operator==(const OnionSkinOptions&) const = default;
};

struct MotionPathOptions {
  bool enabled = false;  // View > Motion Paths: the selected joint's path
  // The frames shown around the playhead (0..kMaxPathFramesAround each);
  // unused with `whole_range`.
  int before = 30;
  int after = 30;
  // The whole clip (or timeline) instead of a window around the playhead.
  bool whole_range = false;
  // A small cross at every frame and a dot at the joint's keyed frames.
  bool frame_ticks = true;
  glm::vec3 past_color{0.95f, 0.55f, 0.35f};
  glm::vec3 future_color{0.45f, 0.75f, 1.0f};
  bool operator==(const MotionPathOptions&) const = default;
};

struct ViewOptions {
  OnionSkinOptions onion;
  MotionPathOptions paths;
  bool operator==(const ViewOptions&) const = default;
};

// {"onion": {"enabled": false, "before": 3, ..., "past_color": [r, g, b]},
//  "paths": {...}}
nlohmann::ordered_json ViewOptionsToJson(const ViewOptions& options);
// Reads `at` (an object) into *options; absent members keep their values, an
// unknown member, a wrong type or a value out of range is an error naming the
// JSON path ("prefs.json /view/onion/before: expected an integer in [0, 20], got 99").
core::Status ViewOptionsFromJson(const core::JsonCursor& at, ViewOptions* options);

}  // namespace kinevo::ui
