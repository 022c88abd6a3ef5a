// The environment every product reads, resolved once per job and the same way for bake, chart and verify:
//   1. the map, read (host/io/map_loader.h) or generated on the device (host/stages/procedural.h), its NaN, Inf and negative
//      texels sanitised and counted;
//   2. its yaw: the file's own convention (OpenEXR latlong: -90 degrees) plus the job's rotation_deg;
//   3. the input cube, kept when the map came as one and nothing turns it: the specular and irradiance products
//      then read its own texels, at any face size (host/stages/cube_resample.h); a turned cube is read through its
//      equirect, four times the face size wide;
//   4. the level-0 face size: cube_size when the job sets it, else the largest power of two not above the input
//      cube's face size (its own size when that is one; at most 4096), else the largest power of two not finer than
//      the source (autoCubeSize).
#pragma once
#include <string>
#include <vector>

#include "core/cube_map.h"
#include "core/equirect_image.h"
#include "batch/job_schema.h"
#include "io/map_loader.h"
#include "core/map_stats.h"

namespace envbake {

class ClRuntime;

enum class CubeSizeRule { Requested, InputCube, SourceWidth };

struct Environment {
  EquirectImage image;        // the map as an equirect, its yaw applied
  CubeMap cube;               // the input cube as read, when the map came as one and is not turned; else empty
  LoadedMap source;           // what was read: format, layout, cube face size and arrangement (its images moved out)
  double file_yaw_deg = 0;    // the yaw of the file's own convention
  SanitiseCounts counts;
  MapStats stats;
  int cube_size = 0;          // the level-0 face size
  CubeSizeRule cube_size_rule = CubeSizeRule::Requested;
  std::vector<std::string> warnings;
  double read_ms = 0, stats_ms = 0;  // reading or generating; the statistics

  const CubeMap* inputCube() const { return cube.size > 0 ? &cube : nullptr; }
};

// cl is used only to generate a procedural input (under its device lock). requestedCubeSize 0 means auto.
Environment resolveEnvironment(ClRuntime* cl, const InputSpec& input, double rotationDeg, int requestedCubeSize);

// The rule of step 4, in words, for the manifest.
std::string cubeSizeRuleText(const Environment& env);

}  // namespace envbake
