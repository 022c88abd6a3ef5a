// Small exact routines for the GGX lobe of split-sum prefiltering, where n = v = R (docs/conventions.md).
//
// With n = v the light direction l is the reflection of v about the half vector h, so in the frame where n = +z
//   l = 2 (h.z) h - z,   n.l = 2 (n.h)^2 - 1,   and the density of l is pdf(l) = D(h) (n.h) / (4 (v.h)) = D(h) / 4
// when h is drawn with density D(h) (n.h) (Walter et al. 2007):
//   cos^2 theta_h = (1 - u1) / (1 + (alpha^2 - 1) u1),   phi_h = 2 pi u2.
// A fraction alpha^2 / (1 + alpha^2) of such l fall below the horizon (n.l <= 0) and carry no weight.
#pragma once
#include <cstdint>
#include <vector>

#include "core/conventions.h"

namespace envbake {

// The base-2 radical inverse of i (van der Corput), exact in double.
double radicalInverse2(uint32_t i);

// GGX normal distribution D(h) for cos theta_h.
double ggxD(double cosThetaH, double alpha);

struct LobeSample {
  Vec3 l;      // unit light direction in the frame n = +z (l.z > 0)
  double pdf;  // its solid-angle density D(h) / 4, counting the whole set of draws
};
// The Hammersley set (i / count, radicalInverse2(i)) mapped through the GGX half-vector draw, with the
// below-horizon directions dropped: at most count samples. alpha > 0.
std::vector<LobeSample> ggxLobeSamples(int count, double alpha);

// Integral over the sphere of D(h) max(0, n.l) dl with n = v: the normaliser of the split-sum lobe.
double ggxLobeIntegral(double alpha);

}  // namespace envbake
