#include "ui/preferences.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "core/base/atomic_file.h"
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
  return j.dump(2) + "\n";
}

core::Expected<EditorPreferences> PreferencesFromJson(std::string_view json,
                                                      const std::string& source_name) {
  nlohmann::json j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    return core::Status::Error(source_name + ": not valid JSON");
  }
  if (!j.is_object()) return core::Status::Error(source_name + ": expected a JSON object");
  auto fail = [&](const char* field, const std::string& what) {
    return core::Status::Error(source_name + " /" + field + ": " + what);
  };
  EditorPreferences p;
  if (j.contains("version")) {
    const auto& v = j["version"];
    if (!v.is_number_integer()) return fail("version", "expected an integer");
    if (v.get<int>() > kPreferencesVersion) {
      return fail("version", "version " + std::to_string(v.get<int>()) +
                                 " is newer than this editor reads (" +
                                 std::to_string(kPreferencesVersion) + ")");
    }
  }
  if (j.contains("autosave_seconds")) {
    const auto& v = j["autosave_seconds"];
    if (!v.is_number()) return fail("autosave_seconds", "expected a number");
    const double s = v.get<double>();
    if (!(s >= 0.0 && s <= kMaxAutosaveSeconds)) {
      return fail("autosave_seconds", "expected 0 (off) to 3600 seconds, got " + v.dump());
    }
    p.autosave_seconds = static_cast<float>(s);
  }
  if (j.contains("undo_depth")) {
    const auto& v = j["undo_depth"];
    if (!v.is_number_integer()) return fail("undo_depth", "expected an integer");
    const long long d = v.get<long long>();
    if (d < kMinUndoDepth || d > kMaxUndoDepth) {
      return fail("undo_depth", "expected 10 to 100000 steps, got " + v.dump());
    }
    p.undo_depth = static_cast<int>(d);
  }
  if (j.contains("ui_scale")) {
    const auto& v = j["ui_scale"];
    if (!v.is_number()) return fail("ui_scale", "expected a number");
    const double s = v.get<double>();
    if (!(s >= kMinUiScale && s <= kMaxUiScale)) {
      return fail("ui_scale", "expected 0.5 to 3, got " + v.dump());
    }
    p.ui_scale = static_cast<float>(s);
  }
  if (j.contains("recent")) {
    const auto& v = j["recent"];
    if (!v.is_array()) return fail("recent", "expected an array of paths");
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_string()) {
        return core::Status::Error(source_name + " /recent/" + std::to_string(i) +
                                   ": expected a path (a string)");
      }
      // Older entries past the limit are dropped rather than refused.
      if (p.recent.size() < static_cast<size_t>(kMaxRecentFiles)) {
        p.recent.push_back(v[i].get<std::string>());
      }
    }
  }
  if (j.contains("show_start_screen")) {
    const auto& v = j["show_start_screen"];
    if (!v.is_boolean()) return fail("show_start_screen", "expected true or false");
    p.show_start_screen = v.get<bool>();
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
