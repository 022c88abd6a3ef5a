#include "stages/irradiance.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/luminance_error.h"
#include "stages/specular.h"
#include "core/stopwatch.h"

namespace envbake {

std::array<double, 3> hannWindow(double w) {
  std::array<double, 3> h{};
  for (int l = 0; l < 3; ++l) h[l] = l < w ? 0.5 * (1.0 + std::cos(kPi * l / w)) : 0.0;
  return h;
}

ShError compareSh9(const Sh9& e, const CubeMap& cube, const std::array<double, 3>& window) {
  const int n = cube.size;
  double mostNeg = 0;
  std::vector<double> ysh(size_t(6) * n * n), ycube(ysh.size());
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const size_t t = cube.texelIndex(f, i, j);
        const auto v = sh9Irradiance(e, glm::normalize(cubeDirection(f, texelCoord(i, n), texelCoord(j, n))), window);
        for (double x : v) mostNeg = std::min(mostNeg, x);
        const float* c = cube.at(f, i, j);
        ysh[t] = luminance(v[0], v[1], v[2]);
        ycube[t] = luminance(c[0], c[1], c[2]);
      }
  const LuminanceError le = luminanceError(ysh, ycube);
  ShError r;
  r.rel_rmse = le.rel_rmse;
  r.max_rel_error = le.max_rel_error;
  r.most_negative = mostNeg;
  r.mean = le.mean_truth;
  return r;
}

bool irradianceCanShare(const SpecularSource& src) {
  const std::vector<int>& sizes = src.pyramid_sizes;
  return std::find(sizes.begin(), sizes.end(), kIrradianceQuadratureFace) != sizes.end() &&
         src.bright.threshold_over_mean == brightThresholdOverMean();
}

IrradianceResult bakeIrradiance(ClRuntime& cl, const EquirectImage& img, const IrradianceSettings& s,
                                const CubeMap* native, const SpecularSource* shared) {
  IrradianceResult res;
  Stopwatch sw;
  const int np = kIrradianceQuadratureFace;
  std::optional<SpecularSource> own;
  if (!shared || !irradianceCanShare(*shared))
    own = prepareSpecularSource(cl, img, np, brightThresholdOverMean(), maxBrightTexels(), native);
  const SpecularSource& src = own ? *own : *shared;
  res.shared_preparation = !own;
  LevelPlan p;
  p.level = 0;
  p.face_size = s.cube_size;
  p.roughness = 1.0;
  p.alpha = 1.0;
  p.method = LevelMethod::Quadrature;
  p.quadrature_face_size = np;
  p.why = "irradiance = GGX prefiltering at alpha 1 (the cosine lobe); quadrature over a 32^2-per-face level";
  res.plan = p;
  res.bright_texels = src.bright_count;
  res.cube = bakeSpecularLevel(cl, src, p);
  res.cube_ms = sw.lapMs();

  res.radiance = native ? projectSh9(*native) : projectSh9(cl, img);
  res.irradiance = irradianceCoefficients(res.radiance);
  res.sh_error = compareSh9(res.irradiance, res.cube);
  res.sh_error_windowed = res.sh_error;
  if (s.sh_window == ShWindow::Cutoff) {
    res.window_cutoff = s.sh_window_cutoff;
  } else if (s.sh_window == ShWindow::Auto && res.sh_error.most_negative < 0) {
    // The largest cutoff whose reconstruction is nowhere negative; w = 1 leaves only the constant band.
    double lo = 1.0, hi = 1e4;
    for (int it = 0; it < 50; ++it) {
      const double mid = std::sqrt(lo * hi);
      (compareSh9(res.irradiance, res.cube, hannWindow(mid)).most_negative >= 0 ? lo : hi) = mid;
    }
    res.window_cutoff = lo;
  }
  if (res.window_cutoff > 0) {
    res.window = hannWindow(res.window_cutoff);
    res.sh_error_windowed = compareSh9(res.irradiance, res.cube, res.window);
  }
  res.sh_ms = sw.lapMs();
  return res;
}

}  // namespace envbake
