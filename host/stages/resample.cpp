#include "stages/resample.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "core/mean_luminance.h"
#include "core/stopwatch.h"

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

namespace {

// The source texels read at the fine refinement (1), those brighter than kFineOverMean x the mean luminance.
std::vector<cl_uchar> fineTexels(const EquirectImage& src, size_t& count) {
  std::vector<cl_uchar> fine(src.texels(), 0);
  count = 0;
  const double threshold = kFineOverMean * meanLuminance(src);
  for (size_t t = 0; t < src.texels(); ++t)
    if (luminance(src.rgb[3 * t], src.rgb[3 * t + 1], src.rgb[3 * t + 2]) > threshold) {
      fine[t] = 1;
      ++count;
    }
  return fine;
}

// The kernel's cell tables for a source of w x h texels read as refine^2 cells (bright) or rd^2 cells (the rest).
struct CellTables {
  std::vector<float> colCos, colSin, rowZ, rowS;  // cell edges: phi_i = 2 pi i / gw - pi, theta_j = pi j / gh
  std::vector<float> rowOmega, rowOmegaDim;       // cell solid angle of each row at refine and at rd
};

CellTables cellTables(int w, int h, int refine, int rd) {
  const int gw = w * refine, gh = h * refine;
  CellTables c;
  c.colCos.resize(gw + 1), c.colSin.resize(gw + 1), c.rowZ.resize(gh + 1), c.rowS.resize(gh + 1);
  c.rowOmega.resize(gh), c.rowOmegaDim.resize(size_t(h) * rd);
  for (int i = 0; i <= gw; ++i) {
    const double phi = 2.0 * kPi * i / gw - kPi;
    c.colCos[i] = float(std::cos(phi));
    c.colSin[i] = float(std::sin(phi));
  }
  for (int j = 0; j <= gh; ++j) {
    c.rowZ[j] = float(std::cos(kPi * j / gh));
    c.rowS[j] = float(std::sin(kPi * j / gh));
  }
  // Cell solid angle of row j: (2 pi / gw) (cos theta_j - cos theta_j+1), as 2 sin(mid) sin(half-width) so the
  // difference does not cancel.
  auto cellOmega = [](int j, int cols, int rows) {
    const double t0 = kPi * j / rows, t1 = kPi * (j + 1) / rows;
    return float((2.0 * kPi / cols) * 2.0 * std::sin(0.5 * (t0 + t1)) * std::sin(0.5 * (t1 - t0)));
  };
  for (int j = 0; j < gh; ++j) c.rowOmega[j] = cellOmega(j, gw, gh);
  for (int j = 0; j < h * rd; ++j) c.rowOmegaDim[j] = cellOmega(j, w * rd, h * rd);
  c.rowZ[0] = 1.0f;
  c.rowS[0] = 0.0f;
  c.rowZ[gh] = -1.0f;
  c.rowS[gh] = 0.0f;
  return c;
}

// The source's yaw as a whole number of columns in [0, w) (the texel at world column c is the file's c + yawColumns),
// or -1 where it is not one.
int yawColumns(const EquirectImage& src) {
  const double c = src.yaw_deg * src.width / 360.0, whole = std::round(c);
  if (std::fabs(c - whole) > 1e-9) return -1;
  return int(((long long)whole % src.width + src.width) % src.width);
}

// The source's symmetry serves (kernels/resample.cl): turned by whole columns, a quarter turn a whole number of
// them, rows and the cube's texels mirrored onto their own kind.
bool symmetryServes(const EquirectImage& src, int n) {
  return yawColumns(src) >= 0 && src.width % 4 == 0 && src.height % 2 == 0 && n % 2 == 0;
}

// Image m's map of source texels (resample.cl's image_of): column si -> (mirrorCol ? w - 1 - si : si) + shift
// (mod w), row sj -> mirrorRow ? h - 1 - sj : sj. Side images m = 0..15, polar images 16 + (0..7).
struct ImageMap {
  bool mirrorCol, mirrorRow;
  int shift;
};
ImageMap imageMap(int m, int w) {
  if (m < 16) return {(m & 1) != 0, (m & 2) != 0, (m >> 2) * (w / 4)};
  const int p = m - 16;
  return {false, (p & 1) != 0, ((p >> 1) & 3) * (w / 4)};
}

// Per world source texel s, bit m set where image m of s is a bright texel (read at the fine refinement): the
// inverse of each image's map applied to every bright texel's world column.
std::vector<cl_uint> fineOrbits(const std::vector<cl_uchar>& fine, int w, int h, int yawCols) {
  std::vector<cl_uint> orbit(fine.size(), 0);
  for (size_t t = 0; t < fine.size(); ++t) {
    if (!fine[t]) continue;
    const int tj = int(t / w), ti = (int(t % w) - yawCols + w) % w;
    for (int m = 0; m < 24; ++m) {
      const ImageMap im = imageMap(m, w);
      const int col = ((ti - im.shift) % w + w) % w;
      const int si = im.mirrorCol ? w - 1 - col : col, sj = im.mirrorRow ? h - 1 - tj : tj;
      orbit[size_t(sj) * w + si] |= cl_uint(1) << m;
    }
  }
  return orbit;
}

// The per-texel kernel over the six n x n faces; the symmetric one over a quadrant of +X (16 images a texel) and one
// of +Y (8), as z = 0 and 1, in small work-groups: PoCL would otherwise pick thousands of work-items, each with a
// kilobyte of lanes on one thread's stack.
void enqueueFootprint(ClRuntime& cl, const cl::Kernel& k, int n, bool symmetric) {
  if (!symmetric) {
    cl.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(size_t(n), size_t(n), 6));
    return;
  }
  const size_t tile = 8, side = (size_t(n / 2) + tile - 1) / tile * tile;
  cl.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(side, side, 2), cl::NDRange(tile, tile, 1));
}

// resample_footprint (or resample_footprint_symmetric) over the six n x n faces: per texel the value and its
// measured solid angle (out), and the remainder's value (outRem).
void runFootprint(ClRuntime& cl, const EquirectImage& src, const std::vector<float>& keep,
                  const std::vector<cl_uchar>& fine, const CellTables& c, int rd, int q, int n, bool symmetric,
                  std::vector<cl_float4>& out, std::vector<cl_float4>& outRem) {
  const int w = src.width, h = src.height;
  const double yaw = src.yaw_deg * kPi / 180.0;
  out.resize(size_t(6) * n * n);
  outRem.resize(out.size());
  const int yawCols = symmetric ? yawColumns(src) : 0;
  const std::vector<cl_uint> orbits = symmetric ? fineOrbits(fine, w, h, yawCols) : std::vector<cl_uint>{};
  clCall([&] {
    auto input = [&](const auto& v) { return cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v); };
    // The source and its keep fractions are the large buffers: used in place (a CPU device keeps no copy).
    auto inPlace = [&](const auto& v) { return cl.buffer(CL_MEM_READ_ONLY | CL_MEM_USE_HOST_PTR, v); };
    cl::Buffer srcBuf = inPlace(src.rgb), keepBuf = inPlace(keep);
    cl::Buffer cc = input(c.colCos), cs = input(c.colSin), rz = input(c.rowZ), rs = input(c.rowS),
               ro = input(c.rowOmega), rod = input(c.rowOmegaDim);
    cl::Buffer fineBuf = symmetric ? inPlace(orbits) : inPlace(fine);
    cl::Buffer dstBuf = cl.buffer(CL_MEM_WRITE_ONLY, out.size() * sizeof(cl_float4));
    cl::Buffer remBuf = cl.buffer(CL_MEM_WRITE_ONLY, out.size() * sizeof(cl_float4));
    cl::Kernel k(cl.program("resample.cl"), symmetric ? "resample_footprint_symmetric" : "resample_footprint");
    int arg = 0;
    for (const cl::Buffer* b : {&srcBuf, &keepBuf, &fineBuf}) k.setArg(arg++, *b);
    for (int v : {w, h, rd, q}) k.setArg(arg++, cl_int(v));
    for (const cl::Buffer* b : {&cc, &cs, &rz, &rs, &ro, &rod}) k.setArg(arg++, *b);
    if (symmetric) {
      k.setArg(arg++, cl_int(yawCols));
    } else {
      k.setArg(arg++, cl_float(std::cos(yaw)));
      k.setArg(arg++, cl_float(std::sin(yaw)));
    }
    k.setArg(arg++, cl_int(n));
    k.setArg(arg++, dstBuf);
    k.setArg(arg++, remBuf);
    enqueueFootprint(cl, k, n, symmetric);
    cl.queue().enqueueReadBuffer(dstBuf, CL_TRUE, 0, out.size() * sizeof(cl_float4), out.data());
    cl.queue().enqueueReadBuffer(remBuf, CL_TRUE, 0, out.size() * sizeof(cl_float4), outRem.data());
    return 0;
  });
}

// The kernel's output as the cube and the remainder; returns max |measured texel solid angle / exact - 1|.
double unpackFootprint(const std::vector<cl_float4>& out, const std::vector<cl_float4>& outRem, int n, CubeMap& cube,
                       CubeMap& remainder) {
  cube = CubeMap(n);
  remainder = CubeMap(n);
  // Every face has the same texel solid angles: one table of n * n serves all six.
  const std::vector<double> omega = faceTexelSolidAngles(n);
  double worstArea = 0;
  for (size_t t = 0; t < out.size(); ++t) {
    for (int ch = 0; ch < 3; ++ch) {
      cube.rgb[t * 3 + ch] = out[t].s[ch];
      remainder.rgb[t * 3 + ch] = outRem[t].s[ch];
    }
    worstArea = std::max(worstArea, std::fabs(out[t].s[3] / omega[t % omega.size()] - 1.0));
  }
  return worstArea;
}

}  // namespace

CubeMap resampleToCube(ClRuntime& cl, const EquirectImage& src, int n, const std::vector<float>& keep,
                       CubeMap& remainder, ResampleInfo* info, FootprintSymmetry symmetry) {
  const int w = src.width, h = src.height;
  const int refine = resampleRefinement(w, n), rd = resampleDimRefinement(w, n), q = refine / rd;
  size_t fineCount = 0;
  const std::vector<cl_uchar> fine = fineTexels(src, fineCount);
  const CellTables cells = cellTables(w, h, refine, rd);
  std::vector<cl_float4> out, outRem;
  const Stopwatch kernelTime;
  const bool symmetric = symmetry == FootprintSymmetry::Use && symmetryServes(src, n);
  runFootprint(cl, src, keep, fine, cells, rd, q, n, symmetric, out, outRem);
  CubeMap cube;
  const double worstArea = unpackFootprint(out, outRem, n, cube, remainder);
  if (info) {
    info->refine = refine;
    info->refine_dim = rd;
    info->fine_texels = fineCount;
    info->max_solid_angle_error = worstArea;
    info->kernel_ms = kernelTime.ms();
    info->symmetric = symmetric;
  }
  return cube;
}

}  // namespace envbake
