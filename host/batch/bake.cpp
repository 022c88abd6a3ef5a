#include "batch/bake.h"

#include <algorithm>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <unistd.h>

#include "io/atomic_file.h"
#include "batch/path_template.h"
#include "products/cdf_product.h"
#include "products/dfg_product.h"
#include "stages/environment.h"
#include "products/engine_files_product.h"
#include "products/gltf_light_product.h"
#include "products/irradiance_product.h"
#include "batch/manifest.h"
#include "products/preview_product.h"
#include "core/sha256.h"
#include "products/specular_product.h"
#include "batch/memory_estimate.h"
#include "batch/stop_request.h"
#include "core/stopwatch.h"

namespace envbake {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

json statsJson(const Environment& env) {
  const MapStats& st = env.stats;
  const SanitiseCounts& c = env.counts;
  return {{"min_luminance", st.min_luminance},        {"max_luminance", st.max_luminance},
          {"mean_luminance", st.mean_luminance},      {"max_over_mean", st.max_over_mean},
          {"dynamic_range_log10", st.dynamic_range_log10}, {"energy", st.energy},
          {"nonfinite_texels", c.nonfinite()},        {"nan_texels", c.nan_texels},
          {"posinf_texels", c.posinf_texels},         {"neginf_texels", c.neginf_texels},
          {"negative_texels", c.negative_texels}};
}

// What was read: the file (its hash, format, layout and, for a cube, its arrangement) or the procedural spec.
json sourceJson(const Job& job, const Environment& env) {
  if (job.input.is_procedural) {
    const EquirectImage& img = env.image;
    return {{"path", nullptr}, {"procedural", proceduralJson(job.input.procedural)},
            {"sha256", sha256Bytes(img.rgb.data(), img.rgb.size() * sizeof(float))},
            {"sha256_of", "generated float32 RGB texels"},
            {"spec_sha256", inputContentHash(job.input)},  // what a re-bake compares: the spec, not the rounding
            {"format", "procedural"}};
  }
  const LoadedMap& m = env.source;
  json in{{"path", job.input.path}, {"sha256", inputContentHash(job.input)}};
  if (job.input.path.find("{face}") != std::string::npos) in["sha256_of"] = "the six face files' sha256s, +X..-Z";
  in["format"] = m.file_format;
  in["layout"] = name(m.layout);
  if (m.cube_face_size > 0) {
    in["cube_face_size"] = m.cube_face_size;
    in["cube_layout"] = m.cube_layout;
    in["resampled_to"] = "an equirect " + std::to_string(env.image.width) + "x" + std::to_string(env.image.height) +
                         " (4 x the face size) for the CDFs and a turned cube; the specular and irradiance products "
                         "read the cube's own texels unless it is turned";
  }
  if (job.input.scale != 1.0) in["scale"] = job.input.scale;
  if (m.envmap != ExrEnvmap::None) in["envmap"] = name(m.envmap);
  return in;
}

json inputJson(const Job& job, const Environment& env) {
  json in = sourceJson(job, env);
  in["width"] = env.image.width;
  in["height"] = env.image.height;
  if (!in.contains("layout")) in["layout"] = "equirect";
  in["yaw_deg"] = {{"file_convention", env.file_yaw_deg}, {"rotation_deg", job.rotation_deg}};
  in["stats"] = statsJson(env);
  return in;
}

Manifest manifestHeader(const ClRuntime& cl, const JobFile& file, const Job& job, const Environment& env) {
  Manifest m;
  m.envbake_version = ENVBAKE_VERSION;
  m.job = {{"name", job.name},
           {"settings_sha256", jobSettingsHash(job)},
           {"job_file", fs::absolute(file.path).lexically_normal().string()},
           {"rotation_deg", job.rotation_deg},
           {"cube_size", job.cube_size > 0 ? json(job.cube_size) : json("auto")}};
  m.input_json = inputJson(job, env);
  const auto& di = cl.info();
  m.device = {{"platform", di.platform}, {"name", di.name}, {"type", di.type}, {"version", di.version}};
  m.products_json = json::object();
  m.timings_ms = {{job.input.is_procedural ? "generate" : "load", env.read_ms}, {"stats", env.stats_ms}};
  m.warnings = env.warnings;
  return m;
}

// A product's files, section, warnings and timings, into the manifest.
void add(Manifest& m, const char* product, const ProductResult& r) {
  m.files.insert(m.files.end(), r.files.begin(), r.files.end());
  if (!r.section.is_null()) m.products_json[product] = r.section;
  m.warnings.insert(m.warnings.end(), r.warnings.begin(), r.warnings.end());
  for (const auto& [name, ms] : r.timings_ms) m.timings_ms[name] = ms;
}

// Each file's size, and the sizes summed per product and in all: the bytes axis of envbake chart and the storage a
// bake costs.
void addBytes(Manifest& m, const fs::path& dir) {
  json byProduct = json::object();
  std::uintmax_t total = 0;
  for (ManifestFile& f : m.files) {
    const std::uintmax_t b = fs::file_size(dir / f.path);
    f.json["bytes"] = b;
    const std::string p = f.json.value("product", "other");
    byProduct[p] = byProduct.value(p, std::uintmax_t(0)) + b;
    total += b;
  }
  m.bytes = {{"total", total}, {"by_product", byProduct}};
}

// A re-bake overwrites the files one by one: the old manifest goes first, so that no manifest ever describes a
// mixture of old and new files, even if this bake fails half-way.
void removeManifest(const fs::path& manifest) {
  if (::unlink(manifest.c_str()) != 0 && errno != ENOENT)
    throw std::runtime_error(manifest.string() + ": cannot remove the previous bake's manifest: " +
                             std::strerror(errno));
}

// Every product the job asks for, in order; the manifest gathers what each returns.
void bakeProducts(const ProductContext& cx, const BakeRunOptions& run, Manifest& m) {
  const Job& job = cx.job;
  std::optional<SpecularProduct> specular;
  std::optional<IrradianceProduct> irradiance;
  std::optional<DfgProduct> dfg;
  if (job.specular) add(m, "specular", (specular = bakeSpecularProduct(cx))->result);
  if (job.irradiance)
    add(m, "irradiance", (irradiance = bakeIrradianceProduct(cx, specular ? &specular->source : nullptr))->result);
  if (specular) specular->source = SpecularSource();  // the device buffers, no longer needed
  if (job.dfg) add(m, "dfg", (dfg = bakeDfgProduct(cx))->result);
  if (specular && irradiance && job.gltf_light)
    add(m, "gltf_light", bakeGltfLightProduct(cx, irradiance->baked.irradiance, specular->chain));
  if (specular && irradiance)
    add(m, "engine_files", bakeEngineFilesProduct(cx, specular->chain, irradiance->baked.irradiance));
  else if (std::any_of(job.formats.begin(), job.formats.end(), [](const OutputFormat& f) { return f.format == ImageFormat::Env; }))
    m.warnings.push_back("no .env written: a Babylon.js .env holds the specular chain and the SH9, and this job "
                         "bakes " + std::string(specular ? "no irradiance" : "no specular chain"));
  if (job.cdf) add(m, "cdf", bakeCdfProduct(cx));
  if (run.preview && (specular || irradiance))
    add(m, "preview", bakePreviewProduct(cx, specular ? &specular->chain : nullptr,
                                         irradiance ? &irradiance->baked.cube : nullptr, dfg ? &dfg->lut : nullptr));
}

// Refuses, with the figures, a job whose estimated memory does not fit: a procedural input before it is made, a file
// once its size is known (its read is bounded by the input limit, host/io/map_loader.h).
void checkMemory(const ClRuntime& cl, const Job& job, int width, int height) {
  checkJobFits(estimateJobMemory(job, width, height), memoryLimitsOf(cl.info()));
}

}  // namespace

const char* statusName(const JobResult& r) {
  if (r.not_started) return "not started";
  if (r.interrupted) return "interrupted";
  return !r.ok ? "FAILED" : r.skipped ? "skipped" : "baked";
}

JobResult bakeJob(ClRuntime& cl, const JobFile& file, const Job& job, const ProgressFn& progress,
                  const BakeRunOptions& run) {
  return bakeJob(cl, file, job, progress, run,
                 [&] { return resolveEnvironment(&cl, job.input, job.rotation_deg, job.cube_size); });
}

Environment readFileEnvironment(const Job& job) {
  return resolveEnvironment(nullptr, job.input, job.rotation_deg, job.cube_size);
}

std::vector<std::string> kernelFilesFor(const Job& job) {
  std::vector<std::string> files;
  if (job.input.is_procedural) files.push_back("procedural.cl");
  if (job.specular || job.irradiance) files.push_back("resample.cl");
  if (job.specular) files.push_back("specular.cl");
  if (job.irradiance) files.push_back("sh9.cl");
  if (job.dfg) files.push_back("dfg.cl");
  if (job.cdf) files.push_back("cdf.cl");
  for (const OutputFormat& f : job.formats)
    if (isContainer(f.format) && (f.container.pixel == GpuPixel::Bc6h || f.container.pixel_auto)) {
      files.push_back("bc6h.cl");
      break;
    }
  return files;
}

JobResult bakeJob(ClRuntime& cl, const JobFile& file, const Job& job, const ProgressFn& progress,
                  const BakeRunOptions& run, const EnvironmentReader& read) {
  JobResult res;
  res.name = job.name;
  const Stopwatch sw;
  // Each stage begins only if no signal asked the batch to stop (host/batch/stop_request.h).
  auto stage = [&](const std::string& s) {
    throwIfStopRequested();
    if (progress) progress(job.name, s);
  };
  Manifest m;
  try {
    const fs::path dir = fs::path(file.output_dir) / job.name;
    res.output_dir = dir.string();
    stage(job.input.is_procedural ? "generate" : "load");
    const ProceduralSpec& spec = job.input.procedural;
    if (job.input.is_procedural) checkMemory(cl, job, spec.width, spec.width / 2);
    const Environment env = read();
    if (!job.input.is_procedural) checkMemory(cl, job, env.image.width, env.image.height);
    m = manifestHeader(cl, file, job, env);
    removeManifest(dir / "manifest.json");
    bakeProducts(ProductContext{cl, job, env, dir, stage}, run, m);
    addBytes(m, dir);
    m.timings_ms["total"] = sw.ms();
    stage("manifest");
    createFolder(dir);
    writeTextAtomically((dir / "manifest.json").string(), manifestJson(m).dump(2) + "\n");
    res.ok = true;
  } catch (const StopRequested& e) {
    res.interrupted = true;
    res.error = e.what();
  } catch (const fs::filesystem_error& e) {
    res.error = ioErrorLine(e);
  } catch (const std::exception& e) {
    res.ok = false;
    res.error = e.what();
  }
  res.warnings = m.warnings;
  res.seconds = sw.seconds();
  return res;
}

}  // namespace envbake
