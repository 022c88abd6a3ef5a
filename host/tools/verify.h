// envbake verify: checks a finished bake from its files alone. It re-reads the job's manifest.json and every file it
// lists, reloads the input (or regenerates a procedural one) and checks its content hash against the manifest,
// then recomputes a deterministic subset of every product's texels with the CPU reference (host/reference/) and
// compares:
//
//   specular level k   luminance relRMSE and worst texel (docs/conventions.md "Error"), estimated on
//                      reference::levelSample (the level's bright texels, listed in the manifest, in full; corners,
//                      edges and interior weighted by what they stand for; every texel at face 16 and below); level
//                      0 against the box filter of the source, levels k >= 1 against the brute-force GGX
//                      prefilter. A level levels: auto dropped: the last level kept, read where its texels lie.
//                      Target: the manifest's products.specular.error_target.
//   irradiance cube    the same, against the cosine-lobe reference (GGX at alpha 1). Target: products.irradiance.
//                      error_target (1% when the manifest predates it).
//   SH9                the manifest's irradiance coefficients against reference::projectSh9: the largest
//                      difference over the 27 numbers, relative to |E_00|. Target 1e-3.
//   DFG LUT            max |value - reference| over a stratified subset (corners included). Target: products.dfg.
//                      error.error_target (1e-3 when absent).
//   CDFs               conditional, marginal and pdf arrays against reference::cdfTables over the same grid: max
//                      abs difference (pdf relative to its largest value); the alias table against the texel
//                      probabilities it must reproduce. Target 1e-5 (alias 1e-4).
//
// Each file is compared as it is stored: a half EXR against the reference with channels clamped at 65504 (what
// half clamping keeps), RGBM / RGBD PNG against the reference clipped at the preset's top, with the encoding's
// documented precision bound added to the target (host/io/ldr_encoding.h), RGBE (.hdr) with 2^-7 added. Lat-long
// (layout: equirect) files are resamples of the cube and are only checked for non-finite values. A KTX2 or DDS
// level (BC6H included) has the storage's own error on the very texels compared added to its target: the bake
// recorded it for these subset sizes (host/products/storage_error.h); at another --texels it is bounded by the
// level's worst stored texel instead, which is looser. Every listed file must exist and hold finite values.
#pragma once
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "reference/specular.h"

namespace envbake {

struct VerifyOptions {
  int texels = reference::kVerifySubsets[1];  // reference texels per level above face 16 (more: slower, tighter)
  std::string input;       // the input's path, when it moved since the bake ("" = the manifest's)
  std::string device = "auto";  // OpenCL device, only to regenerate a procedural input
};

struct VerifyCheck {
  std::string product;      // specular | irradiance | sh9 | dfg | cdf
  int level = -1;           // specular level, else -1
  std::string files;        // what was read, e.g. "specular/m1_{face}.exr (half)"
  std::string measure;      // "relRMSE" | "max abs" | "max rel"
  double error = 0;         // the measure
  double worst = 0;         // worst texel (relative to max(Y, 1% of mean)) where it applies, else = error
  std::string worst_at;     // where, e.g. "+X (0, 127)"
  double target = 0;
  size_t compared = 0;
  bool pass = false;
  std::string note;
};

struct VerifyReport {
  std::string job_dir;
  std::vector<VerifyCheck> checks;
  std::vector<std::string> problems;  // failures outside the checks (missing file, non-finite value, input changed)
  std::vector<std::string> notes;
  bool ok() const;
};

// Thrown when the folder holds no readable manifest (exit 2 in the CLI).
struct VerifyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// jobDir: a job's output folder (or its manifest.json).
VerifyReport verifyBake(const std::string& jobDir, const VerifyOptions& opt,
                        const std::function<void(const std::string&)>& progress = {});

}  // namespace envbake
