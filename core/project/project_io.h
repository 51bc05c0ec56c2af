// Reading and writing .kinevo project files: versioned JSON.
//
// Saving is atomic (core/base/atomic_file.h): a crash at any point leaves
// either the old file or the new one at <path>, never a torn file, and the
// previous version is kept as "<path>.bak".
//
// Loading never touches the caller's project: it returns a new Project or an
// error whose message names the file and the JSON path ("demo.kinevo
// /clips/2/channels/0/keys/5/time: expected a number, got a string").
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "core/base/atomic_file.h"  // WriteFileAtomic, ReadFile, BackupPathFor
#include "core/base/status.h"
#include "core/project/project.h"

namespace kinevo::core {

// The format version this build writes; it reads every version up to it.
// Version 2 added dense channels (a binary block of per-frame samples,
// docs/FILE_FORMAT.md); a project that has none is still written as version 1.
inline constexpr int kProjectFormatVersion = 2;
// Project files larger than this are refused before they are read: a real
// project is far smaller, so a larger file is damaged or not a project.
inline constexpr size_t kMaxProjectFileBytes = size_t{1} << 30;

// The whole project as JSON text (pretty-printed, stable key order, one
// curve key per line, floats in their shortest exact text; layout in
// docs/FILE_FORMAT.md). Deterministic: equal projects give equal bytes. A
// non-finite number is written as null (SaveProject refuses those first).
// The name project files give a prop kind ("box", "barrier"); the editor
// shows the same words.
std::string_view PropKindName(PropKind kind);

std::string ProjectToJson(const Project& project);
// Parses JSON text, checks every field (type, enum, index, structure) and
// runs Project::Validate. `source_name` prefixes error messages (a file name).
Expected<Project> ProjectFromJson(std::string_view json, std::string_view source_name);

// Writes the project atomically and keeps the previous file as
// BackupPathFor(path) (core/base/atomic_file.h). Refuses (writing nothing) a project that could not
// be loaded back: one that fails Project::Validate, or holds a non-finite number or text that is
// not UTF-8; the message names the JSON path of the value. Also removes temp files beside `path`
// left by saves that were killed.
Status SaveProject(const Project& project, const std::string& path);
// Reads and validates a project file (at most kMaxProjectFileBytes). Every
// error message names `path` and, for bad content, the JSON path or the line.
Expected<Project> LoadProject(const std::string& path);

// The autosave of the project saved at `path`: "demo.kinevo" ->
// "demo.recovery.kinevo" (other names get ".recovery.kinevo" appended).
std::string RecoveryPathFor(const std::string& path);
// Autosave: writes the project to RecoveryPathFor(path) atomically, without a
// backup, leaving `path` and its backup alone. Load it with LoadProject.
Status SaveRecovery(const Project& project, const std::string& path);

}  // namespace kinevo::core
