// The rule (docs/accuracy.md, "Sample counts"), fitted to bench/specular_sweep.cpp on the seven equirect maps of
// ../shared/hdri at 512x256 into cube 128, and checked at 1024x512 into 256:
//
// - Bright texels: every texel above 16 x the mean luminance (at most 4096 of them) is integrated exactly; what is
//   left is a map whose contrast is capped, so its error no longer depends on how bright the sun was.
// - FIS of the remainder: relRMSE ~ 0.0077 cv (1 + alpha)^1.6 (128 / N)^0.7, with cv the remainder's
//   solid-angle-weighted coefficient of variation of luminance (the worst of the seven maps at levels 1-4, N = 128
//   and 512). A flat map (cv -> 0) needs few draws; a contrasty one more.
// - Quadrature over a pyramid level of face size np: relRMSE ~ 0.12 / (alpha np)^2 + 0.3 / np^2, np >= 8: the lobe
//   must span a few of the level's texels, and the level's texels must be small next to the map's own structure
//   (the second term, fitted to dikhololo_night, the worst map at np = 4 and 8). Its cost does not depend on the map.
// - Cost per output texel: FIS ~ 29 N, quadrature 6 np^2 terms. Both kernels work in float16 lanes; a draw reads 8
//   texels, which no lane can load together, and costs about 29 quadrature terms (measured on pedestrian_overpass,
//   cube 256: 46 M draws/s against 1.35 G terms/s; docs/performance.md). Auto takes the cheaper of the two that
//   meets the target.
#include "stages/specular_plan.h"

#include "stages/specular_window.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace envbake {

namespace {

constexpr double kFisCoefficient = 0.0077, kFisAlphaExponent = 1.6, kFisExponent = 0.7;
constexpr double kQuadCoefficient = 0.12, kQuadCoarseCoefficient = 0.3;
constexpr int kMinFisSamples = 32, kMaxFisSamples = 4096, kMinQuadFace = 8;
// The pyramid level a chosen quadrature reads at the least (or the base). The model above is of relRMSE; a single
// texel misses by more: on dikhololo_night at cube 256, np 8 left levels 4 and 5 (alpha 0.64 and 1) within 0.63%
// and 0.43% but with a texel 6.7% and 6.8% off, past the 5% bound of docs/conventions.md; at np 32 they were 0.036%
// and 0.031%, worst texel 0.62% and 0.97%, for 16 ms more over levels 3-5 (6 x 32^2 terms per texel at faces of 32
// and less). Raised after the choice of method, so that it changes no choice.
constexpr int kMinQuadFaceRead = 32;
constexpr double kFisCostPerDraw = 29.0;
// The window quadrature (host/stages/specular_window.h), from its finest level np: relRMSE ~ 0.05 / (alpha np)^2 +
// 1.4 / np^2, fitted to bench/specular_sweep.cpp on the nine maps of ../shared/hdri and the made studio at 1024x512
// into cube 256, to bound the worst of them: level 1 from np 64 0.10-0.56% (estimate 0.80%), level 2 from np 32
// 0.07-0.30% (0.33%) and from np 16 0.32-1.07% (1.31%), StageEnvCube the worst at each. A term costs about 1.2
// quadrature terms (its texel is read by index, the same for 16 output texels). It tiles faces of 64 and more: below,
// a level costs little either way, and the lists' setup would outweigh what it saves.
constexpr double kWindowCoefficient = 0.05, kWindowCoarseCoefficient = 1.4, kWindowCostPerTerm = 1.2;
constexpr int kMinWindowFace = 64;
// The bright-texel threshold T / mean: above it a texel is split off and summed exactly as a point on every
// specular level (host/stages/bright_texels.h); it rises when more than maxBrightTexels texels are above it. The
// same 16 as host/stages/resample.h's kFineOverMean by choice, not by necessity: that one picks the texels level 0's
// footprint resample reads at the fine refinement, an accuracy knob of the resample.
constexpr double kBrightOverMean = 16.0;

double fisError(double cv, double alpha, int n) {
  return kFisCoefficient * cv * std::pow(1.0 + alpha, kFisAlphaExponent) * std::pow(128.0 / n, kFisExponent);
}
double quadError(double alpha, int np) {
  return kQuadCoefficient / ((alpha * np) * (alpha * np)) + kQuadCoarseCoefficient / (double(np) * np);
}
double windowError(double alpha, int np) {
  return kWindowCoefficient / ((alpha * np) * (alpha * np)) + kWindowCoarseCoefficient / (double(np) * np);
}

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

}  // namespace

double brightThresholdOverMean() { return kBrightOverMean; }

size_t maxBrightTexels() { return 4096; }

std::vector<LevelPlan> planSpecularLevels(int n0, int count, int base, const BrightSplitSummary& bright,
                                          const SpecularSettings& s) {
  std::vector<LevelPlan> out;
  const double cv = bright.remainder_cv, target = s.error_target;
  for (int k = 0; k < count; ++k) {
    LevelPlan p;
    p.level = k;
    p.face_size = std::max(n0 >> k, 1);
    p.roughness = levelRoughness(s.roughness_mapping, k, count, n0);
    p.alpha = levelAlpha(s.roughness_mapping, k, count, n0);
    if (k == 0 && p.alpha == 0) {
      p.method = LevelMethod::Footprint;
      p.why = "level 0 is the environment box-filtered to its face size";
      out.push_back(p);
      continue;
    }
    // FIS: the fewest power-of-two draws meeting the target (or the forced count).
    int draws = kMinFisSamples;
    if (s.samples > 0) draws = s.samples;
    else
      while (draws < kMaxFisSamples && fisError(cv, p.alpha, draws) > target) draws *= 2;
    // Quadrature: the coarsest pyramid level meeting the target, not coarser than 8 (or the base).
    int np = std::min(kMinQuadFace, base);
    while (np < base && quadError(p.alpha, np) > target) np *= 2;
    // Faces of 4 texels or fewer (chains to 1 x 1, as engines want them) read a pyramid level of 32 at least: the
    // model above underestimates there (envbake verify: a 1 x 1 level at alpha 1 on np 8 was 0.96% off, estimated
    // 0.66%), and 6 N^2 texels x 6 np^2 stays under 10^5 evaluations.
    if (p.face_size <= 4) np = std::max(np, std::min(4 * kMinQuadFace, base));
    const double fisCost = kFisCostPerDraw * draws, quadCost = 6.0 * np * np;
    const bool fisMeets = fisError(cv, p.alpha, draws) <= target, quadMeets = quadError(p.alpha, np) <= target;
    bool useQuad;
    if (s.method == SpecularMethod::Quadrature) useQuad = true;
    else if (s.method == SpecularMethod::Fis) useQuad = false;
    else if (s.samples > 0) useQuad = false;
    // FIS's model underestimates at such faces too (envbake verify, an overcast sky sized to a 32 cube by content:
    // 1 x 1 at alpha 1 0.81% off, estimated 0.62%), and quadrature there costs under 10^5 evaluations.
    else if (p.face_size <= 4) useQuad = true;
    else if (fisMeets != quadMeets) useQuad = quadMeets;
    else useQuad = quadCost <= fisCost;
    const int readNp = std::max(np, std::min(kMinQuadFaceRead, base));
    // The window: the coarsest finest level meeting the target, and the same floor for the worst texel.
    int wnp = std::min(kMinQuadFace, base);
    while (wnp < base && windowError(p.alpha, wnp) > target) wnp *= 2;
    wnp = std::max(wnp, std::min(kMinQuadFaceRead, base));
    // Never from the base itself: a lobe that needs it may be narrower than the source's texels, which FIS reads as
    // they are (fisBaseRead, host/stages/specular.cpp), where the base is a resampled stand-in.
    const bool windowFits = s.method == SpecularMethod::Auto && s.samples == 0 && p.face_size >= kMinWindowFace &&
                            windowResolvesBrightTexels(p.alpha, bright.max_rho) && 2 * wnp <= base;
    const double terms = windowTerms(wnp, p.face_size, p.alpha), windowCost = kWindowCostPerTerm * terms;
    const double chosenCost = useQuad ? 6.0 * readNp * readNp : fisCost;
    const bool chosenMeets = useQuad ? quadError(p.alpha, readNp) <= target : fisMeets;
    const bool useWindow = windowFits && windowError(p.alpha, wnp) <= target && (!chosenMeets || windowCost < chosenCost);
    if (useWindow) {
      p.method = LevelMethod::Window;
      p.quadrature_face_size = wnp;
      p.samples = int(std::lround(terms));
      p.estimated_error = windowError(p.alpha, wnp);
    } else if (useQuad) {
      p.method = LevelMethod::Quadrature;
      p.quadrature_face_size = readNp;
      p.estimated_error = quadError(p.alpha, readNp);
    } else {
      p.method = LevelMethod::Fis;
      p.samples = draws;
      p.estimated_error = fisError(cv, p.alpha, draws);
    }
    p.why = fmt("remainder cv %.3f, alpha %.4f, target %.4f: ", cv, p.alpha, target) +
            fmt("fis needs %.0f draws (est. %.4f, cost %.0f); ", draws, fisError(cv, p.alpha, draws), fisCost) +
            fmt("quadrature needs face %.0f (est. %.4f, cost %.0f)", np, quadError(p.alpha, np), quadCost) +
            (windowFits ? fmt("; window from face %.0f (est. %.4f, cost %.0f)", wnp, windowError(p.alpha, wnp), windowCost)
                        : "") +
            (useQuad && !useWindow && readNp != np ? fmt(", reads face %.0f for the worst texel", readNp) : "") +
            (s.method != SpecularMethod::Auto ? "; method forced" : s.samples > 0 ? "; samples forced" : "");
    out.push_back(p);
  }
  return out;
}

int narrowLobeBaseSize(const SpecularSettings& s, int n0, int levelCount, int sourceFace) {
  const int base = remainderBaseSize(n0);
  const RoughnessMapping m = s.roughness_mapping;
  if (m == RoughnessMapping::Envbake || m == RoughnessMapping::Gltf) return base;
  double narrowest = 1;
  for (int k = 0; k < levelCount; ++k)
    if (const double a = levelAlpha(m, k, levelCount, n0); a > 0) narrowest = std::min(narrowest, a);
  int want = base;
  while (want < 4 / narrowest && want < kMaxNarrowLobeBase && want * 2 <= sourceFace) want *= 2;
  return want;
}

}  // namespace envbake
