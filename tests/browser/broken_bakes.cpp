#include "browser/broken_bakes.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/exr_writer.h"
#include "io/image_reader.h"

namespace envbake::test {

namespace fs = std::filesystem;

namespace {

void copyBake(const fs::path& good, const fs::path& to) {
  fs::remove_all(to);
  fs::copy(good, to, fs::copy_options::recursive);
  fs::remove(to / ".envbake.lock");
}

int levelCount(const fs::path& dir, const char* ext) {
  int k = 0;
  while (fs::exists(dir / "specular" / ("m" + std::to_string(k) + "_px" + ext))) ++k;
  return k;
}

fs::path face(const fs::path& dir, int level, const char* suffix, const char* ext = ".exr") {
  return dir / "specular" / ("m" + std::to_string(level) + "_" + suffix + ext);
}

void writeFloatExr(const fs::path& p, int w, int h, const std::vector<float>& rgb) {
  writeExrRgb(p.string(), w, h, rgb.data(), ExrSettings{ExrPixel::Float, ExrCompression::Zip});
}

std::vector<float> rgbOf(const ImagePixels& px) {
  std::vector<float> rgb(size_t(px.width) * px.height * 3);
  for (size_t t = 0; t < size_t(px.width) * px.height; ++t)
    for (int c = 0; c < 3; ++c) rgb[t * 3 + c] = px.f[t * px.channels + c];
  return rgb;
}

}  // namespace

void swapFacesX(const fs::path& good, const fs::path& to, const char* ext) {
  copyBake(good, to);
  for (int k = 0; k < levelCount(to, ext); ++k) {
    const fs::path px = face(to, k, "px", ext), nx = face(to, k, "nx", ext), tmp = to / "swap.tmp";
    fs::rename(px, tmp);
    fs::rename(nx, px);
    fs::rename(tmp, nx);
  }
}

void flipFaceY(const fs::path& good, const fs::path& to) {
  copyBake(good, to);
  for (int k = 0; k < levelCount(to, ".exr"); ++k) {
    const ImagePixels px = readImagePixels(face(to, k, "py").string());
    const std::vector<float> rgb = rgbOf(px);
    std::vector<float> flipped(rgb.size());
    const size_t row = size_t(px.width) * 3;
    for (int y = 0; y < px.height; ++y)
      std::copy_n(&rgb[(px.height - 1 - y) * row], row, &flipped[y * row]);
    writeFloatExr(face(to, k, "py"), px.width, px.height, flipped);
  }
}

void levelOffByOne(const fs::path& good, const fs::path& to) {
  copyBake(good, to);
  for (const char* f : {"px", "nx", "py", "ny", "pz", "nz"}) {
    const ImagePixels px = readImagePixels(face(to, 2, f).string());
    const std::vector<float> rgb = rgbOf(px);
    const int n = 2 * px.width;
    std::vector<float> doubled(size_t(n) * n * 3);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) doubled[(size_t(j) * n + i) * 3 + c] = rgb[(size_t(j / 2) * px.width + i / 2) * 3 + c];
    writeFloatExr(face(to, 1, f), n, n, doubled);
  }
}

void wrongDecodeGamma(const fs::path& good, const fs::path& to) {
  copyBake(good, to);
  nlohmann::json m;
  std::ifstream(to / "manifest.json") >> m;
  for (auto& f : m["files"])
    if (f.value("format", "") == "png" && f.value("product", "") == "specular") f["gamma"] = 1.0;
  std::ofstream(to / "manifest.json") << m.dump(1);
}

}  // namespace envbake::test
