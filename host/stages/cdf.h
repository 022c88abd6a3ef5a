// Host driver of kernels/cdf.cl: importance-sampling tables of the environment for path tracers (docs/conventions.md).
//
// The grid is an equirect in the world frame (the environment's yaw applied), W x W/2: the source's own grid, or the
// source resampled to `width`. Resampling is exact area weighting: equirect texels are rectangles in
// (phi, cos theta), where solid angle is d phi d cos theta, so each output texel is the overlap-weighted mean of the
// source texels under it (separable: one pass in phi, wrapping, then one in cos theta).
//
// Tables, as in pbrt's PiecewiseConstant2D with texel weight w_ij = max(Y, 0) sin(theta_j):
//   conditional[j][i], i = 0..W: the CDF of row j over u (first 0, last 1; uniform for a row of zero weight);
//   row_integrals[j] = (1 / W) sum_i w_ij, the integral of row j over u;
//   marginal[j], j = 0..H: the CDF over rows of row_integrals (uniform, with a warning, when the map is black);
//   integral = (1 / H) sum_j row_integrals[j], the integral of w over [0, 1]^2;
//   pdf[j][i] = w_ij / integral, the density over (u, v); solid angle: pdf_w(d) = pdf_uv / (2 pi^2 sin theta).
// Optionally an alias table over all W H texels (Vose): probability[k] and alias[k], k = j W + i.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/equirect_image.h"
#include "batch/job_settings.h"
#include "gpu/opencl_runtime.h"

namespace envbake {

// The weight kernels/cdf.cl gives a texel (its cl_int mode): max(Y, 0); max(Y - mean, 0), pbrt-v4's
// MIS-compensated distribution; or 1, the uniform distribution over the sphere (when nothing else has weight).
enum class CdfWeighting { Plain = 0, Compensated = 1, Uniform = 2 };

struct CdfTables {
  int width = 0, height = 0;
  bool compensated = false;
  bool uniform = false;                 // the map had no weight anywhere: the uniform distribution
  std::vector<float> conditional;       // height x (width + 1)
  std::vector<float> marginal;          // height + 1
  std::vector<float> row_integrals;     // height
  std::vector<float> pdf;               // height x width
  double integral = 0;                  // of w over [0, 1]^2
  double mean_luminance = 0;            // solid-angle-weighted, subtracted when compensated
  std::vector<float> alias_probability;  // height x width, when built
  std::vector<uint32_t> alias_index;     // height x width
  double kernel_ms = 0, host_ms = 0;
};

// The world-frame grid: img resampled (yaw and width) by exact area weighting. width must be even.
EquirectImage cdfGrid(const EquirectImage& img, int width);
int cdfDefaultWidth(int sourceWidth);

CdfTables buildCdfTables(ClRuntime& cl, const EquirectImage& grid, const CdfSettings& s);

// One little-endian binary file a renderer can mmap: the 8 bytes "ENVBKCDF", a uint32 byte length n, n bytes of
// JSON saying what each array is (name, element type, shape, byte offset from the file start; offsets are multiples
// of 16), then the arrays. Returns the JSON header.
std::string writeCdfBinary(const std::string& path, const CdfTables& t);
// One array as a single-channel float32 (or uint32 for the alias index) OpenEXR, cols wide and rows high.
void writeCdfExr(const std::string& path, int rows, int cols, const float* data);
void writeCdfExrIndex(const std::string& path, int rows, int cols, const uint32_t* data);

}  // namespace envbake
