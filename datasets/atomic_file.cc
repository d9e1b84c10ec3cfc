// WriteFileAtomically: temporary file (O_EXCL, same folder) + std::rename.
#include "liegraph/datasets/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace liegraph {
namespace {

// The temporary file being written, for RemovePendingTemporaryFile (a
// signal handler): the name is complete before `pending_set` says so.
char pending_name[4096];
volatile sig_atomic_t pending_set = 0;

void SetPending(const std::string& name) {
  pending_set = 0;
  if (name.size() >= sizeof(pending_name)) return;
  std::memcpy(pending_name, name.c_str(), name.size() + 1);
  pending_set = 1;
}

std::string ErrnoText(int error) {
  return std::error_code(error, std::generic_category()).message();
}

Status CannotWrite(const std::string& path, const std::string& reason) {
  return IoError(path + ": cannot write: " + reason);
}

// Creates a new, exclusively owned file next to `path`; returns its
// descriptor (or -1 with errno set) and its name in *temporary.
int CreateTemporaryNextTo(const std::string& path, std::string* temporary) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path target(path);
  const std::filesystem::path folder = target.parent_path();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name = "." + target.filename().string() + ".tmp." +
                             std::to_string(::getpid()) + "." +
                             std::to_string(counter++);
    *temporary = (folder / name).string();
    const int fd = ::open(temporary->c_str(),
                          O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

bool WriteAll(int fd, const std::string& contents) {
  const char* data = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += written;
    left -= static_cast<size_t>(written);
  }
  return true;
}

// Writes, closes and renames the temporary file (removed on failure).
Status FinishTemporary(int fd, const std::string& temporary,
                       const std::string& path, const std::string& contents) {
  if (!WriteAll(fd, contents)) {
    const int error = errno;
    ::close(fd);
    ::unlink(temporary.c_str());
    return CannotWrite(path, ErrnoText(error));
  }
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    return CannotWrite(path, ErrnoText(error));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    return CannotWrite(path, ErrnoText(error));
  }
  return Status::Ok();
}

}  // namespace

Status WriteFileAtomically(const std::string& path,
                           const std::string& contents) {
  if (path == kStandardStream) {
    std::fflush(stdout);
    if (!WriteAll(STDOUT_FILENO, contents))
      return CannotWrite("<stdout>", ErrnoText(errno));
    return Status::Ok();
  }
  if (path.empty()) return CannotWrite(path, "empty file name");
  if (!std::filesystem::path(path).has_filename())
    return CannotWrite(path, ErrnoText(EISDIR));
  std::string temporary;
  const int fd = CreateTemporaryNextTo(path, &temporary);
  if (fd < 0) return CannotWrite(path, ErrnoText(errno));
  SetPending(temporary);
  const Status status = FinishTemporary(fd, temporary, path, contents);
  pending_set = 0;
  return status;
}

void RemovePendingTemporaryFile() noexcept {
  if (pending_set) ::unlink(pending_name);
}

}  // namespace liegraph
