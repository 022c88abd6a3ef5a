// Babylon.js .env reader; what it checks and undoes is in babylon_env_reader.h, the format in babylon_env.h.
#include "io/babylon_env_reader.h"


#include <algorithm>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "io/cube_orientation.h"
#include "io/file_reading.h"
#include "io/ldr_encoding.h"
#include "io/png_codec.h"

namespace envbake {

namespace {

using nlohmann::json;

constexpr std::array<uint8_t, 8> kMagic{0x86, 0x16, 0x87, 0x96, 0xf6, 0xd6, 0x96, 0x36};

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

// The manifest and the offset of the first image byte.
json parseManifest(const Bytes& bytes, const std::string& path, size_t& dataStart) {
  if (bytes.size() < kMagic.size() || !std::equal(kMagic.begin(), kMagic.end(), bytes.begin()))
    fail(path, "not a Babylon.js environment file (wrong magic bytes)");
  const auto end = std::find(bytes.begin() + kMagic.size(), bytes.end(), uint8_t(0));
  if (end == bytes.end()) fail(path, "the JSON manifest has no terminating 0 byte");
  dataStart = size_t(end - bytes.begin()) + 1;
  try {
    return json::parse(bytes.begin() + kMagic.size(), end);
  } catch (const json::exception& e) {
    fail(path, std::string("the JSON manifest does not parse: ") + e.what());
  }
}

const json& member(const json& j, const char* key, const std::string& path, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) fail(path, "the manifest has no " + where + key);
  return j.at(key);
}

double number(const json& j, const std::string& path, const std::string& what) {
  if (!j.is_number()) fail(path, what + " is not a number");
  return j.get<double>();
}

BabylonPolynomial readPolynomial(const json& irradiance, const std::string& path) {
  BabylonPolynomial p{};
  for (int t = 0; t < 9; ++t) {
    const char* key = kBabylonPolynomialKeys[t];
    const json& v = member(irradiance, key, path, "irradiance.");
    if (!v.is_array() || v.size() != 3) fail(path, std::string("irradiance.") + key + " is not 3 numbers");
    for (int c = 0; c < 3; ++c) p[t][c] = number(v[c], path, std::string("irradiance.") + key);
  }
  return p;
}

// The RGBA bytes of one PNG, width x width, alpha left unassociated.
std::vector<uint8_t> facePixels(const Bytes& png, int width, const std::string& path, const std::string& what) {
  PngImage img;
  try {
    img = decodePng(what, png.data(), png.size());
  } catch (const std::runtime_error& e) {
    fail(path, what + " is not a readable PNG (" + e.what() + ")");
  }
  if (img.width != width || img.height != width || img.channels != 4 || img.bit_depth != 8)
    fail(path, what + " is " + std::to_string(img.width) + "x" + std::to_string(img.height) + " with " +
                   std::to_string(img.channels) + " channels of " + std::to_string(img.bit_depth) + " bits, not " +
                   std::to_string(width) + "x" + std::to_string(width) + " 8-bit RGBA");
  return std::move(img.bytes);
}

// Level k's six images and their decoded cube (envbake's orientation).
void readLevel(const Bytes& bytes, size_t dataStart, const json& mipmaps, int k, int size, const std::string& path,
               BabylonEnv& env) {
  std::array<Bytes, 6> images;
  CubeMap babylon(size);
  const LdrPreset preset = ldrPreset(PngPreset::Babylon);
  for (int f = 0; f < 6; ++f) {
    const std::string what = "level " + std::to_string(k) + " face " + std::to_string(f);
    const json& m = mipmaps[size_t(k) * 6 + f];
    const double pos = number(member(m, "position", path, "specular.mipmaps[]."), path, what + " position");
    const double len = number(member(m, "length", path, "specular.mipmaps[]."), path, what + " length");
    if (pos < 0 || len <= 0 || dataStart + pos + len > double(bytes.size()))
      fail(path, what + " lies outside the file");
    images[f].assign(bytes.begin() + dataStart + size_t(pos), bytes.begin() + dataStart + size_t(pos + len));
    const std::vector<uint8_t> rgba = facePixels(images[f], size, path, what);
    decodeLdr(rgba.data(), size_t(size) * size, preset, babylon.at(f, 0, 0));
  }
  env.images.push_back(std::move(images));
  env.levels.push_back(toBabylonLeftHanded(babylon));
}

}  // namespace

BabylonEnv decodeBabylonEnv(const Bytes& bytes, const std::string& path) {
  size_t dataStart = 0;
  const json j = parseManifest(bytes, path, dataStart);
  BabylonEnv env;
  env.version = int(number(member(j, "version", path, ""), path, "version"));
  if (env.version != 1 && env.version != 2) fail(path, "unsupported version " + std::to_string(env.version));
  if (j.contains("imageType") && j["imageType"] != "image/png")
    fail(path, "imageType " + j["imageType"].dump() + " is not image/png");
  env.width = int(number(member(j, "width", path, ""), path, "width"));
  if (env.width <= 0 || (env.width & (env.width - 1)) != 0)
    fail(path, "width " + std::to_string(env.width) + " is not a power of two");
  env.polynomial = readPolynomial(member(j, "irradiance", path, ""), path);
  env.irradianceE = irradianceFromBabylonPolynomial(env.polynomial);
  const json& specular = member(j, "specular", path, "");
  env.lodGenerationScale = number(member(specular, "lodGenerationScale", path, "specular."), path,
                                  "specular.lodGenerationScale");
  const json& mipmaps = member(specular, "mipmaps", path, "specular.");
  int levels = 1;
  while ((1 << (levels - 1)) < env.width) ++levels;
  if (!mipmaps.is_array() || mipmaps.size() != size_t(levels) * 6)
    fail(path, "specular.mipmaps has " + std::to_string(mipmaps.is_array() ? mipmaps.size() : 0) +
                   " images, not 6 x " + std::to_string(levels) + " (the full chain)");
  for (int k = 0; k < levels; ++k) readLevel(bytes, dataStart, mipmaps, k, std::max(env.width >> k, 1), path, env);
  return env;
}

BabylonEnv readBabylonEnv(const std::string& path) {
  const std::string s = readFileBytes(path);
  return decodeBabylonEnv(Bytes(s.begin(), s.end()), path);
}

}  // namespace envbake
