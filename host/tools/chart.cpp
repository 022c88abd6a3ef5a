#include "tools/chart.h"

#include "io/bc6h_decoder.h"
#include "io/gpu_pixels.h"
#include "stages/bc6h_encode.h"

#include "stages/environment.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "io/atomic_file.h"
#include "tools/chart_figures.h"
#include "tools/cmgen_levels.h"
#include "core/conventions.h"
#include "stages/irradiance.h"
#include "io/map_loader.h"
#include "stages/procedural.h"
#include "reference/sh9.h"
#include "reference/level_sample.h"
#include "reference/specular.h"
#include "stages/specular.h"
#include "stages/specular_window.h"
#include "core/stopwatch.h"

namespace envbake {

namespace fs = std::filesystem;

namespace {

// The error targets the whole chain is baked at for the bake points.
constexpr double kChartTargets[] = {0.04, 0.02, 0.01, 0.005, 0.0025};

using Progress = std::function<void(const std::string&)>;

// cmgen's points for one job: its whole run timed, each level k >= 1 against the reference at its own alpha, in
// the file's own orientation.
// asIs: the reference source of the file's pixels as they are, when the job's own is that (else built here).
void chartCmgen(const std::string& exe, const Job& job, const EquirectImage& img, int n0, const fs::path& work,
                const reference::SourceTexels* asIs, const ChartOptions& opt, ChartResult& result,
                const Progress& progress) {
  auto skip = [&](const std::string& why) { result.notes.push_back(job.name + ": no cmgen points: " + why); };
  if (job.input.is_procedural) return skip("a procedural input (cmgen reads files only)");
  if (job.input.path.find("{face}") != std::string::npos || job.input.scale != 1.0)
    return skip("cmgen cannot read face patterns or apply input scale");
  if (progress) progress(job.name + ": cmgen");
  const CmgenRun run = runCmgen(exe, job.input.path, n0, (work / job.name).string());
  fs::remove_all(work / job.name);
  if (!run.ok) return skip(run.error);
  reference::SourceTexels own;
  if (!asIs) {  // cmgen sees the file's pixels as they are: yaw 0
    EquirectImage unturned = img;
    unturned.yaw_deg = 0;
    own = reference::sourceTexels(unturned);
  }
  const reference::SourceTexels& ref = asIs ? *asIs : own;
  BakePoint whole{job.name, "cmgen", 0, run.seconds, 0, 0};
  for (const CmgenLevel& lv : run.levels) {
    if (lv.level == 0) continue;
    if (progress) progress(job.name + ": cmgen level " + std::to_string(lv.level) + " reference");
    const reference::LevelSample sample = reference::levelSample(lv.cube, size_t(opt.texels));
    const auto truth = reference::prefilteredTexels(ref, lv.cube.size, lv.alpha, sample.ids);
    const reference::TexelErrors e = reference::compareTexels(lv.cube, sample, truth);
    result.rows.push_back({job.name, "cmgen", 0, lv.level, lv.alpha, run.seconds / double(run.levels.size()),
                           e.rel_rmse, e.max_rel_error, 0});
    whole.worst_rel_rmse = std::max(whole.worst_rel_rmse, e.rel_rmse);
    if (e.nonfinite)
      result.notes.push_back(job.name + ": cmgen level " + std::to_string(lv.level) + " holds " +
                             std::to_string(e.nonfinite) + " non-finite texels among those compared");
  }
  result.bakes.push_back(whole);
  if (img.yaw_deg != 0)
    result.notes.push_back(job.name + ": cmgen ignores the file's envmap convention and rotation_deg: its levels are "
                                      "compared with the reference of the file's pixels as they are (yaw 0)");
}

bool wants(const ChartOptions& opt, const char* method) {
  return std::find(opt.methods.begin(), opt.methods.end(), method) != opt.methods.end();
}

// A level's sample (host/reference/level_sample.h, its bright stratum drawn from the auto rule's bake) and its
// reference values there.
struct LevelTruth {
  reference::LevelSample sample;
  std::vector<std::array<double, 3>> truth;
};

// The auto level's BC6H point: its faces encoded on the device, decoded, measured like the rest.
ChartRow bc6hRow(ClRuntime& cl, const CubeMap& c, const ChartRow& autoRow, const LevelTruth& t) {
  std::vector<RgbImage> faces;
  for (int f = 0; f < 6; ++f) faces.push_back({c.size, c.size, c.at(f, 0, 0)});
  const Stopwatch sw;
  const Bc6hEncoded enc = encodeBc6h(cl, faces);
  const double secs = sw.seconds();
  CubeMap decoded(c.size);
  size_t bytes = 0;
  for (int f = 0; f < 6; ++f) {
    const std::vector<float> rgb = decodeBc6h(enc.images[f].data(), c.size, c.size);
    std::copy(rgb.begin(), rgb.end(), decoded.at(f, 0, 0));
    bytes += enc.images[f].size();
  }
  const reference::TexelErrors e = reference::compareTexels(decoded, t.sample, t.truth);
  ChartRow r = autoRow;
  r.method = "auto+bc6h", r.seconds += secs, r.rel_rmse = e.rel_rmse, r.max_rel_error = e.max_rel_error, r.bytes = bytes;
  return r;
}

// The auto level stored as a packed GPU pixel (host/io/gpu_pixels.h) and read back.
ChartRow packedRow(GpuPixel p, const CubeMap& c, const ChartRow& autoRow, const LevelTruth& t) {
  CubeMap back(c.size);
  size_t bytes = 0;
  for (int f = 0; f < 6; ++f) {
    const PackedImage packed = packPixels(p, c.at(f, 0, 0), c.size, c.size);
    const std::vector<float> rgb = unpackPixels(p, packed.bytes.data(), c.size, c.size);
    std::copy(rgb.begin(), rgb.end(), back.at(f, 0, 0));
    bytes += packed.bytes.size();
  }
  const reference::TexelErrors e = reference::compareTexels(back, t.sample, t.truth);
  ChartRow r = autoRow;
  r.method = std::string("auto+") + name(p), r.rel_rmse = e.rel_rmse, r.max_rel_error = e.max_rel_error, r.bytes = bytes;
  return r;
}

void addStorageRows(ClRuntime& cl, const CubeMap& c, const LevelTruth& t, std::vector<ChartRow>& rows) {
  const ChartRow autoRow = rows.back();
  for (GpuPixel p : {GpuPixel::Float, GpuPixel::Half, GpuPixel::Rgb9e5, GpuPixel::B10g11r11})
    rows.push_back(packedRow(p, c, autoRow, t));
  rows.push_back(bc6hRow(cl, c, autoRow, t));
}

// The job's input as a bake sees it: the equirect turned by rotation_deg, and the input cube when it came as one.
// Level k's points: FIS at each draw count, quadrature at each pyramid level and the auto rule (base), each baked,
// timed on the device and measured against the reference on the level's texel subset.
void chartLevel(ClRuntime& cl, const Job& job, int k, const LevelPlan& base, const SpecularSource& src,
                const LevelTruth& t, const ChartOptions& opt, std::vector<ChartRow>& rows, const Progress& progress) {
  const int n = base.face_size;
  auto add = [&](const LevelPlan& p, const std::string& method, int samples) {
    double ms = 0;
    const CubeMap c = bakeSpecularLevel(cl, src, p, &ms);
    const reference::TexelErrors e = reference::compareTexels(c, t.sample, t.truth);
    rows.push_back({job.name, method, samples, k, p.alpha, ms / 1000.0, e.rel_rmse, e.max_rel_error,
                    size_t(6) * n * n * 8});
    if (method == "auto") addStorageRows(cl, c, t, rows);
  };
  if (progress) progress(job.name + ": level " + std::to_string(k) + " methods");
  if (wants(opt, "fis"))
    for (int sm : opt.samples) {
      LevelPlan p = base;
      p.method = LevelMethod::Fis;
      p.samples = sm;
      add(p, "fis", sm);
    }
  if (wants(opt, "quadrature"))
    for (int np : src.pyramid_sizes) {
      if (np < 4 || double(np) * np * n * n * 36 > 4e9) continue;
      LevelPlan p = base;
      p.method = LevelMethod::Quadrature;
      p.quadrature_face_size = np;
      add(p, "quadrature", 6 * np * np);
    }
  if (wants(opt, "window") && n % 8 == 0 && windowResolvesBrightTexels(base.alpha, src.bright.max_rho))
    for (int np : src.pyramid_sizes) {
      if (np < 8 || np > 2 * n) continue;
      LevelPlan p = base;
      p.method = LevelMethod::Window;
      p.quadrature_face_size = np;
      add(p, "window", int(std::lround(windowTerms(np, n, base.alpha))));
    }
  if (wants(opt, "auto"))
    add(base, "auto", base.method == LevelMethod::Quadrature ? 6 * base.quadrature_face_size * base.quadrature_face_size
                                                             : base.samples);
}

// The irradiance cube's point: the whole bakeIrradiance timed, measured against the reference irradiance cube.
void chartIrradiance(ClRuntime& cl, const Job& job, const Environment& env, const reference::SourceTexels& ref,
                     const ChartOptions& opt, std::vector<ChartRow>& rows, const Progress& progress) {
  if (progress) progress(job.name + ": irradiance");
  const Stopwatch sw;
  const IrradianceResult ir = bakeIrradiance(cl, env.image, job.irradiance_settings, env.inputCube());
  const double secs = sw.seconds();
  const int n = ir.cube.size;
  const reference::LevelSample sample = reference::levelSample(ir.cube, size_t(opt.texels));
  const std::vector<double> full = reference::irradianceCube(ref, n);
  std::vector<std::array<double, 3>> truth;
  for (const auto& t : sample.ids) {
    const size_t at = ((size_t(t.face) * n + t.j) * n + t.i) * 3;
    truth.push_back({full[at], full[at + 1], full[at + 2]});
  }
  const reference::TexelErrors e = reference::compareTexels(ir.cube, sample, truth);
  rows.push_back({job.name, "irradiance", 6 * 32 * 32, -1, 1.0, secs, e.rel_rmse, e.max_rel_error, size_t(6) * n * n * 8});
}

// cmgen as opt.cmgen asks for it, "" (and a note why) when there is none.
std::string chartCmgenPath(const ChartOptions& opt, std::vector<std::string>& notes) {
  const std::string cmgen = opt.cmgen == "off" ? "" : findCmgen(opt.cmgen == "auto" ? "" : opt.cmgen);
  if (opt.cmgen != "off" && cmgen.empty())
    notes.push_back(opt.cmgen == "auto" ? "cmgen is not on PATH (scripts/deps --bench installs "
                                          "libfilament-tools): no cmgen points"
                                        : opt.cmgen + ": not an executable: no cmgen points");
  return cmgen;
}

// The reference of level k on its sample, whose bright stratum is the auto rule's bake's.
LevelTruth levelTruth(ClRuntime& cl, const SpecularSource& src, const reference::SourceTexels& ref, const LevelPlan& p,
                      const ChartOptions& opt) {
  LevelTruth t;
  t.sample = reference::levelSample(bakeSpecularLevel(cl, src, p), size_t(opt.texels));
  t.truth = reference::prefilteredTexels(ref, p.face_size, p.alpha, t.sample.ids);
  return t;
}

// The whole chain at each error target: its device time and its worst level, one bake point each.
void chartTargets(ClRuntime& cl, const Job& job, const SpecularSource& src, int count,
                  const std::vector<LevelTruth>& truths, std::vector<BakePoint>& bakes) {
  for (double target : kChartTargets) {
    SpecularSettings s = job.specular_settings;
    s.error_target = target;
    const std::vector<LevelPlan> plans = planSpecularLevels(src.n0, count, src.pyramid_sizes.front(), src.bright, s);
    BakePoint b{job.name, "envbake", target, (src.resample.kernel_ms + src.pyramid_ms) / 1000.0, 0, 0};
    for (int k = 0; k < count; ++k) {
      b.bytes += size_t(6) * plans[size_t(k)].face_size * plans[size_t(k)].face_size * 8;
      if (k == 0) continue;
      double ms = 0;
      const CubeMap c = bakeSpecularLevel(cl, src, plans[size_t(k)], &ms);
      b.seconds += ms / 1000.0;
      b.worst_rel_rmse = std::max(b.worst_rel_rmse, reference::compareTexels(c, truths[size_t(k)].sample,
                                                                              truths[size_t(k)].truth).rel_rmse);
    }
    bakes.push_back(b);
  }
}

}  // namespace

ChartResult chartJobs(ClRuntime& cl, const JobFile& file, const std::vector<const Job*>& jobs, const ChartOptions& opt,
                      const Progress& progress) {
  ChartResult result;
  const std::string cmgen = chartCmgenPath(opt, result.notes);
  for (const Job* job : jobs) {
    const Environment env = resolveEnvironment(&cl, job->input, job->rotation_deg, job->cube_size);
    const EquirectImage& img = env.image;
    const CubeMap* cube = env.inputCube();
    const int n0 = env.cube_size;
    const SpecularSettings& s = job->specular_settings;
    const int count = s.levels > 0 ? s.levels : specularLevelCount(n0, s.min_face_size);
    const SpecularSource src =
        prepareSpecularSource(cl, img, n0, brightThresholdOverMean(), maxBrightTexels(), cube);
    const std::vector<LevelPlan> plans = planSpecularLevels(n0, count, src.pyramid_sizes.front(), src.bright, s);
    const reference::SourceTexels ref = cube ? reference::sourceTexels(*cube) : reference::sourceTexels(img);
    std::vector<LevelTruth> truths(static_cast<size_t>(count));
    for (int k = 1; k < count; ++k) {
      const LevelPlan& p = plans[size_t(k)];
      if (progress) progress(job->name + ": level " + std::to_string(k) + " reference");
      truths[size_t(k)] = levelTruth(cl, src, ref, p, opt);
      result.levels.push_back({job->name, k, p.face_size, p.roughness, p.alpha});
      if (progress) progress(job->name + ": level " + std::to_string(k) + " methods");
      chartLevel(cl, *job, k, p, src, truths[size_t(k)], opt, result.rows, progress);
    }
    if (progress) progress(job->name + ": the chain at each error target");
    chartTargets(cl, *job, src, count, truths, result.bakes);
    if (!cmgen.empty())
      chartCmgen(cmgen, *job, img, n0, fs::path(file.output_dir) / "chart_cmgen",
                 !cube && img.yaw_deg == 0 ? &ref : nullptr, opt, result, progress);
    if (job->irradiance) chartIrradiance(cl, *job, env, ref, opt, result.rows, progress);
  }
  return result;
}

namespace {

std::string chartCsv(const std::vector<ChartRow>& rows) {
  std::ostringstream csv;
  csv << "map,method,samples,level,alpha,seconds,rel_rmse,max_rel_error,bytes\n";
  for (const ChartRow& r : rows)
    csv << r.map << "," << r.method << "," << r.samples << "," << r.level << "," << r.alpha << "," << r.seconds << ","
        << r.rel_rmse << "," << r.max_rel_error << "," << r.bytes << "\n";
  return csv.str();
}

std::string bakePointsCsv(const std::vector<BakePoint>& bakes) {
  std::ostringstream csv;
  csv << "map,who,error_target,seconds,worst_rel_rmse,bytes\n";
  for (const BakePoint& b : bakes)
    csv << b.map << "," << b.who << "," << b.target << "," << b.seconds << "," << b.worst_rel_rmse << "," << b.bytes
        << "\n";
  return csv.str();
}

}  // namespace

std::vector<std::string> writeChart(const std::string& dir, const ChartResult& chart, double target) {
  fs::create_directories(dir);
  std::vector<std::string> written;
  auto put = [&](const std::string& file, const std::string& text) {
    const std::string path = (fs::path(dir) / file).string();
    writeTextAtomically(path, text);
    written.push_back(path);
  };
  put("speed_accuracy.csv", chartCsv(chart.rows));
  put("bake_points.csv", bakePointsCsv(chart.bakes));
  for (const std::string& map : chartMaps(chart)) put(mapFigureFile(map), mapFigureSvg(chart, map, target));
  put("speed_accuracy.svg", overviewSvg(chart, target));
  put("index.html", chartHtml(chart, target));
  return written;
}

}  // namespace envbake
