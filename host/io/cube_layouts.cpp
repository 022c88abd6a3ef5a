#include "io/cube_layouts.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/conventions.h"
#include "core/parallel_for.h"

namespace envbake {

namespace {

// How a cell's pixel (x, y) relates to our texel (i, j) of its face.
enum class CellOp { Identity, FlipX, FlipY, Rotate180 };

struct Cell {
  int col, row;
  CellOp op;
};

struct LayoutGeometry {
  int cols, rows;     // the image is cols*N x rows*N
  Cell cells[6];      // per face, in our order +X, -X, +Y, -Y, +Z, -Z
  const char* what;   // for error messages
};

const LayoutGeometry& geometry(CubeLayout layout) {
  using O = CellOp;
  // See the table in cube_layouts.h.
  static const LayoutGeometry hcross{
      4, 3, {{2, 1, O::Identity}, {0, 1, O::Identity}, {1, 0, O::Identity},
             {1, 2, O::Identity}, {1, 1, O::Identity}, {3, 1, O::Identity}}, "horizontal cross (4:3)"};
  static const LayoutGeometry vcross{
      3, 4, {{2, 1, O::Identity}, {0, 1, O::Identity}, {1, 0, O::Identity},
             {1, 2, O::Identity}, {1, 1, O::Identity}, {1, 3, O::Rotate180}}, "vertical cross (3:4)"};
  static const LayoutGeometry exr{
      1, 6, {{0, 0, O::FlipX}, {0, 1, O::FlipX}, {0, 2, O::FlipY},
             {0, 3, O::FlipY}, {0, 4, O::FlipX}, {0, 5, O::FlipX}}, "OpenEXR cube strip (1:6)"};
  static const LayoutGeometry vstrip{
      1, 6, {{0, 0, O::FlipX}, {0, 1, O::FlipX}, {0, 2, O::FlipY},
             {0, 3, O::FlipY}, {0, 4, O::FlipX}, {0, 5, O::FlipX}}, "vertical strip (1:6)"};
  static const LayoutGeometry hstrip{
      6, 1, {{0, 0, O::Identity}, {1, 0, O::Identity}, {2, 0, O::Identity},
             {3, 0, O::Identity}, {4, 0, O::Identity}, {5, 0, O::Identity}}, "horizontal strip (6:1)"};
  switch (layout) {
    case CubeLayout::HorizontalCross: return hcross;
    case CubeLayout::VerticalCross: return vcross;
    case CubeLayout::ExrCubeStrip: return exr;
    case CubeLayout::VerticalStrip: return vstrip;
    case CubeLayout::HorizontalStrip: return hstrip;
  }
  throw std::invalid_argument("unknown cube layout");
}

// Image pixel (x, y) holding texel (i, j) of the cell's face.
inline void cellPixel(const Cell& c, int n, int i, int j, int* x, int* y) {
  int cx = i, cy = j;
  switch (c.op) {
    case CellOp::Identity: break;
    case CellOp::FlipX: cx = n - 1 - i; break;
    case CellOp::FlipY: cy = n - 1 - j; break;
    case CellOp::Rotate180: cx = n - 1 - i; cy = n - 1 - j; break;
  }
  *x = c.col * n + cx;
  *y = c.row * n + cy;
}

}  // namespace

CubeMap cubeFromLayout(const std::vector<float>& rgb, int width, int height, CubeLayout layout) {
  const LayoutGeometry& g = geometry(layout);
  const int n = g.cols > 0 ? width / g.cols : 0;
  if (width <= 0 || height <= 0 || n < 1 || width != g.cols * n || height != g.rows * n) {
    std::string expect = "width a multiple of " + std::to_string(g.cols) + " and height = width * " +
                         std::to_string(g.rows) + " / " + std::to_string(g.cols);
    if (n >= 1) expect += " (" + std::to_string(g.cols * n) + " x " + std::to_string(g.rows * n) + " for faces of " +
                          std::to_string(n) + ")";
    throw std::runtime_error("cube layout " + cubeLayoutName(layout) + ": a " + g.what + " image of " +
                             std::to_string(width) + " x " + std::to_string(height) + " does not fit; expected " +
                             expect);
  }
  if (rgb.size() != size_t(width) * size_t(height) * 3)
    throw std::runtime_error("cube layout " + cubeLayoutName(layout) + ": " + std::to_string(rgb.size()) +
                             " floats given for a " + std::to_string(width) + " x " + std::to_string(height) +
                             " RGB image (expected " + std::to_string(size_t(width) * size_t(height) * 3) + ")");
  CubeMap cube(n);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        int x, y;
        cellPixel(g.cells[f], n, i, j, &x, &y);
        const float* src = &rgb[(size_t(y) * width + x) * 3];
        float* dst = cube.at(f, i, j);
        dst[0] = src[0], dst[1] = src[1], dst[2] = src[2];
      }
  return cube;
}

std::vector<float> layoutFromCube(const CubeMap& cube, CubeLayout layout, int* width, int* height) {
  const LayoutGeometry& g = geometry(layout);
  const int n = cube.size;
  if (n < 1 || cube.rgb.size() != size_t(6) * n * n * 3)
    throw std::runtime_error("layoutFromCube: cube of size " + std::to_string(n) + " holds " +
                             std::to_string(cube.rgb.size()) + " floats");
  const int w = g.cols * n, h = g.rows * n;
  std::vector<float> rgb(size_t(w) * size_t(h) * 3, 0.0f);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        int x, y;
        cellPixel(g.cells[f], n, i, j, &x, &y);
        const float* src = cube.at(f, i, j);
        float* dst = &rgb[(size_t(y) * w + x) * 3];
        dst[0] = src[0], dst[1] = src[1], dst[2] = src[2];
      }
  if (width) *width = w;
  if (height) *height = h;
  return rgb;
}

bool cubeLayoutFromAspect(int width, int height, CubeLayout* out) {
  if (width <= 0 || height <= 0) return false;
  CubeLayout l;
  if (width % 4 == 0 && long(height) * 4 == long(width) * 3)
    l = CubeLayout::HorizontalCross;
  else if (width % 3 == 0 && long(height) * 3 == long(width) * 4)
    l = CubeLayout::VerticalCross;
  else if (long(height) == long(width) * 6)
    l = CubeLayout::VerticalStrip;
  else if (long(width) == long(height) * 6)
    l = CubeLayout::HorizontalStrip;
  else
    return false;
  if (out) *out = l;
  return true;
}

std::string cubeLayoutName(CubeLayout layout) {
  switch (layout) {
    case CubeLayout::HorizontalCross: return "horizontal-cross";
    case CubeLayout::VerticalCross: return "vertical-cross";
    case CubeLayout::ExrCubeStrip: return "exr-cube";
    case CubeLayout::VerticalStrip: return "vertical-strip";
    case CubeLayout::HorizontalStrip: return "horizontal-strip";
  }
  return "unknown";
}

EquirectImage cubeToEquirect(const CubeMap& cube, int width) {
  if (width < 2 || width % 2 != 0)
    throw std::runtime_error("cubeToEquirect: width must be even and at least 2, got " + std::to_string(width));
  const int n = cube.size;
  if (n < 1 || cube.rgb.size() != size_t(6) * n * n * 3)
    throw std::runtime_error("cubeToEquirect: invalid cube of size " + std::to_string(n));
  EquirectImage out;
  out.width = width;
  out.height = width / 2;
  out.rgb.assign(out.texels() * 3, 0.0f);
  const int w = out.width, h = out.height;
  constexpr int kS = 4;  // 4 x 4 strata per texel

  auto texelIndex = [n](double a) {
    const int k = int(std::floor((a + 1.0) * 0.5 * n));
    return std::clamp(k, 0, n - 1);
  };
  auto doRows = [&](int j0, int j1) {
    for (int j = j0; j < j1; ++j) {
      double sinT[kS], cosT[kS];
      for (int t = 0; t < kS; ++t) {
        const double theta = kPi * (j + (t + 0.5) / kS) / h;
        sinT[t] = std::sin(theta);
        cosT[t] = std::cos(theta);
      }
      for (int i = 0; i < w; ++i) {
        double acc[3] = {0, 0, 0}, wsum = 0;
        for (int s = 0; s < kS; ++s) {
          const double phi = 2.0 * kPi * (i + (s + 0.5) / kS) / w - kPi;
          const double cp = std::cos(phi), sp = std::sin(phi);
          for (int t = 0; t < kS; ++t) {
            const Vec3 d{sinT[t] * cp, cosT[t], sinT[t] * sp};
            const FaceCoord fc = directionToFace(d);
            const float* p = cube.at(fc.face, texelIndex(fc.a), texelIndex(fc.b));
            const double wt = sinT[t];
            acc[0] += wt * p[0], acc[1] += wt * p[1], acc[2] += wt * p[2];
            wsum += wt;
          }
        }
        float* o = out.at(i, j);
        for (int c = 0; c < 3; ++c) o[c] = float(acc[c] / wsum);
      }
    }
  };
  parallelFor(size_t(h), [&](size_t j) { doRows(int(j), int(j) + 1); });
  return out;
}

}  // namespace envbake
