// envbake_bc6h_quality: how well the device BC6H encoder (host/stages/bc6h_encode.h) keeps a real specular chain,
// decoded by host/io/bc6h_decoder.h; and the dump bench/bc6h-vs-bcdec compares that decoder with bcdec. Not a test.
//
//   envbake_bc6h_quality chain HDRI_DIR [CUBE_SIZE=256] [CROP_DIR]      (device: $ENVBAKE_DEVICE, default auto)
//       For each map of HDRI_DIR (.hdr, .exr; $BC6H_MAPS: only those whose name holds it), the chain envbake bakes
//       at CUBE_SIZE (default settings), every level's 6 faces encoded in one call and decoded; tab-separated per
//       level:
//         level MAP LEVEL FACE_SIZE RELRMSE_% WORST_BLOCK_% CLAMPED ENCODE_MS HALF_FLOOR_%
//       RELRMSE: luminance relRMSE of the decoded level against the float level clamped to BC6H's range
//       (docs/conventions.md; negatives as 0, texels with a channel above 65504 left out); WORST_BLOCK: the largest
//       |mean Y decoded - mean Y float| / mean Y float over the 4x4 blocks (the mean floored at 1% of the level's
//       mean), the same texels left out; CLAMPED: channel values the encoder clamped; HALF_FLOOR: the relRMSE of
//       the float level rounded to half floats, what no BC6H encoding can beat. With $BC6H_TOP = N, the N blocks
//       that hold the most squared luminance error, texel by texel (float > decoded); with $BC6H_WORST set, each
//       block that is the worst by mean so far, its texels' luminance (float > decoded). Then per map:
//         chain MAP TEXELS ENCODE_MS MS_PER_MTEXEL CPU_MS
//       for the whole chain encoded in one call (the fastest of three; CPU_MS: the process's CPU time per call,
//       all of the OpenCL runtime's threads). With CROP_DIR, CROP_DIR/crop_<map>.png: 16 x 16 texels of level 0
//       around its brightest texel, float left, decoded right, tone-mapped (x / (1 + x) after scaling the crop's
//       median to 0.18, then gamma 2.2), each texel 8 x 8 pixels; and the crop's largest change of chromaticity
//       (a channel's share of R + G + B), the sun's tint.
//   envbake_bc6h_quality compare HDRI_DIR CUBE_SIZE KERNEL_A KERNEL_B
//       Two versions of kernels/bc6h.cl (files; e.g. `git show REV:kernels/bc6h.cl > /tmp/a.cl`) on each map's chain
//       as chain bakes it ($BC6H_MAPPING: an engine's roughness mapping, e.g. unreal, with its full chain down to 1 x
//       1), the two alternating three times in one process, so that a shared machine's load falls on both. Per map:
//         compare MAP MS_A MS_B CPU_MS_A CPU_MS_B
//       the fastest of three encodes of the whole chain in one call, and per level
//         clevel MAP LEVEL RELRMSE_A_% WORST_BLOCK_A_% RELRMSE_B_% WORST_BLOCK_B_% SAME_BLOCKS (1: every block equal)
//   envbake_bc6h_quality dump N OUT_DIR
//       N pseudo-random 16-byte blocks (every mode, reserved ones included) to OUT_DIR/blocks.bin, and their decodes,
//       16 texels x RGB half-float bits each, unsigned to OUT_DIR/unsigned.bin and signed to OUT_DIR/signed.bin.
#include <Imath/half.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "batch/settings_enums.h"
#include "core/conventions.h"
#include "core/luminance_error.h"
#include "core/stopwatch.h"
#include "io/bc6h_decoder.h"
#include "io/image_encoder.h"
#include "io/map_loader.h"
#include "io/png_codec.h"
#include "stages/bc6h_encode.h"
#include "stages/roughness_mapping.h"
#include "stages/specular.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {

double lum(const float* p) { return luminance(p[0], p[1], p[2]); }
// The float level as BC6H can hold it: negatives to 0 (a texel with a channel above 65504 is left out instead).
double lumClamped(const float* p) {
  return luminance(std::max(p[0], 0.0f), std::max(p[1], 0.0f), std::max(p[2], 0.0f));
}
bool above(const float* p) { return std::max({p[0], p[1], p[2]}) > 65504.0f; }

struct Quality {
  double rel_rmse = 0, worst_block = 0, half_floor = 0;
};

float toHalf(float v) { return float(Imath::half(std::clamp(v, 0.0f, 65504.0f))); }

// src, dec: the 6 faces of n x n, stacked.
Quality measure(const std::vector<float>& src, const std::vector<float>& dec, int n) {
  std::vector<double> y, truth;
  for (size_t t = 0; t < src.size() / 3; ++t)
    if (!above(&src[t * 3])) truth.push_back(lumClamped(&src[t * 3])), y.push_back(lum(&dec[t * 3]));
  const LuminanceError e = luminanceError(y, truth);
  std::vector<double> yh;
  for (size_t t = 0; t < src.size() / 3; ++t)
    if (!above(&src[t * 3]))
      yh.push_back(luminance(toHalf(src[t * 3]), toHalf(src[t * 3 + 1]), toHalf(src[t * 3 + 2])));
  Quality q{e.rel_rmse, 0, luminanceError(yh, truth).rel_rmse};
  if (const char* top = getenv("BC6H_TOP")) {
    struct B { double se; int bx, by; };
    std::vector<B> bs;
    for (int by = 0; by < 6 * n; by += 4)
      for (int bx = 0; bx < n; bx += 4) {
        double se = 0;
        for (int j = by; j < by + 4; ++j)
          for (int i = bx; i < bx + 4; ++i) {
            const size_t t = size_t(j) * n + i;
            if (!above(&src[t * 3])) se += std::pow(lum(&dec[t * 3]) - lum(&src[t * 3]), 2);
          }
        bs.push_back({se, bx, by});
      }
    std::sort(bs.begin(), bs.end(), [](const B& a, const B& b) { return a.se > b.se; });
    double total = 0;
    for (const B& b : bs) total += b.se;
    for (int k = 0; k < std::min<int>(std::atoi(top), int(bs.size())); ++k) {
      std::printf("block (%d, %d) share %.3f mean %.4g\n", bs[k].bx, bs[k].by, bs[k].se / total, e.mean_truth);
      for (int j = bs[k].by; j < bs[k].by + 4; ++j) {
        for (int i = bs[k].bx; i < bs[k].bx + 4; ++i) {
          const float* s = &src[(size_t(j) * n + i) * 3];
          const float* d = &dec[(size_t(j) * n + i) * 3];
          std::printf("  %9.4g %9.4g %9.4g > %9.4g %9.4g %9.4g |", s[0], s[1], s[2], d[0], d[1], d[2]);
        }
        std::printf("\n");
      }
    }
  }
  const int rows = 6 * n;
  for (int by = 0; by < rows; by += 4)
    for (int bx = 0; bx < n; bx += 4) {
      double ss = 0, sd = 0;
      int count = 0;
      for (int j = by; j < std::min(by + 4, rows); ++j)
        for (int i = bx; i < std::min(bx + 4, n); ++i) {
          const size_t t = size_t(j) * n + i;
          if (above(&src[t * 3])) continue;
          ss += lumClamped(&src[t * 3]), sd += lum(&dec[t * 3]), ++count;
        }
      if (!count) continue;
      const double err = std::abs(sd - ss) / std::max(ss, 0.01 * e.mean_truth * count);
      if (err > q.worst_block && getenv("BC6H_WORST"))
        std::printf("worst block so far (%d, %d): mean float %.4g decoded %.4g (%.2f%%)\n", bx, by, ss / count,
                    sd / count, 100 * err);
      if (err > q.worst_block && getenv("BC6H_WORST"))
        for (int j = by; j < std::min(by + 4, rows); ++j) {
          for (int i = bx; i < std::min(bx + 4, n); ++i) {
            const size_t t = size_t(j) * n + i;
            std::printf("  %9.4g > %9.4g |", lumClamped(&src[t * 3]), lum(&dec[t * 3]));
          }
          std::printf("\n");
        }
      q.worst_block = std::max(q.worst_block, err);
    }
  return q;
}

std::vector<RgbImage> faces(const CubeMap& c) {
  std::vector<RgbImage> out;
  for (int f = 0; f < 6; ++f) out.push_back({c.size, c.size, c.rgb.data() + size_t(f) * c.size * c.size * 3});
  return out;
}

void writeCrop(const std::string& path, const CubeMap& c, const std::vector<float>& dec) {
  const int n = c.size, k = 16, zoom = 8;
  size_t brightest = 0;
  for (size_t t = 0; t < c.rgb.size() / 3; ++t)
    if (lum(&c.rgb[t * 3]) > lum(&c.rgb[brightest * 3])) brightest = t;
  const int face = int(brightest / (size_t(n) * n)), j = int(brightest / n % n), i = int(brightest % n);
  const int x0 = std::clamp(i - k / 2, 0, std::max(n - k, 0)), y0 = std::clamp(j - k / 2, 0, std::max(n - k, 0));
  const int kw = std::min(k, n);
  std::vector<double> ys;
  for (int y = 0; y < kw; ++y)
    for (int x = 0; x < kw; ++x) ys.push_back(lum(c.at(face, x0 + x, y0 + y)));
  std::nth_element(ys.begin(), ys.begin() + ys.size() / 2, ys.end());
  const double scale = 0.18 / std::max(ys[ys.size() / 2], 1e-9);
  const int W = 2 * kw * zoom + zoom, H = kw * zoom;
  std::vector<uint8_t> px(size_t(W) * H * 3, 0);
  for (int side = 0; side < 2; ++side)
    for (int y = 0; y < kw; ++y)
      for (int x = 0; x < kw; ++x) {
        const size_t t = c.texelIndex(face, x0 + x, y0 + y);
        const float* v = side == 0 ? &c.rgb[t * 3] : &dec[t * 3];
        for (int yy = 0; yy < zoom; ++yy)
          for (int xx = 0; xx < zoom; ++xx)
            for (int ch = 0; ch < 3; ++ch) {
              const double m = v[ch] * scale, tone = std::pow(m / (1 + m), 1 / 2.2);
              const int X = side * (kw * zoom + zoom) + x * zoom + xx, Y = y * zoom + yy;
              px[(size_t(Y) * W + X) * 3 + ch] = uint8_t(std::lround(255 * std::clamp(tone, 0.0, 1.0)));
            }
      }
  writeImageFile(path, encodePng(path, W, H, 3, 8, px.data()));
  // The sun's tint: the largest change of chromaticity (each channel's share of R + G + B) over the crop's texels.
  double tint = 0;
  for (int y = 0; y < kw; ++y)
    for (int x = 0; x < kw; ++x) {
      const size_t t = c.texelIndex(face, x0 + x, y0 + y);
      const float *s = &c.rgb[t * 3], *d = &dec[t * 3];
      if (above(s)) continue;
      const double ss = double(s[0]) + s[1] + s[2], sd = double(d[0]) + d[1] + d[2];
      if (ss <= 0) continue;
      for (int ch = 0; ch < 3; ++ch) tint = std::max(tint, std::abs(d[ch] / std::max(sd, 1e-30) - s[ch] / ss));
    }
  std::printf("crop\t%s\tface %d texel (%d, %d) Y %.4g max chromaticity change %.4f\n", path.c_str(), face, i, j,
              lum(&c.rgb[brightest * 3]), tint);
}

std::vector<fs::path> mapsIn(const std::string& dir) {
  std::vector<fs::path> maps;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".hdr" || e.path().extension() == ".exr") maps.push_back(e.path());
  std::sort(maps.begin(), maps.end());
  if (const char* only = getenv("BC6H_MAPS"))
    maps.erase(std::remove_if(maps.begin(), maps.end(),
                              [&](const fs::path& p) { return p.stem().string().find(only) == std::string::npos; }),
               maps.end());
  return maps;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// An engine's roughness mapping by its name in job files (envbake, filament, gltf, babylon, unity, unreal).
RoughnessMapping mappingNamed(const std::string& n) {
  for (const auto& [m, spelled] : EnumNames<RoughnessMapping>::entries)
    if (n == spelled) return m;
  throw std::runtime_error("BC6H_MAPPING: no roughness mapping named " + n);
}

int chain(const std::string& dir, int cubeSize, const std::string& cropDir) {
  ClRuntime cl(getenv("ENVBAKE_DEVICE") ? getenv("ENVBAKE_DEVICE") : "auto");
  const std::vector<fs::path> maps = mapsIn(dir);
  std::printf("#level\tmap\tlevel\tface\trelrmse_%%\tworst_block_%%\tclamped\tencode_ms\n");
  for (const fs::path& p : maps) {
    const LoadedMap in = loadMap(p.string());
    const SpecularChain ch = bakeSpecularChain(cl, in.image, cubeSize, {}, in.cube_face_size > 0 ? &in.cube : nullptr);
    const std::string name = p.stem().string();
    encodeBc6h(cl, faces(ch.levels[0].cube));  // the kernel's first build and launch, out of the timings
    std::vector<RgbImage> all;
    size_t texels = 0;
    for (size_t k = 0; k < ch.levels.size(); ++k) {
      const CubeMap& c = ch.levels[k].cube;
      const Bc6hEncoded enc = encodeBc6h(cl, faces(c));
      std::vector<float> dec;
      for (const Bytes& b : enc.images) {
        const std::vector<float> d = decodeBc6h(b.data(), c.size, c.size);
        dec.insert(dec.end(), d.begin(), d.end());
      }
      const Quality q = measure(c.rgb, dec, c.size);
      std::printf("level\t%s\t%zu\t%d\t%.4f\t%.4f\t%zu\t%.1f\t%.4f\n", name.c_str(), k, c.size, 100 * q.rel_rmse,
                  100 * q.worst_block, enc.clamped_values, enc.kernel_ms, 100 * q.half_floor);
      if (k == 0 && !cropDir.empty()) writeCrop((fs::path(cropDir) / ("crop_" + name + ".png")).string(), c, dec);
      for (const RgbImage& f : faces(c)) all.push_back(f);
      texels += c.rgb.size() / 3;
    }
    // The fastest of three (the machine is shared), and the process's CPU time per encode (all of PoCL's threads).
    double ms = 1e30;
    const double cpu0 = std::clock();
    for (int run = 0; run < 3; ++run) ms = std::min(ms, encodeBc6h(cl, all).kernel_ms);
    const double cpuMs = (std::clock() - cpu0) * 1000.0 / CLOCKS_PER_SEC / 3;
    std::printf("chain\t%s\t%zu\t%.1f\t%.1f\t%.1f\n", name.c_str(), texels, ms, ms / (texels * 1e-6), cpuMs);
    std::fflush(stdout);
  }
  return 0;
}

// The chain's levels, each decoded from the blocks of one encode of the whole chain (a level's 6 faces in order).
std::vector<std::vector<float>> decodeChain(const SpecularChain& ch, const Bc6hEncoded& enc) {
  std::vector<std::vector<float>> out;
  size_t image = 0;
  for (const SpecularLevel& l : ch.levels) {
    std::vector<float>& dec = out.emplace_back();
    for (int f = 0; f < 6; ++f, ++image) {
      const std::vector<float> d = decodeBc6h(enc.images[image].data(), l.cube.size, l.cube.size);
      dec.insert(dec.end(), d.begin(), d.end());
    }
  }
  return out;
}

int compare(const std::string& dir, int cubeSize, const std::string& kernelA, const std::string& kernelB) {
  ClRuntime cl(getenv("ENVBAKE_DEVICE") ? getenv("ENVBAKE_DEVICE") : "auto");
  const cl::Program programs[2] = {cl.buildProgram("bc6h.cl", readText(kernelA)),
                                   cl.buildProgram("bc6h.cl", readText(kernelB))};
  SpecularSettings settings;
  if (const char* mapping = getenv("BC6H_MAPPING")) {
    settings.roughness_mapping = mappingNamed(mapping);
    settings.min_face_size = 1;
  }
  std::printf("#compare\tmap\tms_a\tms_b\tcpu_ms_a\tcpu_ms_b\n");
  for (const fs::path& p : mapsIn(dir)) {
    const LoadedMap in = loadMap(p.string());
    const SpecularChain ch = bakeSpecularChain(cl, in.image, cubeSize, settings, in.cube_face_size > 0 ? &in.cube : nullptr);
    std::vector<RgbImage> all;
    for (const SpecularLevel& l : ch.levels)
      for (const RgbImage& f : faces(l.cube)) all.push_back(f);
    Bc6hEncoded enc[2] = {encodeBc6h(cl, all, programs[0]), encodeBc6h(cl, all, programs[1])};  // first builds
    double ms[2] = {1e30, 1e30}, cpu[2] = {1e30, 1e30};
    for (int run = 0; run < 3; ++run)
      for (int k = 0; k < 2; ++k) {
        const double cpu0 = std::clock();
        ms[k] = std::min(ms[k], encodeBc6h(cl, all, programs[k]).kernel_ms);
        cpu[k] = std::min(cpu[k], (std::clock() - cpu0) * 1000.0 / CLOCKS_PER_SEC);
      }
    const std::string name = p.stem().string();
    std::printf("compare\t%s\t%.1f\t%.1f\t%.1f\t%.1f\n", name.c_str(), ms[0], ms[1], cpu[0], cpu[1]);
    const auto decA = decodeChain(ch, enc[0]), decB = decodeChain(ch, enc[1]);
    for (size_t k = 0, image = 0; k < ch.levels.size(); ++k, image += 6) {
      const CubeMap& c = ch.levels[k].cube;
      const Quality a = measure(c.rgb, decA[k], c.size), b = measure(c.rgb, decB[k], c.size);
      bool same = true;
      for (size_t f = image; f < image + 6; ++f) same = same && enc[0].images[f] == enc[1].images[f];
      std::printf("clevel\t%s\t%zu\t%.4f\t%.4f\t%.4f\t%.4f\t%d\n", name.c_str(), k, 100 * a.rel_rmse,
                  100 * a.worst_block, 100 * b.rel_rmse, 100 * b.worst_block, int(same));
    }
    std::fflush(stdout);
  }
  return 0;
}

int dump(size_t n, const std::string& dir) {
  std::mt19937 rng(20261216);
  std::vector<uint8_t> blocks(n * 16);
  for (auto& b : blocks) b = uint8_t(rng());
  std::ofstream(fs::path(dir) / "blocks.bin", std::ios::binary).write(reinterpret_cast<const char*>(blocks.data()),
                                                                     std::streamsize(blocks.size()));
  for (bool isSigned : {false, true}) {
    std::ofstream out(fs::path(dir) / (isSigned ? "signed.bin" : "unsigned.bin"), std::ios::binary);
    for (size_t i = 0; i < n; ++i) {
      const auto d = decodeBc6hBlock(&blocks[i * 16], isSigned);
      out.write(reinterpret_cast<const char*>(d.data()), sizeof(d));
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  try {
    if (cmd == "chain" && argc >= 3)
      return chain(argv[2], argc > 3 ? std::stoi(argv[3]) : 256, argc > 4 ? argv[4] : "");
    if (cmd == "compare" && argc == 6) return compare(argv[2], std::stoi(argv[3]), argv[4], argv[5]);
    if (cmd == "dump" && argc == 4) return dump(std::stoul(argv[2]), argv[3]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "envbake_bc6h_quality: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: envbake_bc6h_quality chain HDRI_DIR [CUBE_SIZE] [CROP_DIR] | compare HDRI_DIR CUBE_SIZE "
                       "KERNEL_A KERNEL_B | dump N OUT_DIR\n");
  return 2;
}
