#include "io/cube_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/atomic_file.h"
#include "core/conventions.h"
#include "core/parallel_for.h"
#include "batch/path_template.h"
#include "io/cube_orientation.h"
#include "io/cube_layouts.h"
#include "io/exr_writer.h"
#include "io/image_writers.h"
#include "io/ldr_encoding.h"

namespace envbake {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

// The preset a PNG format asks for: custom, a named one, or by encoding (karis for RGBM, babylon for RGBD), with
// the format's range and gamma where it gives them (an auto range is set per product, productPreset).
LdrPreset presetFor(const OutputFormat& f) {
  if (f.preset == PngPreset::Custom)
    return ldrCustomPreset(f.encoding, f.range > 0 ? f.range : 1.0, f.gamma > 0 ? f.gamma : 1.0);
  const PngPreset byEncoding = f.encoding == LdrEncoding::Rgbd ? PngPreset::Babylon : PngPreset::Karis;
  LdrPreset p = ldrPreset(f.preset == PngPreset::ByEncoding ? byEncoding : f.preset);
  if (f.range > 0) p.range = f.range;
  if (f.gamma > 0) p.gamma = f.gamma;
  return p;
}

}  // namespace

size_t writeExrCubeStrip(const std::string& path, const CubeMap& cube, const ExrSettings& s) {
  int w = 0, h = 0;
  const std::vector<float> rgb = layoutFromCube(cube, CubeLayout::ExrCubeStrip, &w, &h);
  return writeExrRgb(path, w, h, rgb.data(), s, ExrEnvmap::Cube).clamped_values;
}

namespace {

// The file's path in the job's folder: the format's template, or envbake's own names.
std::string filePath(const OutputFormat& f, const CubeFileId& id, const std::string& face) {
  const std::string tmpl = f.path.empty() ? defaultPathTemplate(id.product, false) : f.path;
  return expandPath(tmpl, {id.job, id.product, id.level, face, name(f.format)});
}

// One file's image: its name suffix, its face ("" for a lat-long), and its texels.
struct Image {
  std::string name, face;
  int width, height;
  std::vector<float> rgb;
};

// The images of the faces and equirect layouts: six faces, or one lat-long 4N x 2N.
std::vector<Image> layoutImages(const CubeMap& cube, OutputLayout layout) {
  std::vector<Image> images;
  if (layout == OutputLayout::Faces) {
    for (int face = 0; face < 6; ++face) {
      const float* p = cube.at(face, 0, 0);
      images.push_back({std::string(faceFileSuffix(face)), std::string(faceName(face)), cube.size, cube.size,
                        std::vector<float>(p, p + size_t(cube.size) * cube.size * 3)});
    }
  } else if (layout == OutputLayout::Equirect) {
    const EquirectImage e = cubeToEquirect(cube, 4 * cube.size);
    images.push_back({"equirect", "", e.width, e.height, e.rgb});
  }
  return images;
}

// Where a product's files go and what they report.
struct ProductSink {
  const fs::path& dir;
  json& files;
  std::vector<std::string>& warnings;
};

// The strip layout (EXR only, the schema says so): one OpenEXR cube-map file.
void writeStrip(const ProductSink& out, const CubeFileId& id, const CubeMap& cube, const OutputFormat& f,
                const json& entry) {
  const std::string rel = filePath(f, id, "cube");
  createFolder((out.dir / rel).parent_path());
  const size_t clamped = writeExrCubeStrip((out.dir / rel).string(), cube, f.exr);
  json e = entry;
  e.update({{"path", rel}, {"layout", name(OutputLayout::Strip)}, {"width", cube.size}, {"height", 6 * cube.size},
            {"faces", "OpenEXR envmap=cube: +X, -X, +Y, -Y, +Z, -Z stacked vertically, OpenEXR's orientation"},
            {"format", name(ImageFormat::Exr)}, {"pixel", name(f.exr.pixel)}, {"compression", name(f.exr.compression)},
            {"channels", "RGB"}, {"encoding", "linear"}, {"clamped_values", clamped}});
  out.files.push_back(e);
  if (clamped) out.warnings.push_back(rel + ": " + std::to_string(clamped) + " values above 65504 clamped in half EXR");
}

// PNG: one range for the whole product, so that its files decode alike; auto picks it from the largest value.
LdrPreset productPreset(const OutputFormat& f, const std::vector<Image>& images) {
  LdrPreset preset = presetFor(f);
  if (f.range < 0) {
    double mx = 0;
    for (const Image& im : images)
      for (float v : im.rgb) mx = std::max(mx, double(v));
    preset.range = autoRange(ldrRangeNeeded(preset, mx), f.range_cap);
  }
  return preset;
}

void writeExrImage(const ProductSink& out, const std::string& rel, const Image& im, const ExrSettings& s, json& e) {
  const ExrWriteResult w = writeExrRgb((out.dir / rel).string(), im.width, im.height, im.rgb.data(), s);
  e.update({{"pixel", name(s.pixel)}, {"compression", name(s.compression)}, {"channels", "RGB"},
            {"encoding", "linear"}, {"clamped_values", w.clamped_values}});
  if (w.clamped_values)
    out.warnings.push_back(rel + ": " + std::to_string(w.clamped_values) +
                           " channel values above the half-float maximum were clamped to 65504 (use pixel: float "
                           "to keep them)");
}

void writeHdrImage(const ProductSink& out, const std::string& rel, const Image& im, json& e) {
  writeRadianceHdr((out.dir / rel).string(), im.width, im.height, im.rgb.data());
  e.update({{"pixel", "rgbe"}, {"channels", "RGB"}, {"encoding", "Radiance RGBE, linear"}});
}

void writePngImage(const ProductSink& out, const std::string& rel, const Image& im, const LdrPreset& preset, json& e) {
  const LdrEncoded enc = encodeLdr(im.rgb.data(), size_t(im.width) * im.height, preset);
  writePngRgba8((out.dir / rel).string(), im.width, im.height, enc.rgba.data());
  e.update({{"pixel", "uint8"},
            {"channels", "RGBA (alpha unassociated: it is M or D, not coverage)"},
            {"encoding", name(preset.encoding)},
            {"preset", preset.name},
            {"range", preset.range},
            {"gamma", preset.gamma},
            {"decode", ldrDecodeFormula(preset)},
            {"clipped_texels", enc.clipped_texels},
            {"energy_lost_fraction", enc.energy_lost_fraction}});
  if (enc.clipped_texels) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s: %zu texels above the %s range %g were clipped (%.3g%% of the energy lost)",
                  rel.c_str(), enc.clipped_texels, preset.name.c_str(), preset.range, 100 * enc.energy_lost_fraction);
    out.warnings.push_back(buf);
  }
}

// One image of the faces or equirect layouts: its file, and its manifest entry into e.
void writeImage(const ProductSink& out, const CubeFileId& id, const Image& im, const OutputFormat& f,
                const LdrPreset& preset, json& e) {
  const std::string rel = filePath(f, id, im.name);
  e["path"] = rel;
  if (!im.face.empty()) e["face"] = im.face;
  e["layout"] = name(f.layout);
  if (f.frame != CubeFrame::Envbake) e["frame"] = name(f.frame);
  if (f.engine != Engine::None) e["engine"] = name(f.engine);
  e["width"] = im.width;
  e["height"] = im.height;
  e["format"] = name(f.format);
  switch (f.format) {
    case ImageFormat::Exr: writeExrImage(out, rel, im, f.exr, e); break;
    case ImageFormat::Hdr: writeHdrImage(out, rel, im, e); break;
    case ImageFormat::Png: writePngImage(out, rel, im, preset, e); break;
    case ImageFormat::Ktx2:
    case ImageFormat::Dds:
    case ImageFormat::Env: break;  // containers: host/products/container_files.h
  }
}

// The faces and equirect layouts: a file per image, each listed with what decodes it. The images are encoded on
// every hardware thread (the device is idle meanwhile); entries and warnings keep the images' order.
void writeImages(const ProductSink& out, const CubeFileId& id, const CubeMap& cube, const OutputFormat& f,
                 const json& entry) {
  const std::vector<Image> images = layoutImages(cube, f.layout);
  const LdrPreset preset = f.format == ImageFormat::Png ? productPreset(f, images) : LdrPreset{};
  for (const Image& im : images) createFolder((out.dir / filePath(f, id, im.name)).parent_path());
  std::vector<json> entries(images.size(), entry);
  std::vector<std::vector<std::string>> warnings(images.size());
  parallelFor(images.size(), [&](size_t k) {
    json unused = json::array();
    writeImage(ProductSink{out.dir, unused, warnings[k]}, id, images[k], f, preset, entries[k]);
  });
  for (size_t k = 0; k < images.size(); ++k) {
    out.files.push_back(entries[k]);
    out.warnings.insert(out.warnings.end(), warnings[k].begin(), warnings[k].end());
  }
}

}  // namespace

void writeCubeProduct(const fs::path& outDir, const CubeFileId& id, const CubeMap& cube,
                      const std::vector<OutputFormat>& formats, const json& entry, json& files,
                      std::vector<std::string>& warnings) {
  const ProductSink out{outDir, files, warnings};
  for (const OutputFormat& f : formats) {
    if (isContainer(f.format)) continue;
    CubeMap remapped;  // a copy only where the format's frame is not envbake's
    if (f.frame != CubeFrame::Envbake) remapped = cubeInFrame(cube, f.frame);
    const CubeMap& framed = f.frame == CubeFrame::Envbake ? cube : remapped;
    if (f.layout == OutputLayout::Strip) writeStrip(out, id, framed, f, entry);
    else writeImages(out, id, framed, f, entry);
  }
}

}  // namespace envbake
