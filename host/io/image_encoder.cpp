#include "io/image_encoder.h"

#include <OpenImageIO/filesystem.h>

#include <stdexcept>
#include <string_view>

#include "io/atomic_file.h"

namespace envbake {

std::vector<unsigned char> encodeImage(const std::string& path, const char* format, const OIIO::ImageSpec& spec,
                                       OIIO::TypeDesc type, const void* pixels) {
  auto out = OIIO::ImageOutput::create(format);
  if (!out) throw std::runtime_error(path + ": OpenImageIO has no " + format + " writer: " + OIIO::geterror());
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  OIIO::ImageSpec s = spec;
  OIIO::Filesystem::IOProxy* proxy = &memory;
  s.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  if (!out->open(path, s)) throw std::runtime_error(path + ": cannot encode: " + out->geterror());
  if (!out->write_image(type, pixels)) throw std::runtime_error(path + ": cannot encode pixels: " + out->geterror());
  if (!out->close()) throw std::runtime_error(path + ": cannot finish encoding: " + out->geterror());
  return bytes;
}

void writeImageFile(const std::string& path, const char* format, const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
                    const void* pixels) {
  const std::vector<unsigned char> bytes = encodeImage(path, format, spec, type, pixels);
  writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace envbake
