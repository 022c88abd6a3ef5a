#include "test_support.h"

#include <algorithm>
#include <memory>

#include "conventions.h"

namespace envbake::test {

ClRuntime& runtime() {
  static std::unique_ptr<ClRuntime> rt = std::make_unique<ClRuntime>("auto");
  return *rt;
}

std::string sharedMap(const std::string& name) { return std::string(ENVBAKE_SHARED_DIR) + "/hdri/" + name; }

EquirectImage downsize(const EquirectImage& img, int f) {
  EquirectImage out;
  out.width = img.width / f;
  out.height = img.height / f;
  out.yaw_deg = img.yaw_deg;
  out.rgb.assign(out.texels() * 3, 0.0f);
  for (int j = 0; j < out.height; ++j)
    for (int i = 0; i < out.width; ++i)
      for (int ch = 0; ch < 3; ++ch) {
        double s = 0;
        for (int y = 0; y < f; ++y)
          for (int x = 0; x < f; ++x) s += img.at(i * f + x, j * f + y)[ch];
        out.at(i, j)[ch] = float(s / (f * f));
      }
  return out;
}

EquirectImage constantMap(int width, const Rgb& value) {
  ProceduralSpec s;
  s.kind = "constant";
  s.width = width;
  s.value = value;
  return generateProcedural(runtime(), s);
}

ErrorStats compareLuminance(const std::vector<float>& rgb, const std::vector<double>& ref, double relFloor) {
  const size_t n = ref.size() / 3;
  double meanRef = 0;
  for (size_t t = 0; t < n; ++t) meanRef += luminance(ref[3 * t], ref[3 * t + 1], ref[3 * t + 2]);
  meanRef /= n;
  ErrorStats e;
  double sq = 0;
  for (size_t t = 0; t < n; ++t) {
    const double yr = luminance(ref[3 * t], ref[3 * t + 1], ref[3 * t + 2]);
    const double y = luminance(rgb[3 * t], rgb[3 * t + 1], rgb[3 * t + 2]);
    sq += (y - yr) * (y - yr);
    const double denom = std::max(yr, relFloor * meanRef);
    const double rel = denom > 0 ? std::fabs(y - yr) / denom : 0.0;
    if (rel > e.max_rel_error) {
      e.max_rel_error = rel;
      e.worst_texel = t;
    }
  }
  e.rel_rmse = meanRef > 0 ? std::sqrt(sq / n) / meanRef : 0.0;
  return e;
}

}  // namespace envbake::test
