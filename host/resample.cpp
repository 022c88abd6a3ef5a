#include "resample.h"

#include <algorithm>
#include <cmath>

#include "conventions.h"
#include "mean_luminance.h"
#include "stopwatch.h"

namespace envbake {

namespace {
// Source texel width 2 pi / w at the equator against the smallest cube texel, (2 / n) / 3 at face corners;
// and cells no wider than a degree, so the chords that stand for arcs of parallels stay short.
int cellsPerTexel(int w, int n, double cellsPerCubeTexel) {
  const double texel = 2.0 * kPi / w;
  const double ratio = texel / ((2.0 / n) / 3.0);
  const int byCube = int(std::ceil(cellsPerCubeTexel * ratio - 1e-9)), byArc = int(std::ceil(texel / (kPi / 180.0)));
  return std::clamp(std::max(byCube, byArc), 1, 64);
}
}  // namespace

// Dim texels: cells up to 2.5 corner texels wide. Measured against the reference on the real maps this costs
// nothing in accuracy (the values divide by the measured areas) and makes 1024x512 -> 256 several times faster.
int resampleDimRefinement(int w, int n) { return cellsPerTexel(w, n, 0.4); }

int resampleRefinement(int w, int n) {
  const int rd = resampleDimRefinement(w, n), want = cellsPerTexel(w, n, 4.0);
  return rd * int(std::ceil(double(want) / rd));
}

CubeMap resampleToCube(ClRuntime& cl, const EquirectImage& src, int n, ResampleInfo* info) {
  CubeMap unused;
  return resampleToCube(cl, src, n, std::vector<float>(src.texels(), 1.0f), unused, info);
}

CubeMap resampleToCube(ClRuntime& cl, const EquirectImage& src, int n, const std::vector<float>& keep,
                       CubeMap& remainder, ResampleInfo* info) {
  const int w = src.width, h = src.height;
  const int refine = resampleRefinement(w, n), rd = resampleDimRefinement(w, n), q = refine / rd;
  const int gw = w * refine, gh = h * refine;
  // Bright texels, read at the fine refinement.
  std::vector<cl_uchar> fine(src.texels(), 0);
  size_t fineCount = 0;
  {
    const double threshold = kFineOverMean * meanLuminance(src);
    for (size_t t = 0; t < src.texels(); ++t)
      if (luminance(src.rgb[3 * t], src.rgb[3 * t + 1], src.rgb[3 * t + 2]) > threshold) {
        fine[t] = 1;
        ++fineCount;
      }
  }
  // Cell edge tables: phi_i = 2 pi i / gw - pi (i = 0..gw), theta_j = pi j / gh (j = 0..gh).
  std::vector<float> colCos(gw + 1), colSin(gw + 1), rowZ(gh + 1), rowS(gh + 1), rowOmega(gh);
  for (int i = 0; i <= gw; ++i) {
    const double phi = 2.0 * kPi * i / gw - kPi;
    colCos[i] = float(std::cos(phi));
    colSin[i] = float(std::sin(phi));
  }
  for (int j = 0; j <= gh; ++j) {
    rowZ[j] = float(std::cos(kPi * j / gh));
    rowS[j] = float(std::sin(kPi * j / gh));
  }
  // Cell solid angle of row j: (2 pi / gw) (cos theta_j - cos theta_j+1), as 2 sin(mid) sin(half-width) so the
  // difference does not cancel.
  auto cellOmega = [](int j, int cols, int rows) {
    const double t0 = kPi * j / rows, t1 = kPi * (j + 1) / rows;
    return float((2.0 * kPi / cols) * 2.0 * std::sin(0.5 * (t0 + t1)) * std::sin(0.5 * (t1 - t0)));
  };
  for (int j = 0; j < gh; ++j) rowOmega[j] = cellOmega(j, gw, gh);
  std::vector<float> rowOmegaDim(size_t(h) * rd);
  for (int j = 0; j < h * rd; ++j) rowOmegaDim[j] = cellOmega(j, w * rd, h * rd);
  rowZ[0] = 1.0f;
  rowS[0] = 0.0f;
  rowZ[gh] = -1.0f;
  rowS[gh] = 0.0f;
  const double yaw = src.yaw_deg * kPi / 180.0;

  std::vector<cl_float4> out(size_t(6) * n * n), outRem(out.size());
  const Stopwatch kernelTime;
  clCall([&] {
    auto input = [&](const auto& v) { return cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v); };
    // The source and its keep fractions are the large buffers: used in place (a CPU device keeps no copy).
    auto inPlace = [&](const auto& v) { return cl.buffer(CL_MEM_READ_ONLY | CL_MEM_USE_HOST_PTR, v); };
    cl::Buffer srcBuf = inPlace(src.rgb), keepBuf = inPlace(keep);
    cl::Buffer cc = input(colCos), cs = input(colSin), rz = input(rowZ), rs = input(rowS),
               ro = input(rowOmega), rod = input(rowOmegaDim), fineBuf = inPlace(fine);
    cl::Buffer dstBuf = cl.buffer(CL_MEM_WRITE_ONLY, out.size() * sizeof(cl_float4));
    cl::Buffer remBuf = cl.buffer(CL_MEM_WRITE_ONLY, out.size() * sizeof(cl_float4));
    cl::Kernel k(cl.program("resample.cl"), "resample_footprint");
    int arg = 0;
    for (const cl::Buffer* b : {&srcBuf, &keepBuf, &fineBuf}) k.setArg(arg++, *b);
    for (int v : {w, h, rd, q}) k.setArg(arg++, cl_int(v));
    for (const cl::Buffer* b : {&cc, &cs, &rz, &rs, &ro, &rod}) k.setArg(arg++, *b);
    k.setArg(arg++, cl_float(std::cos(yaw)));
    k.setArg(arg++, cl_float(std::sin(yaw)));
    k.setArg(arg++, cl_int(n));
    k.setArg(arg++, dstBuf);
    k.setArg(arg++, remBuf);
    cl.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(size_t(n), size_t(n), 6));
    cl.queue().enqueueReadBuffer(dstBuf, CL_TRUE, 0, out.size() * sizeof(cl_float4), out.data());
    cl.queue().enqueueReadBuffer(remBuf, CL_TRUE, 0, out.size() * sizeof(cl_float4), outRem.data());
    return 0;
  });
  CubeMap cube(n);
  remainder = CubeMap(n);
  // Every face has the same texel solid angles: one table of n * n serves all six.
  std::vector<double> omega(size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) omega[size_t(j) * n + i] = cubeTexelSolidAngle(i, j, n);
  double worstArea = 0;
  for (size_t t = 0; t < out.size(); ++t) {
    for (int ch = 0; ch < 3; ++ch) {
      cube.rgb[t * 3 + ch] = out[t].s[ch];
      remainder.rgb[t * 3 + ch] = outRem[t].s[ch];
    }
    worstArea = std::max(worstArea, std::fabs(out[t].s[3] / omega[t % omega.size()] - 1.0));
  }
  if (info) {
    info->refine = refine;
    info->refine_dim = rd;
    info->fine_texels = fineCount;
    info->max_solid_angle_error = worstArea;
    info->kernel_ms = kernelTime.ms();
  }
  return cube;
}

}  // namespace envbake
