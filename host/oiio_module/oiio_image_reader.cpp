// libenvbake_oiio.so: the one place envbake calls OpenImageIO (host/io/oiio_reader.h says why it is a module).
#include <OpenImageIO/imageio.h>

#include <algorithm>

#include "io/oiio_reader.h"

namespace {

using envbake::OiioImage;

// The first three channels, in strips of rows (of whole tiles in a tiled file), so that a large map costs its own
// size and little more.
std::string readPixels(OIIO::ImageInput& in, const std::string& path, OiioImage& r) {
  const OIIO::ImageSpec& spec = in.spec();
  const int nread = std::min(spec.nchannels, 3);
  const bool tiled = spec.tile_width > 0 && spec.tile_height > 0;
  const int strip = tiled ? spec.tile_height * std::max(1, 64 / spec.tile_height) : 64;
  std::vector<float> buf(size_t(r.width) * strip * nread);
  for (int y0 = 0; y0 < r.height; y0 += strip) {
    const int y1 = std::min(r.height, y0 + strip);
    const bool ok = tiled ? in.read_tiles(0, 0, spec.x, spec.x + spec.width, spec.y + y0, spec.y + y1, spec.z,
                                          spec.z + std::max(1, spec.depth), 0, nread, OIIO::TypeDesc::FLOAT, buf.data())
                          : in.read_scanlines(0, 0, spec.y + y0, spec.y + y1, 0, 0, nread, OIIO::TypeDesc::FLOAT,
                                              buf.data());
    if (!ok) return path + ": cannot decode pixels: " + in.geterror();
    const size_t first = size_t(y0) * r.width, count = size_t(y1 - y0) * r.width;
    for (size_t t = 0; t < count; ++t)
      for (int ch = 0; ch < 3; ++ch) r.rgb[(first + t) * 3 + ch] = buf[t * nread + (nread == 3 ? ch : 0)];
  }
  // Some readers (JPEG, TIFF) hand back a truncated file's missing part as grey and only leave a message.
  if (const std::string err = in.geterror(); !err.empty()) return path + ": cannot decode pixels: " + err;
  return "";
}

std::string readRgb(const std::string& path, envbake::OiioSizeCheck check, OiioImage& r) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    const std::string err = OIIO::geterror();
    return path + ": cannot read: " + (err.empty() ? "unknown format or unreadable file" : err);
  }
  const OIIO::ImageSpec& spec = in->spec();
  r.format = in->format_name();
  r.channels = spec.nchannels;
  r.textureformat = spec.get_string_attribute("textureformat");
  if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1)
    return path + ": image is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " with " +
           std::to_string(spec.nchannels) + " channels, too small for an environment";
  if (std::string refused = check(path, spec.width, spec.height); !refused.empty()) return refused;
  r.width = spec.width;
  r.height = spec.height;
  r.rgb.assign(size_t(r.width) * r.height * 3, 0.0f);
  const std::string cs = spec.get_string_attribute("oiio:ColorSpace");
  r.srgb_encoded = (spec.format == OIIO::TypeDesc::UINT8 || spec.format == OIIO::TypeDesc::UINT16) &&
                   cs != "Linear" && cs != "linear";
  return readPixels(*in, path, r);
}

}  // namespace

// No exception crosses into the core: each becomes the message returned.
extern "C" std::string envbake_oiio_read_rgb(const std::string& path, envbake::OiioSizeCheck check, OiioImage& r) {
  try {
    return readRgb(path, check, r);
  } catch (const std::exception& e) {
    return path + ": cannot read: " + e.what();
  }
}
