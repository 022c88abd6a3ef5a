#include "tools/verify.h"

#include <Imath/half.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>

#include "stages/environment.h"
#include "batch/manifest.h"
#include "batch/up_to_date.h"
#include "stages/cdf.h"
#include "tools/cmgen_levels.h"
#include "core/conventions.h"
#include "core/cube_sampling.h"
#include "io/exr_writer.h"
#include "io/file_reading.h"
#include "batch/path_template.h"
#include <tuple>

#include "io/babylon_env_reader.h"
#include "io/cube_orientation.h"
#include "io/dds_reader.h"
#include "io/gpu_texture_decode.h"
#include "io/image_reader.h"
#include "io/ktx2_reader.h"
#include "io/image_writers.h"
#include "io/ldr_encoding.h"
#include "core/luminance_error.h"
#include "io/map_loader.h"
#include "gpu/opencl_runtime.h"
#include "stages/procedural.h"
#include "reference/cdf.h"
#include "reference/dfg.h"
#include "reference/resample.h"
#include "reference/sh9.h"
#include "reference/level_sample.h"
#include "reference/specular.h"
#include "core/sha256.h"
#include "stages/sh9.h"

namespace envbake {

namespace fs = std::filesystem;
using reference::TexelId;
using Truth = std::vector<std::array<double, 3>>;

bool VerifyReport::ok() const {
  if (!problems.empty()) return false;
  for (const VerifyCheck& c : checks)
    if (!c.pass) return false;
  return true;
}

namespace {

size_t countNonfinite(const std::vector<float>& v) {
  size_t k = 0;
  for (float x : v) k += !std::isfinite(x);
  return k;
}

std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g%%", 100 * v);
  return b;
}

// The files of one product level in one format: six faces, a strip, or a lat-long.
struct FileGroup {
  ImageFormat format = ImageFormat::Exr;
  OutputLayout layout = OutputLayout::Faces;
  std::string pixel;
  std::vector<ManifestFile> entries;
  std::string label() const {
    std::string p = entries.front().path;
    if (layout == OutputLayout::Faces && entries.size() > 1) {
      const std::string suffix = std::string(faceFileSuffix(0));
      const size_t at = p.rfind(suffix + ".");
      if (at != std::string::npos) p = p.substr(0, at) + "{face}" + p.substr(at + suffix.size());
    }
    return p + " (" + pixel + ")";
  }
};

// A Babylon.js .env holds the irradiance as SH only, so a job that writes one may have no irradiance cube files.
bool hasEnv(const std::vector<ManifestFile>& files) {
  for (const ManifestFile& f : files)
    if (f.image_format == ImageFormat::Env) return true;
  return false;
}

bool hasContainer(const std::vector<ManifestFile>& files, Product product) {
  for (const ManifestFile& f : files)
    if (f.product == product && f.image_format && isContainer(*f.image_format)) return true;
  return false;
}

std::vector<FileGroup> groupsOf(const std::vector<ManifestFile>& files, Product product, int level) {
  std::map<std::string, FileGroup> groups;
  std::vector<std::string> order;
  for (const ManifestFile& f : files) {
    if (f.product != product) continue;
    if (level >= 0 && f.level != level) continue;
    if (!f.image_format || isContainer(*f.image_format)) continue;  // text (sh9.txt), or a container: checkContainers
    const std::string key = f.format + "|" + name(f.layout) + "|" + f.pixel + "|" + f.preset + "|" + std::to_string(f.range);
    if (!groups.count(key)) {
      order.push_back(key);
      groups[key] = FileGroup{*f.image_format, f.layout, f.pixel, {}};
    }
    groups[key].entries.push_back(f);
  }
  std::vector<FileGroup> out;
  for (const auto& k : order) out.push_back(groups[k]);
  return out;
}

// The frame a file's cube was written in (host/io/cube_orientation.h cubeInFrame, its own inverse).
CubeFrame frameOf(const ManifestFile& f) {
  return parseName<CubeFrame>(f.json.value("frame", "envbake")).value_or(CubeFrame::Envbake);
}

// Reads a group into a cube; non-finite values are counted (and kept, so that they fail the comparison).
struct ReadCube {
  CubeMap cube;
  size_t nonfinite = 0;
  bool comparable = true;  // false for lat-long files
  LdrPreset preset;
  bool ldr = false;
};
ReadCube readGroup(const fs::path& dir, const FileGroup& g, int n) {
  ReadCube r;
  if (g.layout == OutputLayout::Equirect) {
    const ImagePixels p = readImagePixels((dir / g.entries.front().path).string());
    r.nonfinite = countNonfinite(p.f);
    r.comparable = false;
    return r;
  }
  if (g.layout == OutputLayout::Strip) {
    const std::string path = (dir / g.entries.front().path).string();
    const ImagePixels raw = readImagePixels(path);
    r.nonfinite = countNonfinite(raw.f);
    LoadedMap m = loadMap(path, LoadOptions{InputLayout::Strip, 1.0});
    r.cube = cubeInFrame(m.cube, frameOf(g.entries.front()));
    if (r.cube.size != n) throw std::runtime_error(path + ": face size " + std::to_string(r.cube.size) + ", manifest says " + std::to_string(n));
    return r;
  }
  r.cube = CubeMap(n);
  std::array<bool, 6> have{};
  for (const ManifestFile& e : g.entries) {
    const std::string& face = e.face;
    int fi = -1;
    for (int k = 0; k < 6; ++k)
      if (face == faceName(k)) fi = k;
    const std::string path = (dir / e.path).string();
    if (fi < 0) throw std::runtime_error(path + ": face '" + face + "' is not one of +X .. -Z");
    std::vector<float> rgb(size_t(n) * n * 3);
    if (g.format == ImageFormat::Png) {
      const ImagePixels p = readImagePixels(path, SampleRead::U8);
      if (p.width != n || p.height != n || p.channels != 4)
        throw std::runtime_error(path + ": expected " + std::to_string(n) + "x" + std::to_string(n) + " RGBA");
      r.preset = ldrCustomPreset(e.ldr_encoding, e.range, e.gamma);
      r.ldr = true;
      decodeLdr(p.bytes.data(), size_t(n) * n, r.preset, rgb.data());
    } else {
      const ImagePixels p = readImagePixels(path);
      if (p.width != n || p.height != n || p.channels < 3)
        throw std::runtime_error(path + ": expected " + std::to_string(n) + "x" + std::to_string(n) + " RGB");
      r.nonfinite += countNonfinite(p.f);
      for (size_t t = 0; t < size_t(n) * n; ++t)
        for (int c = 0; c < 3; ++c) rgb[t * 3 + c] = p.f[t * p.channels + c];
    }
    std::copy(rgb.begin(), rgb.end(), r.cube.at(fi, 0, 0));
    have[fi] = true;
  }
  for (int k = 0; k < 6; ++k)
    if (!have[k]) throw std::runtime_error(g.label() + ": the manifest lists no " + std::string(faceName(k)) + " face");
  r.cube = cubeInFrame(r.cube, frameOf(g.entries.front()));
  return r;
}

// The reference as the file can hold it, and that storage's own error on these texels (relRMSE of the stored
// reference against the reference): half rounds and clamps at 65504; RGBM / RGBD quantise and clip at the top;
// RGBE keeps 8-bit mantissas. Each texel weighs what it stands for in the level (reference/level_sample.h).
std::pair<Truth, double> storedTruth(const Truth& truth, const std::vector<double>& weight, const FileGroup& g,
                                     const ReadCube& rc) {
  Truth t = truth;
  std::vector<double> yStored, yTrue;
  if (rc.ldr) {
    const double top = ldrTop(rc.preset);
    std::vector<float> v;
    for (auto& c : t)
      for (double& x : c) x = std::min(x, top), v.push_back(float(x));
    const LdrEncoded enc = encodeLdr(v.data(), t.size(), rc.preset);
    std::vector<float> dec(v.size());
    decodeLdr(enc.rgba.data(), t.size(), rc.preset, dec.data());
    for (size_t k = 0; k < t.size(); ++k) {
      const double y = luminance(t[k][0], t[k][1], t[k][2]), yd = luminance(dec[k * 3], dec[k * 3 + 1], dec[k * 3 + 2]);
      yStored.push_back(yd), yTrue.push_back(y);
    }
  } else if (g.format == ImageFormat::Exr && parseName<ExrPixel>(g.pixel) == ExrPixel::Half) {
    for (auto& c : t) {
      for (double& x : c) x = std::min(x, double(kHalfMax));
      const double yc = luminance(c[0], c[1], c[2]);
      const double yh = luminance(float(Imath::half(float(c[0]))), float(Imath::half(float(c[1]))),
                                  float(Imath::half(float(c[2]))));
      yStored.push_back(yh), yTrue.push_back(yc);
    }
  } else if (g.format == ImageFormat::Hdr) {  // RGBE
    for (const auto& c : t) {
      float v[3] = {float(c[0]), float(c[1]), float(c[2])};
      rgbeRound(v);
      const double y = luminance(c[0], c[1], c[2]), yq = luminance(v[0], v[1], v[2]);
      yStored.push_back(yq), yTrue.push_back(y);
    }
  }
  return {t, yTrue.empty() ? 0.0 : luminanceError(yStored, yTrue, weight).rel_rmse};
}

std::string texelName(const TexelId& t) {
  return std::string(faceName(t.face)) + " (" + std::to_string(t.i) + ", " + std::to_string(t.j) + ")";
}

struct Context {
  fs::path dir;
  Manifest manifest;
  Environment env;                 // as the bake resolved it (host/stages/environment.h)
  reference::SourceTexels source;  // built on first use
  bool sourceReady = false;
  const VerifyOptions& opt;
  VerifyReport& report;
  const std::function<void(const std::string&)>& progress;
  std::map<std::string, std::vector<CubeMap>> containers;  // each container's levels, decoded on first use

  const reference::SourceTexels& src() {
    if (!sourceReady) {
      source = env.inputCube() ? reference::sourceTexels(env.cube) : reference::sourceTexels(env.image);
      sourceReady = true;
    }
    return source;
  }
  void say(const std::string& s) const {
    if (progress) progress(s);
  }
};

// One level's reference values, computed on first use and kept per texel, so that a file whose sample differs from
// another's (one drawn from its own texels where the manifest lists no bright stratum, reference/level_sample.h)
// costs only the texels no file of the level asked for before.
class LevelReference {
 public:
  using Compute = std::function<Truth(const std::vector<TexelId>&)>;
  LevelReference(Context& cx, std::string label, const std::optional<std::vector<int>>& bright, Compute compute)
      : cx_(cx), label_(std::move(label)), bright_(bright), compute_(std::move(compute)) {}

  // The sample a file of the level is compared on: with the manifest's bright stratum, or one drawn from the file.
  reference::LevelSample sample(const CubeMap& file) const {
    if (bright_) return reference::levelSample(file.size, *bright_, size_t(cx_.opt.texels));
    return reference::levelSample(file, size_t(cx_.opt.texels));
  }

  Truth at(const std::vector<TexelId>& ids) {
    std::vector<TexelId> missing;
    for (const TexelId& t : ids)
      if (!known_.count(key(t))) missing.push_back(t);
    if (!missing.empty()) {
      cx_.say(label_ + ": reference on " + std::to_string(missing.size()) + " texels");
      const Truth v = compute_(missing);
      for (size_t k = 0; k < missing.size(); ++k) known_[key(missing[k])] = v[k];
    }
    Truth t;
    for (const TexelId& id : ids) t.push_back(known_.at(key(id)));
    return t;
  }

 private:
  static std::tuple<int, int, int> key(const TexelId& t) { return {t.face, t.i, t.j}; }
  Context& cx_;
  std::string label_;
  std::optional<std::vector<int>> bright_;
  Compute compute_;
  std::map<std::tuple<int, int, int>, std::array<double, 3>> known_;
};

// One check: measure fills in the error, worst texel, count and target; it passes when the error is finite and within
// the target. An exception while measuring is the check's note, and a failure.
void record(Context& cx, VerifyCheck c, const std::function<void(VerifyCheck&)>& measure) {
  try {
    measure(c);
    c.pass = std::isfinite(c.error) && c.error <= c.target;
  } catch (const std::exception& ex) {
    c.pass = false, c.note = ex.what();
  }
  cx.report.checks.push_back(c);
}

// The levels a ktx2 or dds file holds, read by envbake's own readers, decoded once per file and put back in envbake's
// frame (host/io/cube_orientation.h: each frame is its own inverse).
const std::vector<CubeMap>& containerLevels(Context& cx, const ManifestFile& f) {
  if (auto it = cx.containers.find(f.path); it != cx.containers.end()) return it->second;
  const std::string path = (cx.dir / f.path).string();
  if (*f.image_format == ImageFormat::Env) return cx.containers[f.path] = readBabylonEnv(path).levels;
  const GpuTexture t = *f.image_format == ImageFormat::Ktx2 ? readKtx2(path).texture : readDds(path).texture;
  std::vector<CubeMap> levels;
  try {
    levels = decodeCubeLevels(t);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  for (CubeMap& c : levels) c = cubeInFrame(c, frameOf(f));
  return cx.containers[f.path] = std::move(levels);
}

// The storage's own error on `count` compared texels of a level (relative to meanTruth, their mean reference
// luminance), from what the bake recorded (host/products/storage_error.h): exact for the subset sizes it recorded,
// or when every texel is compared; else bounded by the level's worst stored texel; from manifests that predate
// those fields, the whole level's relRMSE. note says which.
double storageOnTexels(const nlohmann::ordered_json& info, int texels, bool everyTexel, double meanTruth, std::string& note) {
  if (meanTruth <= 0) return 0;
  const auto* subsets = info.contains("storage_subset_rms") ? &info["storage_subset_rms"] : nullptr;
  const std::string key = std::to_string(texels);
  if (subsets && subsets->contains(key)) {
    note = "on these texels";
    return (*subsets)[key].get<double>() / meanTruth;
  }
  if (everyTexel && info.contains("storage_rms")) {
    note = "on every texel";
    return info["storage_rms"].get<double>() / meanTruth;
  }
  if (info.contains("storage_max_abs")) {
    note = "bounded by the level's worst texel (the bake recorded it on " + std::to_string(reference::kVerifySubsets[0]) +
           " and " + std::to_string(reference::kVerifySubsets[1]) + " texels)";
    return info["storage_max_abs"].get<double>() / meanTruth;
  }
  note = "the whole level's";
  return info.value("storage_rel_rmse", 0.0);
}

// Compares the level of every ktx2 and dds file of the product with its reference values. The target includes the
// storage's own error on the texels compared (storageOnTexels).
void checkContainers(Context& cx, Product product, int level, int n, LevelReference& ref, double target) {
  const int k = std::max(level, 0);
  for (const ManifestFile& f : cx.manifest.files) {
    if (f.product != product || !f.image_format || !isContainer(*f.image_format)) continue;
    VerifyCheck check;
    check.product = name(product), check.level = level, check.measure = "relRMSE";
    check.files = f.path + " level " + std::to_string(k) + " (" + f.pixel + ")";
    record(cx, check, [&](VerifyCheck& c) {
      const std::vector<CubeMap>& levels = containerLevels(cx, f);
      if (k >= int(levels.size()) || levels[k].size != n)
        throw std::runtime_error(f.path + ": holds no level " + std::to_string(k) + " of face size " + std::to_string(n));
      const reference::LevelSample sample = ref.sample(levels[k]);
      const std::vector<TexelId>& ids = sample.ids;
      double q = 0;
      std::string how = "on these texels";
      Truth stored = ref.at(ids);
      const bool env = *f.image_format == ImageFormat::Env;
      if (env) {  // RGBD PNGs, Babylon's preset: the reference as they hold it
        ReadCube rgbd;
        rgbd.ldr = true, rgbd.preset = ldrPreset(PngPreset::Babylon);
        std::tie(stored, q) =
            storedTruth(stored, sample.weight, FileGroup{ImageFormat::Png, OutputLayout::Faces, "uint8", {}}, rgbd);
      }
      const reference::TexelErrors e = reference::compareTexels(levels[k], sample, stored);
      if (!env && f.json.contains("level_info"))
        q = storageOnTexels(f.json["level_info"][k], cx.opt.texels, ids.size() == size_t(6) * n * n, e.mean_truth, how);
      c.error = e.rel_rmse, c.worst = e.max_rel_error, c.compared = ids.size();
      c.worst_at = ids.empty() ? "" : texelName(ids[e.worst]);
      c.target = target + q;
      if (q > 0) c.note = "target includes the storage's own error " + how + ", " + pct(q);
      if (e.mean_truth == 0) c.measure = "max abs", c.error = c.worst = e.max_abs_error, c.target = 1e-6;
    });
  }
}

// Compares every file group of one cube product level against its reference values.
void checkCubeLevel(Context& cx, Product product, int level, int n, LevelReference& ref, double target) {
  checkContainers(cx, product, level, n, ref, target);
  const auto groups = groupsOf(cx.manifest.files, product, level);
  if (groups.empty() && !hasContainer(cx.manifest.files, product) && !hasEnv(cx.manifest.files))
    cx.report.problems.push_back(std::string(name(product)) + (level >= 0 ? " level " + std::to_string(level) : "") +
                                 ": the manifest lists no files");
  for (const FileGroup& g : groups) {
    VerifyCheck c;
    c.product = name(product), c.level = level, c.files = g.label(), c.measure = "relRMSE";
    try {
      const ReadCube rc = readGroup(cx.dir, g, n);
      if (rc.nonfinite)
        cx.report.problems.push_back(g.label() + ": " + std::to_string(rc.nonfinite) + " non-finite values");
      if (!rc.comparable) {
        cx.report.notes.push_back(g.label() + ": a lat-long resample of the cube; checked for finite values only");
        continue;
      }
      const reference::LevelSample sample = ref.sample(rc.cube);
      const std::vector<TexelId>& ids = sample.ids;
      const auto [t, q] = storedTruth(ref.at(ids), sample.weight, g, rc);
      const reference::TexelErrors e = reference::compareTexels(rc.cube, sample, t);
      c.error = e.rel_rmse, c.worst = e.max_rel_error, c.compared = ids.size();
      c.worst_at = ids.empty() ? "" : texelName(ids[e.worst]);
      c.target = target + q;
      if (q > 0) c.note = "target includes the storage's own error " + pct(q);
      if (e.mean_truth == 0) {  // a black map: relative errors say nothing
        c.measure = "max abs", c.error = c.worst = e.max_abs_error, c.target = 1e-6;
      }
      c.pass = std::isfinite(c.error) && c.error <= c.target;
    } catch (const std::exception& ex) {
      c.pass = false, c.note = ex.what();
    }
    cx.report.checks.push_back(c);
  }
}

void checkDroppedLevel(Context& cx, const ManifestDroppedLevel& d, int lastFaceSize);

void checkSpecular(Context& cx) {
  const ManifestSpecular& sp = *cx.manifest.products.specular;
  for (const ManifestLevel& lv : sp.levels) {
    const int level = lv.level, n = lv.face_size;
    const double alpha = lv.alpha;
    LevelReference ref(cx, "specular level " + std::to_string(level), lv.sample_bright_texels, [&cx, n, alpha](const std::vector<TexelId>& ids) {
      if (alpha == 0 && cx.env.inputCube()) return reference::boxFilteredTexels(cx.env.cube, n, ids);
      if (alpha == 0) return reference::boxFilteredTexels(cx.env.image, n, ids);
      return reference::prefilteredTexels(cx.src(), n, alpha, ids);
    });
    checkCubeLevel(cx, Product::Specular, level, n, ref, sp.error_target);
  }
  for (const ManifestDroppedLevel& d : sp.dropped)
    for (const ManifestLevel& lv : sp.levels)
      if (lv.level == d.read_from) checkDroppedLevel(cx, d, lv.face_size);
}

// A level levels: auto dropped: each file group of the last level stored, read at the dropped level's texel centres
// (seamless bilinear, as a GPU clamping lod reads its last mip), against the dropped level's reference.
void checkDroppedLevel(Context& cx, const ManifestDroppedLevel& d, int lastFaceSize) {
  const int n = d.face_size;
  const double alpha = d.alpha;
  LevelReference ref(cx, "specular level " + std::to_string(d.level) + " (dropped)", std::nullopt,
                     [&cx, n, alpha](const std::vector<TexelId>& ids) {
                       return reference::prefilteredTexels(cx.src(), n, alpha, ids);
                     });
  for (const FileGroup& g : groupsOf(cx.manifest.files, Product::Specular, d.read_from)) {
    VerifyCheck check;
    check.product = "specular", check.level = d.level, check.measure = "relRMSE";
    check.files = g.label() + " read as level " + std::to_string(d.level);
    record(cx, check, [&](VerifyCheck& c) {
      const ReadCube rc = readGroup(cx.dir, g, lastFaceSize);
      if (!rc.comparable) throw std::runtime_error("a lat-long resample of the cube: not read as a dropped level");
      const CubeMap read = readAtTexelCentres(rc.cube, n);
      const reference::LevelSample sample = ref.sample(read);
      const auto [t, q] = storedTruth(ref.at(sample.ids), sample.weight, g, rc);
      const reference::TexelErrors e = reference::compareTexels(read, sample, t);
      c.error = e.rel_rmse, c.worst = e.max_rel_error, c.compared = sample.ids.size();
      c.worst_at = sample.ids.empty() ? "" : texelName(sample.ids[e.worst]);
      c.target = cx.manifest.products.specular->error_target + q;
      c.note = "levels: auto dropped it; read from level " + std::to_string(d.read_from);
    });
  }
}

void checkIrradiance(Context& cx) {
  const ManifestIrradiance& ir = *cx.manifest.products.irradiance;
  if (ir.cube_written) {  // irradiance.form may have written SH9 alone
    const int n = ir.cube_size;
    // The cosine lobe is the GGX lobe at alpha 1 (host/stages/irradiance.h), and the reference normalises by the same
    // sum.
    LevelReference ref(cx, "irradiance", ir.sample_bright_texels, [&cx, n](const std::vector<TexelId>& ids) {
      return reference::prefilteredTexels(cx.src(), n, 1.0, ids);
    });
    checkCubeLevel(cx, Product::Irradiance, -1, n, ref, ir.error_target);
  }

  if (!ir.sh9_irradiance) return;
  VerifyCheck sh;
  sh.product = "sh9", sh.files = "manifest: sh9.irradiance", sh.measure = "max rel";
  record(cx, sh, [&](VerifyCheck& c) {
    const auto L = reference::projectSh9(cx.src());
    const auto& E = *ir.sh9_irradiance;
    double scale = 0, worst = 0;
    for (int ch = 0; ch < 3; ++ch) scale = std::max(scale, std::fabs(sh9CosineFactor(0) * L[0][ch]));
    for (int b = 0; b < 9; ++b)
      for (int ch = 0; ch < 3; ++ch) {
        const double d = std::fabs(E[b][ch] - sh9CosineFactor(b) * L[b][ch]);
        if (d > worst) worst = d, c.worst_at = "E[" + std::to_string(b) + "]." + "rgb"[ch];
      }
    c.error = c.worst = scale > 0 ? worst / scale : worst;
    c.target = 1e-3;
    c.compared = 27;
  });
}

// The DFG table of an image file, or of a 2D KTX2 (decoded: RGB, B = 0).
ImagePixels dfgPixels(const fs::path& path, const ManifestFile& f) {
  if (f.image_format != ImageFormat::Ktx2) return readImagePixels(path.string());
  const GpuTexture t = readKtx2(path.string()).texture;
  if (t.faces != 1 || t.images.empty()) throw std::runtime_error(path.string() + ": not a 2D texture");
  ImagePixels p;
  p.width = t.width, p.height = t.height, p.channels = 3;
  p.f = decodeImage(t.pixel, t.images[0][0], t.width, t.height);
  return p;
}

void checkDfg(Context& cx) {
  const ManifestDfg& d = *cx.manifest.products.dfg;
  const int size = d.size;
  const bool ms = d.multiscatter;
  const double target = d.error_target;
  // The four corners and a stratified grid of up to 8 x 8 texels.
  std::vector<std::pair<int, int>> ids{{0, 0}, {size - 1, 0}, {0, size - 1}, {size - 1, size - 1}};
  const int g = std::min(size, 8);
  for (int y = 0; y < g; ++y)
    for (int x = 0; x < g; ++x) ids.push_back({(2 * x + 1) * size / (2 * g), (2 * y + 1) * size / (2 * g)});
  cx.say("dfg: reference on " + std::to_string(ids.size()) + " texels");
  std::vector<std::array<double, 2>> truth;
  for (auto [i, j] : ids) truth.push_back(reference::dfgTexel((i + 0.5) / size, (j + 0.5) / size, ms));
  for (const ManifestFile& f : cx.manifest.files) {
    if (f.product != Product::Dfg) continue;
    VerifyCheck check;
    check.product = "dfg", check.files = f.path + " (" + f.pixel + ")", check.measure = "max abs";
    record(cx, check, [&](VerifyCheck& c) {
      const ImagePixels p = dfgPixels(cx.dir / f.path, f);
      if (p.width != size || p.height != size || p.channels < 2) throw std::runtime_error(c.files + ": not a " + std::to_string(size) + "^2 table of 2+ channels");
      if (size_t k = countNonfinite(p.f)) cx.report.problems.push_back(c.files + ": " + std::to_string(k) + " non-finite values");
      for (size_t k = 0; k < ids.size(); ++k) {
        const auto [i, j] = ids[k];
        for (int ch = 0; ch < 2; ++ch) {
          const double e = std::fabs(p.f[(size_t(j) * size + i) * p.channels + ch] - truth[k][ch]);
          if (!(e <= c.error)) c.error = e, c.worst_at = "(" + std::to_string(i) + ", " + std::to_string(j) + ") " + "RG"[ch];
        }
      }
      c.worst = c.error;
      c.compared = ids.size();
      c.target = target + (f.pixel == "uint16" ? 0.5 / 65535 : f.json.value("storage_max_abs", 0.0));
    });
  }
}

// One exported CDF array against the reference's: max abs difference (relative to the largest value for the pdf).
void checkCdfArray(Context& cx, const std::map<std::string, std::string>& paths, const std::string& array,
                   const std::vector<double>& want, bool relative) {
  VerifyCheck check;
  check.product = "cdf", check.files = paths.count(array) ? paths.at(array) : "cdf/" + array + ".exr";
  check.measure = relative ? "max rel" : "max abs";
  record(cx, check, [&](VerifyCheck& c) {
    if (!paths.count(array)) throw std::runtime_error("the manifest lists no " + array + " array");
    const ImagePixels p = readImagePixels((cx.dir / paths.at(array)).string());
    if (size_t(p.width) * p.height != want.size())
      throw std::runtime_error(c.files + ": " + std::to_string(p.width) + "x" + std::to_string(p.height) +
                               " values, the reference has " + std::to_string(want.size()));
    if (size_t k = countNonfinite(p.f)) cx.report.problems.push_back(c.files + ": " + std::to_string(k) + " non-finite values");
    double scale = 1;
    if (relative) scale = std::max(1e-300, *std::max_element(want.begin(), want.end()));
    for (size_t k = 0; k < want.size(); ++k) {
      const double e = std::fabs(p.f[k * p.channels] - want[k]) / scale;
      if (!(e <= c.error)) c.error = e, c.worst_at = "(" + std::to_string(k % p.width) + ", " + std::to_string(k / p.width) + ")";
    }
    c.worst = c.error, c.compared = want.size(), c.target = 1e-5;
  });
}

// The alias table: the probability it draws each texel with, against the reference's.
void checkAliasTable(Context& cx, const std::map<std::string, std::string>& paths,
                     const reference::CdfReference& ref) {
  VerifyCheck check;
  check.product = "cdf", check.files = paths.at("alias_probability") + " + alias_index", check.measure = "max rel";
  record(cx, check, [&](VerifyCheck& c) {
    const ImagePixels pr = readImagePixels((cx.dir / paths.at("alias_probability")).string());
    const ImagePixels ix = readImagePixels((cx.dir / paths.at("alias_index")).string(), SampleRead::U32);
    const size_t N = ref.probability.size();
    if (pr.f.size() != N || ix.u32.size() != N) throw std::runtime_error("alias tables are not " + std::to_string(N) + " texels");
    // Texel k is drawn with probability (keep_k + sum over j aliased to k of (1 - keep_j)) / N.
    std::vector<double> q(N, 0.0);
    for (size_t j = 0; j < N; ++j) {
      q[j] += pr.f[j] / N;
      if (ix.u32[j] >= N) throw std::runtime_error("alias_index texel " + std::to_string(j) + " points outside the table");
      q[ix.u32[j]] += (1.0 - pr.f[j]) / N;
    }
    const double scale = std::max(1e-300, *std::max_element(ref.probability.begin(), ref.probability.end()));
    for (size_t k = 0; k < N; ++k) {
      const double e = std::fabs(q[k] - ref.probability[k]) / scale;
      if (!(e <= c.error)) c.error = e, c.worst_at = "texel " + std::to_string(k);
    }
    c.worst = c.error, c.compared = N, c.target = 1e-4;
  });
}

void checkCdf(Context& cx) {
  const ManifestCdf& cd = *cx.manifest.products.cdf;
  cx.say("cdf: reference tables " + std::to_string(cd.width) + "x" + std::to_string(cd.width / 2));
  const reference::CdfReference ref = reference::cdfTables(cdfGrid(cx.env.image, cd.width), cd.mis_compensation);
  std::map<std::string, std::string> paths;
  for (const ManifestFile& f : cx.manifest.files)
    if (f.product == Product::Cdf && f.image_format == ImageFormat::Exr) paths[f.array] = f.path;
  checkCdfArray(cx, paths, "conditional", ref.conditional, false);
  checkCdfArray(cx, paths, "marginal", ref.marginal, false);
  // pdf over (u, v) = probability * W * H.
  std::vector<double> pdf(ref.probability.size());
  for (size_t k = 0; k < pdf.size(); ++k) pdf[k] = ref.probability[k] * ref.width * ref.height;
  checkCdfArray(cx, paths, "pdf", pdf, true);
  if (paths.count("alias_probability") && paths.count("alias_index")) checkAliasTable(cx, paths, ref);
}
}  // namespace

namespace {

// The input as the bake saw it, resolved as the bake resolves it (host/stages/environment.h). False when the input's
// content is not the baked one's: then nothing can be compared (the report says why).
bool resolveInput(Context& cx, const fs::path& mpath) {
  const ManifestInput& in = cx.manifest.input;
  InputSpec spec;
  std::unique_ptr<ClRuntime> cl;
  if (in.procedural) {
    cx.say("input: regenerating the procedural map on the OpenCL device");
    cl = std::make_unique<ClRuntime>(cx.opt.device);
    spec.is_procedural = true;
    spec.procedural = *in.procedural;
  } else {
    spec.path = cx.opt.input.empty() ? in.path.value_or("") : cx.opt.input;
    if (spec.path.empty()) throw VerifyError(mpath.string() + ": input.path is empty");
    spec.layout = in.layout;
    spec.scale = in.scale;
    std::string h;
    try {
      h = inputContentHash(spec);
    } catch (const std::exception& e) {
      throw VerifyError(std::string(e.what()) + (cx.opt.input.empty() ? " (pass --input PATH if it moved)" : ""));
    }
    if (h != in.sha256) {
      cx.report.problems.push_back(spec.path + ": its content (sha256 " + h.substr(0, 12) +
                                   "...) is not the baked input's (" + in.sha256.substr(0, 12) +
                                   "...): nothing can be compared");
      return false;
    }
    cx.say("input: loading " + spec.path);
  }
  cx.env = resolveEnvironment(cl.get(), spec, in.rotation_deg, 0);
  if (in.procedural && sha256Bytes(cx.env.image.rgb.data(), cx.env.image.rgb.size() * sizeof(float)) != in.sha256)
    cx.report.notes.push_back("the regenerated procedural map's texels differ from the baked one's (another device's "
                              "rounding): the reference is of the regenerated map");
  return true;
}

Manifest manifestOf(const fs::path& mpath) {
  try {
    return readManifest(mpath.string());
  } catch (const ManifestError& e) {
    throw VerifyError(e.what());
  }
}

}  // namespace

VerifyReport verifyBake(const std::string& jobDir, const VerifyOptions& opt,
                        const std::function<void(const std::string&)>& progress) {
  fs::path dir = jobDir, mpath = dir / "manifest.json";
  if (fs::is_regular_file(dir)) mpath = dir, dir = dir.parent_path();
  if (!fs::is_regular_file(mpath)) throw VerifyError(mpath.string() + ": no manifest (is " + jobDir + " a job's output folder?)");
  VerifyReport report;
  report.job_dir = dir.string();
  Context cx{dir, manifestOf(mpath), {}, {}, false, opt, report, progress, {}};
  for (const ManifestFile& f : cx.manifest.files)
    if (!fs::is_regular_file(dir / f.path)) report.problems.push_back(f.path + ": listed in the manifest but missing");
  if (!resolveInput(cx, mpath)) return report;
  const ManifestProducts& p = cx.manifest.products;
  if (p.specular) checkSpecular(cx);
  if (p.irradiance) checkIrradiance(cx);
  if (p.dfg) checkDfg(cx);
  if (p.cdf) checkCdf(cx);
  return report;
}

}  // namespace envbake
