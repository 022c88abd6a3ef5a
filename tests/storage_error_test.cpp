// host/products/storage_error.h: what storing a level lost, over every texel, at the worst one and on the subsets
// envbake verify compares; and the bound verify builds on it, checked on a level whose error sits on one texel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/conventions.h"
#include "products/storage_error.h"
#include "reference/level_sample.h"
#include "reference/specular.h"

using namespace envbake;

namespace {

CubeMap randomLevel(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.1f, 2.0f);
  CubeMap c(n);
  for (float& v : c.rgb) v = u(rng);
  return c;
}

bool inSubset(const std::vector<reference::TexelId>& ids, int f, int i, int j) {
  return std::any_of(ids.begin(), ids.end(), [&](const auto& t) { return t.face == f && t.i == i && t.j == j; });
}

void addGrey(CubeMap& c, int f, int i, int j, float d) {
  for (int ch = 0; ch < 3; ++ch) c.at(f, i, j)[ch] += d;  // luminance weights sum to 1: Y moves by d
}

}  // namespace

TEST(StorageError, ALosslessLevelLosesNothing) {
  const CubeMap c = randomLevel(32, 1);
  const StorageError e = storageError(c, c);
  EXPECT_EQ(e.rel_rmse, 0.0);
  EXPECT_EQ(e.rms, 0.0);
  EXPECT_EQ(e.max_abs, 0.0);
  ASSERT_EQ(e.subset_rms.size(), reference::kVerifySubsets.size());
  for (const auto& [count, rms] : e.subset_rms) EXPECT_EQ(rms, 0.0) << count;
}

// One texel off by d: the whole level's rms is d / sqrt(6 n^2); a subset's is d sqrt(w / sum w) when it holds the
// texel (w: the level's texels it stands for, reference/level_sample.h) and 0 when it does not; the worst texel is d.
TEST(StorageError, OneTexelOffIsSeenBySubsetsThatHoldIt) {
  const int n = 64;
  const float d = 0.5f;
  const CubeMap floats = randomLevel(n, 2);
  const reference::LevelSample sample = reference::levelSample(floats, size_t(reference::kVerifySubsets[1]));
  const size_t at = sample.ids.size() / 2;
  const reference::TexelId in = sample.ids[at];
  const double weights = std::accumulate(sample.weight.begin(), sample.weight.end(), 0.0);
  int outI = 1;
  while (inSubset(sample.ids, 0, outI, n / 2)) ++outI;
  for (bool held : {true, false}) {
    CubeMap stored = floats;
    held ? addGrey(stored, in.face, in.i, in.j, d) : addGrey(stored, 0, outI, n / 2, d);
    const StorageError e = storageError(stored, floats);
    EXPECT_NEAR(e.max_abs, d, 1e-6);
    EXPECT_NEAR(e.rms, d / std::sqrt(6.0 * n * n), 1e-7);
    const double sub = e.subset_rms[1].second;
    EXPECT_EQ(e.subset_rms[1].first, reference::kVerifySubsets[1]);
    if (held) {
      EXPECT_NEAR(sub, d * std::sqrt(sample.weight[at] / weights), 1e-6);
    } else {
      EXPECT_EQ(sub, 0.0);
    }
  }
}

// The bound verify uses: over the sample S, rms_S(stored - ref) <= rms_S(stored - float) + rms_S(float - ref), for a
// stored level whose error sits on one compared texel and a float level off the reference everywhere.
TEST(StorageError, TheSubsetFigureBoundsTheStoredLevelAgainstTheReference) {
  const int n = 64;
  const CubeMap ref = randomLevel(n, 3);
  CubeMap floats = ref;
  std::mt19937 rng(4);
  std::normal_distribution<float> noise(0.0f, 0.005f);
  for (float& v : floats.rgb) v += noise(rng);
  const reference::LevelSample sample = reference::levelSample(floats, size_t(reference::kVerifySubsets[1]));
  CubeMap stored = floats;
  const reference::TexelId& hit = sample.ids[7];
  addGrey(stored, hit.face, hit.i, hit.j, 3.0f);
  const StorageError e = storageError(stored, floats);
  auto rmsOn = [&](const CubeMap& a, const CubeMap& b) {
    double s = 0, w = 0;
    for (size_t k = 0; k < sample.ids.size(); ++k) {
      const reference::TexelId& t = sample.ids[k];
      const float *x = a.at(t.face, t.i, t.j), *y = b.at(t.face, t.i, t.j);
      s += sample.weight[k] * std::pow(luminance(x[0], x[1], x[2]) - luminance(y[0], y[1], y[2]), 2);
      w += sample.weight[k];
    }
    return std::sqrt(s / w);
  };
  const double lhs = rmsOn(stored, ref), storage = e.subset_rms[1].second, flt = rmsOn(floats, ref);
  std::printf("[ measured ] subset rms: stored vs ref %.5f <= storage %.5f + float %.5f; whole-level storage rms %.5f\n",
              lhs, storage, flt, e.rms);
  EXPECT_LE(lhs, storage + flt + 1e-12);
  EXPECT_GT(lhs, e.rms + flt);  // the whole level's figure would not have covered it
}
