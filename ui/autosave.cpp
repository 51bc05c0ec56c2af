#include "ui/autosave.h"

#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <system_error>
#include <utility>

#include "core/project/project_io.h"

namespace kinevo::ui {
namespace {

constexpr const char* kUntitledName = "untitled.kinevo";

// The file's modification time, or nullopt when it is absent or not a regular file.
std::optional<timespec> ModifiedTime(const std::string& path) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
  return st.st_mtim;
}

bool Newer(const timespec& a, const timespec& b) {
  return a.tv_sec != b.tv_sec ? a.tv_sec > b.tv_sec : a.tv_nsec > b.tv_nsec;
}

void RemoveFile(const std::string& path) {
  std::error_code ec;
  if (!path.empty()) std::filesystem::remove(path, ec);
}

}  // namespace

bool AutosaveDue(float interval_seconds, bool dirty, uint64_t revision,
                 std::optional<uint64_t> autosaved_revision, double now, double since) {
  if (!(interval_seconds > 0.0f) || !dirty) return false;
  if (autosaved_revision && *autosaved_revision == revision) return false;
  return now - since >= interval_seconds;
}

std::string RecoveryBaseFor(const std::string& project_path, const std::string& untitled_folder) {
  if (!project_path.empty()) return project_path;
  if (untitled_folder.empty()) return "";
  return untitled_folder + "/" + kUntitledName;
}

std::string RecoveryFileFor(const std::string& project_path, const std::string& untitled_folder) {
  const std::string base = RecoveryBaseFor(project_path, untitled_folder);
  return base.empty() ? "" : core::RecoveryPathFor(base);
}

std::optional<RecoveryOffer> FindRecovery(const std::string& project_path,
                                          const std::string& untitled_folder) {
  const std::string recovery = RecoveryFileFor(project_path, untitled_folder);
  std::optional<timespec> written = ModifiedTime(recovery);
  if (!written) return std::nullopt;
  if (!project_path.empty()) {
    std::optional<timespec> saved = ModifiedTime(project_path);
    // Saved after the last autosave: the project holds everything.
    if (saved && !Newer(*written, *saved)) return std::nullopt;
  }
  return RecoveryOffer{recovery, written->tv_sec};
}

std::string FormatLocalTime(std::time_t t) {
  std::tm tm{};
  localtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M:%S", &tm);
  return text;
}

Autosave::~Autosave() {
  Wait();
}

float Autosave::Interval(const EditorState& s) const {
  return interval_override_ >= 0.0f ? interval_override_ : s.preferences.autosave_seconds;
}

void Autosave::Wait() {
  job_.Wait();
}

void Autosave::Collect(EditorState& s) {
  if (!pending_ || !job_.Finished()) return;
  job_.Wait();
  pending_ = false;
  if (result_) {
    written_ = in_flight_;
    // The log only: the status bar keeps what the animator did last.
    s.log.push_back({"Autosaved to " + written_, false});
  } else {
    s.LogError("Autosave failed: " + result_.message());
  }
}

void Autosave::Tick(EditorState& s, double now) {
  Collect(s);
  if (!started_) {
    started_ = true;
    since_ = now;
  }
  if (!s.Dirty()) {
    since_ = now;
    autosaved_revision_.reset();
    if (!written_.empty() && !pending_) {
      RemoveFile(written_);
      written_.clear();
    }
    return;
  }
  if (pending_) return;
  if (!AutosaveDue(Interval(s), true, s.undo.revision(), autosaved_revision_, now, since_)) return;
  const std::string base = RecoveryBaseFor(s.path, untitled_folder_);
  if (base.empty()) return;
  if (!untitled_folder_.empty() && s.path.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(untitled_folder_, ec);
  }
  autosaved_revision_ = s.undo.revision();
  since_ = now;
  in_flight_ = core::RecoveryPathFor(base);
  pending_ = job_.Start([this, project = s.project, base](const std::atomic<bool>&) {
    result_ = core::SaveRecovery(project, base);
  });
}

void Autosave::Discard(EditorState& s) {
  Wait();
  Collect(s);
  RemoveFile(written_);
  written_.clear();
  autosaved_revision_.reset();
}

}  // namespace kinevo::ui
