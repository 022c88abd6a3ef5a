#include "batch/up_to_date.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "batch/manifest.h"
#include "io/map_loader.h"
#include "core/sha256.h"

namespace envbake {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

json formatsJson(const std::vector<OutputFormat>& formats) {
  json f = json::array();
  for (const OutputFormat& o : formats)
    f.push_back({{"format", name(o.format)}, {"pixel", name(o.exr.pixel)}, {"compression", name(o.exr.compression)},
                 {"layout", name(o.layout)}, {"encoding", name(o.encoding)}, {"preset", name(o.preset)},
                 {"range", o.range}, {"gamma", o.gamma}, {"range_cap", o.range_cap}});
  // The keys of containers, engines and paths, only where they are set, so that older settings hash as before.
  for (size_t i = 0; i < formats.size(); ++i) {
    const OutputFormat& o = formats[i];
    if (o.format == ImageFormat::Ktx2 || o.format == ImageFormat::Dds)
      f[i].update({{"gpu_pixel", o.container.pixel_auto ? "auto" : name(o.container.pixel)},
                   {"supercompression", name(o.container.supercompression)}});
    if (!o.auto_among.empty()) {
      f[i]["format"] = "auto";
      for (StoredEncoding e : o.auto_among) f[i]["among"].push_back(name(e));
    }
    if (o.engine != Engine::None) f[i]["engine"] = name(o.engine);
    if (o.frame != CubeFrame::Envbake) f[i]["frame"] = name(o.frame);
    if (!o.path.empty()) f[i]["path"] = o.path;
  }
  return f;
}

json productSettingsWithoutMapping(const Job& job) {
  const SpecularSettings& sp = job.specular_settings;
  const IrradianceSettings& ir = job.irradiance_settings;
  return {{"specular", job.specular ? json{{"levels", sp.levels}, {"min_face_size", sp.min_face_size},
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
                          : json(false)}};
}

// The roughness mapping only where it is not envbake's, so that older settings hash as before.
json productSettingsJson(const Job& job) {
  json j = productSettingsWithoutMapping(job);
  const RoughnessMapping m = job.specular_settings.roughness_mapping;
  if (job.specular && m != RoughnessMapping::Envbake) j["specular"]["roughness_mapping"] = name(m);
  if (!job.gltf_light) j["gltf_light"] = false;  // only when off, for the same reason
  if (job.specular && job.specular_settings.levels_auto) j["specular"]["levels"] = "auto";
  if (job.irradiance && job.irradiance_settings.form != IrradianceForm::Both)
    j["irradiance"]["form"] = name(job.irradiance_settings.form);
  return j;
}

json settingsJson(const Job& job) {
  json s{{"input", job.input.is_procedural ? proceduralJson(job.input.procedural)
                                           : json{{"layout", name(job.input.layout)}, {"scale", job.input.scale}}},
         {"rotation_deg", job.rotation_deg},
         // auto sizes by content since 0.3 (host/stages/cube_size_by_content.h): older auto bakes re-bake
         {"cube_size", job.cube_size > 0 ? json(job.cube_size) : json("by_content")}};
  s.update(productSettingsJson(job));
  s["formats"] = formatsJson(job.formats);
  return s;
}

UpToDate no(std::string why) { return {false, std::move(why)}; }

// Every listed file exists, and the preview when the run writes one.
UpToDate filesPresent(const fs::path& dir, const Manifest& m, const Job& job, const BakeRunOptions& run) {
  std::error_code ec;
  bool preview = false;
  for (const ManifestFile& f : m.files) {
    if (!fs::is_regular_file(dir / f.path, ec)) return no("file missing: " + f.path);
    preview |= f.product == Product::Preview;
  }
  if (run.preview && !preview && (job.specular || job.irradiance)) return no("no preview.png yet");
  return {true, "unchanged"};
}

}  // namespace

std::string jobSettingsHash(const Job& job) {
  const std::string s = settingsJson(job).dump();
  return sha256Bytes(s.data(), s.size());
}

std::string inputContentHash(const InputSpec& input) {
  if (input.is_procedural) {
    const std::string s = proceduralJson(input.procedural).dump();
    return sha256Bytes(s.data(), s.size());
  }
  if (input.path.find("{face}") != std::string::npos) {
    std::string all;
    for (const std::string& p : facePaths(input.path)) all += sha256File(p);
    return sha256Bytes(all.data(), all.size());
  }
  return sha256File(input.path);
}

UpToDate upToDate(const JobFile& file, const Job& job, const BakeRunOptions& run) {
  const fs::path dir = fs::path(file.output_dir) / job.name, mpath = dir / "manifest.json";
  std::error_code ec;
  if (!fs::is_regular_file(mpath, ec)) return no("no manifest yet");
  Manifest m;
  try {
    m = readManifest(mpath.string());
  } catch (const std::exception&) {
    return no("the manifest does not parse");
  }
  if (m.envbake_version != ENVBAKE_VERSION) return no("baked by envbake " + (m.envbake_version.empty() ? "?" : m.envbake_version));
  if (m.settings_sha256 != jobSettingsHash(job)) return no("settings changed");
  try {
    const std::string& baked = job.input.is_procedural ? m.input.spec_sha256 : m.input.sha256;
    if (baked != inputContentHash(job.input)) return no("input content changed");
  } catch (const std::exception& e) {
    return no(e.what());
  }
  return filesPresent(dir, m, job, run);
}

}  // namespace envbake
