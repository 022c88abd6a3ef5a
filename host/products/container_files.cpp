#include "products/container_files.h"
#include "io/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "batch/path_template.h"
#include "core/conventions.h"
#include "core/stopwatch.h"
#include "gpu/opencl_runtime.h"
#include "io/cube_orientation.h"
#include "io/dds_writer.h"
#include "io/gpu_pixels.h"
#include "io/gpu_texture_decode.h"
#include "io/ktx2_writer.h"
#include "products/storage_error.h"
#include "stages/bc6h_encode.h"

namespace envbake {

using json = nlohmann::ordered_json;

namespace {

// A texture's images, packed, and what packing them lost.
struct Packed {
  GpuTexture texture;
  size_t clamped_values = 0;
  double encode_ms = 0;
};

// Level k of a cube texture, decoded again and put back in envbake's frame (each frame is its own inverse).
CubeMap decodedLevel(const GpuTexture& t, int k, CubeFrame frame) {
  CubeMap c(t.levelWidth(k));
  for (int f = 0; f < 6; ++f) {
    const std::vector<float> dec = decodeImage(t.pixel, t.images[k][f], c.size, c.size);
    std::copy(dec.begin(), dec.end(), c.at(f, 0, 0));
  }
  return cubeInFrame(c, frame);
}

// images[level][face] RGB floats of the sizes t describes, into t's pixel format.
Packed pack(ClRuntime& cl, GpuTexture t, const std::vector<std::vector<const float*>>& images) {
  Packed p;
  const Stopwatch sw;
  t.images.assign(images.size(), std::vector<Bytes>(t.faces));
  if (t.pixel == GpuPixel::Bc6h) {
    std::vector<RgbImage> all;
    for (size_t k = 0; k < images.size(); ++k)
      for (const float* rgb : images[k]) all.push_back({t.levelWidth(int(k)), t.levelHeight(int(k)), rgb});
    std::lock_guard lock(cl.deviceMutex());
    Bc6hEncoded enc = encodeBc6h(cl, all);
    for (size_t k = 0, n = 0; k < images.size(); ++k)
      for (int f = 0; f < t.faces; ++f) t.images[k][f] = std::move(enc.images[n++]);
    p.clamped_values = enc.clamped_values;
  } else {
    for (size_t k = 0; k < images.size(); ++k)
      for (int f = 0; f < t.faces; ++f) {
        PackedImage im = packPixels(t.pixel, images[k][f], t.levelWidth(int(k)), t.levelHeight(int(k)));
        t.images[k][f] = std::move(im.bytes);
        p.clamped_values += im.clamped_values;
      }
  }
  p.encode_ms = sw.ms();
  p.texture = std::move(t);
  return p;
}

// The largest difference between a 2D texture's stored level 0 and the floats it was made from.
double maxAbsError(const GpuTexture& t, const std::vector<float>& rgb) {
  const std::vector<float> dec = decodeImage(t.pixel, t.images[0][0], t.width, t.height);
  double worst = 0;
  for (size_t i = 0; i < rgb.size(); ++i) worst = std::max(worst, std::fabs(double(dec[i]) - rgb[i]));
  return worst;
}

size_t fileBytes(const GpuTexture& t) {
  size_t n = 0;
  for (const auto& level : t.images)
    for (const Bytes& b : level) n += b.size();
  return n;
}

// Writes the texture as f's container at rel and returns its manifest entry.
json writeContainer(const ProductContext& cx, const OutputFormat& f, const std::string& rel, const Packed& p) {
  const std::filesystem::path path = cx.dir / rel;
  createFolder(path.parent_path());
  if (f.format == ImageFormat::Ktx2) writeKtx2(path.string(), p.texture, f.container.supercompression);
  else writeDds(path.string(), p.texture);
  const GpuTexture& t = p.texture;
  json e{{"path", rel}, {"format", name(f.format)}, {"pixel", name(t.pixel)}, {"levels", t.levels()},
         {"faces", t.faces}, {"width", t.width}, {"height", t.height},
         {"bytes", std::filesystem::file_size(path)}, {"image_bytes", fileBytes(t)}};
  if (f.format == ImageFormat::Ktx2) e["supercompression"] = name(f.container.supercompression);
  if (f.frame != CubeFrame::Envbake) e["frame"] = name(f.frame);
  if (f.engine != Engine::None) e["engine"] = name(f.engine);
  e["clamped_values"] = p.clamped_values;
  e["encode_ms"] = p.encode_ms;
  return e;
}

// The level-by-level storage error of a packed texture, against the levels in envbake's frame.
double worstStorageError(const Packed& p, const std::vector<ContainerLevel>& levels, CubeFrame frame) {
  double worst = 0;
  for (size_t k = 0; k < levels.size(); ++k)
    worst = std::max(worst, storageError(decodedLevel(p.texture, int(k), frame), *levels[k].cube).rel_rmse);
  return worst;
}

// pixel: auto for a cube texture (the header says the rule). t.pixel is set to the choice; trials says why.
Packed packLeanest(ClRuntime& cl, GpuTexture t, const std::vector<std::vector<const float*>>& images,
                   const std::vector<ContainerLevel>& levels, CubeFrame frame, double limit, json& trials) {
  const std::vector<std::vector<GpuPixel>> tiers{
      {GpuPixel::Bc6h}, {GpuPixel::Rgb9e5, GpuPixel::B10g11r11}, {GpuPixel::Half}, {GpuPixel::Float}};
  trials = json::array();
  for (const std::vector<GpuPixel>& tier : tiers) {
    std::optional<Packed> best;
    double bestError = INFINITY;
    for (GpuPixel px : tier) {
      t.pixel = px;
      Packed p = pack(cl, t, images);
      const double e = worstStorageError(p, levels, frame);
      trials.push_back({{"pixel", name(px)}, {"image_bytes", fileBytes(p.texture)}, {"worst_level_rel_rmse", e},
                        {"clamped_values", p.clamped_values}});
      if (e < bestError) bestError = e, best = std::move(p);
    }
    if (bestError <= limit || tier.front() == GpuPixel::Float) return std::move(*best);
  }
  throw std::logic_error("packLeanest: no tier");  // float ends the list
}

std::string containerPath(const ProductContext& cx, const OutputFormat& f, const std::string& product) {
  return expandPath(f.path.empty() ? defaultPathTemplate(product, true) : f.path,
                    {cx.job.name, product, 0, "", name(f.format)});
}

bool isGpuContainer(const OutputFormat& f) { return f.format == ImageFormat::Ktx2 || f.format == ImageFormat::Dds; }

}  // namespace

void writeCubeContainers(const ProductContext& cx, const std::string& product, const std::vector<ContainerLevel>& levels,
                         ProductResult& out) {
  for (const OutputFormat& f : cx.job.formats) {
    if (!isGpuContainer(f) || levels.empty()) continue;
    // The levels in the format's frame: remapped copies only where the frame is not envbake's.
    std::vector<CubeMap> remapped;
    if (f.frame != CubeFrame::Envbake)
      for (const ContainerLevel& lv : levels) remapped.push_back(cubeInFrame(*lv.cube, f.frame));
    std::vector<std::vector<const float*>> images;
    for (size_t k = 0; k < levels.size(); ++k) {
      const CubeMap& c = remapped.empty() ? *levels[k].cube : remapped[k];
      images.emplace_back();
      for (int face = 0; face < 6; ++face) images.back().push_back(c.at(face, 0, 0));
    }
    GpuTexture t;
    t.pixel = f.container.pixel, t.width = t.height = levels[0].cube->size, t.faces = 6;
    const double limit = kPixelErrorShare * cx.job.specular_settings.error_target;
    json trials;
    const Packed p = f.container.pixel_auto ? packLeanest(cx.cl, t, images, levels, f.frame, limit, trials)
                                            : pack(cx.cl, t, images);
    t.pixel = p.texture.pixel;
    json e = writeContainer(cx, f, containerPath(cx, f, product), p);
    e["product"] = product;
    if (f.container.pixel_auto)
      e["pixel_choice"] = {{"requested", "auto"}, {"error_limit", limit}, {"share_of_target", kPixelErrorShare},
                           {"trials", trials},
                           {"rule", "the fewest bytes a texel whose worst level, decoded, is within error_limit "
                                    "(luminance relRMSE against the floats; host/products/container_files.h)"}};
    json info = json::array();
    for (size_t k = 0; k < levels.size(); ++k) {
      info.push_back(levels[k].info);
      addStorageError(info.back(), storageError(decodedLevel(p.texture, int(k), f.frame), *levels[k].cube));
    }
    e["level_info"] = info;
    if (p.clamped_values)
      out.warnings.push_back(e["path"].get<std::string>() + ": " + std::to_string(p.clamped_values) +
                             " values outside what " + name(t.pixel) + " stores were clamped");
    out.files.push_back(manifestFile(e));
  }
}

void writeDfgContainers(const ProductContext& cx, int size, const std::vector<float>& rg, ProductResult& out) {
  std::vector<float> rgb(size_t(size) * size * 3, 0.0f);
  for (size_t t = 0; t < size_t(size) * size; ++t) rgb[3 * t] = rg[2 * t], rgb[3 * t + 1] = rg[2 * t + 1];
  for (const OutputFormat& f : cx.job.formats) {
    if (f.format != ImageFormat::Ktx2) continue;
    GpuTexture t;
    t.pixel = f.container.pixel_auto ? GpuPixel::Half : f.container.pixel, t.width = t.height = size, t.faces = 1;
    Packed p = pack(cx.cl, t, {{rgb.data()}});
    if (f.container.pixel_auto && maxAbsError(p.texture, rgb) > kPixelErrorShare * 1e-3) {
      t.pixel = GpuPixel::Float;
      p = pack(cx.cl, t, {{rgb.data()}});
    }
    json e = writeContainer(cx, f, containerPath(cx, f, "dfg"), p);
    if (f.container.pixel_auto)
      e["pixel_choice"] = {{"requested", "auto"}, {"error_limit_abs", kPixelErrorShare * 1e-3}};
    e["product"] = "dfg";
    e["channels"] = "RG (B = 0, A = 1)";
    e["storage_max_abs"] = maxAbsError(p.texture, rgb);
    out.files.push_back(manifestFile(e));
  }
}

}  // namespace envbake
