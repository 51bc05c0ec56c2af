// kinevo-import FILE: reads FILE with Kinevo's importers in this process and
// writes what it read to standard output as a project document
// (core/io/import_worker.h), or the reason it could not to standard error
// with exit code 1. The editor and kinevo-cli run it for Assimp's formats, so
// that a file on which Assimp aborts (an assertion inside Debian's Assimp on
// some malformed FBX) ends this process and not theirs. Not meant to be run
// by hand, though it does no harm.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#include "core/io/import_worker.h"
#include "core/io/motion_file.h"

int main(int argc, char** argv) {
#if defined(__SANITIZE_ADDRESS__)
  // Assimp leaks on some malformed files; this process ends right after, and
  // a leak report would turn a clean refusal into a failure.
  __lsan_disable();
#endif
  if (argc != 2) {
    std::fprintf(stderr, "usage: kinevo-import FILE (writes a project document to stdout)\n");
    return 2;
  }
  const std::string file = argv[1];
  try {
    kinevo::core::Expected<kinevo::core::ImportResult> imported =
        kinevo::core::ImportMotionFileInProcess(file);
    if (!imported) {
      std::fprintf(stderr, "%s\n", imported.message().c_str());
      return 1;
    }
    const std::string json = kinevo::core::ImportResultToWorkerJson(
        imported.value(), std::filesystem::path(file).stem().string());
    if (std::fwrite(json.data(), 1, json.size(), stdout) != json.size() ||
        std::fflush(stdout) != 0) {
      std::fprintf(stderr, "%s: kinevo-import could not write its output\n", file.c_str());
      return 1;
    }
  } catch (const std::exception& e) {  // std::bad_alloc on a file too big for memory
    std::fprintf(stderr, "%s: the importer failed: %s\n", file.c_str(), e.what());
    return 1;
  }
  return 0;
}
