#include "products/cdf_product.h"
#include "io/atomic_file.h"

#include <mutex>

#include "stages/cdf.h"
#include "gpu/opencl_runtime.h"
#include "core/stopwatch.h"

namespace envbake {

using json = nlohmann::ordered_json;

namespace {

// One array of the tables, as its own OpenEXR file.
struct CdfArray {
  const char* name;
  int rows, cols;
  const float* data;
  const uint32_t* index;  // uint32 arrays (alias_index)
};

std::vector<CdfArray> cdfArrays(const CdfTables& t, bool alias) {
  std::vector<CdfArray> a{{"conditional", t.height, t.width + 1, t.conditional.data(), nullptr},
                          {"marginal", 1, t.height + 1, t.marginal.data(), nullptr},
                          {"row_integrals", 1, t.height, t.row_integrals.data(), nullptr},
                          {"pdf", t.height, t.width, t.pdf.data(), nullptr}};
  if (alias) {
    a.push_back({"alias_probability", t.height, t.width, t.alias_probability.data(), nullptr});
    a.push_back({"alias_index", t.height, t.width, nullptr, t.alias_index.data()});
  }
  return a;
}

json writeCdfFiles(const std::filesystem::path& dir, const CdfTables& t, bool alias, std::string& header) {
  createFolder(dir / "cdf");
  header = writeCdfBinary((dir / "cdf/cdf.bin").string(), t);
  json files = json::array();
  files.push_back({{"path", "cdf/cdf.bin"}, {"product", "cdf"}, {"array", "all"}, {"format", "binary"},
                   {"encoding", "little-endian: \"ENVBKCDF\", uint32 header length n, n bytes of JSON naming each "
                                "array's dtype, shape and byte offset (multiples of 16), then the arrays"}});
  for (const CdfArray& o : cdfArrays(t, alias)) {
    const std::string rel = std::string("cdf/") + o.name + ".exr";
    if (o.index) writeCdfExrIndex((dir / rel).string(), o.rows, o.cols, o.index);
    else writeCdfExr((dir / rel).string(), o.rows, o.cols, o.data);
    files.push_back({{"path", rel}, {"product", "cdf"}, {"array", o.name}, {"shape", {o.rows, o.cols}},
                     {"format", "exr"}, {"pixel", o.index ? "uint32" : "float"}, {"channels", "Y"},
                     {"width", o.cols}, {"height", o.rows}, {"encoding", "one array, cols wide and rows high"}});
  }
  return files;
}

json arraysJson(bool alias) {
  return {{"conditional", "[H][W + 1] float32: row j's CDF over u; first 0, last 1; uniform in a row of zero weight"},
          {"marginal", "[H + 1] float32: the CDF over rows of row_integrals; first 0, last 1"},
          {"row_integrals", "[H] float32: (1/W) sum_i w_ij"},
          {"pdf", "[H][W] float32: pdf over (u, v) = w_ij / integral"},
          {"alias_probability",
           alias ? json("[H][W] float32: texel k = j W + i is kept with this probability") : json(nullptr)},
          {"alias_index", alias ? json("[H][W] uint32: the texel taken otherwise") : json(nullptr)}};
}

json sectionJson(const CdfTables& t, bool alias, bool ownGrid, const std::string& header) {
  return {{"width", t.width},
          {"height", t.height},
          {"grid", "equirect in the world frame (yaw applied), " + std::to_string(t.width) + "x" +
                       std::to_string(t.height) +
                       (ownGrid ? ": the source's own grid" : ": the source resampled by exact area weighting")},
          {"texel", "i = column, u = (i + 0.5) / W, phi = 2 pi u - pi; j = row (top first), v = (j + 0.5) / H, theta = pi v"},
          {"weight", t.compensated ? "max(max(Y, 0) - mean Y, 0) * sin(theta_j), mean Y solid-angle weighted "
                                     "(pbrt-v4's MIS-compensated distribution)"
                                   : "max(Y, 0) * sin(theta_j)"},
          {"mis_compensation", t.compensated},
          {"mean_luminance", t.mean_luminance},
          {"integral", t.integral},
          {"integral_of", "w over (u, v) in [0, 1]^2: (1/H) sum_j row_integrals[j]"},
          {"uniform", t.uniform},
          {"arrays", arraysJson(alias)},
          {"pdf_solid_angle", "pdf_w(d) = pdf_uv(u, v) / (2 pi^2 sin(theta))"},
          {"sampling", "invert marginal with u2 (row j, continuous v), then conditional[j] with u1 (column i, "
                       "continuous u); host/stages/cdf_sampler.h is the reference routine"},
          {"binary_header", json::parse(header)},
          {"kernel_ms", t.kernel_ms}};
}

}  // namespace

ProductResult bakeCdfProduct(const ProductContext& cx) {
  ProductResult out;
  const CdfSettings& cs = cx.job.cdf_settings;
  const EquirectImage& img = cx.env.image;
  Stopwatch sw;
  cx.say("cdf");
  const int width = cs.width > 0 ? cs.width : cdfDefaultWidth(img.width);
  const EquirectImage grid = cdfGrid(img, width);
  const CdfTables tables = [&] {
    std::lock_guard lock(cx.cl.deviceMutex());
    return buildCdfTables(cx.cl, grid, cs);
  }();
  out.timings_ms.push_back({"cdf", sw.lapMs()});
  if (tables.uniform)
    out.warnings.push_back(std::string("the environment has no ") +
                           (cs.mis_compensation ? "weight left after MIS compensation" : "light") +
                           ": the CDFs are the uniform distribution over the sphere");
  std::string header;
  out.addFiles(writeCdfFiles(cx.dir, tables, cs.alias, header));
  out.section = sectionJson(tables, cs.alias, width == img.width && img.yaw_deg == 0, header);
  out.timings_ms.push_back({"cdf_write", sw.lapMs()});
  return out;
}

}  // namespace envbake
