// Importing in a child process: kinevo-import (app/import) reads a file with
// the in-process importers and writes what it read to its standard output as
// a project document; the caller reads that back with the project reader,
// which checks every field. A file that crashes a third-party importer
// (Assimp aborts inside an assertion on some malformed FBX) or makes it run
// away then ends only the child, and the caller gets an error naming the
// file. ImportMotionFile (motion_file.h) sends Assimp's formats here once the
// application has named its worker (SetImportWorker).
//
// The document: the result's characters as the scene's characters (a placed
// one with its node placed), its clips as the project's clips, and an
// "import" extension {"placed": [bool per character], "warnings": [text]}.
// Reading it back gives the result the child had, value for value (floats
// are written in their shortest exact text, per-frame keys as float32
// blocks); text that is not UTF-8 comes back with U+FFFD in place of the bad
// bytes, as a saved project would have it.
#pragma once

#include <string>
#include <string_view>

#include "core/base/status.h"
#include "core/io/retarget/imported_motion.h"

namespace kinevo::core {

std::string ImportResultToWorkerJson(const ImportResult& result, std::string_view name);
// `file` is the imported file, named in every message.
Expected<ImportResult> ImportResultFromWorkerJson(std::string_view json, const std::string& file);

struct ImportWorkerOptions {
  // A worker still reading after this long is stopped (an hour of capture
  // reads in seconds; a hang in the importer should not keep the user).
  double timeout_seconds = 300.0;
};

// Runs `worker file` and reads its output. Errors name the file: the
// worker's own message when it refused the file, "the importer crashed
// (SIGABRT)" when it died, "did not finish within N s" at the deadline.
Expected<ImportResult> ImportInWorker(const std::string& worker, const std::string& file,
                                      const ImportWorkerOptions& options = {});

}  // namespace kinevo::core
