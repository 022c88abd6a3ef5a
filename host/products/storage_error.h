// What storing a cube level lost: the luminance of the stored level (decoded again) against the float level it was
// made from, over every texel, at the worst texel, and on each texel subset `envbake verify` may compare
// (reference::levelSample of the float level, with the counts of reference::kVerifySubsets). verify adds the storage's error on the very
// texels it compares to a stored level's target (host/tools/verify.cpp), which a whole-level figure cannot give:
// a block-compressed level's error sits on a few texels beside a sun, and a subset holds them or not. By the
// triangle inequality, over any texels S with any weights,
//   rms_S(Y_stored - Y_ref) <= rms_S(Y_stored - Y_float) + rms_S(Y_float - Y_ref),
// so a stored level is within its target + rms_S(Y_stored - Y_float) / mean_S(Y_ref) wherever the float level is
// within its target.
#pragma once
#include <nlohmann/json.hpp>

#include <utility>
#include <vector>

#include "core/cube_map.h"

namespace envbake {

struct StorageError {
  double rel_rmse = 0;  // luminance relRMSE over every texel (docs/conventions.md)
  double rms = 0;       // sqrt(mean (Y_stored - Y_float)^2) over every texel
  double max_abs = 0;   // max |Y_stored - Y_float|: bounds the rms on any subset
  std::vector<std::pair<int, double>> subset_rms;  // (count, the weighted rms on levelSample(floats, count))
};

// stored and floats: the same level, of one face size, in envbake's frame.
StorageError storageError(const CubeMap& stored, const CubeMap& floats);

// The manifest's level_info fields: storage_rel_rmse, storage_rms, storage_max_abs, storage_subset_rms {"count": rms}.
void addStorageError(nlohmann::ordered_json& levelInfo, const StorageError& e);

}  // namespace envbake
