#include "browser/stored_cube_read.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/cube_sampling.h"
#include "io/dds_reader.h"
#include "io/gpu_texture_decode.h"
#include "io/image_reader.h"
#include "io/ktx2_reader.h"

namespace envbake::test {

namespace fs = std::filesystem;

namespace {

int faceIndex(const std::string& name) {
  for (int f = 0; f < 6; ++f)
    if (faceName(f) == name) return f;
  throw std::runtime_error("no face " + name);
}

void putFace(StoredLevel& lv, int face, const ImagePixels& px, bool png) {
  const int n = px.width;
  if (lv.rgb.size == 0) {
    lv.rgb = CubeMap(n);
    if (png) lv.alpha = CubeMap(n);
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const size_t p = (size_t(j) * n + i) * px.channels;
      float* t = lv.rgb.at(face, i, j);
      for (int c = 0; c < 3; ++c) t[c] = png ? px.bytes[p + c] / 255.0f : px.f[p + c];
      if (png) lv.alpha.at(face, i, j)[0] = px.bytes[p + 3] / 255.0f;
    }
}

// A KTX2 or DDS cube: every level decoded to linear RGB (host/io/gpu_texture_decode.h).
StoredChain readContainer(const fs::path& file, const std::string& format) {
  const GpuTexture t = format == "ktx2" ? readKtx2(file.string()).texture : readDds(file.string()).texture;
  StoredChain c;
  c.format = format;
  c.encoding = "linear";
  for (CubeMap& level : decodeCubeLevels(t)) c.levels.push_back({std::move(level), {}});
  return c;
}

}  // namespace

StoredChain readStoredChain(const fs::path& jobDir, const std::string& format) {
  std::ifstream in(jobDir / "manifest.json");
  const nlohmann::json m = nlohmann::json::parse(in);
  if (format == "ktx2" || format == "dds")
    for (const auto& f : m["files"])
      if (f.value("product", "") == "specular" && f.value("format", "") == format)
        return readContainer(jobDir / f["path"].get<std::string>(), format);
  StoredChain c;
  c.format = format;
  for (const auto& f : m["files"]) {
    if (f.value("product", "") != "specular" || f.value("format", "") != format || f.value("layout", "") != "faces" ||
        f.contains("frame"))
      continue;
    const int level = f.value("level", 0);
    if (int(c.levels.size()) <= level) c.levels.resize(level + 1);
    const bool png = format == "png";
    c.encoding = f.value("encoding", "linear");
    c.range = f.value("range", 1.0);
    c.gamma = f.value("gamma", 1.0);
    const ImagePixels px = readImagePixels((jobDir / f["path"].get<std::string>()).string(),
                                           png ? SampleRead::U8 : SampleRead::Float);
    putFace(c.levels[level], faceIndex(f["face"]), px, png);
  }
  if (c.levels.empty()) throw std::runtime_error(jobDir.string() + ": no " + format + " specular faces");
  return c;
}

std::array<double, 3> readStored(const StoredChain& c, int level, Vec3 d) {
  const StoredLevel& lv = c.levels.at(level);
  const Rgb3 v = sampleCube(lv.rgb, d);
  if (c.format != "png") return {v.r, v.g, v.b};
  const double a = sampleCube(lv.alpha, d).r;
  std::array<double, 3> out{v.r, v.g, v.b};
  for (double& x : out)
    x = c.encoding == "rgbd" ? std::pow(x, c.gamma) * (c.range / 255.0) / a : std::pow(x * a * c.range, c.gamma);
  return out;
}

}  // namespace envbake::test
