// Log-log chart panels as SVG, for envbake chart (host/tools/chart.h): each panel a decade grid with readable tick
// labels (ms and s, percent, kB and MB), axis titles, an optional target line, and series drawn as lines and marks,
// each series named beside its rightmost point so that no curve needs a legend. A figure lays panels out in a grid
// (by default three 400-pixel columns: 1200 pixels, a laptop's width).
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace envbake {

enum class Axis { Seconds, Fraction, Bytes };  // how tick labels read: "10 ms", "1%", "64 kB"
enum class Mark { None, Dot, Ring, Square };

struct SvgSeries {
  std::string label;                 // drawn beside the rightmost point
  std::string colour = "#1f77b4";
  std::vector<double> x, y;          // positive values (log axes); a non-finite y plots at the top
  std::vector<std::string> point_labels;  // optional, one per point, drawn beside it
  bool line = true;
  Mark mark = Mark::None;
  std::string dash;                  // SVG stroke-dasharray, "" for solid
  double width = 1.5;
};

struct SvgPanel {
  std::string title;
  std::string subtitle;  // a second line under the title, "" for none
  Axis x_axis = Axis::Seconds, y_axis = Axis::Fraction;
  std::string x_title, y_title;
  std::vector<SvgSeries> series;
  std::optional<double> target;  // a horizontal dashed line at this y
  std::string target_label;
};

// The panels in a grid of `columns`, under a heading (and an optional line of prose below it).
std::string svgFigure(const std::string& heading, const std::string& subheading, const std::vector<SvgPanel>& panels,
                      int columns = 3, int panelWidth = 400, int panelHeight = 300);

// A tick label: 1e-3 s -> "1 ms", 0.01 -> "1%", 65536 bytes -> "64 kB".
std::string axisLabel(Axis a, double v);

}  // namespace envbake
