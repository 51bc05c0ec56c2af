#pragma once

// One scratch folder per test process. CTest runs every test case in its own
// process and several at once, so a fixed /tmp path would be shared between
// them; the folder is named after the process and removed when it exits.

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace kinevo::testing {

struct ProcessTempDir {
  std::filesystem::path path;
  ~ProcessTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

// The process's folder /tmp/PREFIX_PID, created on first use. The first
// call's prefix names it; later calls return the same folder.
inline const std::filesystem::path& TestTempDir(const std::string& prefix) {
  static ProcessTempDir dir{std::filesystem::temp_directory_path() /
                            (prefix + "_" + std::to_string(::getpid()))};
  std::filesystem::create_directories(dir.path);
  return dir.path;
}

}  // namespace kinevo::testing
