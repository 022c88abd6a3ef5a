// Filament's cmgen as a point of comparison: running it on a map and reading its specular levels into our cube
// convention, so that `envbake chart` and bench/level_error.cpp measure them against the same CPU reference.
//
// cmgen (filament 1.9, `cmgen --no-mirror --format=exr --size=N --ibl-ld=DIR MAP`) writes DIR/<map>/m<k>_<face>.exr,
// face in px nx py ny pz nz, K = log2(N) - 3 levels (256 -> 5 levels, 256 ... 16), level k at lod = k / (K - 1),
// perceptual roughness 1 - sqrt(1 - lod), alpha = roughness^2 (its log prints both). It maps a direction to the
// equirect by u = 0.5 + atan2(x, z) / 2pi where ours is atan2(z, x): x and z swap, a mirror, which --no-mirror
// keeps. It also ignores OpenEXR's envmap attribute and a job's rotation: its levels are of the file's pixels as
// they are (yaw 0).
//
// Face mapping (kCmgenFace), found by bench/level_error.cpp's exhaustive `orient` search (every file, all 8
// orientations, level 0 of both tools) on potsdamer_platz_1k and venice_sunset_1k at 256, where the match is
// unambiguous, and re-checked on every map by `envbake_level_error errors`: it is the x <-> z swap and nothing
// else. cmgen's px file holds our +Z face, nx our -Z, pz our +X, nz our -X, py / ny our +Y / -Y; the four side
// faces are mirrored left-right, py is transposed (our (i, j) is its (j, i)), ny is transposed and turned 180
// degrees (our (i, j) is its (n-1-j, n-1-i)). (Derivation, which agrees: cmgen's faces are OpenGL's, like ours, but
// its texel direction (x, y, z) is our direction (z, y, x); e.g. its px texel (1, -b, -a) is our (-a, -b, 1), our
// +Z face at column -a.)
#pragma once
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/cube_map.h"

namespace envbake {

// One orientation of a square face: our texel (i, j) is the file's pixel (x, y) with (x, y) = (i, j), then swapped
// if transpose, then x = n-1-x if flipX, then y = n-1-y if flipY.
struct FaceOrient {
  int file;  // cmgen face file 0..5 = px nx py ny pz nz
  bool transpose, flipX, flipY;
};
// Our face F (+X -X +Y -Y +Z -Z) lies in cmgen's file kCmgenFace[F].
extern const std::array<FaceOrient, 6> kCmgenFace;
std::pair<int, int> orientPixel(const FaceOrient& o, int i, int j, int n);

// One square RGB face as a file holds it (row 0 at the top); reads the first three channels (or the first, as
// grey). Throws std::runtime_error naming the file.
struct FaceImage {
  int n = 0;
  std::vector<float> rgb;
};
FaceImage readFaceImage(const std::string& path);

struct CmgenLevel {
  int level = 0;
  double alpha = 0;
  CubeMap cube;  // in our face order and orientation
};
// cmgen's alpha at level k of K: lod = k / (K - 1), roughness 1 - sqrt(1 - lod), alpha = roughness^2.
double cmgenAlpha(int level, int levelCount);
// The levels cmgen wrote into dir (m0_px.exr ...), remapped by kCmgenFace, with cmgen's alpha per level.
std::vector<CmgenLevel> readCmgenLevels(const std::string& dir);

// cmgen on PATH (or the given path when it is executable); "" when there is none.
std::string findCmgen(const std::string& hint = "");

struct CmgenRun {
  bool ok = false;
  std::string error;   // why not, in one line (cmgen's last words)
  double seconds = 0;  // wall time of the whole run: reading, prefiltering, writing
  std::vector<CmgenLevel> levels;
};
// Runs `exe --no-mirror --format=exr --size=faceSize --ibl-ld=workDir MAP` and reads its levels back.
CmgenRun runCmgen(const std::string& exe, const std::string& mapPath, int faceSize, const std::string& workDir);

}  // namespace envbake
