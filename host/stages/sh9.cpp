#include "stages/sh9.h"

#include <cmath>
#include <vector>

#include "core/stopwatch.h"

namespace envbake {

std::array<double, 9> sh9Basis(Vec3 d) {
  return {0.282095,
          0.488603 * d.y,
          0.488603 * d.z,
          0.488603 * d.x,
          1.092548 * d.x * d.y,
          1.092548 * d.y * d.z,
          0.315392 * (3.0 * d.z * d.z - 1.0),
          1.092548 * d.x * d.z,
          0.546274 * (d.x * d.x - d.y * d.y)};
}

Sh9 projectSh9(ClRuntime& cl, const EquirectImage& img, double* kernelMs) {
  const int w = img.width, h = img.height;
  std::vector<float> rowCos(h), rowSin(h), rowOmega(h), colCos(w), colSin(w);
  for (int j = 0; j < h; ++j) {
    const double theta = kPi * (j + 0.5) / h;
    rowCos[j] = float(std::cos(theta));
    rowSin[j] = float(std::sin(theta));
    // (2 pi / w)(cos theta0 - cos theta1) as 2 sin(mid) sin(half-width), free of cancellation near the poles.
    rowOmega[j] = float((2.0 * kPi / w) * 2.0 * std::sin(theta) * std::sin(0.5 * kPi / h));
  }
  for (int i = 0; i < w; ++i) {
    const double phi = 2.0 * kPi * (i + 0.5) / w - kPi;
    colCos[i] = float(std::cos(phi));
    colSin[i] = float(std::sin(phi));
  }
  const double yaw = img.yaw_deg * kPi / 180.0;
  std::vector<float> rows(size_t(h) * 27);
  const Stopwatch kernelTime;
  clCall([&] {
    auto input = [&](const std::vector<float>& v) { return cl.buffer(CL_MEM_READ_ONLY | CL_MEM_USE_HOST_PTR, v); };
    cl::Buffer src = input(img.rgb), rc = input(rowCos), rs = input(rowSin), ro = input(rowOmega),
               cc = input(colCos), cs = input(colSin);
    cl::Buffer out = cl.buffer(CL_MEM_WRITE_ONLY, rows.size() * sizeof(float));
    cl::Kernel k(cl.program("sh9.cl"), "sh9_project_rows");
    int a = 0;
    k.setArg(a++, src);
    k.setArg(a++, cl_int(w));
    k.setArg(a++, cl_int(h));
    for (cl::Buffer* b : {&rc, &rs, &ro, &cc, &cs}) k.setArg(a++, *b);
    k.setArg(a++, cl_float(std::cos(yaw)));
    k.setArg(a++, cl_float(std::sin(yaw)));
    k.setArg(a++, out);
    cl.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(size_t(h)));
    cl.queue().enqueueReadBuffer(out, CL_TRUE, 0, rows.size() * sizeof(float), rows.data());
    return 0;
  });
  Sh9 sh{};
  for (int j = 0; j < h; ++j)
    for (int b = 0; b < 9; ++b)
      for (int c = 0; c < 3; ++c) sh[b][c] += rows[size_t(j) * 27 + 3 * b + c];
  if (kernelMs) *kernelMs = kernelTime.ms();
  return sh;
}

Sh9 projectSh9(const CubeMap& cube) {
  const int n = cube.size;
  Sh9 sh{};
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::array<double, 9> y = sh9Basis(glm::normalize(cubeDirection(f, texelCoord(i, n), texelCoord(j, n))));
        const double omega = cubeTexelSolidAngle(i, j, n);
        const float* p = cube.at(f, i, j);
        for (int b = 0; b < 9; ++b)
          for (int c = 0; c < 3; ++c) sh[b][c] += p[c] * y[b] * omega;
      }
  return sh;
}

Sh9 irradianceCoefficients(const Sh9& l) {
  Sh9 e{};
  for (int b = 0; b < 9; ++b)
    for (int c = 0; c < 3; ++c) e[b][c] = sh9CosineFactor(b) * l[b][c];
  return e;
}

std::array<double, 3> sh9Irradiance(const Sh9& e, Vec3 n, const std::array<double, 3>& window) {
  const std::array<double, 9> y = sh9Basis(n);
  std::array<double, 3> v{0, 0, 0};
  for (int b = 0; b < 9; ++b)
    for (int c = 0; c < 3; ++c) v[c] += window[kSh9Band[b]] * e[b][c] * y[b];
  for (double& x : v) x /= kPi;
  return v;
}

}  // namespace envbake
