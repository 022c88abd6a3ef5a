#include "io/exr_writer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/exr_codec.h"
#include "io/image_encoder.h"

namespace envbake {

ExrWriteResult writeExrRgb(const std::string& path, int width, int height, const float* rgb, const ExrSettings& s,
                           ExrEnvmap envmap) {
  const size_t n = size_t(width) * height * 3;
  std::vector<float> data(rgb, rgb + n);
  ExrWriteResult r;
  for (size_t t = 0; t < n; ++t) {
    float& v = data[t];
    if (!std::isfinite(v))
      throw std::runtime_error(path + ": texel " + std::to_string(t / 3) + " is not finite (internal error)");
    if (s.pixel == ExrPixel::Half && v > kHalfMax) {
      v = kHalfMax;
      ++r.clamped_values;
    }
  }
  ExrImageView v;
  v.width = width, v.height = height, v.names = {"R", "G", "B"};
  v.sample = s.pixel == ExrPixel::Float ? ExrSample::Float : ExrSample::Half;
  v.data = data.data();
  v.compression = s.compression;
  v.envmap = envmap;
  writeImageFile(path, encodeExr(path, v));
  return r;
}

}  // namespace envbake
