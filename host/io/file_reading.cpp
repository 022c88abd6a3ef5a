#include "io/file_reading.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace envbake {

namespace {

// An open descriptor for reading, or -1 with `reason` set.
int openForReading(const std::string& path, std::string& reason) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    reason = std::strerror(errno);
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    reason = "is a directory";
    return -1;
  }
  return fd;
}

}  // namespace

std::string unreadableReason(const std::string& path) {
  std::string reason;
  const int fd = openForReading(path, reason);
  if (fd >= 0) ::close(fd);
  return reason;
}

std::array<unsigned char, 8> fileHead(const std::string& path) {
  std::array<unsigned char, 8> head{};
  std::ifstream(path, std::ios::binary).read(reinterpret_cast<char*>(head.data()), head.size());
  return head;
}

std::string readFileBytes(const std::string& path) {
  std::string reason;
  const int fd = openForReading(path, reason);
  if (fd < 0) throw std::runtime_error(path + ": cannot read: " + reason);
  std::string bytes;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw std::runtime_error(path + ": cannot read: " + std::strerror(err));
    }
    if (n == 0) break;
    bytes.append(buf, size_t(n));
  }
  ::close(fd);
  return bytes;
}

}  // namespace envbake
