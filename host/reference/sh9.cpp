#include "reference/sh9.h"

#include "core/parallel_for.h"

namespace envbake::reference {

std::array<std::array<double, 3>, 9> projectSh9(const SourceTexels& src) {
  std::array<std::array<double, 3>, 9> sh{};
  for (size_t t = 0; t < src.dir.size(); ++t) {
    const Vec3 d = src.dir[t];
    const double y[9] = {0.282095,
                         0.488603 * d.y,
                         0.488603 * d.z,
                         0.488603 * d.x,
                         1.092548 * d.x * d.y,
                         1.092548 * d.y * d.z,
                         0.315392 * (3.0 * d.z * d.z - 1.0),
                         1.092548 * d.x * d.z,
                         0.546274 * (d.x * d.x - d.y * d.y)};
    for (int b = 0; b < 9; ++b)
      for (int c = 0; c < 3; ++c) sh[b][c] += src.rgb[t][c] * y[b] * src.omega[t];
  }
  return sh;
}

std::vector<double> irradianceCube(const SourceTexels& src, int n) {
  std::vector<double> out(size_t(6) * n * n * 3, 0.0);
  parallelFor(size_t(6) * n * n, [&](size_t k) {
    const int f = int(k / (size_t(n) * n)), j = int(k / n % n), i = int(k % n);
    const Vec3 nrm = glm::normalize(cubeDirection(f, texelCoord(i, n), texelCoord(j, n)));
    double acc[3] = {0, 0, 0};
    for (size_t t = 0; t < src.dir.size(); ++t) {
      const double c = glm::dot(nrm, src.dir[t]);
      if (c <= 0) continue;
      for (int ch = 0; ch < 3; ++ch) acc[ch] += src.rgb[t][ch] * c * src.omega[t];
    }
    for (int ch = 0; ch < 3; ++ch) out[3 * k + ch] = acc[ch] / kPi;
  });
  return out;
}

}  // namespace envbake::reference
