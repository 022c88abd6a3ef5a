#include "stages/cdf.h"


#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/exr_codec.h"
#include "io/image_encoder.h"
#include "core/conventions.h"
#include "core/mean_luminance.h"
#include "core/stopwatch.h"

namespace envbake {

int cdfDefaultWidth(int sourceWidth) { return std::min(sourceWidth - sourceWidth % 2, 2048); }

EquirectImage cdfGrid(const EquirectImage& img, int width) {
  if (width < 2 || width % 2) throw std::runtime_error("cdf.width must be even and at least 2");
  const int W = width, H = width / 2, ws = img.width, hs = img.height;
  if (W == ws && H == hs && std::fmod(img.yaw_deg, 360.0) == 0.0) {
    EquirectImage g = img;
    g.yaw_deg = 0;
    return g;
  }
  // Pass 1, in phi: world phi = source phi - yaw, so output column i covers source columns
  // [(i / W + yaw / 360) ws, ((i + 1) / W + yaw / 360) ws), wrapping.
  const double shift = std::fmod(img.yaw_deg / 360.0, 1.0);
  std::vector<float> cols(size_t(W) * hs * 3);
  for (int i = 0; i < W; ++i) {
    const double s0 = (double(i) / W + shift) * ws, s1 = s0 + double(ws) / W;
    for (long long k = (long long)std::floor(s0); k < s1; ++k) {
      const double ov = std::min(s1, double(k + 1)) - std::max(s0, double(k));
      if (ov <= 0) continue;
      const int src = int(((k % ws) + ws) % ws);
      const double f = ov / (s1 - s0);
      for (int r = 0; r < hs; ++r)
        for (int c = 0; c < 3; ++c) cols[(size_t(r) * W + i) * 3 + c] += float(f * img.at(src, r)[c]);
    }
  }
  // Pass 2, in cos theta: the overlap of theta intervals, measured as a cos theta difference written without
  // cancellation.
  auto zlen = [](double lo, double hi) { return 2.0 * std::sin(0.5 * (lo + hi)) * std::sin(0.5 * (hi - lo)); };
  EquirectImage g;
  g.width = W;
  g.height = H;
  g.rgb.assign(size_t(W) * H * 3, 0.0f);
  for (int j = 0; j < H; ++j) {
    const double t0 = kPi * j / H, t1 = kPi * (j + 1) / H;
    const int r0 = std::clamp(int(std::floor(t0 / kPi * hs)), 0, hs - 1);
    const int r1 = std::clamp(int(std::ceil(t1 / kPi * hs)), 1, hs);
    std::vector<double> acc(size_t(W) * 3, 0.0);
    double total = 0;
    for (int r = r0; r < r1; ++r) {
      const double lo = std::max(t0, kPi * r / hs), hi = std::min(t1, kPi * (r + 1) / hs);
      if (hi <= lo) continue;
      const double wgt = zlen(lo, hi);
      total += wgt;
      for (size_t t = 0; t < acc.size(); ++t) acc[t] += wgt * cols[size_t(r) * W * 3 + t];
    }
    for (size_t t = 0; t < acc.size(); ++t) g.rgb[size_t(j) * W * 3 + t] = float(total > 0 ? acc[t] / total : 0.0);
  }
  return g;
}

namespace {

// Vose's alias method over probabilities p (summing to 1).
void buildAlias(const std::vector<double>& p, std::vector<float>& prob, std::vector<uint32_t>& alias) {
  const size_t n = p.size();
  std::vector<double> q(n);
  std::vector<uint32_t> small, large;
  prob.assign(n, 1.0f);
  alias.resize(n);
  for (size_t k = 0; k < n; ++k) {
    q[k] = p[k] * double(n);
    alias[k] = uint32_t(k);
    (q[k] < 1.0 ? small : large).push_back(uint32_t(k));
  }
  while (!small.empty() && !large.empty()) {
    const uint32_t s = small.back(), l = large.back();
    small.pop_back();
    prob[s] = float(q[s]);
    alias[s] = l;
    q[l] = (q[l] + q[s]) - 1.0;
    if (q[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // What is left holds probability 1 up to rounding.
  for (uint32_t k : large) prob[k] = 1.0f;
  for (uint32_t k : small) prob[k] = 1.0f;
}

// The device's part: the weights w_ij (CdfWeighting: plain, compensated or uniform over the sphere), each row's CDF
// (conditional, H x (W + 1)) and each row's sum. The vectors come sized.
void runCdfKernels(ClRuntime& cl, const EquirectImage& grid, const std::vector<float>& rowSin, double meanLuminance,
                   CdfWeighting mode, std::vector<float>& weights, std::vector<float>& conditional,
                   std::vector<float>& rowSums) {
  const int W = grid.width, H = grid.height;
  clCall([&] {
    cl::Buffer rgb = cl.buffer(CL_MEM_READ_ONLY | CL_MEM_USE_HOST_PTR, grid.rgb);
    cl::Buffer sinBuf = cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, rowSin);
    cl::Buffer wBuf = cl.buffer(CL_MEM_READ_WRITE, weights.size() * sizeof(float));
    cl::Buffer cBuf = cl.buffer(CL_MEM_WRITE_ONLY, conditional.size() * sizeof(float));
    cl::Buffer rBuf = cl.buffer(CL_MEM_WRITE_ONLY, rowSums.size() * sizeof(float));
    cl::Program& prog = cl.program("cdf.cl");
    cl::Kernel kw(prog, "cdf_weights");
    int arg = 0;
    kw.setArg(arg++, rgb);
    kw.setArg(arg++, cl_int(W));
    kw.setArg(arg++, cl_int(H));
    kw.setArg(arg++, sinBuf);
    kw.setArg(arg++, cl_float(meanLuminance));
    kw.setArg(arg++, cl_int(mode));  // the kernel's mode: 0 plain, 1 compensated, 2 uniform
    kw.setArg(arg++, wBuf);
    cl.queue().enqueueNDRangeKernel(kw, cl::NullRange, cl::NDRange(size_t(W), size_t(H)));
    cl::Kernel kr(prog, "cdf_rows");
    kr.setArg(0, wBuf);
    kr.setArg(1, cl_int(W));
    kr.setArg(2, cl_int(H));
    kr.setArg(3, cBuf);
    kr.setArg(4, rBuf);
    cl.queue().enqueueNDRangeKernel(kr, cl::NullRange, cl::NDRange(size_t(H)));
    cl.queue().enqueueReadBuffer(wBuf, CL_FALSE, 0, weights.size() * sizeof(float), weights.data());
    cl.queue().enqueueReadBuffer(cBuf, CL_FALSE, 0, conditional.size() * sizeof(float), conditional.data());
    cl.queue().enqueueReadBuffer(rBuf, CL_TRUE, 0, rowSums.size() * sizeof(float), rowSums.data());
    return 0;
  });
}

// The marginal over rows: row_integrals (1/W) sum_i w_ij, their CDF (marginal) and the whole integral.
void buildMarginal(const std::vector<float>& rowSums, CdfTables& t) {
  const int W = t.width, H = t.height;
  t.row_integrals.resize(H);
  t.marginal.assign(H + 1, 0.0f);
  std::vector<double> rowInt(H), m(H + 1, 0.0);
  for (int j = 0; j < H; ++j) {
    rowInt[j] = double(rowSums[j]) / W;
    t.row_integrals[j] = float(rowInt[j]);
    m[j + 1] = m[j] + rowInt[j] / H;
  }
  t.integral = m[H];
  for (int j = 1; j < H; ++j) t.marginal[j] = float(std::min(1.0, m[j] / t.integral));
  t.marginal[H] = 1.0f;
}

// pdf = w / integral, and when alias, Vose's tables over the texel probabilities w / (integral W H).
void buildPdf(const std::vector<float>& weights, bool alias, CdfTables& t) {
  t.pdf.resize(weights.size());
  for (size_t k = 0; k < weights.size(); ++k) t.pdf[k] = float(weights[k] / t.integral);
  if (alias) {
    std::vector<double> p(weights.size());
    const double sum = t.integral * double(t.width) * t.height;
    for (size_t k = 0; k < p.size(); ++k) p[k] = weights[k] / sum;
    buildAlias(p, t.alias_probability, t.alias_index);
  }
}

}  // namespace

CdfTables buildCdfTables(ClRuntime& cl, const EquirectImage& grid, const CdfSettings& s) {
  CdfTables t;
  const int W = grid.width, H = grid.height;
  t.width = W;
  t.height = H;
  t.compensated = s.mis_compensation;
  Stopwatch hostTime;
  std::vector<float> rowSin(H);
  for (int j = 0; j < H; ++j) rowSin[j] = float(std::sin(kPi * (j + 0.5) / H));
  t.mean_luminance = luminanceSums(grid, true).mean();
  t.host_ms = hostTime.ms();

  std::vector<float> weights(size_t(W) * H), rowSums(H);
  t.conditional.resize(size_t(H) * (W + 1));
  const Stopwatch kernelTime;
  runCdfKernels(cl, grid, rowSin, t.mean_luminance, s.mis_compensation ? CdfWeighting::Compensated : CdfWeighting::Plain, weights, t.conditional, rowSums);
  double total = 0;
  for (float r : rowSums) total += r;
  if (!(total > 0)) {
    // No weight anywhere (a black map, or compensation removed everything): uniform over the sphere.
    t.uniform = true;
    runCdfKernels(cl, grid, rowSin, t.mean_luminance, CdfWeighting::Uniform, weights, t.conditional, rowSums);
  }
  t.kernel_ms = kernelTime.ms();

  hostTime.restart();
  buildMarginal(rowSums, t);
  buildPdf(weights, s.alias, t);
  t.host_ms += hostTime.ms();
  return t;
}

namespace {

template <class T>
void appendLittleEndian(std::string& out, const T* data, size_t count) {
  const size_t start = out.size();
  out.resize(start + count * sizeof(T));
  std::memcpy(&out[start], data, count * sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (size_t k = 0; k < count; ++k) std::reverse(&out[start + k * sizeof(T)], &out[start + (k + 1) * sizeof(T)]);
}

// One array of the binary file: its name, element type, shape, data and what it holds.
struct CdfArray {
  const char* name;
  const char* dtype;
  int rows, cols;
  const void* data;
  size_t elem;
  const char* meaning;
};

std::vector<CdfArray> cdfArrays(const CdfTables& t) {
  std::vector<CdfArray> arrays{
      {"conditional", "float32", t.height, t.width + 1, t.conditional.data(), 4,
       "row j: the CDF over u of row j's texels, entry i = sum of the first i weights / the row's sum"},
      {"marginal", "float32", 1, t.height + 1, t.marginal.data(), 4, "the CDF over rows of row_integrals"},
      {"row_integrals", "float32", 1, t.height, t.row_integrals.data(), 4, "(1/W) sum_i w_ij"},
      {"pdf", "float32", t.height, t.width, t.pdf.data(), 4, "pdf over (u, v): w_ij / integral"}};
  if (!t.alias_index.empty()) {
    arrays.push_back({"alias_probability", "float32", t.height, t.width, t.alias_probability.data(), 4,
                      "texel k = j W + i is kept with this probability, else its alias is taken"});
    arrays.push_back({"alias_index", "uint32", t.height, t.width, t.alias_index.data(), 4, "the alias of texel k"});
  }
  return arrays;
}

// The JSON header with the arrays laid out from byte `base` on, each at a multiple of 16.
std::string cdfHeader(const CdfTables& t, const std::vector<CdfArray>& arrays, size_t base) {
  using json = nlohmann::ordered_json;
  json a = json::array();
  size_t off = base;
  for (const CdfArray& x : arrays) {
    const size_t bytes = size_t(x.rows) * x.cols * x.elem;
    a.push_back({{"name", x.name}, {"dtype", x.dtype}, {"shape", {x.rows, x.cols}}, {"offset", off},
                 {"bytes", bytes}, {"meaning", x.meaning}});
    off += (bytes + 15) / 16 * 16;
  }
  return json{{"format", "envbake-cdf"},
              {"version", 1},
              {"byte_order", "little-endian"},
              {"width", t.width},
              {"height", t.height},
              {"weight", t.compensated ? "max(max(Y, 0) - mean Y, 0) sin(theta_j) (MIS-compensated)"
                                       : "max(Y, 0) sin(theta_j)"},
              {"integral", t.integral},
              {"uniform", t.uniform},
              {"texel", "i = column (u = (i + 0.5) / W, phi = 2 pi u - pi), j = row (v = (j + 0.5) / H, theta = pi v)"},
              {"pdf_solid_angle", "pdf_uv(u, v) / (2 pi^2 sin(theta))"},
              {"arrays", a}}
      .dump();
}

}  // namespace

std::string writeCdfBinary(const std::string& path, const CdfTables& t) {
  const std::vector<CdfArray> arrays = cdfArrays(t);
  // Offsets depend on the header's length, which depends on the offsets: settle them with a fixed-width header.
  size_t base = 0;
  std::string h;
  for (int it = 0; it < 4; ++it) {
    h = cdfHeader(t, arrays, base);
    const size_t need = (12 + h.size() + 15) / 16 * 16;
    if (need == base) break;
    base = need;
  }
  std::string out = "ENVBKCDF";
  const uint32_t len = uint32_t(base - 12);
  appendLittleEndian(out, &len, 1);
  out += h;
  out.resize(base, ' ');
  for (const CdfArray& x : arrays) {
    const size_t count = size_t(x.rows) * x.cols;
    if (x.elem == 4 && std::string(x.dtype) == "uint32")
      appendLittleEndian(out, static_cast<const uint32_t*>(x.data), count);
    else
      appendLittleEndian(out, static_cast<const float*>(x.data), count);
    out.resize((out.size() + 15) / 16 * 16, '\0');
  }
  writeTextAtomically(path, out);
  return h;
}

namespace {
void writeSingleChannel(const std::string& path, int rows, int cols, ExrSample sample, const void* data) {
  ExrImageView v;
  v.width = cols, v.height = rows, v.names = {"Y"}, v.sample = sample, v.data = data;
  writeImageFile(path, encodeExr(path, v));
}
}  // namespace

void writeCdfExr(const std::string& path, int rows, int cols, const float* data) {
  writeSingleChannel(path, rows, cols, ExrSample::Float, data);
}
void writeCdfExrIndex(const std::string& path, int rows, int cols, const uint32_t* data) {
  writeSingleChannel(path, rows, cols, ExrSample::Uint, data);
}

}  // namespace envbake
