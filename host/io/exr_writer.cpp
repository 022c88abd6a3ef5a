#include "io/exr_writer.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/image_encoder.h"

namespace envbake {

ExrWriteResult writeExrRgb(const std::string& path, int width, int height, const float* rgb, const ExrSettings& s) {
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
  OIIO::ImageSpec spec(width, height, 3, s.pixel == ExrPixel::Float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::HALF);
  spec.attribute("compression", name(s.compression));
  spec.attribute("oiio:ColorSpace", "Linear");
  spec.attribute("Software", "envbake");
  spec.attribute("DateTime", "");  // no capture date: a re-bake is byte-identical
  writeImageFile(path, "openexr", spec, OIIO::TypeDesc::FLOAT, data.data());
  return r;
}

}  // namespace envbake
