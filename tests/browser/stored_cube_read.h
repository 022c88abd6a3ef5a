// The CPU's read of a job's stored specular files, as a GPU should read them: the six faces of each level loaded as
// stored (EXR linear values; PNG bytes / 255 with alpha), read with envbake's seamless bilinear filter
// (host/core/cube_sampling.h) at one level, then decoded by the manifest's formula. Filtering before decoding is
// what the GPU does with an 8-bit RGBM or RGBD texture, so both sides apply the same operations in the same order.
#pragma once
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/conventions.h"
#include "core/cube_map.h"

namespace envbake::test {

struct StoredLevel {
  CubeMap rgb;    // EXR: linear RGB; PNG: C.rgb
  CubeMap alpha;  // PNG only: C.a in the red channel
};

struct StoredChain {
  std::string format;    // "exr", "png", "ktx2" or "dds"
  std::string encoding;  // "linear", "rgbm", "rgbd"
  double range = 1, gamma = 1;
  std::vector<StoredLevel> levels;
};

// The job's specular faces of one format ("exr" or "png"), as its manifest lists them; or its KTX2 or DDS cube
// ("ktx2", "dds"), every level decoded to linear RGB.
StoredChain readStoredChain(const std::filesystem::path& jobDir, const std::string& format);

// The decoded value at direction d of level k.
std::array<double, 3> readStored(const StoredChain& c, int level, Vec3 d);

}  // namespace envbake::test
