#pragma once

// Autosave and crash recovery.
//
// Every EditorPreferences::autosave_seconds (60 s by default; 0 is off) of
// unsaved work, the project is written to its recovery file
// (core::RecoveryPathFor: "walk.kinevo" -> "walk.recovery.kinevo"; an
// untitled project goes to "<preferences folder>/untitled.recovery.kinevo").
// Only a dirty project is written, and only once per change: an idle editor
// writes nothing. The project is copied on the UI thread and written on a
// worker thread (serialisation, WriteFileAtomic: JSON, write, fsync,
// rename). The copy shares every curve's keys copy-on-write (core::Curve), so
// it costs a reference count per channel: 0.28 ms CPU for an hour of 120 Hz
// capture on 50 DOFs (3.0 s before; bench/capture_bench BM_CopyHourCapture),
// and an edit made while the worker writes lands in the project only, never
// in the file being written.
//
// The recovery file disappears when the project is clean again (saved) and
// when the user quits or discards without saving. So a recovery file found at the next start, newer
// than its project, is unsaved work from a session that crashed or was killed; the editor offers to
// recover it.

#include <atomic>
#include <cstdint>
#include <ctime>
#include <optional>
#include <string>

#include "core/base/background_job.h"
#include "core/base/status.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

// The policy, as a pure function of a clock reading (seconds on any
// monotonic clock): autosave is due when it is on (interval > 0), the project
// is dirty, this revision was not autosaved yet, and `interval` seconds have
// passed since `since` (the last autosave, or the last moment the project
// was clean).
bool AutosaveDue(float interval_seconds, bool dirty, uint64_t revision,
                 std::optional<uint64_t> autosaved_revision, double now, double since);

// Where the recovery file of the project saved at `project_path` lives: next
// to it, or "<untitled_folder>/untitled.recovery.kinevo" for a project never
// saved; "" when there is neither (autosave is then off).
std::string RecoveryFileFor(const std::string& project_path, const std::string& untitled_folder);
// The path to hand core::SaveRecovery so it writes RecoveryFileFor(...).
std::string RecoveryBaseFor(const std::string& project_path, const std::string& untitled_folder);

struct RecoveryOffer {
  std::string recovery_path;
  std::time_t written = 0;  // when the recovery file was last written (wall clock)
};
// The recovery file to offer at startup for the project at `project_path`
// ("" for an untitled start): one exists and is a regular file, and it is
// newer than the project file (or the project file is gone). Never throws.
std::optional<RecoveryOffer> FindRecovery(const std::string& project_path,
                                          const std::string& untitled_folder);
// "2026-12-12 14:03:05" in local time.
std::string FormatLocalTime(std::time_t t);

class Autosave {
 public:
  Autosave() = default;
  ~Autosave();  // waits for a write in flight
  Autosave(const Autosave&) = delete;
  Autosave& operator=(const Autosave&) = delete;

  // Where untitled projects are autosaved ("" disables that).
  void SetUntitledFolder(std::string folder) { untitled_folder_ = std::move(folder); }
  const std::string& untitled_folder() const { return untitled_folder_; }
  // Replaces the preference's interval for this run (tests, --autosave-seconds);
  // negative: use the preference.
  void SetIntervalOverride(float seconds) { interval_override_ = seconds; }
  float Interval(const EditorState& s) const;

  // Call once per frame with a monotonic clock in seconds. Collects a
  // finished write (logging a failure), removes the recovery file once the
  // project is clean, and starts a write when AutosaveDue says so.
  void Tick(EditorState& s, double now);
  // Blocks until no write is in flight (then Tick has nothing to collect).
  void Wait();
  // The user chose not to keep the unsaved changes (Don't save, Discard,
  // a clean quit): waits, then deletes the recovery file of this document.
  void Discard(EditorState& s);
  // After recovering from `recovery_path`: that file belongs to the (dirty)
  // document now, and is removed like one this object wrote.
  void Adopt(const std::string& recovery_path) { written_ = recovery_path; }
  // The recovery file last written for the current document, "" if none.
  const std::string& written() const { return written_; }
  bool Busy() const { return pending_; }

 private:
  void Collect(EditorState& s);

  std::string untitled_folder_;
  float interval_override_ = -1.0f;
  std::optional<uint64_t> autosaved_revision_;
  double since_ = 0.0;
  bool started_ = false;
  std::string written_;
  // One write at a time: job_ runs SaveRecovery on a copy of the project;
  // result_ and in_flight_ are read only once job_ has finished.
  core::BackgroundJob job_;
  bool pending_ = false;  // a write was started and not yet collected
  core::Status result_;
  std::string in_flight_;
};

}  // namespace kinevo::ui
