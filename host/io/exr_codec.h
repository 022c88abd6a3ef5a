// OpenEXR through the OpenEXR library: images encoded into memory (host/io/atomic_file.h then writes them) and
// read from files, scanline or tiled, any compression.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "batch/settings_enums.h"

namespace envbake {

// How a channel is stored in the file.
enum class ExrSample { Half, Float, Uint };

// OpenEXR's envmap attribute (the latlong or cube layout of an environment); None when the file has none.
enum class ExrEnvmap { None, Latlong, Cube };

// An image to encode: width x height texels, channels interleaved in `names` order (the file lists them
// alphabetically, as OpenEXR does). Half and Float are given as floats, Uint as uint32_t.
struct ExrImageView {
  int width = 0, height = 0;
  std::vector<std::string> names;
  ExrSample sample = ExrSample::Float;
  const void* data = nullptr;
  ExrCompression compression = ExrCompression::Zip;
  ExrEnvmap envmap = ExrEnvmap::None;  // written as the envmap attribute unless None
};

// A file's data window, every channel interleaved: R, G, B, A first when present (Y when there is no R, G or B),
// then the others in the file's order. Half and Float channels are read as floats (f), Uint ones as uint32_t (u).
struct ExrImage {
  int width = 0, height = 0;
  std::vector<std::string> names;
  bool uint = false;  // the first channel is stored as Uint: u holds the samples
  std::vector<float> f;
  std::vector<uint32_t> u;
  ExrEnvmap envmap = ExrEnvmap::None;
};

// True when data starts with OpenEXR's magic number.
bool isExr(const unsigned char* data, size_t size);
// The file's bytes: ZIP and ZIPS half and float images through host/io/exr_zip_encoder.h, the rest through OpenEXR.
// Throws std::runtime_error naming path (used only in errors) and OpenEXR's reason.
std::vector<unsigned char> encodeExr(const std::string& path, const ExrImageView& image);
// The same through OpenEXR alone, whatever the compression (the tests and bench/ compare the two).
std::vector<unsigned char> encodeExrThroughOpenExr(const std::string& path, const ExrImageView& image);
// Every channel of the file at path. Throws std::runtime_error naming path and OpenEXR's reason.
ExrImage readExr(const std::string& path);
// The first three channels of readExr's order as RGB floats (one channel, or two, is read as grey into all three);
// channels is set to the file's channel count. checkSize sees the declared width and height before anything is
// allocated and may throw.
ExrImage readExrRgb(const std::string& path, int& channels, const std::function<void(int, int)>& checkSize);

}  // namespace envbake
