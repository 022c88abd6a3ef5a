#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace envbake {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& path, const char* what, int err) {
  throw std::runtime_error(path + ": " + what + ": " + std::strerror(err));
}

// Writes every byte to fd, retrying short writes and interrupted calls; returns 0 or the errno of the failure.
int writeAll(int fd, std::string_view bytes) {
  const char* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return EIO;
    p += n;
    left -= size_t(n);
  }
  return 0;
}

}  // namespace

void createFolder(const std::filesystem::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the folder: " + ec.message());
}

std::string ioErrorLine(const std::filesystem::filesystem_error& e) {
  // what() is "filesystem error: <operation>: <reason> [<path1>] [<path2>]"
  std::string what = e.what();
  const std::string prefix = "filesystem error: ";
  if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
  if (const size_t bracket = what.find(" ["); bracket != std::string::npos) what = what.substr(0, bracket);
  return e.path1().empty() ? what : e.path1().string() + ": " + what;
}

std::string temporaryPathFor(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / ("." + p.stem().string() + ".tmp" + std::to_string(::getpid()) + p.extension().string()))
      .string();
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  const std::string tmp = temporaryPathFor(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, "cannot create", errno);
  int err = writeAll(fd, bytes);
  const char* what = "cannot write";
  if (::close(fd) != 0 && err == 0) err = errno, what = "cannot close";
  if (err == 0 && std::rename(tmp.c_str(), path.c_str()) != 0) err = errno, what = "cannot rename into place";
  if (err != 0) {
    ::unlink(tmp.c_str());
    fail(path, what, err);
  }
}

}  // namespace envbake
