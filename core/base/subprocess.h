// A child process with its output captured and a deadline: how Kinevo runs
// code it cannot trust to stay up (Assimp on a malformed FBX aborts inside an
// assertion no caller can catch), so that only the child dies.
//
// POSIX only (posix_spawn, poll, waitpid), like core/base/atomic_file.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/status.h"

namespace kinevo::core {

struct RunProcessOptions {
  // Wall-clock seconds before the child is killed (SIGKILL); <= 0: no limit.
  double timeout_seconds = 0.0;
  // Bytes kept of each of stdout and stderr; a child that writes more is
  // killed and the run fails, so a runaway child cannot exhaust memory.
  size_t max_output_bytes = size_t{1} << 30;
};

struct ProcessResult {
  int exit_code = -1;      // when it exited; -1 when a signal ended it
  int signal = 0;          // the signal that ended it (SIGABRT, SIGSEGV, ...), 0 if none
  bool timed_out = false;  // killed at the deadline (signal is then SIGKILL)
  std::string out;         // its standard output
  std::string err;         // its standard error
};

// Runs argv[0] (a path, not searched in PATH) with argv[1..], stdin from
// /dev/null, and waits for it. Fails only when the child cannot be started or
// its output overflows max_output_bytes; a child that crashes or times out is
// a result, not a failure.
Expected<ProcessResult> RunProcess(const std::vector<std::string>& argv,
                                   const RunProcessOptions& options = {});

// "SIGABRT", "SIGSEGV", ... ("signal N" for others).
std::string SignalName(int signal);

// The path of `name` in the folder of the running executable (/proc/self/exe),
// or "" when there is no executable file of that name there.
std::string ExecutableBeside(std::string_view name);

}  // namespace kinevo::core
