#include "ui/preferences.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "core/base/atomic_file.h"
#include "core/base/json_reader.h"
#include "nlohmann/json.hpp"

namespace kinevo::ui {
namespace {

constexpr int kPreferencesVersion = 1;
constexpr size_t kMaxPreferencesBytes = size_t{1} << 20;

bool Set(const char* v) {
  return v != nullptr && v[0] != '\0';
}

}  // namespace

std::string PreferencesPathFrom(const char* xdg_config_home, const char* home) {
  if (Set(xdg_config_home)) return std::string(xdg_config_home) + "/kinevo/preferences.json";
  if (Set(home)) return std::string(home) + "/.config/kinevo/preferences.json";
  return "";
}

std::string DefaultPreferencesPath() {
  return PreferencesPathFrom(std::getenv("XDG_CONFIG_HOME"), std::getenv("HOME"));
}

std::string PreferencesToJson(const EditorPreferences& p) {
  nlohmann::ordered_json j;
  j["version"] = kPreferencesVersion;
  j["autosave_seconds"] = p.autosave_seconds;
  j["undo_depth"] = p.undo_depth;
  j["ui_scale"] = p.ui_scale;
  j["recent"] = p.recent;
  j["show_start_screen"] = p.show_start_screen;
  j["view"] = ViewOptionsToJson(p.view);
  return j.dump(2) + "\n";
}

core::Expected<EditorPreferences> PreferencesFromJson(std::string_view json,
                                                      const std::string& source_name) {
  nlohmann::json j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    return core::Status::Error(source_name + ": not valid JSON");
  }
  if (!j.is_object()) return core::Status::Error(source_name + ": expected a JSON object");
  // The one JSON reader names the paths; the messages stay the editor's own
  // (they say what a setting means, e.g. "10 to 100000 steps").
  const core::JsonCursor root(j, source_name);
  EditorPreferences p;
  if (root.Has("version")) {
    const core::JsonCursor v = *root.Member("version");
    if (!v.value().is_number_integer()) return v.Error("expected an integer");
    // Compared in the JSON number's own type: narrowed to int first,
    // "version": 4294967297 read as 1 and was accepted.
    const bool newer = v.value().is_number_unsigned()
                           ? v.value().get<uint64_t>() > uint64_t{kPreferencesVersion}
                           : v.value().get<int64_t>() > int64_t{kPreferencesVersion};
    if (newer) {
      return v.Error("version " + v.value().dump() + " is newer than this editor reads (" +
                     std::to_string(kPreferencesVersion) + ")");
    }
  }
  if (root.Has("autosave_seconds")) {
    const core::JsonCursor v = *root.Member("autosave_seconds");
    if (!v.value().is_number()) return v.Error("expected a number");
    const double s = v.value().get<double>();
    if (!(s >= 0.0 && s <= kMaxAutosaveSeconds)) {
      return v.Error("expected 0 (off) to 3600 seconds, got " + v.value().dump());
    }
    p.autosave_seconds = static_cast<float>(s);
  }
  if (root.Has("undo_depth")) {
    const core::JsonCursor v = *root.Member("undo_depth");
    if (!v.value().is_number_integer()) return v.Error("expected an integer");
    const long long d = v.value().get<long long>();
    if (d < kMinUndoDepth || d > kMaxUndoDepth) {
      return v.Error("expected 10 to 100000 steps, got " + v.value().dump());
    }
    p.undo_depth = static_cast<int>(d);
  }
  if (root.Has("ui_scale")) {
    const core::JsonCursor v = *root.Member("ui_scale");
    if (!v.value().is_number()) return v.Error("expected a number");
    const double s = v.value().get<double>();
    if (!(s >= kMinUiScale && s <= kMaxUiScale)) {
      return v.Error("expected 0.5 to 3, got " + v.value().dump());
    }
    p.ui_scale = static_cast<float>(s);
  }
  if (root.Has("recent")) {
    const core::JsonCursor v = *root.Member("recent");
    if (!v.value().is_array()) return v.Error("expected an array of paths");
    for (size_t i = 0; i < v.size(); ++i) {
      const core::JsonCursor entry = v.Element(i);
      if (!entry.value().is_string()) return entry.Error("expected a path (a string)");
      // Older entries past the limit are dropped rather than refused.
      if (p.recent.size() < static_cast<size_t>(kMaxRecentFiles)) {
        p.recent.push_back(entry.value().get<std::string>());
      }
    }
  }
  if (root.Has("show_start_screen")) {
    const core::JsonCursor v = *root.Member("show_start_screen");
    if (!v.value().is_boolean()) return v.Error("expected true or false");
    p.show_start_screen = v.value().get<bool>();
  }
  if (root.Has("view")) {
    if (core::Status s = ViewOptionsFromJson(*root.Member("view"), &p.view); !s) return s;
  }
  return p;
}

core::Expected<EditorPreferences> LoadPreferences(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) && !ec) return EditorPreferences{};
  core::Expected<std::string> text = core::ReadFile(path, kMaxPreferencesBytes);
  if (!text) return text.status();
  return PreferencesFromJson(*text, path);
}

core::Status SavePreferences(const EditorPreferences& preferences, const std::string& path) {
  if (path.empty()) {
    return core::Status::Error("cannot save preferences: neither XDG_CONFIG_HOME nor HOME is set");
  }
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!folder.empty()) std::filesystem::create_directories(folder, ec);
  if (ec) {
    return core::Status::Error("cannot save preferences: cannot create " + folder.string() + ": " +
                               ec.message());
  }
  return core::WriteFileAtomic(path, PreferencesToJson(preferences), /*keep_backup=*/true);
}

void AddRecentFile(EditorPreferences& preferences, const std::string& path) {
  std::vector<std::string>& r = preferences.recent;
  std::erase(r, path);
  r.insert(r.begin(), path);
  if (r.size() > static_cast<size_t>(kMaxRecentFiles)) r.resize(kMaxRecentFiles);
}

}  // namespace kinevo::ui
