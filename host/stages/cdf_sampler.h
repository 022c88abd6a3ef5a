// Sampling an environment light from envbake's exported tables (host/stages/cdf.h): the reference routine for renderers.
//
//   EnvironmentSampler s = EnvironmentSampler::fromBinary("out/job/cdf/cdf.bin");
//   auto [dir, pdf] = s.sample(u1, u2);   // pdf per unit solid angle
//   double p = s.pdf(dir);                // the same density, for MIS
//
// sample() inverts the marginal CDF with u2 to pick row j and a continuous v, then row j's conditional CDF with u1
// to pick column i and u (pbrt's PiecewiseConstant2D). The density over (u, v) of the texel (i, j) is
// H (marginal[j+1] - marginal[j]) * W (conditional[j][i+1] - conditional[j][i]), and per solid angle
// pdf_w = pdf_uv / (2 pi^2 sin theta). sampleAlias() draws the same distribution from the alias table in O(1):
// u1 picks a texel and, through its fractional part, keeps it or takes its alias; u2 and the rest of u1 place the
// point inside the texel. Directions follow docs/conventions.md: theta = pi v, phi = 2 pi u - pi,
// d = (sin theta cos phi, cos theta, sin theta sin phi).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/conventions.h"

namespace envbake {

class EnvironmentSampler {
 public:
  static constexpr int kMaxGridSide = 65536;  // the largest grid a file may declare (an input's largest side)
  // Both readers check everything sampling relies on (shapes, CDFs that never decrease, alias entries inside the grid)
  // and throw std::runtime_error naming the file and what is wrong.
  static EnvironmentSampler fromBinary(const std::string& path);
  // The conditional and marginal EXRs, and optionally the two alias-table EXRs ("" to skip).
  static EnvironmentSampler fromExr(const std::string& conditional, const std::string& marginal,
                                    const std::string& aliasProbability = "", const std::string& aliasIndex = "");

  struct Sample {
    Vec3 dir = Vec3(0);
    double pdf = 0;  // per unit solid angle
  };
  Sample sample(double u1, double u2) const;
  Sample sampleAlias(double u1, double u2) const;  // needs the alias table
  double pdf(Vec3 dir) const;
  bool hasAlias() const { return !alias_index_.empty(); }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  int w_ = 0, h_ = 0;
  std::vector<float> conditional_, marginal_, alias_probability_;
  std::vector<uint32_t> alias_index_;
  double pdfUv(int i, int j) const;
  Sample at(int i, int j, double du, double dv) const;
  void check(const std::string& where) const;
};

}  // namespace envbake
