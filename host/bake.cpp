#include "bake.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "conventions.h"
#include "exr_writer.h"
#include "map_loader.h"
#include "map_stats.h"
#include "procedural.h"
#include "resample.h"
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
  json j{{"procedural", p.kind}, {"width", p.width}};
  if (p.kind == "sky") {
    j["zenith"] = rgbJson(p.zenith);
    j["horizon"] = rgbJson(p.horizon);
    j["ground"] = rgbJson(p.ground);
    j["sun_radiance"] = rgbJson(p.sun_radiance);
    j["sun_elevation_deg"] = p.sun_elevation_deg;
    j["sun_azimuth_deg"] = p.sun_azimuth_deg;
    j["sun_diameter_deg"] = p.sun_diameter_deg;
  } else if (p.kind == "constant") {
    j["value"] = rgbJson(p.value);
  } else {
    j["value"] = rgbJson(p.value);
    j["background"] = rgbJson(p.background);
    j["elevation_deg"] = p.elevation_deg;
    j["azimuth_deg"] = p.azimuth_deg;
  }
  return j;
}

}  // namespace

JobResult bakeJob(ClRuntime& cl, const JobFile& file, const Job& job, const ProgressFn& progress) {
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
    json input;
    SanitiseCounts counts;
    if (job.input.is_procedural) {
      stage("generate");
      img = generateProcedural(cl, job.input.procedural);
      counts = sanitise(img.rgb);
      input["path"] = nullptr;
      input["procedural"] = proceduralJson(job.input.procedural);
      input["sha256"] = sha256Bytes(img.rgb.data(), img.rgb.size() * sizeof(float));
      input["sha256_of"] = "generated float32 RGB texels";
      input["format"] = "procedural";
        timings["generate"] = sw.lapMs();
    } else {
      stage("load");
      LoadedMap m = loadMap(job.input.path);
      img = std::move(m.image);
      counts = m.counts;
      for (auto& w : m.warnings) res.warnings.push_back(w);
      input["path"] = job.input.path;
      input["sha256"] = sha256File(job.input.path);
      input["format"] = m.file_format;
      input["layout"] = m.layout;
      if (!m.envmap.empty()) input["envmap"] = m.envmap;
      timings["load"] = sw.lapMs();
    }
    const double fileYaw = img.yaw_deg;
    img.yaw_deg += job.rotation_deg;
    const MapStats st = computeStats(img);
    input["width"] = img.width;
    input["height"] = img.height;
    input["layout"] = "equirect";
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
    if (job.specular) {
      // 2. Level 0 on the device.
      stage("resample");
      ResampleInfo ri;
      const CubeMap cube = resampleToCube(cl, img, job.cube_size, &ri);
      for (float v : cube.rgb)
        if (!std::isfinite(v)) throw std::runtime_error("level 0 holds a non-finite value (internal error)");
      const double cubeE = cubeEnergy(cube);
      timings["resample"] = sw.lapMs();

      // 3. Files.
      stage("write");
      fs::create_directories(outDir / "specular");
      size_t clamped = 0;
      for (const OutputFormat& f : job.formats) {
        for (int face = 0; face < 6; ++face) {
          const std::string rel = "specular/m0_" + std::string(faceFileSuffix(face)) + ".exr";
          const ExrWriteResult w =
              writeExrRgb((outDir / rel).string(), cube.size, cube.size, cube.at(face, 0, 0), f.exr);
          clamped += w.clamped_values;
          files.push_back({{"path", rel},
                           {"product", "specular"},
                           {"level", 0},
                           {"face", faceName(face)},
                           {"width", cube.size},
                           {"height", cube.size},
                           {"format", "exr"},
                           {"pixel", f.exr.pixel},
                           {"compression", f.exr.compression},
                           {"channels", "RGB"},
                           {"encoding", "linear"},
                           {"clamped_values", w.clamped_values}});
        }
      }
      if (clamped)
        res.warnings.push_back(std::to_string(clamped) +
                               " channel values above the half-float maximum were clamped to 65504 in the half EXR "
                               "files (use pixel: float to keep them)");
      timings["write"] = sw.lapMs();
      json level{{"level", 0},
                 {"face_size", cube.size},
                 {"roughness", 0.0},
                 {"alpha", 0.0},
                 {"method", "footprint"},
                 {"method_detail", "exact box filter: every source texel clipped against each cube texel"},
                 {"samples", nullptr},
                 {"error",
                  {{"energy_relative_error", st.energy > 0 ? cubeE / st.energy - 1.0 : 0.0},
                   {"note", "level 0 against the brute-force box filter is measured by tests/resample_test.cpp"}}},
                 {"kernel_ms", ri.kernel_ms}};
      products["specular"] = {{"levels", json::array({level})}};
    }
    for (auto [enabled, name] : {std::pair{job.irradiance, "irradiance"}, {job.dfg, "dfg"}, {job.cdf, "cdf"}})
      if (enabled)
        res.warnings.push_back(std::string(name) + " is not implemented in this version of envbake; nothing written");

    timings["total"] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    // 4. The manifest, last.
    stage("manifest");
    const auto& di = cl.info();
    json manifest{{"format_version", kFormatVersion},
                  {"envbake_version", ENVBAKE_VERSION},
                  {"job", {{"name", job.name},
                           {"job_file", fs::absolute(file.path).lexically_normal().string()},
                           {"rotation_deg", job.rotation_deg},
                           {"cube_size", job.cube_size}}},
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
