// envbake_level_error: the per-level luminance relRMSE (docs/conventions.md "Error") of an envbake bake and of a
// Filament cmgen bake of the same map, both against the CPU reference (host/reference/specular.h), on a fixed,
// deterministic subset of texels per level. Used by bench/vs-cmgen; not a test.
//
//   envbake_level_error check MAP
//       "ok WIDTHxHEIGHT yaw=DEG" when host/io/map_loader.h reads MAP, else "skipped: <reason>" (exit 3).
//   envbake_level_error errors MAP [--envbake MANIFEST] [--cmgen DIR] [--subset N] [--all-below N]
//                                  [--cmgen-yaw DEG]   (the yaw of the reference cmgen is compared with; default 0)
//       Tab-separated lines on stdout, progress on stderr:
//         level TOOL LEVEL FACE_SIZE ALPHA RELRMSE COMPARED NONFINITE REF_KIND REF_S   (per level and tool)
//           COMPARED: finite texels compared; NONFINITE: non-finite texels in the whole level (all 6 faces);
//           REF_KIND: box (alpha 0) or ggx; REF_S: seconds spent on that reference (0 when shared)
//         orient confirmed|MISMATCH WORST_MATCH WORST_RATIO DETAIL   or   orient unchecked WHY
//         note TEXT
//         reference_s TOTAL
//       or "skipped<TAB>reason" (exit 3) when host/io/map_loader.h rejects MAP.
//   envbake_level_error orient MANIFEST CMGEN_DIR
//       The exhaustive search that found kCmgenFace below: for each of our faces, every cmgen face file in all
//       8 orientations, ranked by the luminance relRMSE of the two level-0 faces.
//
// Texels compared per level of face size n: every texel when n <= --all-below (16), else per face the 4 corners,
// a stratified set along each of the 4 edges and a jittered stratified grid of the interior, --subset (1500) in
// all. The subset depends on n alone, so both tools are compared on the same texels when their sizes agree.
//
// Level 0 (alpha = 0) is compared against a box filter of the source (the definition of level 0: the source,
// piecewise constant over its texels, averaged over the cube texel's solid angle), computed per listed texel by
// reference::boxFilteredTexels, which splits the source texels that texel's boundary crosses.
//
// cmgen's files, levels, alphas and face mapping: host/tools/cmgen_levels.h. It ignores OpenEXR's envmap attribute, so
// a latlong EXR is compared with the reference in the file's own orientation (yaw 0) for cmgen.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "tools/cmgen_levels.h"
#include "core/conventions.h"
#include "core/luminance_error.h"
#include "batch/manifest.h"
#include "io/map_loader.h"
#include "reference/resample.h"
#include "reference/specular.h"
#include "core/stopwatch.h"

using namespace envbake;
namespace fs = std::filesystem;
using reference::TexelId;

namespace {

using Orient = FaceOrient;
const char* kSuffix[6] = {"px", "nx", "py", "ny", "pz", "nz"};

struct Face {
  int n = 0;
  std::vector<float> rgb;  // n * n * 3, row 0 at the top
  float y(int x, int yy) const {
    const float* p = &rgb[(size_t(yy) * n + x) * 3];
    return float(luminance(p[0], p[1], p[2]));
  }
};
using Level = std::array<Face, 6>;  // in the producer's own face order

Face readFace(const fs::path& p) {
  FaceImage f = readFaceImage(p.string());
  return Face{f.n, std::move(f.rgb)};
}

// ---- the producers' levels --------------------------------------------------------------------------------

struct ToolLevel {
  int level = 0, n = 0;
  double alpha = 0;
  Level faces;             // envbake: our order; cmgen: its file order
  bool cmgen = false;
  const float* rgb(int face, int i, int j) const {  // our face and texel
    if (!cmgen) return &faces[face].rgb[(size_t(j) * n + i) * 3];
    const Orient& o = kCmgenFace[face];
    auto [x, y] = orientPixel(o, i, j, n);
    return &faces[o.file].rgb[(size_t(y) * n + x) * 3];
  }
  size_t nonfinite() const {
    size_t k = 0;
    for (const Face& f : faces)
      for (size_t t = 0; t < f.rgb.size(); t += 3)
        k += !(std::isfinite(f.rgb[t]) && std::isfinite(f.rgb[t + 1]) && std::isfinite(f.rgb[t + 2]));
    return k;
  }
};

std::vector<ToolLevel> envbakeLevels(const fs::path& manifest, std::vector<std::string>& notes) {
  const Manifest m = readManifest(manifest.string());
  const fs::path dir = manifest.parent_path();
  std::vector<ToolLevel> out;
  if (!m.products.specular) {
    notes.push_back("envbake manifest has no specular product");
    return out;
  }
  for (const ManifestLevel& l : m.products.specular->levels) {
    ToolLevel t;
    t.level = l.level;
    t.n = l.face_size;
    t.alpha = l.alpha;
    std::array<bool, 6> have{};
    for (const ManifestFile& f : m.files) {
      if (f.product != Product::Specular || f.level != t.level || f.face.empty()) continue;
      for (int k = 0; k < 6; ++k)
        if (f.face == faceName(k) && !have[k]) {
          t.faces[k] = readFace(dir / f.path);
          if (t.faces[k].n != t.n) throw std::runtime_error(f.path + ": size differs from face_size");
          have[k] = true;
        }
    }
    bool all = true;
    for (bool h : have) all = all && h;
    if (!all) {
      notes.push_back("envbake level " + std::to_string(t.level) + ": the manifest lists fewer than 6 faces; skipped");
      continue;
    }
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<ToolLevel> cmgenLevels(const fs::path& dir) {
  std::vector<ToolLevel> out;
  auto file = [&](int k, int f) {
    std::string name = "m";
    name += std::to_string(k);
    name += '_';
    name += kSuffix[f];
    name += ".exr";
    return dir / name;
  };
  for (int k = 0; fs::exists(file(k, 0)); ++k) {
    ToolLevel t;
    t.cmgen = true;
    t.level = k;
    for (int f = 0; f < 6; ++f) t.faces[f] = readFace(file(k, f));
    t.n = t.faces[0].n;
    out.push_back(std::move(t));
  }
  for (auto& t : out) t.alpha = cmgenAlpha(t.level, int(out.size()));
  return out;
}

// ---- the texels compared ----------------------------------------------------------------------------------

// ---- references -------------------------------------------------------------------------------------------

struct Reference {
  const EquirectImage* img;
  const CubeMap* cube;  // the input cube, when the map came as one: its own texels are the source
  int subset, allBelow;
  std::map<double, reference::SourceTexels> src;  // by yaw
  std::map<std::tuple<int, double, double>, std::vector<std::array<double, 3>>> cache;  // (n, alpha, yaw)
  double seconds = 0;

  std::vector<std::array<double, 3>> boxAt(double yaw, int n, const std::vector<TexelId>& texels) const {
    EquirectImage view = *img;  // a shallow change of yaw would do; the copy is small next to the reference's work
    view.yaw_deg = yaw;
    return reference::boxFilteredTexels(view, n, texels);
  }

  const std::vector<std::array<double, 3>>& get(int n, double alpha, double yaw, double& secs) {
    auto key = std::make_tuple(n, alpha, yaw);
    auto it = cache.find(key);
    if (it != cache.end()) {
      secs = 0;
      return it->second;
    }
    const Stopwatch sw;
    const auto texels = reference::texelSubset(n, size_t(subset), allBelow);
    std::vector<std::array<double, 3>> v;
    if (cube && cube->size > 0 && yaw == 0) {
      if (alpha == 0) {
        // Level 0 of a cube input: the reference box filter of its own texels, at any face size.
        v = reference::boxFilteredTexels(*cube, n, texels);
      } else {
        auto s = src.find(yaw);
        if (s == src.end()) s = src.emplace(yaw, reference::sourceTexels(*cube)).first;
        v = reference::prefilteredTexels(s->second, n, alpha, texels);
      }
    } else if (alpha == 0) {
      v = boxAt(yaw, n, texels);
    } else {
      auto s = src.find(yaw);
      if (s == src.end()) {
        EquirectImage copy = *img;
        copy.yaw_deg = yaw;
        s = src.emplace(yaw, reference::sourceTexels(copy)).first;
      }
      v = reference::prefilteredTexels(s->second, n, alpha, texels);
    }
    secs = sw.seconds();
    seconds += secs;
    return cache.emplace(key, std::move(v)).first->second;
  }
};

struct Err {
  double relRmse = NAN, worst = NAN;  // worst: the worst texel's error, relative to max(Y, 1% of the mean)
  size_t compared = 0, excluded = 0;
};

// The relRMSE and worst texel of host/core/luminance_error.h over the texels whose baked value is finite (the others
// are counted).
Err levelError(const ToolLevel& t, const std::vector<TexelId>& texels, const std::vector<std::array<double, 3>>& ref) {
  std::vector<double> yb, yt;
  Err e;
  for (size_t k = 0; k < texels.size(); ++k) {
    const float* p = t.rgb(texels[k].face, texels[k].i, texels[k].j);
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) {
      ++e.excluded;
      continue;
    }
    yb.push_back(luminance(p[0], p[1], p[2]));
    yt.push_back(luminance(ref[k][0], ref[k][1], ref[k][2]));
  }
  e.compared = yb.size();
  if (e.compared) {
    const LuminanceError le = luminanceError(yb, yt);
    e.relRmse = le.rel_rmse;
    e.worst = le.max_rel_error;
  }
  return e;
}

// How well envbake's face `ours` matches cmgen's file in orientation o: the RMS difference of log(Y + eps),
// eps = 1% of the face's mean luminance. Logarithms, because a plain relRMSE is set by where each tool put the
// few sun texels, which says little about the orientation of the rest.
double faceMatch(const Face& ours, const Face& theirs, const Orient& o) {
  const int n = ours.n;
  double mean = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (std::isfinite(ours.y(i, j))) mean += ours.y(i, j);
  const double eps = 0.01 * mean / (double(n) * n) + 1e-12;
  double se = 0;
  size_t cnt = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      auto [x, y] = orientPixel(o, i, j, n);
      const double a = ours.y(i, j), b = theirs.y(x, y);
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      const double d = std::log(std::max(a, 0.0) + eps) - std::log(std::max(b, 0.0) + eps);
      se += d * d;
      ++cnt;
    }
  return cnt ? std::sqrt(se / cnt) : INFINITY;
}

std::string orientName(const Orient& o) {
  std::string s = std::string(kSuffix[o.file]);
  if (o.transpose) s += " transposed";
  if (o.flipX) s += " flipX";
  if (o.flipY) s += " flipY";
  return s;
}

// For each of our faces: the hardcoded orientation's match (faceMatch) against the best of the other 47
// candidates; worstRatio is the largest ratio of the two over the faces (below 1: the hardcoded one wins).
struct OrientCheck {
  bool ok = true;
  double worstMatch = 0, worstRatio = 0;
  std::string detail;
};
OrientCheck checkOrientation(const Level& ours, const Level& cm) {
  OrientCheck r;
  for (int f = 0; f < 6; ++f) {
    const double mine = faceMatch(ours[f], cm[kCmgenFace[f].file], kCmgenFace[f]);
    double other = INFINITY;
    Orient bestO{};
    for (int g = 0; g < 6; ++g)
      for (int m = 0; m < 8; ++m) {
        const Orient o{g, bool(m & 4), bool(m & 1), bool(m & 2)};
        if (g == kCmgenFace[f].file && o.transpose == kCmgenFace[f].transpose && o.flipX == kCmgenFace[f].flipX &&
            o.flipY == kCmgenFace[f].flipY)
          continue;
        const double e = faceMatch(ours[f], cm[g], o);
        if (e < other) other = e, bestO = o;
      }
    r.worstMatch = std::max(r.worstMatch, mine);
    r.worstRatio = std::max(r.worstRatio, mine / other);
    if (!(mine < other)) {
      r.ok = false;
      r.detail += std::string(faceName(f)) + ": " + orientName(bestO) + " matches better; ";
    }
  }
  return r;
}

std::string fmtDeg(double d) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", d);
  return b;
}

int cmdCheck(const std::string& path) {
  try {
    const LoadedMap m = loadMap(path);
    std::printf("ok %dx%d yaw=%g\n", m.image.width, m.image.height, m.image.yaw_deg);
    return 0;
  } catch (const std::exception& e) {
    std::printf("skipped: %s\n", e.what());
    return 3;
  }
}

int cmdOrient(const fs::path& manifest, const fs::path& cmdir) {
  std::vector<std::string> notes;
  auto eb = envbakeLevels(manifest, notes);
  auto cm = cmgenLevels(cmdir);
  if (eb.empty() || cm.empty() || eb[0].level != 0 || eb[0].n != cm[0].n) {
    std::fprintf(stderr, "need level 0 of both at the same face size\n");
    return 1;
  }
  for (int f = 0; f < 6; ++f) {
    std::vector<std::pair<double, Orient>> all;
    for (int g = 0; g < 6; ++g)
      for (int m = 0; m < 8; ++m) {
        const Orient o{g, bool(m & 4), bool(m & 1), bool(m & 2)};
        all.push_back({faceMatch(eb[0].faces[f], cm[0].faces[g], o), o});
      }
    std::sort(all.begin(), all.end(), [](auto& a, auto& b) { return a.first < b.first; });
    std::printf("our %s:", std::string(faceName(f)).c_str());
    for (int k = 0; k < 3; ++k) std::printf("  %-22s %.4f", orientName(all[k].second).c_str(), all[k].first);
    std::printf("\n");
  }
  return 0;
}

int cmdErrors(const std::string& mapPath, const std::optional<fs::path>& manifest, const std::optional<fs::path>& cmdir,
              int subset, int allBelow, std::optional<double> cmgenYaw) {
  LoadedMap map;
  try {
    map = loadMap(mapPath);
  } catch (const std::exception& e) {
    std::printf("skipped\t%s\n", e.what());
    return 3;
  }
  std::vector<std::string> notes;
  std::vector<ToolLevel> eb, cm;
  if (manifest) eb = envbakeLevels(*manifest, notes);
  if (cmdir) cm = cmgenLevels(*cmdir);
  if (cmdir && cm.empty()) notes.push_back("no cmgen levels in " + cmdir->string());
  Reference ref{&map.image, &map.cube, subset, allBelow, {}, {}, 0};
  const double yaw = map.image.yaw_deg;
  // cmgen reads the pixels as a plain equirect: its environment is the file's own orientation.
  const double cmYaw = cmgenYaw.value_or(0.0);
  if (!cm.empty() && yaw != cmYaw)
    notes.push_back("cmgen ignores the file's envmap convention (yaw " + fmtDeg(yaw) +
                    "): its levels are compared with the reference at yaw " + fmtDeg(cmYaw));

  auto run = [&](const char* tool, const ToolLevel& t, double y) {
    const auto texels = reference::texelSubset(t.n, size_t(subset), allBelow);
    std::fprintf(stderr, "  %s level %d (face %d, alpha %.4g): reference on %zu texels ...\n", tool, t.level, t.n,
                 t.alpha, texels.size());
    double secs = 0;
    const auto& r = ref.get(t.n, t.alpha, y, secs);
    const Err e = levelError(t, texels, r);
    std::printf("level\t%s\t%d\t%d\t%.6g\t%.6g\t%zu\t%zu\t%s\t%.2f\t%.6g\n", tool, t.level, t.n, t.alpha, e.relRmse,
                e.compared, t.nonfinite(), t.alpha == 0 ? "box" : "ggx", secs, e.worst);
    std::fflush(stdout);
  };
  for (const auto& t : eb) run("envbake", t, yaw);
  for (const auto& t : cm) run("cmgen", t, cmYaw);

  if (eb.empty() || cm.empty() || eb[0].level != 0 || eb[0].n != cm[0].n) {
    std::printf("orient\tunchecked\tneeds level 0 of both tools at the same face size\n");
  } else if (yaw != cmYaw) {
    std::printf("orient\tunchecked\tthe map's yaw differs between the tools\n");
  } else {
    const OrientCheck c = checkOrientation(eb[0].faces, cm[0].faces);
    std::printf("orient\t%s\t%.3g\t%.3g\t%s\n", c.ok ? "confirmed" : "MISMATCH", c.worstMatch, c.worstRatio,
                c.detail.c_str());
  }
  for (const auto& n : notes) std::printf("note\t%s\n", n.c_str());
  std::printf("reference_s\t%.2f\n", ref.seconds);
  return 0;
}

[[noreturn]] void usage() {
  std::fprintf(stderr,
               "usage: envbake_level_error check MAP\n"
               "       envbake_level_error errors MAP [--envbake MANIFEST] [--cmgen DIR] [--subset N] "
               "[--all-below N] [--cmgen-yaw DEG]\n"
               "       envbake_level_error orient MANIFEST CMGEN_DIR\n");
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> a(argv + 1, argv + argc);
  if (a.empty()) usage();
  try {
    if (a[0] == "check" && a.size() == 2) return cmdCheck(a[1]);
    if (a[0] == "orient" && a.size() == 3) return cmdOrient(a[1], a[2]);
    if (a[0] == "errors" && a.size() >= 2) {
      std::optional<fs::path> manifest, cmdir;
      std::optional<double> cmgenYaw;
      int subset = 1500, allBelow = 16;
      for (size_t k = 2; k < a.size(); ++k) {
        if (k + 1 >= a.size()) usage();
        const std::string& v = a[k + 1];
        if (a[k] == "--envbake") manifest = v;
        else if (a[k] == "--cmgen") cmdir = v;
        else if (a[k] == "--subset") subset = std::stoi(v);
        else if (a[k] == "--all-below") allBelow = std::stoi(v);
        else if (a[k] == "--cmgen-yaw") cmgenYaw = std::stod(v);
        else usage();
        ++k;
      }
      return cmdErrors(a[1], manifest, cmdir, subset, allBelow, cmgenYaw);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "envbake_level_error: %s\n", e.what());
    return 1;
  }
  usage();
}
