// Small helpers shared by the tests: one OpenCL runtime, test maps, the executable, and error measures
// (docs/conventions.md).
#pragma once
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/cube_map.h"
#include "core/equirect_image.h"
#include "core/luminance_error.h"
#include "gpu/opencl_runtime.h"
#include "stages/procedural.h"

namespace envbake::test {

ClRuntime& runtime();  // "auto", built once per test binary

// A small real map shipped in tests/data (tests/data/README.md: what each is, its source and licence).
std::string dataMap(const std::string& name);
// The seven equirect maps of tests/data, 512 x 256 (the eighth, StageEnvCube_64.exr, is a cube).
const std::vector<std::string>& equirectMaps();

// A full-size map (../shared/hdri/<name> beside the checkout, or $ENVBAKE_HDRI_DIR/<name>), or "" when it is not
// there: a clone of the repository alone has only tests/data. Use through ENVBAKE_FULL_SIZE_MAP, which skips.
std::string fullSizeMap(const std::string& name);
std::string fullSizeMapMissing(const std::string& name);  // the skip message: where to put the map
#define ENVBAKE_FULL_SIZE_MAP(var, name)                         \
  const std::string var = ::envbake::test::fullSizeMap(name);    \
  if (var.empty()) GTEST_SKIP() << ::envbake::test::fullSizeMapMissing(name)

// An empty folder under the system temp folder, named envbake_<name> (emptied when it exists).
std::filesystem::path scratchFolder(const std::string& name);

struct CommandResult {
  int code = -1;       // the exit code, -1 when killed by a signal
  std::string output;  // stdout and stderr
};
// Runs a shell command (sh -c) and collects its output.
CommandResult runShell(const std::string& command);
// Runs the envbake executable with `args` (a shell fragment) and collects its output.
CommandResult runEnvbake(const std::string& args);

// How many files under d have an atomic write's temporary name (host/io/atomic_file.h): ".<name>.tmp<pid>...".
size_t temporaryFiles(const std::filesystem::path& d);

// An envbake process started in the background, its stdout and stderr going to `log` (for the signal and lock
// tests, which act on it while it runs).
struct Spawned {
  int pid = -1;
  std::filesystem::path log;
};
// env: extra NAME=VALUE entries for its environment.
Spawned spawnEnvbake(const std::vector<std::string>& args, const std::filesystem::path& log,
                     const std::vector<std::string>& env = {});
// Waits for the process; its exit code, or 128 + the signal that ended it (as the shell reports it).
int waitExit(const Spawned& p);
// Waits until the log holds `text` (true) or `seconds` pass (false).
bool waitForLog(const Spawned& p, const std::string& text, double seconds = 120);
std::string readText(const std::filesystem::path& file);

// Box-downsizes an equirect by an integer factor (plain texel average: a test input, not a product).
EquirectImage downsize(const EquirectImage& img, int factor);

// The procedural constant map (the white furnace) of the given width and colour, made on the device.
EquirectImage constantMap(int width, const Rgb& value);
// The procedural point map: one texel of grey `value` at (elevationDeg, azimuthDeg) over a grey background.
EquirectImage pointMap(int width, float value, float background, double elevationDeg, double azimuthDeg);

// Luminance errors of a cube against reference values (rgb doubles, same layout): host/core/luminance_error.h, with
// max_rel_error dividing by max(Yref, relFloor * mean(Yref)).
using ErrorStats = LuminanceError;
ErrorStats compareLuminance(const std::vector<float>& rgb, const std::vector<double>& ref, double relFloor = 0.0);

}  // namespace envbake::test
