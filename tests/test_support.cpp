#include "test_support.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <iterator>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "core/conventions.h"
#include "tools/equirect_downsize.h"

namespace envbake::test {

ClRuntime& runtime() {
  static std::unique_ptr<ClRuntime> rt = std::make_unique<ClRuntime>("auto");
  return *rt;
}

std::string dataMap(const std::string& name) { return std::string(ENVBAKE_SOURCE_DIR) + "/tests/data/" + name; }

namespace {
std::string fullSizeDir() {
  const char* env = std::getenv("ENVBAKE_HDRI_DIR");
  return env && *env ? std::string(env) : std::string(ENVBAKE_SOURCE_DIR) + "/../shared/hdri";
}
}  // namespace

std::string fullSizeMap(const std::string& name) {
  const std::string p = fullSizeDir() + "/" + name;
  return std::filesystem::is_regular_file(p) ? p : std::string();
}

std::string fullSizeMapMissing(const std::string& name) {
  return "full-size map " + name + " is not in " + fullSizeDir() +
         ": put the full-size maps there (../shared/hdri beside the checkout) or set ENVBAKE_HDRI_DIR to their "
         "folder; tests/data/README.md lists them";
}

CommandResult runEnvbake(const std::string& args) { return runShell(std::string(ENVBAKE_EXE) + " " + args); }

CommandResult runShell(const std::string& command) {
  const std::string cmd = "(" + command + ") 2>&1";
  CommandResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

Spawned spawnEnvbake(const std::vector<std::string>& args, const std::filesystem::path& log,
                     const std::vector<std::string>& env) {
  // Everything the child needs is made before fork: the test process has other threads (the OpenCL driver's), so
  // the child may only call async-signal-safe functions.
  std::vector<std::string> argv{ENVBAKE_EXE}, envv(env);
  argv.insert(argv.end(), args.begin(), args.end());
  for (char** e = environ; *e; ++e) envv.push_back(*e);  // the extra entries first: they win
  std::vector<char*> a, v;
  for (std::string& x : argv) a.push_back(x.data());
  for (std::string& x : envv) v.push_back(x.data());
  a.push_back(nullptr), v.push_back(nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fd, 1), ::dup2(fd, 2);
    ::execve(a[0], a.data(), v.data());
    ::_exit(127);
  }
  ::close(fd);
  return Spawned{pid, log};
}

int waitExit(const Spawned& p) {
  int status = 0;
  while (::waitpid(p.pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

size_t temporaryFiles(const std::filesystem::path& d) {
  size_t n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(d))
    n += e.path().filename().string().find(".tmp") != std::string::npos;
  return n;
}

std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool waitForLog(const Spawned& p, const std::string& text, double seconds) {
  for (int i = 0; i < int(seconds * 50); ++i) {
    if (readText(p.log).find(text) != std::string::npos) return true;
    ::usleep(20000);
  }
  return false;
}

std::filesystem::path scratchFolder(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / ("envbake_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

const std::vector<std::string>& equirectMaps() {
  static const std::vector<std::string> maps{"pedestrian_overpass_512.hdr", "potsdamer_platz_512.hdr",
                                             "st_fagans_interior_512.hdr",  "dikhololo_night_512.hdr",
                                             "venice_sunset_512.hdr",       "blender_world_forest_512.exr",
                                             "KernerEnvLatLong_512.exr"};
  return maps;
}

EquirectImage downsize(const EquirectImage& img, int f) { return boxDownsize(img, f); }

EquirectImage constantMap(int width, const Rgb& value) {
  ProceduralSpec s;
  s.kind = ProceduralKind::Constant;
  s.width = width;
  s.value = value;
  return generateProcedural(runtime(), s);
}

EquirectImage pointMap(int width, float value, float background, double elevationDeg, double azimuthDeg) {
  ProceduralSpec s;
  s.kind = ProceduralKind::Point;
  s.width = width;
  s.value = {value, value, value};
  s.background = {background, background, background};
  s.elevation_deg = elevationDeg;
  s.azimuth_deg = azimuthDeg;
  return generateProcedural(runtime(), s);
}

ErrorStats compareLuminance(const std::vector<float>& rgb, const std::vector<double>& ref, double relFloor) {
  const size_t n = ref.size() / 3;
  std::vector<double> y(n), yRef(n);
  for (size_t t = 0; t < n; ++t) {
    y[t] = luminance(rgb[3 * t], rgb[3 * t + 1], rgb[3 * t + 2]);
    yRef[t] = luminance(ref[3 * t], ref[3 * t + 1], ref[3 * t + 2]);
  }
  return luminanceError(y, yRef, relFloor);
}

}  // namespace envbake::test
