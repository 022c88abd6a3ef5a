#include "io/image_encoder.h"

#include <string_view>

#include "io/atomic_file.h"

namespace envbake {

void writeImageFile(const std::string& path, const std::vector<unsigned char>& bytes) {
  writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace envbake
