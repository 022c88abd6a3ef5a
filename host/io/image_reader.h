// Reads a whole image that OpenImageIO reads, every channel, as floats, bytes or 32-bit integers: for reading back
// products (envbake verify, cmgen's levels), not for inputs (host/io/map_loader.h reads and sanitises those).
// Alpha is read as stored (unassociated), so RGBM / RGBD bytes come back as written.
#pragma once
#include <OpenImageIO/typedesc.h>

#include <cstdint>
#include <string>
#include <vector>

namespace envbake {

struct ImagePixels {
  int width = 0, height = 0, channels = 0;
  std::vector<float> f;        // type FLOAT
  std::vector<uint8_t> bytes;  // type UINT8
  std::vector<uint32_t> u32;   // type UINT32
};
// Throws std::runtime_error naming the file when it cannot be opened or decoded.
ImagePixels readImagePixels(const std::string& path, OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT);

}  // namespace envbake
