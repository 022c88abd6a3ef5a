#include "core/sha256.h"

#include <openssl/evp.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "io/file_reading.h"

namespace envbake {

namespace {
struct Hasher {
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx{EVP_MD_CTX_new(), &EVP_MD_CTX_free};
  Hasher() { EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr); }
  void update(const void* p, size_t n) { EVP_DigestUpdate(ctx.get(), p, n); }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    EVP_DigestFinal_ex(ctx.get(), md, &len);
    static const char* digits = "0123456789abcdef";
    std::string s;
    for (unsigned i = 0; i < len; ++i) {
      s += digits[md[i] >> 4];
      s += digits[md[i] & 15];
    }
    return s;
  }
};
}  // namespace

std::string sha256Bytes(const void* data, size_t size) {
  Hasher h;
  h.update(data, size);
  return h.hex();
}

std::string sha256File(const std::string& path) {
  if (const std::string why = unreadableReason(path); !why.empty())
    throw std::runtime_error(path + ": cannot read to hash: " + why);
  std::ifstream f(path, std::ios::binary);
  Hasher h;
  std::vector<char> buf(1 << 20);
  while (f) {
    f.read(buf.data(), std::streamsize(buf.size()));
    h.update(buf.data(), size_t(f.gcount()));
  }
  if (f.bad()) throw std::runtime_error(path + ": cannot read to hash: " + std::strerror(errno));
  return h.hex();
}

}  // namespace envbake
