// Reads an environment map from disk through OpenImageIO and sanitises it: NaN and negative texels become 0,
// +Inf becomes the largest finite value in the map. Each kind is counted so the caller can warn.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "equirect_image.h"

namespace envbake {

struct SanitiseCounts {
  size_t nan_texels = 0;       // texels with a NaN in any channel (set to 0)
  size_t posinf_texels = 0;    // texels with +Inf in any channel (set to the largest finite value)
  size_t neginf_texels = 0;    // texels with -Inf in any channel (set to 0)
  size_t negative_texels = 0;  // finite texels with a channel below 0 (those channels set to 0)
  size_t nonfinite() const { return nan_texels + posinf_texels + neginf_texels; }
};

struct LoadedMap {
  EquirectImage image;
  std::string layout;         // "equirect"
  std::string layout_guess;   // what the aspect ratio and envmap attribute suggest
  std::string file_format;    // OpenImageIO format name
  std::string envmap;         // OpenEXR envmap attribute ("latlong", "cube") or ""
  int channels = 0;
  SanitiseCounts counts;
  std::vector<std::string> warnings;
};

struct MapError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Guesses the layout from the aspect ratio and OpenEXR's envmap attribute.
std::string guessLayout(int width, int height, const std::string& envmap);

// Reads the first subimage, mip level 0, the first three channels (one channel is read as grey).
// Only the equirect layout is accepted here; throws MapError naming the file and the problem.
LoadedMap loadMap(const std::string& path);

// Replaces non-finite and negative values in place and counts them.
SanitiseCounts sanitise(std::vector<float>& rgb);

}  // namespace envbake
