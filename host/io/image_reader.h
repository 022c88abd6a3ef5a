// Reads a whole image file that envbake writes (OpenEXR, PNG, Radiance .hdr), every channel, as floats, bytes or
// 32-bit integers: for reading back products (envbake verify, cmgen's levels), not for inputs (host/io/map_loader.h
// reads and sanitises those). PNG alpha is read as stored (unassociated), so RGBM / RGBD bytes come back as written.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace envbake {

// The sample type to read into: floats (8- and 16-bit PNG scaled to [0, 1]), bytes (PNG), or uint32 (EXR UINT).
enum class SampleRead { Float, U8, U32 };

struct ImagePixels {
  int width = 0, height = 0, channels = 0;
  std::vector<float> f;        // SampleRead::Float
  std::vector<uint8_t> bytes;  // SampleRead::U8
  std::vector<uint32_t> u32;   // SampleRead::U32
};

// Throws std::runtime_error naming the file when it cannot be opened or decoded, or holds other samples than asked.
ImagePixels readImagePixels(const std::string& path, SampleRead type = SampleRead::Float);

}  // namespace envbake
