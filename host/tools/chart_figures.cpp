#include "tools/chart_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "tools/svg_panel.h"

namespace envbake {

namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

std::string percent(double v) { return axisLabel(Axis::Fraction, std::stod(fmt("%.2g", v))); }

std::vector<const ChartRow*> rowsOf(const ChartResult& c, const std::string& map, int level,
                                    const std::string& method) {
  std::vector<const ChartRow*> out;
  for (const ChartRow& r : c.rows)
    if (r.map == map && r.level == level && r.method == method) out.push_back(&r);
  return out;
}

SvgSeries seriesOf(const std::vector<const ChartRow*>& rows, const std::string& label, const std::string& colour) {
  SvgSeries s;
  s.label = label, s.colour = colour;
  for (const ChartRow* r : rows) s.x.push_back(r->seconds), s.y.push_back(r->rel_rmse);
  return s;
}

// The points no other point beats in both time and error.
SvgSeries paretoFront(const std::vector<const ChartRow*>& rows) {
  std::vector<const ChartRow*> sorted = rows;
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->seconds < b->seconds; });
  SvgSeries s;
  s.label = "Pareto front", s.colour = "#bbbbbb", s.width = 6;
  double best = INFINITY;
  for (const ChartRow* r : sorted)
    if (r->rel_rmse < best) best = r->rel_rmse, s.x.push_back(r->seconds), s.y.push_back(r->rel_rmse);
  return s;
}

SvgPanel levelPanel(const ChartResult& c, const ChartLevel& lv, double target) {
  SvgPanel p;
  p.title = fmt("level %.0f: roughness %.2f, %.0f^2 faces", lv.level, lv.roughness, lv.face_size);
  p.x_title = "device time of the level", p.y_title = "relRMSE";
  p.target = target, p.target_label = "target " + percent(target);
  std::vector<const ChartRow*> all;
  for (const char* m : {"fis", "quadrature", "window", "auto"})
    for (const ChartRow* r : rowsOf(c, lv.map, lv.level, m)) all.push_back(r);
  p.series.push_back(paretoFront(all));
  p.series.push_back(seriesOf(rowsOf(c, lv.map, lv.level, "fis"), "FIS", "#1f77b4"));
  SvgSeries quad = seriesOf(rowsOf(c, lv.map, lv.level, "quadrature"), "quadrature", "#ff7f0e");
  quad.dash = "5,3";
  p.series.push_back(quad);
  SvgSeries window = seriesOf(rowsOf(c, lv.map, lv.level, "window"), "window", "#2ca02c");
  window.dash = "2,2";
  p.series.push_back(window);
  SvgSeries chosen = seriesOf(rowsOf(c, lv.map, lv.level, "auto"), "auto", "#000000");
  chosen.mark = Mark::Dot, chosen.line = false;
  p.series.push_back(chosen);
  const auto cm = rowsOf(c, lv.map, lv.level, "cmgen");
  SvgSeries cmgen = seriesOf(cm, cm.empty() ? "" : fmt("cmgen (alpha %.3f)", cm[0]->alpha), "#d62728");
  cmgen.mark = Mark::Square, cmgen.line = false;
  p.series.push_back(cmgen);
  return p;
}

// "cmgen 6x the time; worst level 0.11% against 12%": how much faster than cmgen, at what error.
std::string chainSubtitle(const ChartResult& c, const std::string& map, double target) {
  const MapSummary s = mapSummary(c, map, target);
  if (!s.envbake) return "";
  const std::string at =
      "envbake at " + percent(s.envbake->target) + ": worst level " + percent(s.envbake->worst_rel_rmse);
  if (!s.cmgen) return at;
  return fmt("cmgen %.0fx the time; ", s.cmgen->seconds / std::max(s.envbake->seconds, 1e-9)) + "worst level " +
         percent(s.envbake->worst_rel_rmse) + " against cmgen's " + percent(s.cmgen->worst_rel_rmse);
}

SvgPanel chainPanel(const ChartResult& c, const std::string& map, double target, bool titled) {
  SvgPanel p;
  p.title = titled ? map : "the whole chain";
  p.subtitle = chainSubtitle(c, map, target);
  p.x_title = "time: envbake's chain on the device; cmgen's whole run", p.y_title = "worst level's relRMSE";
  p.target = target, p.target_label = "target " + percent(target);
  SvgSeries env, cm;
  env.label = "envbake", env.colour = "#000000", env.mark = Mark::Dot;
  cm.label = "cmgen", cm.colour = "#d62728", cm.mark = Mark::Square, cm.line = false;
  for (const BakePoint& b : c.bakes) {
    if (b.map != map) continue;
    SvgSeries& s = b.who == "cmgen" ? cm : env;
    s.x.push_back(b.seconds), s.y.push_back(b.worst_rel_rmse);
    s.point_labels.push_back(b.who == "cmgen" ? fmt("%.1f s", b.seconds) : "at " + percent(b.target));
  }
  p.series = {env, cm};
  return p;
}

SvgPanel storagePanel(const ChartResult& c, const std::string& map, double target) {
  SvgPanel p;
  p.title = "storage of the auto levels";
  p.x_axis = Axis::Bytes, p.x_title = "bytes of levels 1 .. K-1 on the GPU", p.y_title = "worst level's relRMSE";
  p.target = target, p.target_label = "target " + percent(target);
  const char* colours[] = {"#9467bd", "#000000", "#1f77b4", "#2ca02c", "#d62728"};
  int i = 0;
  for (const char* pixel : {"float", "half", "rgb9e5", "b10g11r11", "bc6h"}) {
    double bytes = 0, worst = 0;
    for (const ChartRow& r : c.rows)
      if (r.map == map && r.method == std::string("auto+") + pixel)
        bytes += double(r.bytes), worst = std::max(worst, r.rel_rmse);
    SvgSeries s;
    s.label = pixel, s.colour = colours[i++], s.mark = Mark::Ring, s.line = false;
    if (bytes > 0) s.x = {bytes}, s.y = {std::max(worst, 1e-7)};
    p.series.push_back(s);
  }
  return p;
}

std::string summaryLine(const MapSummary& s) {
  if (!s.envbake) return "no whole-chain points";
  std::string t = "envbake at the " + percent(s.envbake->target) + " target: " +
                  axisLabel(Axis::Seconds, std::stod(fmt("%.3g", s.envbake->seconds))) + ", worst level " +
                  percent(s.envbake->worst_rel_rmse);
  if (!s.cmgen) return t + "; no cmgen points";
  return t + "; cmgen: " + fmt("%.2f s", s.cmgen->seconds) + ", worst level " + percent(s.cmgen->worst_rel_rmse) +
         fmt(": %.0fx the time", s.cmgen->seconds / std::max(s.envbake->seconds, 1e-9));
}

std::string safeName(const std::string& s) {
  std::string o;
  for (char ch : s) o += std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' ? ch : '_';
  return o;
}

std::string html(const std::string& s) {
  std::string o;
  for (char ch : s) o += ch == '<' ? std::string("&lt;") : ch == '&' ? std::string("&amp;") : std::string(1, ch);
  return o;
}

// A click on a column header sorts the table by it (numbers as numbers), again to reverse.
constexpr const char* kSortScript = R"(<script>
document.querySelectorAll('table.sortable th').forEach((th, i) => th.onclick = () => {
  const body = th.closest('table').tBodies[0], rows = [...body.rows];
  const dir = th.dataset.dir = th.dataset.dir === 'up' ? 'down' : 'up';
  const key = r => r.cells[i].dataset.v ?? r.cells[i].textContent;
  rows.sort((a, b) => {
    const x = key(a), y = key(b), nx = parseFloat(x), ny = parseFloat(y);
    const c = isNaN(nx) || isNaN(ny) ? x.localeCompare(y) : nx - ny;
    return dir === 'up' ? c : -c;
  });
  rows.forEach(r => body.appendChild(r));
});
</script>)";

constexpr const char* kStyle =
    "<style>body{font-family:sans-serif;max-width:1220px;margin:0 auto;padding:0 10px}img{width:100%;height:auto}"
    "table{border-collapse:collapse;font-size:13px}td,th{padding:2px 8px;text-align:right;border-bottom:1px solid "
    "#eee}th{cursor:pointer;background:#f2f2f2}td:first-child,th:first-child{text-align:left}</style>";

std::string summaryTable(const ChartResult& c, double target) {
  std::ostringstream o;
  o << "<table class='sortable'><thead><tr><th>map</th><th>envbake chain (s)</th><th>envbake worst level</th>"
    << "<th>cmgen run (s)</th><th>cmgen worst level</th><th>cmgen time / envbake's</th></tr></thead><tbody>";
  for (const std::string& map : chartMaps(c)) {
    const MapSummary s = mapSummary(c, map, target);
    if (!s.envbake) continue;
    o << "<tr><td>" << html(map) << "</td><td>" << fmt("%.3f", s.envbake->seconds) << "</td><td data-v='"
      << s.envbake->worst_rel_rmse << "'>" << percent(s.envbake->worst_rel_rmse) << "</td>";
    if (s.cmgen)
      o << "<td>" << fmt("%.2f", s.cmgen->seconds) << "</td><td data-v='" << s.cmgen->worst_rel_rmse << "'>"
        << percent(s.cmgen->worst_rel_rmse) << "</td><td>"
        << fmt("%.1f", s.cmgen->seconds / std::max(s.envbake->seconds, 1e-9)) << "</td>";
    else
      o << "<td>-</td><td>-</td><td>-</td>";
    o << "</tr>";
  }
  o << "</tbody></table>";
  return o.str();
}

std::string rowsTable(const ChartResult& c) {
  std::ostringstream o;
  o << "<table class='sortable'><thead><tr><th>map</th><th>method</th><th>samples</th><th>level</th><th>alpha</th>"
    << "<th>time (ms)</th><th>relRMSE (%)</th><th>worst texel (%)</th><th>bytes</th></tr></thead><tbody>";
  for (const ChartRow& r : c.rows)
    o << "<tr><td>" << html(r.map) << "</td><td>" << r.method << "</td><td>" << r.samples << "</td><td>" << r.level
      << "</td><td>" << fmt("%.4f", r.alpha) << "</td><td>" << fmt("%.3f", 1000 * r.seconds) << "</td><td>"
      << fmt("%.4f", 100 * r.rel_rmse) << "</td><td>" << fmt("%.3f", 100 * r.max_rel_error) << "</td><td>" << r.bytes
      << "</td></tr>";
  o << "</tbody></table>";
  return o.str();
}

}  // namespace

std::vector<std::string> chartMaps(const ChartResult& chart) {
  std::vector<std::string> maps;
  for (const ChartRow& r : chart.rows)
    if (std::find(maps.begin(), maps.end(), r.map) == maps.end()) maps.push_back(r.map);
  return maps;
}

std::string mapFigureFile(const std::string& map) { return "map_" + safeName(map) + ".svg"; }

MapSummary mapSummary(const ChartResult& chart, const std::string& map, double target) {
  MapSummary s;
  for (const BakePoint& b : chart.bakes) {
    if (b.map != map) continue;
    if (b.who == "cmgen") s.cmgen = &b;
    else if (!s.envbake || std::fabs(std::log(b.target / target)) < std::fabs(std::log(s.envbake->target / target)))
      s.envbake = &b;
  }
  return s;
}

std::string mapFigureSvg(const ChartResult& chart, const std::string& map, double target) {
  std::vector<SvgPanel> panels;
  for (const ChartLevel& lv : chart.levels)
    if (lv.map == map) panels.push_back(levelPanel(chart, lv, target));
  panels.push_back(chainPanel(chart, map, target, false));
  panels.push_back(storagePanel(chart, map, target));
  return svgFigure(map, summaryLine(mapSummary(chart, map, target)), panels);
}

std::string overviewSvg(const ChartResult& chart, double target) {
  std::vector<SvgPanel> panels;
  for (const std::string& map : chartMaps(chart)) panels.push_back(chainPanel(chart, map, target, true));
  return svgFigure("envbake against cmgen: the whole specular chain, every map",
                   "envbake at error targets of 4% to 0.25% (dots, each labelled), cmgen's run (red square): time "
                   "against the worst level's relRMSE",
                   panels);
}

std::string chartHtml(const ChartResult& chart, double target) {
  std::ostringstream o;
  o << "<!doctype html><html><head><meta charset='utf-8'><meta name='viewport' content='width=device-width'>"
    << "<title>envbake: speed against accuracy</title>" << kStyle << "</head><body>"
    << "<h1>envbake: speed against accuracy</h1>"
    << "<p>Error: luminance relRMSE against the brute-force CPU reference on a fixed subset of texels (face centres, "
       "edges, corners; docs/conventions.md). Time: envbake's is device time (a level's kernel and read-back; a "
       "chain's adds level 0's resample and the pyramid); cmgen's is its whole run (read, prefilter, write), the "
       "same map at the same face size. The error target is "
    << percent(target) << ".</p><h2>Every map</h2>" << summaryTable(chart, target)
    << "<p><img src='speed_accuracy.svg' alt='every map: whole chain time against worst level'></p>";
  for (const std::string& map : chartMaps(chart))
    o << "<h2>" << html(map) << "</h2><p>" << html(summaryLine(mapSummary(chart, map, target)))
      << "</p><p><img src='" << mapFigureFile(map) << "' alt='" << html(map) << ": every level'></p>";
  o << "<h2>Every point</h2>" << rowsTable(chart);
  if (!chart.notes.empty()) {
    o << "<h2>Notes</h2><ul>";
    for (const std::string& n : chart.notes) o << "<li>" << html(n) << "</li>";
    o << "</ul>";
  }
  o << kSortScript << "</body></html>\n";
  return o.str();
}

}  // namespace envbake
