#pragma once

// The editor's preferences file: EditorPreferences (ui/editor_state.h) as
// JSON in $XDG_CONFIG_HOME/kinevo/preferences.json, or
// ~/.config/kinevo/preferences.json when XDG_CONFIG_HOME is unset or empty.
//
//   {"version": 1, "autosave_seconds": 60, "undo_depth": 1000,
//    "ui_scale": 1.0, "recent": ["/home/me/walk.kinevo", ...],
//    "show_start_screen": true,
//    "view": {"onion": {...}, "paths": {...}}}   (ui/view/view_options.h)
//
// Fields added later (show_start_screen, view) keep the version at 1: an older
// file without them loads with their defaults, and an older editor ignores
// them.
//
// Saving is atomic (core::WriteFileAtomic) and keeps the previous file as
// preferences.json.bak, so a damaged file the editor reported is still there
// to look at after the editor writes a fresh one. Reading is forgiving in one
// way only: a missing file is not an error (first run gives the defaults).
// Anything else wrong (bad JSON, a field of the wrong type or out of range)
// is an error naming the file and the JSON path; the caller then uses the
// defaults and tells the user.

#include <string>
#include <string_view>

#include "core/base/status.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

inline constexpr int kMaxRecentFiles = 10;
// Ranges the preferences window offers and the reader accepts.
inline constexpr float kMaxAutosaveSeconds = 3600.0f;
inline constexpr int kMinUndoDepth = 10, kMaxUndoDepth = 100000;
inline constexpr float kMinUiScale = 0.5f, kMaxUiScale = 3.0f;

// The preferences file path for the given environment values (either may be
// null or empty): "<xdg>/kinevo/preferences.json", else
// "<home>/.config/kinevo/preferences.json", else "" (nowhere to keep them).
std::string PreferencesPathFrom(const char* xdg_config_home, const char* home);
// PreferencesPathFrom(getenv("XDG_CONFIG_HOME"), getenv("HOME")).
std::string DefaultPreferencesPath();

std::string PreferencesToJson(const EditorPreferences& preferences);
// `source_name` prefixes error messages (the file name). Missing fields keep
// their defaults, so an older file still loads.
core::Expected<EditorPreferences> PreferencesFromJson(std::string_view json,
                                                      const std::string& source_name);
// A missing file gives the defaults; other failures are errors (see above).
core::Expected<EditorPreferences> LoadPreferences(const std::string& path);
// Creates the folder when needed, then writes atomically.
core::Status SavePreferences(const EditorPreferences& preferences, const std::string& path);

// Puts `path` first in the recent list (moving it if it was there already),
// keeping at most kMaxRecentFiles entries.
void AddRecentFile(EditorPreferences& preferences, const std::string& path);

}  // namespace kinevo::ui
