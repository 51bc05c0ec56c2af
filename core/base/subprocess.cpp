#include "core/base/subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>

extern char** environ;

namespace kinevo::core {
namespace {

// Closes what it holds when it goes out of scope.
struct Fd {
  int fd = -1;
  ~Fd() { Close(); }
  void Close() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

std::string Errno(const char* what) {
  return std::string(what) + ": " + std::strerror(errno);
}

}  // namespace

std::string SignalName(int signal) {
  switch (signal) {
    case SIGABRT:
      return "SIGABRT";
    case SIGSEGV:
      return "SIGSEGV";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGILL:
      return "SIGILL";
    case SIGKILL:
      return "SIGKILL";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "signal " + std::to_string(signal);
  }
}

Expected<ProcessResult> RunProcess(const std::vector<std::string>& argv,
                                   const RunProcessOptions& options) {
  if (argv.empty()) return Status::Error("RunProcess: no program given");
  const std::string& program = argv[0];
  Fd out_r, out_w, err_r, err_w;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return Status::Error(program + ": " + Errno("pipe"));
  out_r.fd = fds[0];
  out_w.fd = fds[1];
  if (::pipe2(fds, O_CLOEXEC) != 0) return Status::Error(program + ": " + Errno("pipe"));
  err_r.fd = fds[0];
  err_w.fd = fds[1];

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_w.fd, 1);
  posix_spawn_file_actions_adddup2(&actions, err_w.fd, 2);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int spawned = ::posix_spawn(&pid, program.c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    return Status::Error(program + ": cannot start it: " + std::strerror(spawned));
  }
  out_w.Close();
  err_w.Close();

  ProcessResult result;
  const auto start = std::chrono::steady_clock::now();
  bool overflow = false;
  std::array<char, 65536> buffer;
  while (out_r.fd >= 0 || err_r.fd >= 0) {
    int wait_ms = -1;
    if (options.timeout_seconds > 0.0) {
      const double left =
          options.timeout_seconds -
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (left <= 0.0) {
        result.timed_out = true;
        break;
      }
      wait_ms = static_cast<int>(left * 1000.0) + 1;
    }
    std::array<pollfd, 2> polled{{{out_r.fd, POLLIN, 0}, {err_r.fd, POLLIN, 0}}};
    const int ready = ::poll(polled.data(), polled.size(), wait_ms);
    if (ready < 0) {
      if (errno == EINTR) continue;
      break;  // cannot happen with valid descriptors; the child is reaped below
    }
    for (size_t i = 0; i < polled.size(); ++i) {
      if (polled[i].fd < 0 || polled[i].revents == 0) continue;
      Fd& fd = i == 0 ? out_r : err_r;
      std::string& sink = i == 0 ? result.out : result.err;
      const ssize_t n = ::read(fd.fd, buffer.data(), buffer.size());
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (n <= 0) {
        fd.Close();
        continue;
      }
      if (sink.size() + static_cast<size_t>(n) > options.max_output_bytes) {
        overflow = true;
        break;
      }
      sink.append(buffer.data(), static_cast<size_t>(n));
    }
    if (overflow) break;
  }
  if (result.timed_out || overflow) ::kill(pid, SIGKILL);
  out_r.Close();
  err_r.Close();
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return Status::Error(program + ": " + Errno("waitpid"));
  }
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  if (overflow) {
    return Status::Error(program + ": wrote more than " + std::to_string(options.max_output_bytes) +
                         " bytes; stopped it");
  }
  return result;
}

std::string ExecutableBeside(std::string_view name) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const std::filesystem::path candidate = self.parent_path() / std::string(name);
  if (::access(candidate.c_str(), X_OK) != 0) return "";
  struct stat st {};
  if (::stat(candidate.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return "";
  return candidate.string();
}

}  // namespace kinevo::core
