#include "io/exr_header_check.h"

#include <cstdint>
#include <fstream>
#include <stdexcept>

namespace envbake {

namespace {

constexpr uint32_t kMultipartFlag = 0x1000;  // version field bit 12
constexpr int kMaxAttributes = 100000;       // per file: far above any real file's, far below a loop's cost

class HeaderWalk {
 public:
  explicit HeaderWalk(const std::string& path) : path_(path), in_(path, std::ios::binary | std::ios::ate) {
    if (!in_) fail("cannot open it");
    size_ = uint64_t(in_.tellg());
    in_.seekg(0);
  }

  void run() {
    skip(4);  // the magic number, checked by the caller
    const uint32_t version = word();
    const bool multipart = version & kMultipartFlag;
    for (int part = 0, attributes = 0;; ++part) {
      std::string name = text();
      if (name.empty()) {
        if (!multipart || part == 0) return;  // one header, or the empty header that ends a multi-part list
        continue;
      }
      while (!name.empty()) {
        if (++attributes > kMaxAttributes) fail("more than " + std::to_string(kMaxAttributes) + " attributes");
        text();  // the type name
        const int32_t size = int32_t(word());
        if (size < 0 || uint64_t(size) > size_ - uint64_t(in_.tellg()))
          fail("its header's attribute '" + name + "' declares " + std::to_string(size) + " bytes, and " +
               std::to_string(size_ - uint64_t(in_.tellg())) + " are left in the file");
        skip(uint64_t(size));
        name = text();
      }
      if (!multipart) return;
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(path_ + ": cannot read: " + what); }

  void skip(uint64_t n) {
    in_.seekg(std::streamoff(n), std::ios::cur);
    if (!in_ || uint64_t(in_.tellg()) > size_) fail("its headers run past the end of the file");
  }

  uint32_t word() {
    unsigned char b[4];
    if (!in_.read(reinterpret_cast<char*>(b), 4)) fail("its headers run past the end of the file");
    return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
  }

  // A null-terminated name of at most 255 characters.
  std::string text() {
    std::string s;
    for (char c; in_.get(c);) {
      if (c == '\0') return s;
      if (s.size() == 255) fail("a header name runs past 255 characters");
      s += c;
    }
    fail("its headers run past the end of the file");
  }

  std::string path_;
  std::ifstream in_;
  uint64_t size_ = 0;
};

}  // namespace

void checkExrHeaders(const std::string& path) { HeaderWalk(path).run(); }

}  // namespace envbake
