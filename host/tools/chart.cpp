#include "tools/chart.h"

#include "io/bc6h_decoder.h"
#include "stages/bc6h_encode.h"

#include "stages/environment.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "io/atomic_file.h"
#include "tools/cmgen_levels.h"
#include "core/conventions.h"
#include "stages/irradiance.h"
#include "io/map_loader.h"
#include "stages/procedural.h"
#include "reference/sh9.h"
#include "reference/specular.h"
#include "stages/specular.h"
#include "stages/specular_window.h"
#include "core/stopwatch.h"

namespace envbake {

namespace fs = std::filesystem;

namespace {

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
  for (const CmgenLevel& lv : run.levels) {
    if (lv.level == 0) continue;
    if (progress) progress(job.name + ": cmgen level " + std::to_string(lv.level) + " reference");
    const auto ids = reference::texelSubset(lv.cube.size, size_t(opt.texels), 16);
    const auto truth = reference::prefilteredTexels(ref, lv.cube.size, lv.alpha, ids);
    const reference::TexelErrors e = reference::compareTexels(lv.cube, ids, truth);
    result.rows.push_back({job.name, "cmgen", 0, lv.level, lv.alpha, run.seconds / double(run.levels.size()),
                           e.rel_rmse, e.max_rel_error, 0});
    if (e.nonfinite)
      result.notes.push_back(job.name + ": cmgen level " + std::to_string(lv.level) + " holds " +
                             std::to_string(e.nonfinite) + " non-finite texels among those compared");
  }
  if (img.yaw_deg != 0)
    result.notes.push_back(job.name + ": cmgen ignores the file's envmap convention and rotation_deg: its levels are "
                                      "compared with the reference of the file's pixels as they are (yaw 0)");
}

bool wants(const ChartOptions& opt, const char* method) {
  return std::find(opt.methods.begin(), opt.methods.end(), method) != opt.methods.end();
}

// The auto level's block-compressed point: its faces BC6H-encoded on the device, decoded, measured like the rest.
ChartRow bc6hRow(ClRuntime& cl, const CubeMap& c, const ChartRow& autoRow, const std::vector<reference::TexelId>& ids,
                 const std::vector<std::array<double, 3>>& truth) {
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
  const reference::TexelErrors e = reference::compareTexels(decoded, ids, truth);
  ChartRow r = autoRow;
  r.method = "auto+bc6h", r.seconds += secs, r.rel_rmse = e.rel_rmse, r.max_rel_error = e.max_rel_error, r.bytes = bytes;
  return r;
}

// The job's input as a bake sees it: the equirect turned by rotation_deg, and the input cube when it came as one.
// Level k's points: FIS at each draw count, quadrature at each pyramid level and the auto rule (base), each baked,
// timed on the device and measured against the reference on the level's texel subset.
void chartLevel(ClRuntime& cl, const Job& job, int k, const LevelPlan& base, const SpecularSource& src,
                const reference::SourceTexels& ref, const ChartOptions& opt, std::vector<ChartRow>& rows,
                const Progress& progress) {
  const int n = base.face_size;
  if (progress) progress(job.name + ": level " + std::to_string(k) + " reference");
  const auto ids = reference::texelSubset(n, size_t(opt.texels), 16);
  const auto truth = reference::prefilteredTexels(ref, n, base.alpha, ids);
  auto add = [&](const LevelPlan& p, const std::string& method, int samples) {
    double ms = 0;
    const CubeMap c = bakeSpecularLevel(cl, src, p, &ms);
    const reference::TexelErrors e = reference::compareTexels(c, ids, truth);
    rows.push_back({job.name, method, samples, k, p.alpha, ms / 1000.0, e.rel_rmse, e.max_rel_error,
                    size_t(6) * n * n * 8});
    if (method == "auto") rows.push_back(bc6hRow(cl, c, rows.back(), ids, truth));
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
  const auto ids = reference::texelSubset(n, size_t(opt.texels), 16);
  const std::vector<double> full = reference::irradianceCube(ref, n);
  std::vector<std::array<double, 3>> truth;
  for (const auto& t : ids) {
    const size_t at = ((size_t(t.face) * n + t.j) * n + t.i) * 3;
    truth.push_back({full[at], full[at + 1], full[at + 2]});
  }
  const reference::TexelErrors e = reference::compareTexels(ir.cube, ids, truth);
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
    for (int k = 1; k < count; ++k) chartLevel(cl, *job, k, plans[k], src, ref, opt, result.rows, progress);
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

// The SVG's frame: x = log10 seconds, y = log10 relRMSE, each range the rows' (and the target's) plus a margin.
struct ChartFrame {
  static constexpr double W = 900, H = 600, L = 70, R = 20, T = 30, B = 60;  // size and margins, pixels
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  static double finite(double v) { return std::isfinite(v) ? v : 1e3; }  // a non-finite error plots at the top
  double px(double s) const { return L + (std::log10(std::max(s, 1e-5)) - x0) / (x1 - x0) * (W - L - R); }
  double py(double e) const { return T + (y1 - std::log10(std::max(finite(e), 1e-6))) / (y1 - y0) * (H - T - B); }
};

ChartFrame chartFrame(const std::vector<ChartRow>& rows, double target) {
  ChartFrame f;
  for (const ChartRow& r : rows) {
    const double x = std::log10(std::max(r.seconds, 1e-5)), y = std::log10(std::max(f.finite(r.rel_rmse), 1e-6));
    f.x0 = std::min(f.x0, x), f.x1 = std::max(f.x1, x), f.y0 = std::min(f.y0, y), f.y1 = std::max(f.y1, y);
  }
  f.y0 = std::min(f.y0, std::log10(target)) - 0.1, f.y1 = std::max(f.y1, std::log10(target)) + 0.1;
  f.x0 -= 0.1, f.x1 += 0.1;
  return f;
}

// The decade grid lines, the error target and the axis titles.
void svgAxes(std::ostream& svg, const ChartFrame& f, double target) {
  const double W = f.W, H = f.H, L = f.L, R = f.R, T = f.T, B = f.B;
  for (int e = int(std::floor(f.y0)); e <= int(std::ceil(f.y1)); ++e) {
    const double y = T + (f.y1 - e) / (f.y1 - f.y0) * (H - T - B);
    if (y < T || y > H - B) continue;
    svg << "<line x1='" << L << "' x2='" << W - R << "' y1='" << y << "' y2='" << y << "' stroke='#ddd'/>"
        << "<text x='5' y='" << y + 4 << "'>1e" << e << "</text>\n";
  }
  for (int e = int(std::floor(f.x0)); e <= int(std::ceil(f.x1)); ++e) {
    const double x = L + (e - f.x0) / (f.x1 - f.x0) * (W - L - R);
    if (x < L || x > W - R) continue;
    svg << "<line y1='" << T << "' y2='" << H - B << "' x1='" << x << "' x2='" << x << "' stroke='#ddd'/>"
        << "<text y='" << H - B + 15 << "' x='" << x - 10 << "'>1e" << e << " s</text>\n";
  }
  svg << "<line x1='" << L << "' x2='" << W - R << "' y1='" << f.py(target) << "' y2='" << f.py(target)
      << "' stroke='red' stroke-dasharray='6,4'/><text x='" << W - R - 120 << "' y='" << f.py(target) - 5
      << "' fill='red'>error target " << target * 100 << "%</text>\n";
  svg << "<text x='" << W / 2 - 120 << "' y='" << H - 15 << "'>kernel time per level (s, log)</text>"
      << "<text x='15' y='" << T - 10 << "'>luminance relRMSE against the reference (log)</text>\n";
}

// One polyline per (map, method, level) of the FIS, quadrature and window rows, in time order.
void svgCurves(std::ostream& svg, const ChartFrame& f, const std::vector<ChartRow>& rows) {
  const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
  std::map<std::string, std::vector<const ChartRow*>> curves;
  for (const ChartRow& r : rows)
    if (r.method == "fis" || r.method == "quadrature" || r.method == "window")
      curves[r.map + " " + r.method + " L" + std::to_string(r.level)].push_back(&r);
  int c = 0;
  for (auto& [name, pts] : curves) {
    std::sort(pts.begin(), pts.end(), [](auto* a, auto* b) { return a->seconds < b->seconds; });
    svg << "<polyline fill='none' stroke='" << colours[c % 8] << "' stroke-width='1.5'"
        << (pts[0]->method == "quadrature" ? " stroke-dasharray='4,2'"
            : pts[0]->method == "window"   ? " stroke-dasharray='1,2'"
                                           : "")
        << " points='";
    for (auto* p : pts) svg << f.px(p->seconds) << "," << f.py(p->rel_rmse) << " ";
    svg << "'><title>" << name << "</title></polyline>\n";
    ++c;
  }
}

// The single points: auto (dots), irradiance (rings), cmgen (red squares).
void svgMarkers(std::ostream& svg, const ChartFrame& f, const std::vector<ChartRow>& rows) {
  for (const ChartRow& r : rows)
    if (r.method == "auto" || r.method == "irradiance")
      svg << "<circle cx='" << f.px(r.seconds) << "' cy='" << f.py(r.rel_rmse) << "' r='4' fill='"
          << (r.method == "auto" ? "black" : "none") << "' stroke='black'><title>" << r.map << " " << r.method
          << " L" << r.level << "</title></circle>\n";
  for (const ChartRow& r : rows)
    if (r.method == "cmgen")
      svg << "<rect x='" << f.px(r.seconds) - 4 << "' y='" << f.py(r.rel_rmse) - 4
          << "' width='8' height='8' fill='none' "
          << "stroke='#d62728' stroke-width='1.5'><title>" << r.map << " cmgen L" << r.level << " (alpha " << r.alpha
          << ")</title></rect>\n";
}

// Log error against log time, one curve per method and level, the auto points marked, the error target drawn.
std::string chartSvg(const std::vector<ChartRow>& rows, double target) {
  const ChartFrame f = chartFrame(rows, target);
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << f.W << "' height='" << f.H
      << "' font-family='sans-serif' "
      << "font-size='11'>\n<rect width='100%' height='100%' fill='white'/>\n";
  svgAxes(svg, f, target);
  svgCurves(svg, f, rows);
  svgMarkers(svg, f, rows);
  svg << "<text x='" << f.L + 10 << "' y='" << f.T + 15
      << "'>solid: FIS over draw counts; dashed: quadrature over pyramid "
      << "levels; dotted: the window quadrature from each level; dots: the auto rule; rings: irradiance; red squares: cmgen (whole run / its levels)</text>\n</svg>\n";
  return svg.str();
}

// The page: the SVG, every row as a table, the notes, and what the times and errors are.
std::string chartHtml(const ChartResult& chart, const std::string& svg) {
  std::ostringstream html;
  html << "<!doctype html><html><head><meta charset='utf-8'><title>envbake speed against accuracy</title>"
       << "<style>body{font-family:sans-serif}td,th{padding:2px 8px;text-align:right}</style></head><body>"
       << "<h1>envbake: speed against accuracy</h1>" << svg
       << "<table><tr><th>map</th><th>method</th><th>samples</th><th>level</th><th>alpha</th><th>seconds</th>"
       << "<th>relRMSE</th><th>max rel. error</th></tr>";
  for (const ChartRow& r : chart.rows)
    html << "<tr><td>" << r.map << "</td><td>" << r.method << "</td><td>" << r.samples << "</td><td>" << r.level
         << "</td><td>" << r.alpha << "</td><td>" << r.seconds << "</td><td>" << r.rel_rmse << "</td><td>"
         << r.max_rel_error << "</td></tr>";
  html << "</table>";
  if (!chart.notes.empty()) {
    html << "<h2>Notes</h2><ul>";
    for (const std::string& n : chart.notes) html << "<li>" << n << "</li>";
    html << "</ul>";
  }
  html << "<p>Time: envbake's rows are the device time of one level (kernel and read-back); cmgen's are its whole "
          "run's wall time (read, prefilter, write) divided by its level count. Error: luminance relRMSE and worst "
          "texel (relative to max(Y, 1% of the mean)) against the brute-force CPU reference on a fixed subset of "
          "texels covering face centres, edges and corners (docs/conventions.md).</p></body></html>\n";
  return html.str();
}

}  // namespace

std::vector<std::string> writeChart(const std::string& dir, const ChartResult& chart, double target) {
  fs::create_directories(dir);
  const std::string csvPath = (fs::path(dir) / "speed_accuracy.csv").string();
  writeTextAtomically(csvPath, chartCsv(chart.rows));
  const std::string svg = chartSvg(chart.rows, target);
  const std::string svgPath = (fs::path(dir) / "speed_accuracy.svg").string();
  writeTextAtomically(svgPath, svg);
  const std::string htmlPath = (fs::path(dir) / "index.html").string();
  writeTextAtomically(htmlPath, chartHtml(chart, svg));
  return {csvPath, svgPath, htmlPath};
}

}  // namespace envbake
