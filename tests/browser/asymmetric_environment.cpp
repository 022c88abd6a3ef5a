#include "browser/asymmetric_environment.h"

#include <array>

namespace envbake::test {

CubeMap asymmetricEnvironment(int n) {
  static constexpr std::array<std::array<float, 3>, 6> kBase{{{1.0f, 0.2f, 0.1f},
                                                             {0.1f, 0.9f, 0.2f},
                                                             {0.2f, 0.3f, 1.0f},
                                                             {0.9f, 0.9f, 0.1f},
                                                             {0.8f, 0.2f, 0.9f},
                                                             {0.1f, 0.8f, 0.8f}}};
  CubeMap c(n);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const float s = (i + 0.5f) / n, t = (j + 0.5f) / n, g = (0.5f + s) * (0.6f + 0.8f * t);
        for (int ch = 0; ch < 3; ++ch) c.at(f, i, j)[ch] = kBase[f][ch] * g;
      }
  const int si = n * 5 / 8, sj = n * 3 / 8;  // +Z is face 4
  for (int j = sj; j < sj + 2; ++j)
    for (int i = si; i < si + 2; ++i)
      for (int ch = 0; ch < 3; ++ch) c.at(4, i, j)[ch] = 2000.0f;
  return c;
}

}  // namespace envbake::test
