// Atomic file writes and bounded whole-file reads: the one place Kinevo
// writes a file it must not tear (projects, models, datasets, glTF,
// preferences, autosaves) and reads one back.
#include "core/base/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>

namespace kinevo::core {
namespace {

std::string ErrnoText(int error) {
  return std::error_code(error, std::generic_category()).message();
}

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string TempPathFor(const std::string& path) {
  return path + ".tmp." + std::to_string(::getpid());
}

Status CloseAndRemove(int fd, const std::string& file, Status status) {
  if (fd >= 0) ::close(fd);
  ::unlink(file.c_str());
  return status;
}

// Creates `file` afresh (removing a stray one first), writes `bytes`, fsyncs
// and closes it. `mode`, when >= 0, replaces the permissions (so a saved
// project keeps the mode of the file it replaces). `what` starts messages.
Status WriteNewFile(const std::string& file, std::string_view bytes, int mode,
                    const std::string& what) {
  // A stray temp file can only be ours by pid reuse after a crash; O_EXCL
  // below then makes sure we write a file we created.
  ::unlink(file.c_str());
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int e = errno;
    return Status::Error(what + ": cannot create " + file + ": " + ErrnoText(e));
  }
  if (mode >= 0) (void)::fchmod(fd, static_cast<mode_t>(mode));
  size_t done = 0;
  while (done < bytes.size()) {
    const size_t chunk = std::min<size_t>(bytes.size() - done, size_t{1} << 24);
    const ssize_t n = ::write(fd, bytes.data() + done, chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      return CloseAndRemove(fd, file,
                            Status::Error(what + ": cannot write " + file + ": " + ErrnoText(e)));
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    return CloseAndRemove(
        fd, file, Status::Error(what + ": cannot flush " + file + " to disk: " + ErrnoText(e)));
  }
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(file.c_str());
    return Status::Error(what + ": cannot write " + file + ": " + ErrnoText(e));
  }
  return Status::Ok();
}

// Makes "<path>.bak" a copy of the current <path> without ever removing
// <path>: a hard link when the file system has them (instant), else a copy;
// either goes to "<path>.tmp.bak.<pid>" first and is renamed over the old
// backup.
Status KeepBackup(const std::string& path, const std::string& what) {
  const std::string backup = BackupPathFor(path);
  const std::string temp = path + ".tmp.bak." + std::to_string(::getpid());
  ::unlink(temp.c_str());
  if (::link(path.c_str(), temp.c_str()) != 0) {
    const int e = errno;
    if (e != EPERM && e != EXDEV && e != ENOTSUP && e != EOPNOTSUPP && e != EMLINK && e != ENOSYS) {
      return Status::Error(what + ": cannot keep the previous version as " + backup + ": " +
                           ErrnoText(e));
    }
    Expected<std::string> old = ReadFile(path, std::numeric_limits<size_t>::max());
    if (!old) return Status::Error(what + ": cannot keep the previous version: " + old.message());
    if (Status s = WriteNewFile(temp, *old, -1, what); !s) return s;
  }
  if (::rename(temp.c_str(), backup.c_str()) != 0) {
    const int e = errno;
    ::unlink(temp.c_str());
    return Status::Error(what + ": cannot keep the previous version as " + backup + ": " +
                         ErrnoText(e));
  }
  return Status::Ok();
}

Status SyncDirectory(const std::string& dir, const std::string& what) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    return Status::Error(what + ": cannot open directory " + dir + " to flush it: " + ErrnoText(e));
  }
  int e = 0;
  if (::fsync(fd) != 0) e = errno;
  ::close(fd);
  // Some file systems cannot fsync a directory (EINVAL); the rename is then
  // as durable as they make it.
  if (e != 0 && e != EINVAL && e != ENOTSUP && e != EOPNOTSUPP) {
    return Status::Error(what + ": cannot flush directory " + dir + " to disk: " + ErrnoText(e));
  }
  return Status::Ok();
}

bool AllDigits(std::string_view s) {
  return !s.empty() && s.size() <= 9 &&
         std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Removes "<name>.tmp.<pid>" and "<name>.tmp.bak.<pid>" files left beside
// `path` by processes that no longer exist (a save killed midway). Temp files
// of live processes (a concurrent save) are left alone. Best effort.
void RemoveStaleTempFiles(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const std::string base = p.filename().string();
  const std::string prefixes[] = {base + ".tmp.", base + ".tmp.bak."};
  std::error_code ec;
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    for (const std::string& prefix : prefixes) {
      if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string_view pid_text = std::string_view(name).substr(prefix.size());
      if (!AllDigits(pid_text)) continue;
      const int pid = std::stoi(std::string(pid_text));
      if (pid == ::getpid() || pid <= 0) continue;
      if (::kill(pid, 0) != 0 && errno == ESRCH) {
        std::error_code ignored;
        fs::remove(it->path(), ignored);
      }
    }
  }
}

}  // namespace

std::string BackupPathFor(const std::string& path) {
  return path + ".bak";
}
Status WriteFileAtomic(const std::string& path, std::string_view bytes, bool keep_backup) {
  const std::string what = "cannot save " + path;
  if (path.empty() || path.back() == '/')
    return Status::Error("cannot save \"" + path + "\": not a file name");
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) return Status::Error(what + ": it is a directory");

  const std::string temp = TempPathFor(path);
  if (Status s =
          WriteNewFile(temp, bytes, exists ? static_cast<int>(st.st_mode & 07777) : -1, what);
      !s) {
    return s;
  }
  if (keep_backup && exists && S_ISREG(st.st_mode)) {
    if (Status s = KeepBackup(path, what); !s) {
      ::unlink(temp.c_str());
      return s;
    }
  }
  // The one step that switches versions: rename replaces <path> atomically,
  // so <path> holds the old bytes or the new ones at every moment.
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(temp.c_str());
    return Status::Error(what + ": cannot rename " + temp + " onto it: " + ErrnoText(e));
  }
  Status synced = SyncDirectory(DirectoryOf(path), what);
  RemoveStaleTempFiles(path);
  return synced;
}

Expected<std::string> ReadFile(const std::string& path, size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    return Status::Error("cannot open " + path + ": " + ErrnoText(e));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return Status::Error("cannot read " + path + ": " + ErrnoText(e));
  }
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    return Status::Error("cannot read " + path + ": it is a directory");
  }
  const auto too_large = [&](uint64_t size) {
    return Status::Error("cannot read " + path + ": the file is " + std::to_string(size) +
                         " bytes, over the limit of " + std::to_string(max_bytes) + " bytes");
  };
  if (S_ISREG(st.st_mode) && static_cast<uint64_t>(st.st_size) > max_bytes) {
    ::close(fd);
    return too_large(static_cast<uint64_t>(st.st_size));
  }
  std::string data;
  if (S_ISREG(st.st_mode)) data.reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      return Status::Error("cannot read " + path + ": " + ErrnoText(e));
    }
    // The file may grow while it is read (or be a pipe): the limit holds for
    // what is actually read, too.
    if (data.size() + static_cast<size_t>(n) > max_bytes) {
      ::close(fd);
      return too_large(data.size() + static_cast<size_t>(n));
    }
    data.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  return data;
}

}  // namespace kinevo::core
