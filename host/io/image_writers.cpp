#include "io/image_writers.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <stdexcept>

#include "io/image_encoder.h"

namespace envbake {

namespace {

void checkSize(const std::string& path, int width, int height) {
  if (width <= 0 || height <= 0)
    throw std::runtime_error(path + ": invalid size " + std::to_string(width) + "x" + std::to_string(height));
}

}  // namespace

void writePngRgba8(const std::string& path, int width, int height, const uint8_t* rgba) {
  checkSize(path, width, height);
  OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  spec.attribute("oiio:UnassociatedAlpha", 1);  // do not un-premultiply: A is a multiplier, not coverage
  spec.attribute("Software", "envbake");
  spec.attribute("DateTime", "");  // no capture date: a re-bake is byte-identical
  writeImageFile(path, "png", spec, OIIO::TypeDesc::UINT8, rgba);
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
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::FLOAT);
  spec.attribute("oiio:ColorSpace", "Linear");
  spec.attribute("Software", "envbake");
  spec.attribute("DateTime", "");  // no capture date: a re-bake is byte-identical
  writeImageFile(path, "hdr", spec, OIIO::TypeDesc::FLOAT, rounded.data());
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
