#include "io/image_reader.h"

#include <OpenImageIO/imageio.h>

#include <stdexcept>

#include "io/file_reading.h"

namespace envbake {

ImagePixels readImagePixels(const std::string& path, OIIO::TypeDesc type) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  if (const std::string why = unreadableReason(path); !why.empty()) throw std::runtime_error(path + ": cannot read: " + why);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw std::runtime_error(path + ": cannot read: " + OIIO::geterror());
  ImagePixels p;
  p.width = in->spec().width, p.height = in->spec().height, p.channels = in->spec().nchannels;
  const size_t n = size_t(p.width) * p.height * p.channels;
  void* dst = nullptr;
  if (type == OIIO::TypeDesc::UINT8) p.bytes.resize(n), dst = p.bytes.data();
  else if (type == OIIO::TypeDesc::UINT32) p.u32.resize(n), dst = p.u32.data();
  else p.f.resize(n), dst = p.f.data();
  if (!in->read_image(0, 0, 0, p.channels, type, dst)) throw std::runtime_error(path + ": cannot decode: " + in->geterror());
  return p;
}

}  // namespace envbake
