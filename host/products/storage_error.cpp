#include "products/storage_error.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/conventions.h"
#include "core/luminance_error.h"
#include "reference/level_sample.h"

namespace envbake {

namespace {

double texelLuminance(const CubeMap& c, int face, int i, int j) {
  const float* v = c.at(face, i, j);
  return luminance(v[0], v[1], v[2]);
}

}  // namespace

StorageError storageError(const CubeMap& stored, const CubeMap& floats) {
  StorageError e;
  const int n = floats.size;
  std::vector<double> y, truth;
  double sum2 = 0;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        y.push_back(texelLuminance(stored, f, i, j)), truth.push_back(texelLuminance(floats, f, i, j));
        const double d = y.back() - truth.back();
        sum2 += d * d, e.max_abs = std::max(e.max_abs, std::fabs(d));
      }
  e.rel_rmse = luminanceError(y, truth).rel_rmse;
  e.rms = std::sqrt(sum2 / double(y.size()));
  for (int count : reference::kVerifySubsets) {
    const reference::LevelSample sample = reference::levelSample(floats, size_t(count));
    double s = 0, w = 0;
    for (size_t k = 0; k < sample.ids.size(); ++k) {
      const reference::TexelId& t = sample.ids[k];
      s += sample.weight[k] * std::pow(texelLuminance(stored, t.face, t.i, t.j) - texelLuminance(floats, t.face, t.i, t.j), 2);
      w += sample.weight[k];
    }
    e.subset_rms.push_back({count, std::sqrt(s / w)});
  }
  return e;
}

void addStorageError(nlohmann::ordered_json& levelInfo, const StorageError& e) {
  levelInfo["storage_rel_rmse"] = e.rel_rmse;
  levelInfo["storage_rms"] = e.rms;
  levelInfo["storage_max_abs"] = e.max_abs;
  nlohmann::ordered_json subsets = nlohmann::ordered_json::object();
  for (const auto& [count, rms] : e.subset_rms) subsets[std::to_string(count)] = rms;
  levelInfo["storage_subset_rms"] = subsets;
}

}  // namespace envbake
