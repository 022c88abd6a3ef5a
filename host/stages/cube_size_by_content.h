// cube_size: auto, sized by the map's content. The source's resolution sets the largest face size worth baking, the
// cap (host/stages/environment.h, step 4); the content decides how much of it the map needs.
//
// Level 0 at the cap is the exact box filter of the map (host/stages/resample.h). At a smaller power of two N it is
// the exact box filter of that (downsampleCube: a coarse texel is the union of its children), so every candidate
// comes from one resample. A size N serves when its level 0, read back bilinearly at the cap's texel centres, is
// within the size's share of the error target of level 0 at the cap:
//
//   err(N) = sqrt(mean_t (Y_N(t) - Y_cap(t))^2) / mean_t Y_cap(t),  t over the cap's 6 cap^2 texels,
//
// Y_N(t) the seamless bilinear read of level 0 at N in the direction of t's centre, as a GPU filters a cube
// (host/core/cube_sampling.h), luminance as docs/conventions.md defines it. A map whose detail is finer than N's
// texels (a sun, a window's edge) moves energy by up to a texel of N and fails; an overcast sky passes at a small N.
// The choice is the smallest N >= minSize with err(M) within the share for every M from N up to the cap: the search
// halves from the cap and stops at the first size that fails.
//
// That is the first half of the search. The second (sizeChainByContent, host/stages/specular.h) bakes the chain at
// that size, compares its small rough levels with the same levels at the cap's sizes in the same way, and doubles the
// size until they pass: on a soft map they, not level 0, decide.
#pragma once
#include <vector>

#include "core/cube_map.h"

namespace envbake {

// The share of the job's error target that the face size may take: the levels' own integration error (against a
// brute-force bake at their face size) takes the rest.
constexpr double kCubeSizeErrorShare = 0.5;

struct CubeSizeTrial {
  int face_size = 0;
  double rel_rmse = 0;  // err(face_size) against the cap
};

struct CubeSizeChoice {
  int face_size = 0;      // the chosen level-0 face size
  int cap = 0;            // the source-resolution rule's size: the largest considered
  int min_size = 0;       // the smallest considered (the chain's level count needs it)
  double limit = 0;       // the error allowed: kCubeSizeErrorShare x the job's target
  std::vector<CubeSizeTrial> trials;  // every size measured, largest first
  // The chain's small rough levels at each size tried, smallest first: the worst of them against the same levels
  // baked at the cap's sizes (host/stages/specular.h, sizeChainByContent). The size rises until it passes.
  std::vector<CubeSizeTrial> tail_trials;
  double ms = 0;
};

// err(coarse.size) of the text above: coarse magnified to fine.size (fine.size / coarse.size a power of two).
double magnificationError(const CubeMap& coarse, const CubeMap& fine);

// What a bake asks of the search: the smallest size it may pick and the error allowed.
struct CubeSizeSearch {
  int min_size = 1;
  double limit = 0;
};

// The smallest face size that serves, and the measurements behind it. level0AtCap.size is the cap.
CubeSizeChoice chooseCubeSizeByContent(const CubeMap& level0AtCap, int minSize, double limit);

}  // namespace envbake
