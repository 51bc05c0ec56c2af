// Atomic file writes and bounded whole-file reads: the only way Kinevo writes
// a file that must never be left half written (projects, autosaves, models,
// datasets, glTF, preferences, reports). Writers serialise to memory first and
// hand the bytes to WriteFileAtomic.
//
// WriteFileAtomic(path, bytes, keep_backup): the bytes go to
// "<path>.tmp.<pid>" in the same folder, which is flushed and fsync'ed; with
// keep_backup the existing file (if any) becomes "<path>.bak" (hard-linked, or
// copied where the file system has no hard links, so <path> itself is never
// absent); then the temp file is renamed onto <path> and the folder fsync'ed.
// A crash at any point leaves either the old file or the new one at <path>,
// never a torn file; a failed write leaves the old file as it was and no temp
// file behind. Errors name the path and the system's reason (errno text):
// "cannot save /a/b.kinevo: cannot create /a/b.kinevo.tmp.42: Permission
// denied".
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "core/base/status.h"

namespace kinevo::core {

// Writes bytes to path atomically (see above), keeping the previous file as
// BackupPathFor(path) when keep_backup is set. A replaced file keeps its
// permissions. Also removes temp files beside `path` left by writes that were
// killed. The temp file is named by process id, so one process must not write
// the same path from two threads at once.
Status WriteFileAtomic(const std::string& path, std::string_view bytes, bool keep_backup);
// "<path>.bak": the previous version, kept by WriteFileAtomic(..., true).
std::string BackupPathFor(const std::string& path);
// Reads a whole file; refuses files larger than max_bytes with a message
// naming the path and both sizes.
Expected<std::string> ReadFile(const std::string& path, size_t max_bytes = size_t{1} << 30);

}  // namespace kinevo::core
