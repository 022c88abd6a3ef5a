#include "bake.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "atomic_file.h"
#include "conventions.h"
#include "cdf.h"
#include "cube_writer.h"
#include "dfg.h"
#include "gltf_light.h"
#include "irradiance.h"
#include "exr_writer.h"
#include "map_loader.h"
#include "map_stats.h"
#include "preview.h"
#include "procedural.h"
#include "specular.h"
#include "sha256.h"

namespace envbake {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

constexpr int kFormatVersion = 1;

namespace {

struct Stopwatch {
  std::chrono::steady_clock::time_point t = std::chrono::steady_clock::now();
  double lapMs() {
    auto now = std::chrono::steady_clock::now();
    double ms = std::chrono::duration<double, std::milli>(now - t).count();
    t = now;
    return ms;
  }
};

// Floats as the shortest decimal that reads back to the same float (0.45f is 0.45, not 0.449999988).
double shortest(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  for (int digits = 1; digits <= 9; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtof(buf, nullptr) == v) break;
  }
  return std::strtod(buf, nullptr);
}
json rgbJson(const Rgb& c) { return json::array({shortest(c[0]), shortest(c[1]), shortest(c[2])}); }

json proceduralJson(const ProceduralSpec& p) {
  json j{{"procedural", name(p.kind)}, {"width", p.width}};
  if (p.kind == ProceduralKind::Sky) {
    j["zenith"] = rgbJson(p.zenith);
    j["horizon"] = rgbJson(p.horizon);
    j["ground"] = rgbJson(p.ground);
    j["sun_radiance"] = rgbJson(p.sun_radiance);
    j["sun_elevation_deg"] = p.sun_elevation_deg;
    j["sun_azimuth_deg"] = p.sun_azimuth_deg;
    j["sun_diameter_deg"] = p.sun_diameter_deg;
  } else if (p.kind == ProceduralKind::Constant) {
    j["value"] = rgbJson(p.value);
  } else {
    j["value"] = rgbJson(p.value);
    j["background"] = rgbJson(p.background);
    j["elevation_deg"] = p.elevation_deg;
    j["azimuth_deg"] = p.azimuth_deg;
  }
  return j;
}

json levelJson(const SpecularLevel& lv, const MapStats& st, const SpecularChain& chain) {
  const LevelPlan& p = lv.plan;
  json j{{"level", p.level}, {"face_size", p.face_size}, {"roughness", p.roughness}, {"alpha", p.alpha},
         {"method", name(p.method)}};
  if (p.method == LevelMethod::Footprint) {
    const double e = cubeEnergy(lv.cube);
    j["method_detail"] = chain.level0_method;
    j["samples"] = nullptr;
    j["source_refinement"] = chain.resample.refine;
    j["error"] = {{"energy_relative_error", st.energy > 0 ? e / st.energy - 1.0 : 0.0},
                  {"note", "against the brute-force box filter: measured by tests/resample_test.cpp"}};
  } else {
    if (p.method == LevelMethod::Fis) {
      j["method_detail"] = "filtered importance sampling of the remainder's pyramid + exact bright texels";
      j["samples"] = p.samples;
      j["lod_bias"] = p.lod_bias;
    } else {
      j["method_detail"] = "quadrature over every texel of one pyramid level of the remainder + exact bright texels";
      j["samples"] = 6 * p.quadrature_face_size * p.quadrature_face_size;
      j["quadrature_face_size"] = p.quadrature_face_size;
    }
    j["error"] = {{"estimated_rel_rmse", p.estimated_error}, {"basis", p.why}};
  }
  j["kernel_ms"] = lv.kernel_ms;
  return j;
}

}  // namespace

namespace {
json settingsJson(const Job& job) {
  json f = json::array();
  for (const OutputFormat& o : job.formats)
    f.push_back({{"format", name(o.format)}, {"pixel", name(o.exr.pixel)}, {"compression", name(o.exr.compression)},
                 {"layout", name(o.layout)}, {"encoding", name(o.encoding)}, {"preset", name(o.preset)},
                 {"range", o.range}, {"gamma", o.gamma}, {"range_cap", o.range_cap}});
  const SpecularSettings& sp = job.specular_settings;
  const IrradianceSettings& ir = job.irradiance_settings;
  return {{"input", job.input.is_procedural ? proceduralJson(job.input.procedural)
                                            : json{{"layout", name(job.input.layout)}, {"scale", job.input.scale}}},
          {"rotation_deg", job.rotation_deg},
          {"cube_size", job.cube_size},
          {"specular", job.specular ? json{{"levels", sp.levels}, {"min_face_size", sp.min_face_size},
                                           {"error_target", sp.error_target}, {"samples", sp.samples},
                                           {"method", name(sp.method)}}
                                    : json(false)},
          {"irradiance", job.irradiance ? json{{"cube_size", ir.cube_size}, {"sh_window", name(ir.sh_window)},
                                               {"cutoff", ir.sh_window_cutoff}, {"sh_max_error", ir.sh_max_error}}
                                        : json(false)},
          {"dfg", job.dfg ? json{{"size", job.dfg_settings.size}, {"multiscatter", job.dfg_settings.multiscatter}}
                          : json(false)},
          {"cdf", job.cdf ? json{{"width", job.cdf_settings.width}, {"alias", job.cdf_settings.alias},
                                 {"mis", job.cdf_settings.mis_compensation}}
                          : json(false)},
          {"formats", f}};
}

void removeManifest(const fs::path& manifest) {
  if (::unlink(manifest.c_str()) != 0 && errno != ENOENT)
    throw std::runtime_error(manifest.string() + ": cannot remove the previous bake's manifest: " +
                             std::strerror(errno));
}

}  // namespace

std::string jobSettingsHash(const Job& job) {
  const std::string s = settingsJson(job).dump();
  return sha256Bytes(s.data(), s.size());
}

std::string inputContentHash(const Job& job) {
  if (job.input.is_procedural) {
    const std::string s = proceduralJson(job.input.procedural).dump();
    return sha256Bytes(s.data(), s.size());
  }
  if (job.input.path.find("{face}") != std::string::npos) {
    std::string all;
    for (const std::string& p : facePaths(job.input.path)) all += sha256File(p);
    return sha256Bytes(all.data(), all.size());
  }
  return sha256File(job.input.path);
}

bool upToDate(const JobFile& file, const Job& job, std::string& reason, const BakeRunOptions& run) {
  const fs::path dir = fs::path(file.output_dir) / job.name, mpath = dir / "manifest.json";
  std::error_code ec;
  if (!fs::is_regular_file(mpath, ec)) {
    reason = "no manifest yet";
    return false;
  }
  json m;
  try {
    std::ifstream f(mpath);
    m = json::parse(f);
  } catch (const std::exception&) {
    reason = "the manifest does not parse";
    return false;
  }
  if (m.value("envbake_version", "") != ENVBAKE_VERSION) {
    reason = "baked by envbake " + m.value("envbake_version", std::string("?"));
    return false;
  }
  if (!m.contains("job") || m["job"].value("settings_sha256", "") != jobSettingsHash(job)) {
    reason = "settings changed";
    return false;
  }
  try {
    const char* key = job.input.is_procedural ? "spec_sha256" : "sha256";
    if (!m.contains("input") || m["input"].value(key, "") != inputContentHash(job)) {
      reason = "input content changed";
      return false;
    }
  } catch (const std::exception& e) {
    reason = e.what();
    return false;
  }
  bool preview = false;
  for (const json& f : m.value("files", json::array())) {
    if (!fs::is_regular_file(dir / f.value("path", std::string()), ec)) {
      reason = "file missing: " + f.value("path", std::string());
      return false;
    }
    preview |= f.value("product", "") == "preview";
  }
  if (run.preview && !preview && (job.specular || job.irradiance)) {
    reason = "no preview.png yet";
    return false;
  }
  reason = "unchanged";
  return true;
}

JobResult bakeJob(ClRuntime& cl, const JobFile& file, const Job& job, const ProgressFn& progress,
                  const BakeRunOptions& run) {
  JobResult res;
  res.name = job.name;
  const auto start = std::chrono::steady_clock::now();
  auto stage = [&](const std::string& s) {
    if (progress) progress(job.name, s);
  };
  try {
    json timings = json::object();
    Stopwatch sw;
    const fs::path outDir = fs::path(file.output_dir) / job.name;
    res.output_dir = outDir.string();

    // 1. The environment.
    EquirectImage img;
    CubeMap nativeCube;  // a cube input, as read
    json input;
    SanitiseCounts counts;
    if (job.input.is_procedural) {
      stage("generate");
      img = [&] { std::lock_guard lock(cl.deviceMutex()); return generateProcedural(cl, job.input.procedural); }();
      counts = sanitise(img.rgb);
      input["path"] = nullptr;
      input["procedural"] = proceduralJson(job.input.procedural);
      input["sha256"] = sha256Bytes(img.rgb.data(), img.rgb.size() * sizeof(float));
      input["sha256_of"] = "generated float32 RGB texels";
      input["spec_sha256"] = inputContentHash(job);  // what a re-bake compares: the spec, not the device's rounding
      input["format"] = "procedural";
        timings["generate"] = sw.lapMs();
    } else {
      stage("load");
      LoadedMap m = loadMap(job.input.path, LoadOptions{job.input.layout, job.input.scale});
      img = std::move(m.image);
      nativeCube = std::move(m.cube);
      counts = m.counts;
      for (auto& w : m.warnings) res.warnings.push_back(w);
      input["path"] = job.input.path;
      input["sha256"] = inputContentHash(job);
      if (job.input.path.find("{face}") != std::string::npos) input["sha256_of"] = "the six face files' sha256s, +X..-Z";
      input["format"] = m.file_format;
      input["layout"] = name(m.layout);
      if (m.cube_face_size > 0) {
        input["cube_face_size"] = m.cube_face_size;
        input["cube_layout"] = m.cube_layout;
        input["resampled_to"] = "an equirect " + std::to_string(m.image.width) + "x" + std::to_string(m.image.height) +
                                " (4 x the face size), which every product reads";
      }
      if (job.input.scale != 1.0) input["scale"] = job.input.scale;
      if (m.envmap != ExrEnvmap::None) input["envmap"] = name(m.envmap);
      timings["load"] = sw.lapMs();
    }
    const double fileYaw = img.yaw_deg;
    img.yaw_deg += job.rotation_deg;
    const MapStats st = computeStats(img);
    input["width"] = img.width;
    input["height"] = img.height;
    if (!input.contains("layout")) input["layout"] = "equirect";
    input["yaw_deg"] = {{"file_convention", fileYaw}, {"rotation_deg", job.rotation_deg}};
    input["stats"] = {{"min_luminance", st.min_luminance},
                      {"max_luminance", st.max_luminance},
                      {"mean_luminance", st.mean_luminance},
                      {"max_over_mean", st.max_over_mean},
                      {"dynamic_range_log10", st.dynamic_range_log10},
                      {"energy", st.energy},
                      {"nonfinite_texels", counts.nonfinite()},
                      {"nan_texels", counts.nan_texels},
                      {"posinf_texels", counts.posinf_texels},
                      {"neginf_texels", counts.neginf_texels},
                      {"negative_texels", counts.negative_texels}};
    if (st.max_luminance == 0) res.warnings.push_back("the environment is black: every output is 0");
    timings["stats"] = sw.lapMs();

    json products = json::object();
    json files = json::array();
    // A cube input is read natively (not through its equirect) when nothing turns it.
    const CubeMap* native = nativeCube.size > 0 && img.yaw_deg == 0 ? &nativeCube : nullptr;
    if (nativeCube.size > 0 && !native)
      res.warnings.push_back("rotation_deg turns a cube input, so it is read through an equirect 4 x its face size "
                             "wide: a sun's energy moves by up to a texel (bake unrotated to keep it exact)");
    const int cubeSize = job.cube_size > 0 ? job.cube_size : nativeCube.size > 0 ? std::min(nativeCube.size, 4096)
                                                                               : autoCubeSize(img.width);
    json cubeSizeJson{{"face_size", cubeSize}, {"requested", job.cube_size > 0 ? json(job.cube_size) : json("auto")}};
    if (job.cube_size == 0 && nativeCube.size > 0)
      cubeSizeJson["rule"] = "the input cube's face size";
    else if (job.cube_size == 0)
      cubeSizeJson["rule"] = "largest power of two N with N <= source width / pi (" + std::to_string(img.width) +
                             " / pi): face-centre texels (2/N rad) not finer than the source's (2 pi/W rad)";
    // A re-bake overwrites the files one by one: the old manifest goes first, so that no manifest ever describes a
    // mixture of old and new files, even if this bake fails half-way.
    removeManifest(outDir / "manifest.json");
    std::optional<SpecularChain> chainKept;  // for the preview
    std::optional<CubeMap> irradianceCube;
    std::optional<DfgLut> dfgLut;
    if (job.specular) {
      // 2. The chain on the device: level 0 (footprint), then every rougher level.
      stage("specular");
      chainKept = [&] {
        std::lock_guard lock(cl.deviceMutex());
        return bakeSpecularChain(cl, img, cubeSize, job.specular_settings, native);
      }();
      const SpecularChain& chain = *chainKept;
      timings["specular"] = sw.lapMs();

      // 3. Files.
      stage("write");
      fs::create_directories(outDir / "specular");
      json levels = json::array();
      for (const SpecularLevel& lv : chain.levels) {
        const CubeMap& cube = lv.cube;
        for (float v : cube.rgb)
          if (!std::isfinite(v))
            throw std::runtime_error("specular level " + std::to_string(lv.plan.level) +
                                     " holds a non-finite value (internal error)");
        writeCubeProduct(outDir, "specular/m" + std::to_string(lv.plan.level) + "_", cube, job.formats,
                         {{"product", "specular"},
                          {"level", lv.plan.level},
                          {"roughness", lv.plan.roughness},
                          {"alpha", lv.plan.alpha}},
                         files, res.warnings);
        levels.push_back(levelJson(lv, st, chain));
      }
      timings["write"] = sw.lapMs();
      const BrightSplitSummary& b = chain.bright;
      products["specular"] = {
          {"cube_size", cubeSizeJson},
          {"level_count", chain.levels.size()},
          {"roughness_mapping", "level k of K: perceptual roughness k/(K-1), alpha = roughness^2, face size N0 >> k"},
          {"texel_value", "split-sum GGX prefiltered radiance with n = v = R (docs/conventions.md)"},
          {"error_target", job.specular_settings.error_target},
          {"bright_texels",
           {{"count", b.texels},
            {"threshold_luminance", b.threshold},
            {"threshold_over_mean", b.threshold_over_mean},
            {"energy_fraction", b.energy_fraction},
            {"remainder_max_over_mean", b.remainder_max_over_mean},
            {"remainder_cv", b.remainder_cv},
            {"note", "texels above the threshold are integrated exactly as points on every level k >= 1; "
                     "the remainder (capped at the threshold) is filtered"}}},
          {"levels", levels}};
    }
    std::optional<Sh9> irradianceE;
    if (job.irradiance) {
      stage("irradiance");
      const IrradianceSettings& is = job.irradiance_settings;
      const IrradianceResult ir = [&] {
        std::lock_guard lock(cl.deviceMutex());
        return bakeIrradiance(cl, img, is, native);
      }();
      for (float v : ir.cube.rgb)
        if (!std::isfinite(v)) throw std::runtime_error("the irradiance cube holds a non-finite value (internal error)");
      timings["irradiance"] = sw.lapMs();
      fs::create_directories(outDir / "irradiance");
      writeCubeProduct(outDir, "irradiance/", ir.cube, job.formats, {{"product", "irradiance"}}, files, res.warnings);
      auto shJson = [](const Sh9& c) {
        json a = json::array();
        for (const auto& v : c) a.push_back({v[0], v[1], v[2]});
        return a;
      };
      auto errJson = [](const ShError& e) {
        return json{{"rel_rmse", e.rel_rmse},
                    {"max_rel_error", e.max_rel_error},
                    {"most_negative", e.most_negative},
                    {"most_negative_over_mean", e.mean > 0 ? e.most_negative / e.mean : 0.0}};
      };
      // The text file, for people.
      {
        std::string t = "# SH9 of " + (job.input.is_procedural ? std::string("a procedural map") : job.input.path) +
                        "\n# basis and order: docs/conventions.md (Y00, Y1-1, Y10, Y11, Y2-2, Y2-1, Y20, Y21, Y22), "
                        "world +Y up\n# radiance L_lm = integral L Y_lm dw; irradiance E_lm = A_l L_lm "
                        "(A0 = pi, A1 = 2pi/3, A2 = pi/4); E(n) / pi is the irradiance texel value\n";
        const char* names[9] = {"Y00", "Y1-1", "Y10", "Y11", "Y2-2", "Y2-1", "Y20", "Y21", "Y22"};
        char line[256];
        for (const auto& [label, c] : {std::pair{"radiance", &ir.radiance}, {"irradiance", &ir.irradiance}}) {
          t += std::string("\n") + label + " (r g b)\n";
          for (int b = 0; b < 9; ++b) {
            std::snprintf(line, sizeof line, "%-5s %.9g %.9g %.9g\n", names[b], (*c)[b][0], (*c)[b][1], (*c)[b][2]);
            t += line;
          }
        }
        std::snprintf(line, sizeof line, "\nSH9 against the irradiance cube: relRMSE %.4g, worst texel %.4g, most negative %.4g\n",
                      ir.sh_error.rel_rmse, ir.sh_error.max_rel_error, ir.sh_error.most_negative);
        t += line;
        writeTextAtomically((outDir / "irradiance/sh9.txt").string(), t);
        files.push_back({{"path", "irradiance/sh9.txt"}, {"product", "irradiance"}, {"format", "text"},
                         {"encoding", "SH9 radiance and irradiance coefficients, one basis function a line"}});
      }
      json window{{"mode", name(is.sh_window)}};
      if (ir.window_cutoff > 0) {
        window["cutoff"] = ir.window_cutoff;
        window["band_factors"] = {ir.window[0], ir.window[1], ir.window[2]};
        window["error"] = errJson(ir.sh_error_windowed);
        window["definition"] = "Hann: band l scaled by (1 + cos(pi l / cutoff)) / 2, 0 for l >= cutoff; the "
                               "coefficients above are unwindowed";
      } else if (is.sh_window == ShWindow::Auto) {
        window["note"] = "not needed: the unwindowed reconstruction is nowhere negative";
      }
      products["irradiance"] = {
          {"cube_size", ir.cube.size},
          {"texel_value", "(1/pi) integral L(l) max(0, n.l) dl (docs/conventions.md)"},
          {"method", "GGX prefiltering at alpha 1 (the cosine lobe): exact bright texels + quadrature over every "
                     "texel of a 32^2-per-face level of the remainder"},
          {"bright_texels", ir.bright_texels},
          {"error_target", 0.01},
          {"error", {{"estimated_rel_rmse", 3e-4},
                     {"basis", "measured against the brute-force reference on the eight real maps and suns of 1e2..1e6: at most 0.030% "
                               "relRMSE (tests/irradiance_test.cpp, bench/speed-accuracy)"}}},
          {"sh9",
           {{"basis", "docs/conventions.md: real orthonormal, order Y00, Y1-1, Y10, Y11, Y2-2, Y2-1, Y20, Y21, Y22, "
                      "world (x, y, z), +Y up"},
            {"radiance", shJson(ir.radiance)},
            {"irradiance", shJson(ir.irradiance)},
            {"irradiance_scale", "E_lm = A_l L_lm, A0 = pi, A1 = 2pi/3, A2 = pi/4; E(n)/pi = irradiance texel value"},
            {"error", errJson(ir.sh_error)},
            {"error_against", "the irradiance cube, every texel; luminance; worst texel relative to max(Y, 1% of mean)"},
            {"window", window}}},
          {"cube_ms", ir.cube_ms},
          {"sh_ms", ir.sh_ms}};
      irradianceE = ir.irradiance;
      irradianceCube = ir.cube;
      if (ir.sh_error.rel_rmse > is.sh_max_error) {
        char w[256];
        std::snprintf(w, sizeof w,
                      "SH9 irradiance is %.1f%% off the irradiance cube (relRMSE; worst texel %.0f%%, most negative "
                      "%.3g): above sh_max_error %.1f%%, prefer the irradiance cube",
                      100 * ir.sh_error.rel_rmse, 100 * ir.sh_error.max_rel_error, ir.sh_error.most_negative,
                      100 * is.sh_max_error);
        res.warnings.push_back(w);
      }
      timings["irradiance_write"] = sw.lapMs();
    }
    if (job.dfg) {
      stage("dfg");
      // The LUT depends on no input: a batch computes it once per size and variant.
      static std::map<std::pair<int, bool>, DfgLut> made;
      const auto key = std::pair{job.dfg_settings.size, job.dfg_settings.multiscatter};
      const DfgLut lut = [&] {
        std::lock_guard lock(cl.deviceMutex());  // also guards the cache
        if (!made.count(key)) made[key] = bakeDfgLut(cl, key.first, key.second);
        return made[key];
      }();
      for (float v : lut.rg)
        if (!std::isfinite(v)) throw std::runtime_error("the DFG LUT holds a non-finite value (internal error)");
      dfgLut = lut;
      timings["dfg"] = sw.lapMs();
      fs::create_directories(outDir / "dfg");
      const bool ms = lut.multiscatter;
      const json channels = ms ? json{{"R", "bias = integral Fc D Vis n.l"}, {"G", "scale + bias = integral D Vis n.l"}}
                               : json{{"R", "scale = integral (1 - Fc) D Vis n.l"}, {"G", "bias = integral Fc D Vis n.l"}};
      const json layout{{"x", "n.v = (i + 0.5) / size, column i"},
                        {"y", "perceptual roughness r = (j + 0.5) / size, row j, row 0 at the top (smoothest)"},
                        {"alpha", "r^2"}};
      writeDfgExr((outDir / "dfg/dfg.exr").string(), lut);
      writeDfgPng16((outDir / "dfg/dfg.png").string(), lut);
      files.push_back({{"path", "dfg/dfg.exr"}, {"product", "dfg"}, {"width", lut.size}, {"height", lut.size},
                       {"format", "exr"}, {"pixel", "float"}, {"channels", "RG"}, {"encoding", "linear"}});
      files.push_back({{"path", "dfg/dfg.png"}, {"product", "dfg"}, {"width", lut.size}, {"height", lut.size},
                       {"format", "png"}, {"pixel", "uint16"}, {"channels", "RGB (B = 0)"},
                       {"encoding", "linear, value = round(clamp(v, 0, 1) * 65535)"}});
      products["dfg"] = {
          {"size", lut.size},
          {"variant", ms ? "multiscatter" : "single-scatter"},
          {"channels", channels},
          {"runtime", ms ? "E = mix(R, G, f0); energy compensation 1 + f0 (1 / G - 1) (Filament)"
                         : "specular = prefiltered * (f0 * R + G) (Karis 2013)"},
          {"layout", layout},
          {"brdf", "GGX D, height-correlated Smith-GGX visibility (Heitz 2014), Schlick Fresnel Fc = (1 - v.h)^5"},
          {"samples", lut.samples},
          {"sampling", dfgSamplingName(lut.sampling)},
          {"error", {{"max_abs_error", 3.2e-4},
                     {"error_target", 1e-3},
                     {"basis", "measured against a double-precision quadrature on 16x16 and 32x32 tables "
                               "(tests/dfg_test.cpp)"}}},
          {"kernel_ms", lut.kernel_ms}};
      timings["dfg_write"] = sw.lapMs();
    }
    // glTF EXT_lights_image_based: the SH9 E coefficients (Babylon.js's signs) and the specular faces.
    // It lists one set of face files: the EXR faces, else the PNG, else the HDR ones; a job that writes no specular
    // faces (only strips or lat-longs) gets no gltf_light.json, and a warning.
    std::vector<GltfSpecularLevel> levels;
    int size0 = 0;
    if (irradianceE && job.specular) {
      for (const ImageFormat format : {ImageFormat::Exr, ImageFormat::Png, ImageFormat::Hdr}) {
        for (const json& f : files) {
          if (f["product"] != "specular" || f["format"] != name(format) ||
              f.value("layout", "") != name(OutputLayout::Faces))
            continue;
          const int lv = f["level"].get<int>();
          if (lv == 0) size0 = f["width"].get<int>();
          if (int(levels.size()) <= lv) levels.resize(lv + 1);
          if (levels[lv].face_uris.size() < 6) levels[lv].face_uris.push_back(f["path"].get<std::string>());
        }
        if (!levels.empty()) break;
      }
      if (levels.empty())
        res.warnings.push_back("gltf_light.json is not written: it lists the specular faces, and no format of this "
                               "job writes them (layout: faces)");
    }
    if (!levels.empty()) {
      const json light = gltfLightJson(job.name, *irradianceE, size0, levels);
      writeTextAtomically((outDir / "gltf_light.json").string(), light.dump(2) + "\n");
      files.push_back({{"path", "gltf_light.json"},
                       {"product", "gltf_light"},
                       {"format", "json"},
                       {"encoding", "glTF 2.0 EXT_lights_image_based light; irradianceCoefficients are the SH9 E "
                                    "coefficients with Y1-1, Y11, Y2-1, Y21 negated (Babylon.js's basis); its extras "
                                    "say how the faces relate to the spec's flip rule"}});
    }
    if (job.cdf) {
      stage("cdf");
      const CdfSettings& cs = job.cdf_settings;
      const int width = cs.width > 0 ? cs.width : cdfDefaultWidth(img.width);
      const EquirectImage grid = cdfGrid(img, width);
      const CdfTables t = [&] {
        std::lock_guard lock(cl.deviceMutex());
        return buildCdfTables(cl, grid, cs);
      }();
      timings["cdf"] = sw.lapMs();
      if (t.uniform)
        res.warnings.push_back(std::string("the environment has no ") +
                               (cs.mis_compensation ? "weight left after MIS compensation" : "light") +
                               ": the CDFs are the uniform distribution over the sphere");
      fs::create_directories(outDir / "cdf");
      const std::string header = writeCdfBinary((outDir / "cdf/cdf.bin").string(), t);
      files.push_back({{"path", "cdf/cdf.bin"}, {"product", "cdf"}, {"array", "all"}, {"format", "binary"},
                       {"encoding", "little-endian: \"ENVBKCDF\", uint32 header length n, n bytes of JSON naming each "
                                    "array's dtype, shape and byte offset (multiples of 16), then the arrays"}});
      struct Out {
        const char* array;
        int rows, cols;
        const float* data;
        const uint32_t* index;
      };
      std::vector<Out> outs{{"conditional", t.height, t.width + 1, t.conditional.data(), nullptr},
                            {"marginal", 1, t.height + 1, t.marginal.data(), nullptr},
                            {"row_integrals", 1, t.height, t.row_integrals.data(), nullptr},
                            {"pdf", t.height, t.width, t.pdf.data(), nullptr}};
      if (cs.alias) {
        outs.push_back({"alias_probability", t.height, t.width, t.alias_probability.data(), nullptr});
        outs.push_back({"alias_index", t.height, t.width, nullptr, t.alias_index.data()});
      }
      for (const Out& o : outs) {
        const std::string rel = std::string("cdf/") + o.array + ".exr";
        if (o.index) writeCdfExrIndex((outDir / rel).string(), o.rows, o.cols, o.index);
        else writeCdfExr((outDir / rel).string(), o.rows, o.cols, o.data);
        files.push_back({{"path", rel}, {"product", "cdf"}, {"array", o.array}, {"shape", {o.rows, o.cols}},
                         {"format", "exr"}, {"pixel", o.index ? "uint32" : "float"}, {"channels", "Y"},
                         {"width", o.cols}, {"height", o.rows}, {"encoding", "one array, cols wide and rows high"}});
      }
      products["cdf"] = {
          {"width", t.width},
          {"height", t.height},
          {"grid", "equirect in the world frame (yaw applied), " + std::to_string(t.width) + "x" +
                       std::to_string(t.height) +
                       (width == img.width && img.yaw_deg == 0 ? ": the source's own grid"
                                                               : ": the source resampled by exact area weighting")},
          {"texel", "i = column, u = (i + 0.5) / W, phi = 2 pi u - pi; j = row (top first), v = (j + 0.5) / H, theta = pi v"},
          {"weight", t.compensated ? "max(max(Y, 0) - mean Y, 0) * sin(theta_j), mean Y solid-angle weighted "
                                     "(pbrt-v4's MIS-compensated distribution)"
                                   : "max(Y, 0) * sin(theta_j)"},
          {"mis_compensation", t.compensated},
          {"mean_luminance", t.mean_luminance},
          {"integral", t.integral},
          {"integral_of", "w over (u, v) in [0, 1]^2: (1/H) sum_j row_integrals[j]"},
          {"uniform", t.uniform},
          {"arrays",
           {{"conditional", "[H][W + 1] float32: row j's CDF over u; first 0, last 1; uniform in a row of zero weight"},
            {"marginal", "[H + 1] float32: the CDF over rows of row_integrals; first 0, last 1"},
            {"row_integrals", "[H] float32: (1/W) sum_i w_ij"},
            {"pdf", "[H][W] float32: pdf over (u, v) = w_ij / integral"},
            {"alias_probability", cs.alias ? json("[H][W] float32: texel k = j W + i is kept with this probability")
                                           : json(nullptr)},
            {"alias_index", cs.alias ? json("[H][W] uint32: the texel taken otherwise") : json(nullptr)}}},
          {"pdf_solid_angle", "pdf_w(d) = pdf_uv(u, v) / (2 pi^2 sin(theta))"},
          {"sampling", "invert marginal with u2 (row j, continuous v), then conditional[j] with u1 (column i, "
                       "continuous u); host/cdf_sampler.h is the reference routine"},
          {"binary_header", nlohmann::ordered_json::parse(header)},
          {"kernel_ms", t.kernel_ms}};
      timings["cdf_write"] = sw.lapMs();
    }

    if (run.preview && (chainKept || irradianceCube)) {
      stage("preview");
      PreviewInput pin;
      if (chainKept)
        for (const SpecularLevel& lv : chainKept->levels) {
          pin.specular.push_back(&lv.cube);
          pin.specular_roughness.push_back(lv.plan.roughness);
        }
      pin.irradiance = irradianceCube ? &*irradianceCube : nullptr;
      pin.dfg = dfgLut ? &*dfgLut : nullptr;
      const PreviewImage pv = renderPreview(pin);
      writePreview((outDir / "preview.png").string(), pv);
      const PreviewLayout lay = previewLayout(int(pin.specular.size()), pin.irradiance != nullptr);
      files.push_back(
          {{"path", "preview.png"},
           {"product", "preview"},
           {"width", pv.width},
           {"height", pv.height},
           {"format", "png"},
           {"pixel", "uint8"},
           {"channels", "RGBA (alpha 255)"},
           {"encoding", "sRGB of the ACES fitted curve (Narkowicz 2015) of exposure * linear; for looking at, not "
                        "for loading"},
           {"exposure", pv.exposure},
           {"log_average_luminance", pv.log_average_luminance},
           {"layout", "row 1: level 0 as a lat-long; row 2: specular levels 1.. and the irradiance cube as lat-longs; "
                      "then spheres of roughness 0, 0.2 ... 1 lit by the baked maps: metal (f0 0.95), then dielectric "
                      "(f0 0.04, albedo 0.8); host/preview.h"},
           {"brdf", pin.dfg ? "the baked DFG LUT" : "Karis' EnvBRDFApprox (the job bakes no DFG LUT)"},
           {"thumbnails", lay.levels.size() + (pin.irradiance ? 1 : 0)}});
      timings["preview"] = sw.lapMs();
    }

    timings["total"] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    // 4. The manifest, last.
    stage("manifest");
    const auto& di = cl.info();
    json manifest{{"format_version", kFormatVersion},
                  {"envbake_version", ENVBAKE_VERSION},
                  {"job", {{"name", job.name},
                           {"settings_sha256", jobSettingsHash(job)},
                           {"job_file", fs::absolute(file.path).lexically_normal().string()},
                           {"rotation_deg", job.rotation_deg},
                           {"cube_size", job.cube_size > 0 ? json(job.cube_size) : json("auto")}}},
                  {"input", input},
                  {"device", {{"platform", di.platform}, {"name", di.name}, {"type", di.type}, {"version", di.version}}},
                  {"products", products},
                  {"files", files},
                  {"timings_ms", timings},
                  {"warnings", res.warnings}};
    fs::create_directories(outDir);
    writeTextAtomically((outDir / "manifest.json").string(), manifest.dump(2) + "\n");
    res.ok = true;
  } catch (const std::exception& e) {
    res.ok = false;
    res.error = e.what();
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace envbake
