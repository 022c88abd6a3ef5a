#include "stages/environment.h"

#include <algorithm>
#include <mutex>
#include <stdexcept>

#include "gpu/opencl_runtime.h"
#include "stages/procedural.h"
#include "stages/specular.h"
#include "core/stopwatch.h"

namespace envbake {

namespace {

void readInput(ClRuntime* cl, const InputSpec& input, Environment& env) {
  if (input.is_procedural) {
    if (!cl) throw std::runtime_error("a procedural input needs an OpenCL device (internal error)");
    std::lock_guard lock(cl->deviceMutex());
    env.image = generateProcedural(*cl, input.procedural);
    env.counts = sanitise(env.image.rgb);
    return;
  }
  env.source = loadMap(input.path, LoadOptions{input.layout, input.scale});
  env.image = std::move(env.source.image);
  env.cube = std::move(env.source.cube);
  env.counts = env.source.counts;
  env.warnings = std::move(env.source.warnings);
  env.source.image = EquirectImage();
  env.source.cube = CubeMap();
}

void chooseCubeSize(int requested, Environment& env) {
  if (requested > 0) {
    env.cube_size = requested;
    env.cube_size_rule = CubeSizeRule::Requested;
  } else if (env.source.cube_face_size > 0) {
    int n = 1;
    while (n * 2 <= std::min(env.source.cube_face_size, kMaxCubeSize)) n *= 2;
    env.cube_size = n;
    env.cube_size_rule = CubeSizeRule::InputCube;
  } else {
    env.cube_size = autoCubeSize(env.image.width);
    env.cube_size_rule = CubeSizeRule::SourceWidth;
  }
}

}  // namespace

Environment resolveEnvironment(ClRuntime* cl, const InputSpec& input, double rotationDeg, int requestedCubeSize) {
  Environment env;
  Stopwatch sw;
  readInput(cl, input, env);
  env.read_ms = sw.lapMs();
  env.file_yaw_deg = env.image.yaw_deg;
  env.image.yaw_deg += rotationDeg;
  env.stats = computeStats(env.image);
  if (env.stats.max_luminance == 0) env.warnings.push_back("the environment is black: every output is 0");
  env.stats_ms = sw.lapMs();
  if (env.cube.size > 0 && env.image.yaw_deg != 0) {
    env.cube = CubeMap();
    env.warnings.push_back("rotation_deg turns a cube input, so it is read through an equirect 4 x its face size "
                           "wide: a sun's energy moves by up to a texel (bake unrotated to keep it exact)");
  }
  chooseCubeSize(requestedCubeSize, env);
  return env;
}

std::string cubeSizeRuleText(const Environment& env) {
  switch (env.cube_size_rule) {
    case CubeSizeRule::InputCube:
      return env.cube_size == env.source.cube_face_size
                 ? "the input cube's face size"
                 : "the largest power of two not above the input cube's face size (" +
                       std::to_string(env.source.cube_face_size) + ")";
    case CubeSizeRule::SourceWidth:
      return "largest power of two N with N <= source width / pi (" + std::to_string(env.image.width) +
             " / pi): face-centre texels (2/N rad) not finer than the source's (2 pi/W rad)";
    case CubeSizeRule::Requested: break;
  }
  return "";
}

}  // namespace envbake
