// Reads an environment map from disk and sanitises it: NaN and negative texels become 0,
// +Inf becomes the largest finite value in the map. Each kind is counted so the caller can warn.
#pragma once
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/cube_map.h"
#include "core/equirect_image.h"
#include "batch/settings_enums.h"
#include "io/exr_codec.h"

namespace envbake {

template <>
struct EnumNames<ExrEnvmap> {
  static constexpr std::array<EnumEntry<ExrEnvmap>, 3> entries{
      {{ExrEnvmap::None, ""}, {ExrEnvmap::Latlong, "latlong"}, {ExrEnvmap::Cube, "cube"}}};
};

struct SanitiseCounts {
  size_t nan_texels = 0;       // texels with a NaN in any channel (set to 0)
  size_t posinf_texels = 0;    // texels with +Inf in any channel (set to the largest finite value)
  size_t neginf_texels = 0;    // texels with -Inf in any channel (set to 0)
  size_t negative_texels = 0;  // finite texels with a channel below 0 (those channels set to 0)
  size_t nonfinite() const { return nan_texels + posinf_texels + neginf_texels; }
};

struct LoadOptions {
  InputLayout layout = InputLayout::Auto;
  double scale = 1.0;           // multiplies every texel after decoding (input_scale)
};

struct LoadedMap {
  EquirectImage image;        // cube layouts arrive as an equirect 4 x the face size wide
  InputLayout layout = InputLayout::Equirect;  // as read: never Auto
  std::optional<InputLayout> layout_guess;     // what the aspect ratio and envmap attribute suggest, if anything
  std::string file_format;                     // OpenImageIO's name of the format: openexr, hdr, png, tiff, ...
  ExrEnvmap envmap = ExrEnvmap::None;
  int channels = 0;
  SanitiseCounts counts;
  std::vector<std::string> warnings;
  int cube_face_size = 0;     // > 0 when the input was a cube layout
  CubeMap cube;               // that cube, as read (the specular and irradiance products use it directly)
  std::string cube_layout;    // its exact arrangement, in words
};

// The largest input envbake reads: at most 65536 texels a side and 2^28 (268 million) texels in all, a 16384 x
// 16384 image or a 23168 x 11584 equirect (a 16k x 8k equirect is half of it). Reading takes 12 bytes a texel, and a
// bake about three times that. An image whose header declares more is refused before anything is allocated.
constexpr int kMaxInputSide = 65536;
constexpr size_t kMaxInputTexels = size_t(1) << 28;
// Lowers the texel limit for this process (the fuzz targets, so that a header they grow is refused, not allocated);
// never above kMaxInputTexels.
void setInputTexelLimit(size_t texels);

struct MapError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Guesses the layout from the aspect ratio and OpenEXR's envmap attribute; nothing when neither tells.
std::optional<InputLayout> guessLayout(int width, int height, ExrEnvmap envmap);
// The guess in words: its layout's name, or "unknown".
const char* layoutGuessName(const std::optional<InputLayout>& guess);

// Reads the first subimage, mip level 0, the first three channels (one channel is read as grey, alpha is ignored),
// in any layout: equirect (2:1, EXR latlong turned onto our convention), cross (4:3 horizontal, 3:4 vertical), strip
// (1:6 in OpenEXR's cube order and orientation, or 6:1 in ours), or six face files named by a {face} pattern
// (px/nx/..., posx/negx/..., +x/-x/..., right/left/top/bottom/front/back). host/io/cube_layouts.h documents each
// arrangement. Throws MapError naming the file and the problem.
LoadedMap loadMap(const std::string& path, const LoadOptions& options = {});
// The six files a {face} pattern names, in the face order +X, -X, +Y, -Y, +Z, -Z; throws MapError when no naming
// scheme has all six.
std::vector<std::string> facePaths(const std::string& pattern);

// Replaces non-finite and negative values in place and counts them.
SanitiseCounts sanitise(std::vector<float>& rgb);

}  // namespace envbake
