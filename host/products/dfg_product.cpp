#include "products/dfg_product.h"
#include "io/atomic_file.h"

#include <cstring>
#include <map>
#include <mutex>

#include "gpu/opencl_runtime.h"
#include "gpu/program_cache.h"
#include "products/container_files.h"
#include "core/stopwatch.h"

namespace envbake {

using json = nlohmann::ordered_json;

namespace {

// The table an earlier run made on this device with the same settings (kernel_ms 0), else made now and kept.
DfgLut keptOrMadeLut(ClRuntime& cl, int size, bool multiscatter) {
  const std::string key = cl.resultCacheKey("dfg.cl", "dfg_lut size " + std::to_string(size) + " multiscatter " +
                                                          std::to_string(multiscatter) + " samples " +
                                                          std::to_string(kDfgSamples) + " sampling " +
                                                          dfgSamplingName(DfgSampling::VisibleNormals));
  DfgLut lut;
  const std::string kept = readCachedProgram(key);
  if (kept.size() == size_t(size) * size * 2 * sizeof(float)) {
    lut.size = size, lut.multiscatter = multiscatter, lut.samples = kDfgSamples, lut.from_cache = true;
    lut.rg.resize(size_t(size) * size * 2);
    std::memcpy(lut.rg.data(), kept.data(), kept.size());
    return lut;
  }
  lut = bakeDfgLut(cl, size, multiscatter);
  writeCachedProgram(key, std::string(reinterpret_cast<const char*>(lut.rg.data()), lut.rg.size() * sizeof(float)));
  return lut;
}

// One table per (size, multiscatter) for the whole run, made under the device lock, which also guards the map.
DfgLut cachedLut(ClRuntime& cl, int size, bool multiscatter) {
  static std::map<std::pair<int, bool>, DfgLut> made;
  std::lock_guard lock(cl.deviceMutex());
  const auto key = std::pair{size, multiscatter};
  if (!made.count(key)) made[key] = keptOrMadeLut(cl, size, multiscatter);
  return made[key];
}

json sectionJson(const DfgLut& lut) {
  const bool ms = lut.multiscatter;
  const json channels = ms ? json{{"R", "bias = integral Fc D Vis n.l"}, {"G", "scale + bias = integral D Vis n.l"}}
                           : json{{"R", "scale = integral (1 - Fc) D Vis n.l"}, {"G", "bias = integral Fc D Vis n.l"}};
  const json layout{{"x", "n.v = (i + 0.5) / size, column i"},
                    {"y", "perceptual roughness r = (j + 0.5) / size, row j, row 0 at the top (smoothest)"},
                    {"alpha", "r^2"}};
  return {{"size", lut.size},
          {"variant", ms ? "multiscatter" : "single-scatter"},
          {"channels", channels},
          {"runtime", ms ? "E = mix(R, G, f0); energy compensation 1 + f0 (1 / G - 1) (Filament)"
                         : "specular = prefiltered * (f0 * R + G) (Karis 2013)"},
          {"layout", layout},
          {"brdf", "GGX D, height-correlated Smith-GGX visibility (Heitz 2014), Schlick Fresnel Fc = (1 - v.h)^5"},
          {"samples", lut.samples},
          {"sampling", dfgSamplingName(lut.sampling)},
          {"error", {{"max_abs_error", 3.2e-4},
                     {"error_target", 1e-3},
                     {"basis", "measured against a double-precision quadrature on 16x16 and 32x32 tables "
                               "(tests/dfg_test.cpp)"}}},
          {"kernel_ms", lut.kernel_ms},
          {"from_cache", lut.from_cache}};
}

}  // namespace

DfgProduct bakeDfgProduct(const ProductContext& cx) {
  DfgProduct out;
  Stopwatch sw;
  cx.say("dfg");
  out.lut = cachedLut(cx.cl, cx.job.dfg_settings.size, cx.job.dfg_settings.multiscatter);
  const DfgLut& lut = out.lut;
  requireFinite(lut.rg, "the DFG LUT");
  out.result.timings_ms.push_back({"dfg", sw.lapMs()});
  createFolder(cx.dir / "dfg");
  writeDfgExr((cx.dir / "dfg/dfg.exr").string(), lut);
  writeDfgPng16((cx.dir / "dfg/dfg.png").string(), lut);
  out.result.addFiles(json::array(
      {{{"path", "dfg/dfg.exr"}, {"product", "dfg"}, {"width", lut.size}, {"height", lut.size}, {"format", "exr"},
        {"pixel", "float"}, {"channels", "RG"}, {"encoding", "linear"}},
       {{"path", "dfg/dfg.png"}, {"product", "dfg"}, {"width", lut.size}, {"height", lut.size}, {"format", "png"},
        {"pixel", "uint16"}, {"channels", "RGB (B = 0)"},
        {"encoding", "linear, value = round(clamp(v, 0, 1) * 65535)"}}}));
  writeDfgContainers(cx, lut.size, lut.rg, out.result);
  out.result.section = sectionJson(lut);
  out.result.timings_ms.push_back({"dfg_write", sw.lapMs()});
  return out;
}

}  // namespace envbake
