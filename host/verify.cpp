#include "verify.h"

#include <Imath/half.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "bake.h"
#include "cdf.h"
#include "cmgen_levels.h"
#include "conventions.h"
#include "cube_pyramid.h"
#include "exr_writer.h"
#include "file_reading.h"
#include "image_reader.h"
#include "image_writers.h"
#include "ldr_encoding.h"
#include "map_loader.h"
#include "opencl_runtime.h"
#include "procedural.h"
#include "reference/cdf.h"
#include "reference/dfg.h"
#include "reference/resample.h"
#include "reference/sh9.h"
#include "reference/specular.h"
#include "sha256.h"

namespace envbake {

namespace fs = std::filesystem;
using json = nlohmann::json;
using reference::TexelId;
using Truth = std::vector<std::array<double, 3>>;

bool VerifyReport::ok() const {
  if (!problems.empty()) return false;
  for (const VerifyCheck& c : checks)
    if (!c.pass) return false;
  return true;
}

namespace {

json readJson(const fs::path& p) {
  std::string text;
  try {
    text = readFileBytes(p.string());
  } catch (const std::exception& e) {
    throw VerifyError(e.what());
  }
  try {
    return json::parse(text);
  } catch (const std::exception& e) {
    throw VerifyError(p.string() + ": not valid JSON: " + e.what());
  }
}

// A closed choice read back from the manifest (host/settings_enums.h); an unknown name is not envbake's.
template <NamedEnum E>
E manifestChoice(const json& j, const char* key, const std::string& fallback) {
  const std::string v = j.value(key, fallback);
  if (const std::optional<E> e = parseName<E>(v)) return *e;
  throw VerifyError(std::string("manifest: ") + key + " '" + v + "' is not a name envbake writes");
}

Rgb rgbOf(const json& a) { return {a.at(0).get<float>(), a.at(1).get<float>(), a.at(2).get<float>()}; }

ProceduralSpec proceduralFromJson(const json& j) {
  ProceduralSpec p;
  p.kind = manifestChoice<ProceduralKind>(j, "procedural", "");
  p.width = j.at("width").get<int>();
  if (p.kind == ProceduralKind::Sky) {
    p.zenith = rgbOf(j.at("zenith"));
    p.horizon = rgbOf(j.at("horizon"));
    p.ground = rgbOf(j.at("ground"));
    p.sun_radiance = rgbOf(j.at("sun_radiance"));
    p.sun_elevation_deg = j.at("sun_elevation_deg").get<double>();
    p.sun_azimuth_deg = j.at("sun_azimuth_deg").get<double>();
    p.sun_diameter_deg = j.at("sun_diameter_deg").get<double>();
  } else {
    p.value = rgbOf(j.at("value"));
    if (p.kind == ProceduralKind::Point) {
      p.background = rgbOf(j.at("background"));
      p.elevation_deg = j.at("elevation_deg").get<double>();
      p.azimuth_deg = j.at("azimuth_deg").get<double>();
    }
  }
  return p;
}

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
  std::vector<json> entries;
  std::string label() const {
    std::string p = entries.front().value("path", "");
    if (layout == OutputLayout::Faces && entries.size() > 1) {
      const std::string suffix = std::string(faceFileSuffix(0));
      const size_t at = p.rfind(suffix + ".");
      if (at != std::string::npos) p = p.substr(0, at) + "{face}" + p.substr(at + suffix.size());
    }
    return p + " (" + pixel + ")";
  }
};

std::vector<FileGroup> groupsOf(const json& files, const std::string& product, int level) {
  std::map<std::string, FileGroup> groups;
  std::vector<std::string> order;
  for (const json& f : files) {
    if (f.value("product", "") != product) continue;
    if (level >= 0 && f.value("level", -1) != level) continue;
    const std::optional<ImageFormat> fmt = parseName<ImageFormat>(f.value("format", ""));
    if (!fmt) continue;  // e.g. sh9.txt
    std::optional<OutputLayout> layout = parseName<OutputLayout>(f.value("layout", ""));
    if (f.contains("face") || !layout) layout = OutputLayout::Faces;
    const std::string key = f.value("format", "") + "|" + name(*layout) + "|" + f.value("pixel", "") + "|" +
                            f.value("preset", "") + "|" + std::to_string(f.value("range", 0.0));
    if (!groups.count(key)) {
      order.push_back(key);
      groups[key] = FileGroup{*fmt, *layout, f.value("pixel", ""), {}};
    }
    groups[key].entries.push_back(f);
  }
  std::vector<FileGroup> out;
  for (const auto& k : order) out.push_back(groups[k]);
  return out;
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
    const ImagePixels p = readImagePixels((dir / g.entries.front().value("path", "")).string());
    r.nonfinite = countNonfinite(p.f);
    r.comparable = false;
    return r;
  }
  if (g.layout == OutputLayout::Strip) {
    const std::string path = (dir / g.entries.front().value("path", "")).string();
    const ImagePixels raw = readImagePixels(path);
    r.nonfinite = countNonfinite(raw.f);
    LoadedMap m = loadMap(path, LoadOptions{InputLayout::Strip, 1.0});
    r.cube = std::move(m.cube);
    if (r.cube.size != n) throw std::runtime_error(path + ": face size " + std::to_string(r.cube.size) + ", manifest says " + std::to_string(n));
    return r;
  }
  r.cube = CubeMap(n);
  std::array<bool, 6> have{};
  for (const json& e : g.entries) {
    const std::string face = e.value("face", "");
    int fi = -1;
    for (int k = 0; k < 6; ++k)
      if (face == faceName(k)) fi = k;
    const std::string path = (dir / e.value("path", "")).string();
    if (fi < 0) throw std::runtime_error(path + ": face '" + face + "' is not one of +X .. -Z");
    std::vector<float> rgb(size_t(n) * n * 3);
    if (g.format == ImageFormat::Png) {
      const ImagePixels p = readImagePixels(path, OIIO::TypeDesc::UINT8);
      if (p.width != n || p.height != n || p.channels != 4)
        throw std::runtime_error(path + ": expected " + std::to_string(n) + "x" + std::to_string(n) + " RGBA");
      r.preset = ldrCustomPreset(manifestChoice<LdrEncoding>(e, "encoding", "rgbm"), e.value("range", 1.0), e.value("gamma", 1.0));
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
  return r;
}

// The reference as the file can hold it, and that storage's own error on these texels (relRMSE of the stored
// reference against the reference): half rounds and clamps at 65504; RGBM / RGBD quantise and clip at the top;
// RGBE keeps 8-bit mantissas.
std::pair<Truth, double> storedTruth(const Truth& truth, const FileGroup& g, const ReadCube& rc) {
  Truth t = truth;
  double se = 0, sy = 0;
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
      se += (yd - y) * (yd - y), sy += y;
    }
  } else if (g.format == ImageFormat::Exr && parseName<ExrPixel>(g.pixel) == ExrPixel::Half) {
    for (auto& c : t) {
      for (double& x : c) x = std::min(x, double(kHalfMax));
      const double yc = luminance(c[0], c[1], c[2]);
      const double yh = luminance(float(Imath::half(float(c[0]))), float(Imath::half(float(c[1]))),
                                  float(Imath::half(float(c[2]))));
      se += (yh - yc) * (yh - yc), sy += yc;
    }
  } else if (g.format == ImageFormat::Hdr) {  // RGBE
    for (const auto& c : t) {
      float v[3] = {float(c[0]), float(c[1]), float(c[2])};
      rgbeRound(v);
      const double y = luminance(c[0], c[1], c[2]), yq = luminance(v[0], v[1], v[2]);
      se += (yq - y) * (yq - y), sy += y;
    }
  }
  const double q = sy > 0 ? std::sqrt(se / t.size()) / (sy / t.size()) : 0;
  return {t, q};
}

std::string texelName(const TexelId& t) {
  return std::string(faceName(t.face)) + " (" + std::to_string(t.i) + ", " + std::to_string(t.j) + ")";
}

struct Context {
  fs::path dir;
  json manifest;
  EquirectImage img;
  CubeMap native;                 // the input cube, when it came as one and nothing turned it
  reference::SourceTexels source;  // built on first use
  bool sourceReady = false;
  const VerifyOptions& opt;
  VerifyReport& report;
  const std::function<void(const std::string&)>& progress;

  const reference::SourceTexels& src() {
    if (!sourceReady) {
      source = native.size > 0 ? reference::sourceTexels(native) : reference::sourceTexels(img);
      sourceReady = true;
    }
    return source;
  }
  void say(const std::string& s) const {
    if (progress) progress(s);
  }
};

// Compares every file group of one cube product level against its reference values.
void checkCubeLevel(Context& cx, const std::string& product, int level, int n, const std::vector<TexelId>& ids,
                    const Truth& truth, double target) {
  const auto groups = groupsOf(cx.manifest.at("files"), product, level);
  if (groups.empty()) cx.report.problems.push_back(product + (level >= 0 ? " level " + std::to_string(level) : "") + ": the manifest lists no files");
  for (const FileGroup& g : groups) {
    VerifyCheck c;
    c.product = product, c.level = level, c.files = g.label(), c.measure = "relRMSE";
    try {
      const ReadCube rc = readGroup(cx.dir, g, n);
      if (rc.nonfinite)
        cx.report.problems.push_back(g.label() + ": " + std::to_string(rc.nonfinite) + " non-finite values");
      if (!rc.comparable) {
        cx.report.notes.push_back(g.label() + ": a lat-long resample of the cube; checked for finite values only");
        continue;
      }
      const auto [t, q] = storedTruth(truth, g, rc);
      const reference::TexelErrors e = reference::compareTexels(rc.cube, ids, t);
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

void checkSpecular(Context& cx) {
  const json& sp = cx.manifest["products"]["specular"];
  const double target = sp.value("error_target", 0.01);
  for (const json& lv : sp.at("levels")) {
    const int level = lv.at("level").get<int>(), n = lv.at("face_size").get<int>();
    const double alpha = lv.at("alpha").get<double>();
    const auto ids = reference::texelSubset(n, size_t(cx.opt.texels), 16);
    cx.say("specular level " + std::to_string(level) + ": reference on " + std::to_string(ids.size()) + " texels");
    Truth truth;
    if (alpha == 0 && cx.native.size > 0 && cx.native.size % n == 0) {
      const CubeMap box = downsampleCube(cx.native, n);
      for (const auto& t : ids) {
        const float* p = box.at(t.face, t.i, t.j);
        truth.push_back({p[0], p[1], p[2]});
      }
    } else if (alpha == 0) {
      truth = reference::boxFilteredTexels(cx.img, n, ids);
    } else {
      truth = reference::prefilteredTexels(cx.src(), n, alpha, ids);
    }
    checkCubeLevel(cx, "specular", level, n, ids, truth, target);
  }
}

void checkIrradiance(Context& cx) {
  const json& ir = cx.manifest["products"]["irradiance"];
  const int n = ir.at("cube_size").get<int>();
  const auto ids = reference::texelSubset(n, size_t(cx.opt.texels), 16);
  cx.say("irradiance: reference on " + std::to_string(ids.size()) + " texels");
  // The cosine lobe is the GGX lobe at alpha 1 (host/irradiance.h), and the reference normalises by the same sum.
  const Truth truth = reference::prefilteredTexels(cx.src(), n, 1.0, ids);
  checkCubeLevel(cx, "irradiance", -1, n, ids, truth, ir.value("error_target", 0.01));

  if (!ir.contains("sh9")) return;
  VerifyCheck c;
  c.product = "sh9", c.files = "manifest: sh9.irradiance", c.measure = "max rel";
  try {
    const auto L = reference::projectSh9(cx.src());
    const double A[9] = {kPi, 2 * kPi / 3, 2 * kPi / 3, 2 * kPi / 3, kPi / 4, kPi / 4, kPi / 4, kPi / 4, kPi / 4};
    const json& E = ir["sh9"].at("irradiance");
    double scale = 0, worst = 0;
    for (int ch = 0; ch < 3; ++ch) scale = std::max(scale, std::fabs(A[0] * L[0][ch]));
    for (int b = 0; b < 9; ++b)
      for (int ch = 0; ch < 3; ++ch) {
        const double d = std::fabs(E.at(b).at(ch).get<double>() - A[b] * L[b][ch]);
        if (d > worst) worst = d, c.worst_at = "E[" + std::to_string(b) + "]." + "rgb"[ch];
      }
    c.error = c.worst = scale > 0 ? worst / scale : worst;
    c.target = 1e-3;
    c.compared = 27;
    c.pass = std::isfinite(c.error) && c.error <= c.target;
  } catch (const std::exception& ex) {
    c.note = ex.what();
  }
  cx.report.checks.push_back(c);
}

void checkDfg(Context& cx) {
  const json& d = cx.manifest["products"]["dfg"];
  const int size = d.at("size").get<int>();
  const bool ms = d.value("variant", "") == "multiscatter";
  const double target = d.contains("error") ? d["error"].value("error_target", 1e-3) : 1e-3;
  // The four corners and a stratified grid of up to 8 x 8 texels.
  std::vector<std::pair<int, int>> ids{{0, 0}, {size - 1, 0}, {0, size - 1}, {size - 1, size - 1}};
  const int g = std::min(size, 8);
  for (int y = 0; y < g; ++y)
    for (int x = 0; x < g; ++x) ids.push_back({(2 * x + 1) * size / (2 * g), (2 * y + 1) * size / (2 * g)});
  cx.say("dfg: reference on " + std::to_string(ids.size()) + " texels");
  std::vector<std::array<double, 2>> truth;
  for (auto [i, j] : ids) truth.push_back(reference::dfgTexel((i + 0.5) / size, (j + 0.5) / size, ms));
  for (const json& f : cx.manifest.at("files")) {
    if (f.value("product", "") != "dfg") continue;
    VerifyCheck c;
    c.product = "dfg", c.files = f.value("path", "") + " (" + f.value("pixel", "") + ")", c.measure = "max abs";
    try {
      const ImagePixels p = readImagePixels((cx.dir / f.value("path", "")).string());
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
      c.target = target + (f.value("pixel", "") == "uint16" ? 0.5 / 65535 : 0.0);
      c.pass = std::isfinite(c.error) && c.error <= c.target;
    } catch (const std::exception& ex) {
      c.note = ex.what();
    }
    cx.report.checks.push_back(c);
  }
}

void checkCdf(Context& cx) {
  const json& cd = cx.manifest["products"]["cdf"];
  const int width = cd.at("width").get<int>();
  const bool compensated = cd.contains("mis_compensation") ? cd["mis_compensation"].get<bool>()
                                                           : cd.value("weight", "").rfind("max(max(Y", 0) == 0;
  cx.say("cdf: reference tables " + std::to_string(width) + "x" + std::to_string(width / 2));
  const reference::CdfReference ref = reference::cdfTables(cdfGrid(cx.img, width), compensated);
  std::map<std::string, std::string> paths;
  for (const json& f : cx.manifest.at("files"))
    if (f.value("product", "") == "cdf" && f.value("format", "") == "exr") paths[f.value("array", "")] = f.value("path", "");
  auto check = [&](const std::string& array, const std::vector<double>& want, bool relative) {
    VerifyCheck c;
    c.product = "cdf", c.files = paths.count(array) ? paths[array] : "cdf/" + array + ".exr";
    c.measure = relative ? "max rel" : "max abs";
    try {
      if (!paths.count(array)) throw std::runtime_error("the manifest lists no " + array + " array");
      const ImagePixels p = readImagePixels((cx.dir / paths[array]).string());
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
      c.pass = std::isfinite(c.error) && c.error <= c.target;
    } catch (const std::exception& ex) {
      c.note = ex.what();
    }
    cx.report.checks.push_back(c);
  };
  check("conditional", ref.conditional, false);
  check("marginal", ref.marginal, false);
  // pdf over (u, v) = probability * W * H.
  std::vector<double> pdf(ref.probability.size());
  for (size_t k = 0; k < pdf.size(); ++k) pdf[k] = ref.probability[k] * ref.width * ref.height;
  check("pdf", pdf, true);
  if (paths.count("alias_probability") && paths.count("alias_index")) {
    VerifyCheck c;
    c.product = "cdf", c.files = paths["alias_probability"] + " + alias_index", c.measure = "max rel";
    try {
      const ImagePixels pr = readImagePixels((cx.dir / paths["alias_probability"]).string());
      const ImagePixels ix = readImagePixels((cx.dir / paths["alias_index"]).string(), OIIO::TypeDesc::UINT32);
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
      c.pass = std::isfinite(c.error) && c.error <= c.target;
    } catch (const std::exception& ex) {
      c.note = ex.what();
    }
    cx.report.checks.push_back(c);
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
  Context cx{dir, readJson(mpath), {}, {}, {}, false, opt, report, progress};
  const json& m = cx.manifest;
  if (m.value("format_version", 0) != 1)
    throw VerifyError(mpath.string() + ": format_version " + m.value("format_version", json(nullptr)).dump() +
                      " (this envbake reads 1)");
  if (!m.contains("files") || !m.contains("input") || !m.contains("products"))
    throw VerifyError(mpath.string() + ": lacks files, input or products");

  // Every listed file exists.
  for (const json& f : m["files"])
    if (!fs::is_regular_file(dir / f.value("path", ""))) report.problems.push_back(f.value("path", "?") + ": listed in the manifest but missing");

  // The input, as the bake saw it.
  const json& in = m["input"];
  std::unique_ptr<ClRuntime> cl;
  if (in.contains("procedural") && !in["procedural"].is_null()) {
    cx.say("input: regenerating the procedural map on the OpenCL device");
    cl = std::make_unique<ClRuntime>(opt.device);
    cx.img = generateProcedural(*cl, proceduralFromJson(in["procedural"]));
    sanitise(cx.img.rgb);
    const std::string h = sha256Bytes(cx.img.rgb.data(), cx.img.rgb.size() * sizeof(float));
    if (h != in.value("sha256", ""))
      report.notes.push_back("the regenerated procedural map's texels differ from the baked one's (another device's "
                             "rounding): the reference is of the regenerated map");
  } else {
    const std::string path = opt.input.empty() ? in.value("path", "") : opt.input;
    if (path.empty()) throw VerifyError(mpath.string() + ": input.path is empty");
    Job j;
    j.input.path = path;
    std::string h;
    try {
      h = inputContentHash(j);
    } catch (const std::exception& e) {
      throw VerifyError(std::string(e.what()) + (opt.input.empty() ? " (pass --input PATH if it moved)" : ""));
    }
    if (h != in.value("sha256", "")) {
      report.problems.push_back(path + ": its content (sha256 " + h.substr(0, 12) + "...) is not the baked input's (" +
                                in.value("sha256", "").substr(0, 12) + "...): nothing can be compared");
      return report;
    }
    cx.say("input: loading " + path);
    LoadedMap lm = loadMap(path, LoadOptions{manifestChoice<InputLayout>(in, "layout", "auto"), in.value("scale", 1.0)});
    cx.img = std::move(lm.image);
    cx.native = std::move(lm.cube);
  }
  if (in.contains("yaw_deg")) cx.img.yaw_deg += in["yaw_deg"].value("rotation_deg", 0.0);
  if (cx.img.yaw_deg != 0) cx.native = CubeMap();  // a turned cube input was baked through its equirect

  const json& p = m["products"];
  if (p.contains("specular")) checkSpecular(cx);
  if (p.contains("irradiance")) checkIrradiance(cx);
  if (p.contains("dfg")) checkDfg(cx);
  if (p.contains("cdf")) checkCdf(cx);
  return report;
}

}  // namespace envbake
