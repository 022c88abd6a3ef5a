#include "io/image_writers.h"


#include <algorithm>
#include <cmath>
#include <vector>
#include <stdexcept>

#include "io/image_encoder.h"
#include "io/png_codec.h"
#include "io/radiance_hdr_codec.h"

namespace envbake {

namespace {

void checkSize(const std::string& path, int width, int height) {
  if (width <= 0 || height <= 0)
    throw std::runtime_error(path + ": invalid size " + std::to_string(width) + "x" + std::to_string(height));
}

}  // namespace

void writePngRgba8(const std::string& path, int width, int height, const uint8_t* rgba) {
  checkSize(path, width, height);
  writeImageFile(path, encodePng(path, width, height, 4, 8, rgba));
}

void writeRadianceHdr(const std::string& path, int width, int height, const float* rgb) {
  checkSize(path, width, height);
  const size_t n = size_t(width) * size_t(height) * 3;
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(rgb[i]) || rgb[i] < 0) {
      const size_t t = i / 3;
      throw std::runtime_error(path + ": texel " + std::to_string(t) + " (x " + std::to_string(t % width) + ", y " +
                               std::to_string(t / width) + ") holds " + std::to_string(rgb[i]) +
                               ": Radiance RGBE takes finite values >= 0 (internal error)");
    }
  }
  std::vector<float> rounded(rgb, rgb + n);
  for (size_t t = 0; t < n; t += 3) rgbeRound(&rounded[t]);
  writeImageFile(path, encodeRadianceHdr(path, width, height, rounded.data()));
}

void rgbeRound(float rgb[3]) {
  const float m = std::max({rgb[0], rgb[1], rgb[2]});
  if (!(m >= 1e-32f)) {  // RGBE's zero
    rgb[0] = rgb[1] = rgb[2] = 0;
    return;
  }
  int e = 0;
  std::frexp(m, &e);
  const double step = std::ldexp(1.0, e - 8);
  for (int c = 0; c < 3; ++c) rgb[c] = float(std::floor(rgb[c] / step + 0.5) * step);
}

}  // namespace envbake
