// Measures the error and cost of each way of baking a specular level, against the brute-force reference, so that
// host/stages/specular_plan.cpp's rule rests on numbers: for every level k >= 1 of a map, FIS at several draw counts
// and lod biases, and quadrature at several pyramid levels, each with the bright-texel threshold given.
//
//   envbake_specular_sweep MAP [--downsize F] [--cube N] [--levels K] [--threshold T] [--texels M]
//
// Prints one line per (level, method, parameter): relRMSE and worst texel (docs/conventions.md), kernel time.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tools/equirect_downsize.h"
#include "io/map_loader.h"
#include "reference/specular.h"
#include "stages/specular.h"

using namespace envbake;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MAP [--downsize F] [--cube N] [--levels K] [--threshold T] [--texels M] [--fis N] [--bias B] [--quick 1] [--level K] [--methods fis,quad,window]\n", argv[0]);
    return 2;
  }
  int factor = 1, n0 = 256, levels = 0, maxTexels = 1500;
  double threshold = 32;
  std::vector<int> fisCounts{16, 32, 64, 128, 256, 512, 1024};
  std::vector<double> biases{0.0, 1.0};
  bool quick = false;
  int onlyLevel = 0;              // --level K: that level only
  std::string methods = "fis,quad,window";  // --methods: which of them

  for (int a = 2; a + 1 < argc; a += 2) {
    std::string k = argv[a];
    if (k == "--downsize") factor = std::atoi(argv[a + 1]);
    else if (k == "--cube") n0 = std::atoi(argv[a + 1]);
    else if (k == "--levels") levels = std::atoi(argv[a + 1]);
    else if (k == "--threshold") threshold = std::atof(argv[a + 1]);
    else if (k == "--texels") maxTexels = std::atoi(argv[a + 1]);
    else if (k == "--fis") fisCounts = {std::atoi(argv[a + 1])};
    else if (k == "--bias") biases = {std::atof(argv[a + 1])};
    else if (k == "--quick") quick = std::atoi(argv[a + 1]) != 0;
    else if (k == "--level") onlyLevel = std::atoi(argv[a + 1]);
    else if (k == "--methods") methods = argv[a + 1];
  }
  EquirectImage img = boxDownsize(loadMap(argv[1]).image, factor);
  ClRuntime cl("auto");
  SpecularSettings s;
  s.levels = levels;
  const int count = levels > 0 ? levels : specularLevelCount(n0, s.min_face_size);
  SpecularSource src = prepareSpecularSource(cl, img, n0, threshold, maxBrightTexels());
  std::printf("map %s %dx%d cube %d levels %d threshold %.0f x mean: %zu bright texels, %.1f%% of the energy, "
              "remainder max/mean %.1f cv %.3f\n",
              argv[1], img.width, img.height, n0, count, threshold, src.bright.texels, 100 * src.bright.energy_fraction,
              src.bright.remainder_max_over_mean, src.bright.remainder_cv);
  const reference::SourceTexels ref = reference::sourceTexels(img);
  std::vector<LevelPlan> plans = planSpecularLevels(n0, count, src.pyramid_sizes.front(), src.bright, s);
  auto wanted = [&](const char* m) { return methods.find(m) != std::string::npos; };
  for (int k = 1; k < count; ++k) {
    if (onlyLevel > 0 && k != onlyLevel) continue;
    const LevelPlan base = plans[k];
    const int n = base.face_size;
    const auto ids = reference::texelSubset(n, size_t(maxTexels));
    const auto truth = reference::prefilteredTexels(ref, n, base.alpha, ids);
    auto measure = [&](const LevelPlan& p, const char* label, double param) {
      double ms = 0;
      const CubeMap c = bakeSpecularLevel(cl, src, p, &ms);
      const reference::TexelErrors e = reference::compareTexels(c, ids, truth);
      std::printf("level %d n %4d alpha %.4f %-10s %7.2f  relRMSE %7.3f%%  worst %7.2f%%  %8.1f ms\n", k, n, p.alpha,
                  label, param, 100 * e.rel_rmse, 100 * e.max_rel_error, ms);
      std::fflush(stdout);
    };
    for (double bias : biases)
      for (int samples : fisCounts) {
        if (!wanted("fis")) break;
        LevelPlan p = base;
        p.method = LevelMethod::Fis;
        p.samples = samples;
        p.lod_bias = bias;
        char label[32];
        std::snprintf(label, sizeof label, "fis-b%g", bias);
        measure(p, label, samples);
      }
    for (int np : src.pyramid_sizes) {
      if (double(np) * np * n * n * 36 > 4e9 || np < 2) continue;
      if (quick && (base.alpha * np < 1.5 || base.alpha * np > 6)) continue;
      LevelPlan p = base;
      p.method = LevelMethod::Quadrature;
      p.quadrature_face_size = np;
      if (wanted("quad")) measure(p, "quad", np);
      if (n % 8 != 0 || !wanted("window")) continue;
      p.method = LevelMethod::Window;
      measure(p, "window", np);
    }
  }
}
