// The figures and the page of envbake chart, drawn from its rows (host/tools/chart.h) with host/tools/svg_panel.h:
//  - map_<name>.svg, per map: a panel per level k >= 1 (error against device time: FIS over draw counts, quadrature
//    over pyramid levels and the window quadrature, each curve named; their Pareto front in grey; the auto rule's
//    choice as a black dot; cmgen's level, at its own alpha, as a red square), the whole chain (its device time
//    against its worst level at each error target, cmgen's whole run beside it) and the storage (the auto levels'
//    bytes in each GPU pixel against the worst of them read back);
//  - speed_accuracy.svg: every map's whole-chain panel, side by side;
//  - index.html: per map, envbake at the error target against cmgen (time, worst level, how many times faster), the
//    figures, and every row in a table that a click on a column sorts.
#pragma once
#include <string>
#include <vector>

#include "tools/chart.h"

namespace envbake {

std::vector<std::string> chartMaps(const ChartResult& chart);  // the maps, in row order
std::string mapFigureFile(const std::string& map);             // map_<name>.svg, other than [A-Za-z0-9_-] as _
std::string mapFigureSvg(const ChartResult& chart, const std::string& map, double target);
std::string overviewSvg(const ChartResult& chart, double target);
std::string chartHtml(const ChartResult& chart, double target);

// envbake's bake point at the target (the nearest target charted) and cmgen's, when there are: what the summary says.
struct MapSummary {
  const BakePoint* envbake = nullptr;
  const BakePoint* cmgen = nullptr;
};
MapSummary mapSummary(const ChartResult& chart, const std::string& map, double target);

}  // namespace envbake
