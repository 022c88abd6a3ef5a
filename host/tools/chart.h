// envbake chart: speed against accuracy. For each job of a job file, every specular level k >= 1 is baked by FIS at
// each draw count, by quadrature at each pyramid level, and by the `auto` rule, timed on the device, and measured
// against the brute-force CPU reference (host/reference/specular.h) on a deterministic subset of texels that covers
// face centres, edges and corners; the irradiance cube too. When Filament's cmgen is installed, it bakes each file
// input in the same run (host/tools/cmgen_levels.h) and its levels k >= 1 are measured against the same reference, each
// at cmgen's own face size and alpha, in the file's own orientation (cmgen ignores envmap and rotation_deg); its
// time per level is its whole run's wall time (read, prefilter, write) over its level count. Each auto level also
// gets a point per GPU storage (half, float, rgb9e5, b10g11r11, BC6H): its bytes against the error of the level read
// back from it. The whole chain is baked again at error targets of 4% ... 0.25% (bake points: its device time against
// its worst level), and cmgen's whole run joins them. Writes speed_accuracy.csv (every row), bake_points.csv,
// map_<name>.svg (host/tools/chart_figures.h: a panel per level, the whole chain against cmgen, the storage),
// speed_accuracy.svg (every map's whole-chain panel) and index.html (the figures and a sortable table).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "batch/job_schema.h"
#include "gpu/opencl_runtime.h"

namespace envbake {

struct ChartOptions {
  std::vector<int> samples{16, 32, 64, 128, 256, 512, 1024, 2048, 4096};
  std::vector<std::string> methods{"fis", "quadrature", "window", "auto"};
  std::string out_dir;  // default <output_dir>/chart
  int texels = 1500;    // reference texels per level above face 16
  std::string cmgen = "auto";  // auto (cmgen on PATH, if any) | off | a path to cmgen
};

// bytes: what the level takes on the GPU, RGBA16F (8 bytes a texel) or, for method auto+<pixel> (the auto level
// stored as that GPU pixel, host/io/gpu_pixels.h, or BC6H-encoded on the device, and read back), its bytes; 0 where not
// measured (cmgen). seconds of auto+bc6h include the encoding.
struct ChartRow {
  std::string map, method;
  int samples = 0, level = 0;
  double alpha = 0, seconds = 0, rel_rmse = 0, max_rel_error = 0;
  size_t bytes = 0;
};

// One whole chain: envbake's at an error target (its device time: level 0's resample and pyramid and every level's
// kernel), or cmgen's whole run (read, prefilter, write). worst: the largest relRMSE of its levels k >= 1.
struct BakePoint {
  std::string map, who;  // who: envbake or cmgen
  double target = 0;     // envbake's error target; 0 for cmgen
  double seconds = 0, worst_rel_rmse = 0;
  size_t bytes = 0;      // the chain as RGBA16F (0 for cmgen)
};

// What each charted level is, for the panels' titles.
struct ChartLevel {
  std::string map;
  int level = 0, face_size = 0;
  double roughness = 0, alpha = 0;
};

struct ChartResult {
  std::vector<ChartRow> rows;
  std::vector<BakePoint> bakes;
  std::vector<ChartLevel> levels;
  std::vector<std::string> notes;  // e.g. why cmgen has no points for a map
};

ChartResult chartJobs(ClRuntime& cl, const JobFile& file, const std::vector<const Job*>& jobs, const ChartOptions& opt,
                      const std::function<void(const std::string&)>& progress);
// Writes the CSV, the SVG and the HTML page into dir; returns their paths.
std::vector<std::string> writeChart(const std::string& dir, const ChartResult& chart, double errorTarget);

}  // namespace envbake
