#include "core/cube_map.h"

#include "core/conventions.h"

namespace envbake {

double cubeEnergy(const CubeMap& cube) {
  double e = 0;
  const std::vector<double> omegas = faceTexelSolidAngles(cube.size);
  for (int j = 0; j < cube.size; ++j)
    for (int i = 0; i < cube.size; ++i) {
      const double omega = omegas[size_t(j) * cube.size + i];
      for (int f = 0; f < 6; ++f) {
        const float* p = cube.at(f, i, j);
        e += luminance(p[0], p[1], p[2]) * omega;
      }
    }
  return e;
}

}  // namespace envbake
