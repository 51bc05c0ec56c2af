// Reading and writing .kinevo project files: versioned JSON.
//
// Saving is atomic: the JSON is written to "<path>.tmp.<pid>", flushed and
// fsync'ed, the existing file (if any) is renamed to "<path>.bak", then the
// temp file is renamed onto <path> and the directory fsync'ed. A crash at any
// point leaves either the old file or the new one at <path>, never a torn file.
//
// Loading never touches the caller's project: it returns a new Project or an
// error whose message names the file and the JSON path ("demo.kinevo
// /clips/2/channels/0/keys/5/time: expected a number, got a string").
#pragma once

#include <string>

#include "core/base/status.h"
#include "core/project/project.h"

namespace kinevo::core {

// The format version this build writes; it reads every version up to it.
inline constexpr int kProjectFormatVersion = 1;

// The whole project as JSON text (pretty-printed, stable key order).
std::string ProjectToJson(const Project& project);
// Parses JSON text. `source_name` prefixes error messages (a file name).
Expected<Project> ProjectFromJson(std::string_view json, std::string_view source_name);

Status SaveProject(const Project& project, const std::string& path);
Expected<Project> LoadProject(const std::string& path);

// Writes bytes to path atomically (temp file, fsync, rename), keeping the
// previous file as "<path>.bak" when keep_backup is set.
Status WriteFileAtomic(const std::string& path, std::string_view bytes, bool keep_backup);
// Reads a whole file; refuses files larger than max_bytes with a message.
Expected<std::string> ReadFile(const std::string& path, size_t max_bytes = size_t{1} << 30);

}  // namespace kinevo::core
