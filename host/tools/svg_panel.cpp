#include "tools/svg_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace envbake {

namespace {

constexpr double kLeft = 58, kRight = 12, kTop = 40, kBottom = 40;  // plot margins inside a panel, pixels
constexpr double kLabelHeight = 11;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

std::string escaped(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

// A panel's log10 ranges, over its points and its target, with a margin.
struct Frame {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, w = 0, h = 0;
  double px(double x) const { return kLeft + (std::log10(x) - x0) / (x1 - x0) * (w - kLeft - kRight); }
  double py(double y) const {
    const double ly = std::isfinite(y) ? std::log10(y) : y1;
    return kTop + (y1 - std::min(ly, y1)) / (y1 - y0) * (h - kTop - kBottom);
  }
};

Frame frameOf(const SvgPanel& p, double w, double h) {
  Frame f;
  f.w = w, f.h = h;
  auto take = [&](double& lo, double& hi, double v) {
    if (v > 0 && std::isfinite(v)) lo = std::min(lo, std::log10(v)), hi = std::max(hi, std::log10(v));
  };
  for (const SvgSeries& s : p.series) {
    for (double x : s.x) take(f.x0, f.x1, x);
    for (double y : s.y) take(f.y0, f.y1, y);
  }
  if (p.target) take(f.y0, f.y1, *p.target);
  if (f.x0 > f.x1) f.x0 = -3, f.x1 = 0;
  if (f.y0 > f.y1) f.y0 = -3, f.y1 = 0;
  const double mx = std::max(0.15, 0.08 * (f.x1 - f.x0)), my = std::max(0.15, 0.08 * (f.y1 - f.y0));
  f.x0 -= mx, f.x1 += mx * 2.5, f.y0 -= my, f.y1 += my;  // room on the right for the curves' names
  return f;
}

// The tick values of a log axis from 10^lo to 10^hi: the decades, and 2 and 5 times them where it spans less than two.
std::vector<double> ticks(double lo, double hi) {
  std::vector<double> t;
  const bool fine = hi - lo < 2;
  for (int e = int(std::floor(lo)); e <= int(std::ceil(hi)); ++e)
    for (double m : fine ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
      const double v = m * std::pow(10.0, e), l = std::log10(v);
      if (l >= lo && l <= hi) t.push_back(v);
    }
  return t;
}

void drawGrid(std::ostream& o, const SvgPanel& p, const Frame& f) {
  const double right = f.w - kRight, bottom = f.h - kBottom;
  for (double v : ticks(f.x0, f.x1)) {
    const double x = f.px(v);
    o << "<line x1='" << num(x) << "' x2='" << num(x) << "' y1='" << kTop << "' y2='" << bottom
      << "' stroke='#e4e4e4'/><text x='" << num(x) << "' y='" << bottom + 13 << "' text-anchor='middle'>"
      << axisLabel(p.x_axis, v) << "</text>\n";
  }
  for (double v : ticks(f.y0, f.y1)) {
    const double y = f.py(v);
    o << "<line x1='" << kLeft << "' x2='" << right << "' y1='" << num(y) << "' y2='" << num(y)
      << "' stroke='#e4e4e4'/><text x='" << kLeft - 4 << "' y='" << num(y + 4) << "' text-anchor='end'>"
      << axisLabel(p.y_axis, v) << "</text>\n";
  }
  o << "<rect x='" << kLeft << "' y='" << kTop << "' width='" << num(right - kLeft) << "' height='"
    << num(bottom - kTop) << "' fill='none' stroke='#999'/>\n";
  o << "<text x='" << num((kLeft + right) / 2) << "' y='" << f.h - 8 << "' text-anchor='middle'>"
    << escaped(p.x_title) << "</text>\n";
  o << "<text x='12' y='" << num((kTop + bottom) / 2) << "' text-anchor='middle' transform='rotate(-90 12 "
    << num((kTop + bottom) / 2) << ")'>" << escaped(p.y_title) << "</text>\n";
  o << "<text x='" << kLeft << "' y='" << kTop - 24 << "' font-weight='bold'>" << escaped(p.title) << "</text>\n";
  if (!p.subtitle.empty())
    o << "<text x='" << kLeft << "' y='" << kTop - 10 << "'>" << escaped(p.subtitle) << "</text>\n";
  if (p.target) {
    const double y = f.py(*p.target);
    o << "<line x1='" << kLeft << "' x2='" << right << "' y1='" << num(y) << "' y2='" << num(y)
      << "' stroke='#d00' stroke-dasharray='6,4'/><text x='" << num(right - 4) << "' y='" << num(y - 4)
      << "' text-anchor='end' fill='#d00'>" << escaped(p.target_label) << "</text>\n";
  }
}

void drawMark(std::ostream& o, Mark m, double x, double y, const std::string& colour) {
  if (m == Mark::Dot)
    o << "<circle cx='" << num(x) << "' cy='" << num(y) << "' r='4' fill='" << colour << "'/>";
  else if (m == Mark::Ring)
    o << "<circle cx='" << num(x) << "' cy='" << num(y) << "' r='4.5' fill='white' stroke='" << colour
      << "' stroke-width='1.5'/>";
  else if (m == Mark::Square)
    o << "<rect x='" << num(x - 4.5) << "' y='" << num(y - 4.5) << "' width='9' height='9' fill='white' stroke='"
      << colour << "' stroke-width='2'/>";
}

// Names placed so far in a panel: a new one moves down (then up) until it overlaps none.
struct LabelPlacer {
  struct Box {
    double x0, x1, y0, y1;
  };
  std::vector<Box> boxes;
  double place(double x, double y, double width) {
    for (int step = 0; step < 12; ++step) {
      const double dy = (step % 2 ? 1 : -1) * ((step + 1) / 2) * kLabelHeight, yy = y + dy;
      const Box b{x, x + width, yy - kLabelHeight + 2, yy + 2};
      const bool free = std::none_of(boxes.begin(), boxes.end(), [&](const Box& o) {
        return b.x0 < o.x1 && o.x0 < b.x1 && b.y0 < o.y1 && o.y0 < b.y1;
      });
      if (free) {
        boxes.push_back(b);
        return yy;
      }
    }
    return y;
  }
};

void drawLabel(std::ostream& o, LabelPlacer& placer, const Frame& f, double x, double y, const std::string& text,
               const std::string& colour) {
  const double width = 6.0 * double(text.size());
  const bool left = x + 8 + width > f.w - 2;  // no room on the right: the name goes left of the point
  const double x0 = left ? x - 8 - width : x + 8;
  const double yy = placer.place(x0, y + 4, width);
  o << "<text x='" << num(x0) << "' y='" << num(yy) << "' fill='" << colour << "'>" << escaped(text) << "</text>\n";
}

void drawSeries(std::ostream& o, const SvgSeries& s, const Frame& f, LabelPlacer& placer) {
  if (s.x.empty()) return;
  std::vector<size_t> order(s.x.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return s.x[a] < s.x[b]; });
  if (s.line && order.size() > 1) {
    o << "<polyline fill='none' stroke='" << s.colour << "' stroke-width='" << s.width << "'"
      << (s.dash.empty() ? "" : " stroke-dasharray='" + s.dash + "'") << " points='";
    for (size_t i : order) o << num(f.px(s.x[i])) << "," << num(f.py(s.y[i])) << " ";
    o << "'><title>" << escaped(s.label) << "</title></polyline>\n";
  }
  for (size_t i : order) {
    drawMark(o, s.mark, f.px(s.x[i]), f.py(s.y[i]), s.colour);
    if (i < s.point_labels.size() && !s.point_labels[i].empty())
      drawLabel(o, placer, f, f.px(s.x[i]), f.py(s.y[i]), s.point_labels[i], s.colour);
  }
  if (!s.label.empty()) drawLabel(o, placer, f, f.px(s.x[order.back()]), f.py(s.y[order.back()]), s.label, s.colour);
}

std::string panelSvg(const SvgPanel& p, double w, double h) {
  const Frame f = frameOf(p, w, h);
  std::ostringstream o;
  drawGrid(o, p, f);
  LabelPlacer placer;
  for (const SvgSeries& s : p.series) drawSeries(o, s, f, placer);
  return o.str();
}

}  // namespace

std::string axisLabel(Axis a, double v) {
  char b[32];
  auto trim = [](double x) {
    char t[32];
    std::snprintf(t, sizeof t, "%g", x);
    return std::string(t);
  };
  switch (a) {
    case Axis::Seconds:
      if (v < 1e-3) std::snprintf(b, sizeof b, "%s us", trim(v * 1e6).c_str());
      else if (v < 1) std::snprintf(b, sizeof b, "%s ms", trim(v * 1e3).c_str());
      else std::snprintf(b, sizeof b, "%s s", trim(v).c_str());
      return b;
    case Axis::Fraction: std::snprintf(b, sizeof b, "%s%%", trim(v * 100).c_str()); return b;
    case Axis::Bytes:
      if (v < 1e3) std::snprintf(b, sizeof b, "%s B", trim(v).c_str());
      else if (v < 1e6) std::snprintf(b, sizeof b, "%s kB", trim(v / 1e3).c_str());
      else std::snprintf(b, sizeof b, "%s MB", trim(v / 1e6).c_str());
      return b;
  }
  return "";
}

std::string svgFigure(const std::string& heading, const std::string& subheading, const std::vector<SvgPanel>& panels,
                      int columns, int panelWidth, int panelHeight) {
  const int rows = (int(panels.size()) + columns - 1) / std::max(columns, 1);
  const int head = subheading.empty() ? 30 : 48;
  const int w = columns * panelWidth, h = head + rows * panelHeight;
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h << "' viewBox='0 0 " << w << " "
    << h << "' font-family='sans-serif' font-size='11'>\n<rect width='100%' height='100%' fill='white'/>\n"
    << "<text x='8' y='20' font-size='15' font-weight='bold'>" << escaped(heading) << "</text>\n";
  if (!subheading.empty()) o << "<text x='8' y='38' font-size='12'>" << escaped(subheading) << "</text>\n";
  for (size_t i = 0; i < panels.size(); ++i) {
    const int col = int(i) % columns, row = int(i) / columns;
    o << "<g transform='translate(" << col * panelWidth << "," << head + row * panelHeight << ")'>\n"
      << panelSvg(panels[i], panelWidth, panelHeight) << "</g>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace envbake
