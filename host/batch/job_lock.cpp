#include "batch/job_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "batch/stop_request.h"

namespace envbake {

namespace {

[[noreturn]] void fail(const std::string& path, const char* what, int err) {
  throw std::runtime_error(path + ": " + what + ": " + std::strerror(err));
}

// The pid the holder wrote, as text ("" when none could be read).
std::string holderOf(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  return n > 0 ? std::string(buf, size_t(n)) : std::string();
}

}  // namespace

JobFolderLock::JobFolderLock(const std::string& jobDir, const std::function<void(const std::string&)>& onWait) {
  const std::string path = (std::filesystem::path(jobDir) / ".envbake.lock").string();
  std::error_code ec;
  std::filesystem::create_directories(jobDir, ec);
  if (ec) throw std::runtime_error(jobDir + ": cannot create the job folder: " + ec.message());
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  // A folder this process may not write, it cannot bake into either: the job goes on unlocked, to be skipped when
  // up to date or to fail at its first write, with the reason.
  if (fd_ < 0 && (errno == EROFS || errno == EACCES || errno == EPERM)) return;
  if (fd_ < 0) fail(path, "cannot create the lock", errno);
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) {
    recordHolder();
    return;
  }
  if (errno != EWOULDBLOCK) failAndClose(path, "cannot lock", errno);
  waited_ = true;
  const std::string holder = holderOf(fd_);
  if (onWait)
    onWait("waiting for the envbake " + (holder.empty() ? "" : "(pid " + holder + ") ") + "that is baking " + jobDir);
  // Polled, not blocked on: whichever thread a signal lands on, the wait looks at it every 50 ms.
  while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK && errno != EINTR) failAndClose(path, "cannot lock", errno);
    if (stopSignal()) {
      ::close(fd_);
      throwIfStopRequested();
    }
    ::usleep(50000);
  }
  recordHolder();
}

void JobFolderLock::failAndClose(const std::string& path, const char* what, int err) {
  ::close(fd_);
  fail(path, what, err);
}

// The pid, for the message of whoever waits next; a lock without it still locks.
void JobFolderLock::recordHolder() {
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, pid.data(), pid.size(), 0);
}

JobFolderLock::~JobFolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace envbake
