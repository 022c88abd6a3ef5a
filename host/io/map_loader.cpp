#include "io/map_loader.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>

#include "io/cube_layouts.h"
#include "io/exr_codec.h"
#include "io/file_reading.h"
#include "io/oiio_reader.h"
#include "io/png_codec.h"
#include "io/radiance_hdr_codec.h"

namespace envbake {

std::optional<InputLayout> guessLayout(int width, int height, ExrEnvmap envmap) {
  if (envmap == ExrEnvmap::Latlong) return InputLayout::Equirect;
  if (envmap == ExrEnvmap::Cube) return InputLayout::Strip;
  if (width == 2 * height) return InputLayout::Equirect;
  if (width * 3 == height * 4 || width * 4 == height * 3) return InputLayout::Cross;
  if (height == 6 * width || width == 6 * height) return InputLayout::Strip;
  return std::nullopt;
}

const char* layoutGuessName(const std::optional<InputLayout>& guess) { return guess ? name(*guess) : "unknown"; }

SanitiseCounts sanitise(std::vector<float>& rgb) {
  SanitiseCounts c;
  float maxFinite = 0.0f;
  for (float v : rgb)
    if (std::isfinite(v)) maxFinite = std::max(maxFinite, v);
  for (size_t t = 0; t + 2 < rgb.size(); t += 3) {
    bool nan = false, pinf = false, ninf = false, neg = false;
    for (int ch = 0; ch < 3; ++ch) {
      float& v = rgb[t + ch];
      if (std::isnan(v)) {
        nan = true;
        v = 0.0f;
      } else if (std::isinf(v)) {
        (v > 0 ? pinf : ninf) = true;
        v = v > 0 ? maxFinite : 0.0f;
      } else if (v < 0.0f) {
        neg = true;
        v = 0.0f;
      }
    }
    c.nan_texels += nan;
    c.posinf_texels += pinf;
    c.neginf_texels += ninf;
    c.negative_texels += (neg && !nan && !pinf && !ninf);
  }
  return c;
}

namespace {

struct RawImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> rgb;
  std::string format;
  ExrEnvmap envmap = ExrEnvmap::None;
  std::vector<std::string> warnings;
};

std::atomic<size_t> g_texel_limit{kMaxInputTexels};

// "" when an image of the declared size may be read, else why not: the documented limit.
std::string sizeRefusal(const std::string& path, int width, int height) {
  const size_t texels = size_t(width) * size_t(height), limit = g_texel_limit.load();
  if (width <= kMaxInputSide && height <= kMaxInputSide && texels <= limit) return "";
  return path + ": its header declares " + std::to_string(width) + "x" + std::to_string(height) + " (" +
         std::to_string(texels) + " texels), over envbake's input limit of " + std::to_string(kMaxInputSide) +
         " texels a side and " + std::to_string(limit) + " texels in all; nothing was read";
}

// Refuses, before anything is allocated, an image whose header declares more than the documented limit.
std::function<void(int, int)> sizeCheck(const std::string& path) {
  return [path](int width, int height) {
    if (std::string why = sizeRefusal(path, width, height); !why.empty()) throw MapError(why);
  };
}

float srgbToLinear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

RawImage readExrMap(const std::string& path) {
  RawImage r;
  ExrImage e = readExrRgb(path, r.channels, sizeCheck(path));
  r.format = "openexr";
  r.width = e.width, r.height = e.height, r.envmap = e.envmap;
  r.rgb = std::move(e.f);
  return r;
}

RawImage readRadianceMap(const std::string& path, const std::string& bytes) {
  RadianceImage h = decodeRadianceHdr(path, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(),
                                      sizeCheck(path));
  RawImage r;
  r.format = "hdr";
  r.width = h.width, r.height = h.height, r.channels = 3;
  r.rgb = std::move(h.rgb);
  return r;
}

// Samples scaled to [0, 1], the first three channels (one or two as grey), sRGB-decoded unless gAMA says linear.
RawImage readPngMap(const std::string& path, const std::string& bytes) {
  const PngImage p =
      decodePng(path, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), sizeCheck(path));
  RawImage r;
  r.format = "png";
  r.width = p.width, r.height = p.height, r.channels = p.channels;
  const size_t texels = size_t(p.width) * p.height, c = size_t(p.channels);
  const float scale = p.bit_depth == 16 ? 1.0f / 65535.0f : 1.0f / 255.0f;
  r.rgb.resize(texels * 3);
  for (size_t t = 0; t < texels; ++t)
    for (size_t ch = 0; ch < 3; ++ch) {
      const size_t i = t * c + (c >= 3 ? ch : 0);
      const float v = (p.bit_depth == 16 ? float(p.words[i]) : float(p.bytes[i])) * scale;
      r.rgb[t * 3 + ch] = p.linear ? v : srgbToLinear(v);
    }
  return r;
}

RawImage readOiioMap(const std::string& path) {
  OiioImage o = readWithOpenImageIO(path, sizeRefusal);
  RawImage r;
  r.format = o.format;
  r.width = o.width, r.height = o.height, r.channels = o.channels;
  if (o.textureformat == "LatLong Environment") r.envmap = ExrEnvmap::Latlong;
  else if (o.textureformat == "CubeFace Environment") r.envmap = ExrEnvmap::Cube;
  r.rgb = std::move(o.rgb);
  if (o.srgb_encoded)  // OpenImageIO returns LDR formats as encoded values (docs/conventions.md)
    for (float& v : r.rgb) v = srgbToLinear(v);
  return r;
}

// The format by the file's first bytes: OpenEXR, Radiance and PNG by envbake's readers, the rest by OpenImageIO.
// A Radiance file in a form envbake's reader does not take (another row order, XYZE) goes to OpenImageIO too.
RawImage readByFormat(const std::string& path) {
  const auto head = fileHead(path);
  if (isExr(head.data(), head.size())) return readExrMap(path);
  const bool png = isPng(head.data(), head.size());
  if (!png && !isRadianceHdr(head.data(), head.size())) return readOiioMap(path);
  const std::string bytes = readFileBytes(path);
  if (png) return readPngMap(path, bytes);
  try {
    return readRadianceMap(path, bytes);
  } catch (const RadianceLayoutError&) {
    return readOiioMap(path);
  }
}

// The first subimage, mip level 0, the first three channels (one channel is read as grey; alpha is ignored).
// LDR formats are sRGB-decoded to linear. Every failure is a MapError naming the file.
RawImage readImage(const std::string& path) {
  if (const std::string why = unreadableReason(path); !why.empty()) throw MapError(path + ": cannot read: " + why);
  RawImage r;
  try {
    r = readByFormat(path);
  } catch (const MapError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw MapError(e.what());
  }
  if (r.width < 1 || r.height < 1 || r.channels < 1)
    throw MapError(path + ": image is " + std::to_string(r.width) + "x" + std::to_string(r.height) + " with " +
                   std::to_string(r.channels) + " channels, too small for an environment");
  if (r.channels == 2) r.warnings.push_back(path + ": 2 channels; the first is read as grey");
  return r;
}

void warnCounts(const std::string& what, const SanitiseCounts& c, std::vector<std::string>& w) {
  if (c.nan_texels) w.push_back(what + ": " + std::to_string(c.nan_texels) + " NaN texels set to 0");
  if (c.posinf_texels)
    w.push_back(what + ": " + std::to_string(c.posinf_texels) + " +Inf texels set to the largest finite value");
  if (c.neginf_texels) w.push_back(what + ": " + std::to_string(c.neginf_texels) + " -Inf texels set to 0");
  if (c.negative_texels)
    w.push_back(what + ": " + std::to_string(c.negative_texels) + " texels with negative values set to 0");
}

void addCounts(SanitiseCounts& a, const SanitiseCounts& b) {
  a.nan_texels += b.nan_texels;
  a.posinf_texels += b.posinf_texels;
  a.neginf_texels += b.neginf_texels;
  a.negative_texels += b.negative_texels;
}

const char* const kFaceNames[][6] = {{"px", "nx", "py", "ny", "pz", "nz"},
                                     {"posx", "negx", "posy", "negy", "posz", "negz"},
                                     {"+x", "-x", "+y", "-y", "+z", "-z"},
                                     {"right", "left", "top", "bottom", "front", "back"}};

std::string facePath(const std::string& pattern, const char* face) {
  std::string p = pattern;
  const size_t at = p.find("{face}");
  return p.replace(at, 6, face);
}

}  // namespace

std::vector<std::string> facePaths(const std::string& pattern) {
  std::string tried;
  for (const auto& scheme : kFaceNames) {
    std::vector<std::string> paths;
    bool all = true;
    for (const char* f : scheme) {
      paths.push_back(facePath(pattern, f));
      std::error_code ec;
      all &= std::filesystem::is_regular_file(paths.back(), ec);
    }
    if (all) return paths;
    tried += (tried.empty() ? "" : ", ") + std::string(scheme[0]) + "..." + scheme[5];
  }
  throw MapError(pattern + ": no complete set of six face files (tried {face} = " + tried + ")");
}

namespace {

// Six square face files of one size, by a {face} pattern, into a cube.
CubeMap readFaceFiles(const std::string& pattern, LoadedMap& out) {
  CubeMap cube;
  const std::vector<std::string> paths = facePaths(pattern);
  for (int f = 0; f < 6; ++f) {
    RawImage r = readImage(paths[f]);
    if (r.width != r.height) throw MapError(paths[f] + ": a face must be square, got " + std::to_string(r.width) +
                                            "x" + std::to_string(r.height));
    if (f == 0) {
      cube = CubeMap(r.width);
      out.file_format = r.format;
      out.channels = r.channels;
    } else if (r.width != cube.size) {
      throw MapError(paths[f] + ": face is " + std::to_string(r.width) + " wide, " + paths[0] + " is " +
                     std::to_string(cube.size));
    }
    const SanitiseCounts c = sanitise(r.rgb);
    warnCounts(paths[f], c, out.warnings);
    addCounts(out.counts, c);
    for (auto& w : r.warnings) out.warnings.push_back(w);
    std::copy(r.rgb.begin(), r.rgb.end(), cube.at(f, 0, 0));
  }
  out.layout = InputLayout::Faces;
  out.layout_guess = InputLayout::Faces;
  out.cube_layout = "six files " + paths[0] + " ... " + paths[5] + ", each in docs/conventions.md orientation";
  return cube;
}

// A cross (4:3 or 3:4) or a strip (1:6 or 6:1) into a cube.
CubeMap readCubeLayout(const std::string& path, const RawImage& r, InputLayout layout, LoadedMap& out) {
  const bool cross = layout == InputLayout::Cross;
  CubeLayout cl;
  if (cross && r.width * 3 == r.height * 4) cl = CubeLayout::HorizontalCross;
  else if (cross && r.width * 4 == r.height * 3) cl = CubeLayout::VerticalCross;
  else if (!cross && r.height == 6 * r.width) cl = CubeLayout::VerticalStrip;
  else if (!cross && r.width == 6 * r.height) cl = CubeLayout::HorizontalStrip;
  else
    throw MapError(path + ": " + std::to_string(r.width) + "x" + std::to_string(r.height) + " is not a " +
                   name(layout) + " (a cross is 4:3 or 3:4, a strip 1:6 or 6:1)");
  out.cube_layout = cubeLayoutName(cl);
  try {
    return cubeFromLayout(r.rgb, r.width, r.height, cl);
  } catch (const std::exception& e) {
    throw MapError(path + ": " + e.what());
  }
}

// One image file in the layout asked for (or guessed): an equirect into out.image, a cube layout into the cube
// returned (empty for an equirect).
CubeMap readSingleFile(const std::string& path, InputLayout asked, LoadedMap& out) {
  RawImage r = readImage(path);
  out.file_format = r.format;
  out.channels = r.channels;
  out.envmap = r.envmap;
  out.warnings = r.warnings;
  out.layout_guess = guessLayout(r.width, r.height, r.envmap);
  const std::optional<InputLayout> layout = asked == InputLayout::Auto ? out.layout_guess : asked;
  if (layout) out.layout = *layout;
  out.counts = sanitise(r.rgb);
  warnCounts(path, out.counts, out.warnings);
  const std::string size = std::to_string(r.width) + "x" + std::to_string(r.height);
  if (layout == InputLayout::Cross || layout == InputLayout::Strip) return readCubeLayout(path, r, *layout, out);
  if (layout != InputLayout::Equirect)
    throw MapError(path + ": cannot tell the layout of a " + size +
                   " image (2:1 equirect, 4:3 or 3:4 cross, 1:6 or 6:1 strip, or a {face} pattern); set it");
  if (r.width != 2 * r.height)
    throw MapError(path + ": an equirect map is 2:1, this one is " + size + " (set the input's layout)");
  out.image.width = r.width;
  out.image.height = r.height;
  out.image.rgb = std::move(r.rgb);
  // OpenEXR's latlong puts +Z at the centre column (u_ours = u_exr + 0.25): a turn of -90 degrees about +Y.
  if (out.envmap == ExrEnvmap::Latlong) out.image.yaw_deg = -90.0;
  return CubeMap();
}

}  // namespace

void setInputTexelLimit(size_t texels) { g_texel_limit = std::min(texels, kMaxInputTexels); }

LoadedMap loadMap(const std::string& path, const LoadOptions& opt) {
  LoadedMap out;
  const bool pattern = path.find("{face}") != std::string::npos;
  if (!pattern && opt.layout == InputLayout::Faces)
    throw MapError(path + ": layout faces needs a path pattern with {face} (e.g. maps/sky_{face}.hdr)");
  CubeMap cube = pattern ? readFaceFiles(path, out) : readSingleFile(path, opt.layout, out);
  if (cube.size > 0) {
    // Products that need an equirect (the CDFs, a rotated cube) read one four times the face size wide; the
    // specular and irradiance products read the cube itself (host/stages/specular.h, native).
    out.cube_face_size = cube.size;
    if (opt.scale != 1.0)
      for (float& v : cube.rgb) v = float(v * opt.scale);
    out.image = cubeToEquirect(cube, 4 * cube.size);
    out.cube = std::move(cube);
  } else if (opt.scale != 1.0) {
    for (float& v : out.image.rgb) v = float(v * opt.scale);
  }
  return out;
}

}  // namespace envbake
