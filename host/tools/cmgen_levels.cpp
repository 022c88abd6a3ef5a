#include "tools/cmgen_levels.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/image_reader.h"
#include "core/stopwatch.h"

namespace envbake {

namespace fs = std::filesystem;

const std::array<FaceOrient, 6> kCmgenFace{{
    {4, false, true, false},  // our +X = cmgen pz, mirrored left-right
    {5, false, true, false},  // our -X = cmgen nz, mirrored left-right
    {2, true, false, false},  // our +Y = cmgen py, transposed
    {3, true, true, true},    // our -Y = cmgen ny, transposed and turned 180 degrees
    {0, false, true, false},  // our +Z = cmgen px, mirrored left-right
    {1, false, true, false},  // our -Z = cmgen nx, mirrored left-right
}};

namespace {
const char* kCmgenSuffix[6] = {"px", "nx", "py", "ny", "pz", "nz"};
}

std::pair<int, int> orientPixel(const FaceOrient& o, int i, int j, int n) {
  int x = i, y = j;
  if (o.transpose) std::swap(x, y);
  if (o.flipX) x = n - 1 - x;
  if (o.flipY) y = n - 1 - y;
  return {x, y};
}

FaceImage readFaceImage(const std::string& path) {
  const ImagePixels p = readImagePixels(path);
  if (p.width != p.height) throw std::runtime_error(path + ": not square");
  FaceImage f;
  f.n = p.width;
  f.rgb.resize(size_t(f.n) * f.n * 3);
  for (size_t t = 0; t < size_t(f.n) * f.n; ++t)
    for (int c = 0; c < 3; ++c) f.rgb[t * 3 + c] = p.f[t * p.channels + (p.channels >= 3 ? c : 0)];
  return f;
}

std::vector<CmgenLevel> readCmgenLevels(const std::string& dir) {
  std::vector<CmgenLevel> out;
  auto file = [&](int k, int f) {
    std::string name = "m";  // built up in steps: GCC 12 warns falsely (-Wrestrict) on "m" + std::to_string(k)
    name += std::to_string(k);
    name += '_';
    name += kCmgenSuffix[f];
    name += ".exr";
    return (fs::path(dir) / name).string();
  };
  for (int k = 0; fs::exists(file(k, 0)); ++k) {
    std::array<FaceImage, 6> faces;
    for (int f = 0; f < 6; ++f) faces[f] = readFaceImage(file(k, f));
    const int n = faces[0].n;
    CmgenLevel lv;
    lv.level = k;
    lv.cube = CubeMap(n);
    for (int face = 0; face < 6; ++face) {
      const FaceOrient& o = kCmgenFace[face];
      if (faces[o.file].n != n) throw std::runtime_error(file(k, o.file) + ": face size differs from " + file(k, 0));
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          auto [x, y] = orientPixel(o, i, j, n);
          const float* p = &faces[o.file].rgb[(size_t(y) * n + x) * 3];
          float* q = lv.cube.at(face, i, j);
          q[0] = p[0], q[1] = p[1], q[2] = p[2];
        }
    }
    out.push_back(std::move(lv));
  }
  for (auto& lv : out) lv.alpha = cmgenAlpha(lv.level, int(out.size()));
  return out;
}

double cmgenAlpha(int level, int levelCount) {
  const double lod = levelCount > 1 ? double(level) / (levelCount - 1) : 0.0;
  const double r = 1.0 - std::sqrt(1.0 - lod);
  return r * r;
}

std::string findCmgen(const std::string& hint) {
  if (!hint.empty()) return access(hint.c_str(), X_OK) == 0 ? hint : "";
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  for (std::string d; std::getline(ss, d, ':');) {
    if (d.empty()) continue;
    const std::string p = (fs::path(d) / "cmgen").string();
    if (access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

CmgenRun runCmgen(const std::string& exe, const std::string& mapPath, int faceSize, const std::string& workDir) {
  CmgenRun r;
  fs::remove_all(workDir);
  fs::create_directories(workDir);
  const std::string log = (fs::path(workDir) / "cmgen.log").string();
  const Stopwatch wallTime;
  const pid_t pid = fork();
  if (pid < 0) {
    r.error = "cannot start cmgen";
    return r;
  }
  if (pid == 0) {
    const std::string size = "--size=" + std::to_string(faceSize), ld = "--ibl-ld=" + (fs::path(workDir) / "ld").string();
    if (!freopen(log.c_str(), "w", stdout) || !freopen(log.c_str(), "a", stderr)) _exit(127);
    execl(exe.c_str(), exe.c_str(), "--no-mirror", "--format=exr", size.c_str(), ld.c_str(), mapPath.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  r.seconds = wallTime.seconds();
  auto lastWords = [&] {  // its last two lines that are not progress, e.g. the cause and the consequence
    std::ifstream f(log);
    std::string line, before, last;
    while (std::getline(f, line))
      if (!line.empty() && line.find('%') == std::string::npos) before = last, last = line;
    return before.empty() ? last : before + "; " + last;
  };
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    r.error = "cmgen failed: " + lastWords();
    return r;
  }
  std::string levelDir;
  std::error_code ec;
  if (fs::is_directory(fs::path(workDir) / "ld", ec))
    for (const auto& e : fs::directory_iterator(fs::path(workDir) / "ld"))
      if (e.is_directory()) levelDir = e.path().string();
  if (levelDir.empty() || (r.levels = readCmgenLevels(levelDir)).empty()) {
    r.error = "cmgen wrote no levels: " + lastWords();
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace envbake
