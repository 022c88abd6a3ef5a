// The specular product. Each level's manifest entry records its roughness and alpha (host/stages/roughness_mapping.h:
// the job's mapping) and engine_lod, the engine's lod(roughness) there, which equals the level index wherever the
// mapping did not clamp the roughness to [0, 1].
#include "products/specular_product.h"

#include "products/leanest_encoding.h"
#include "stages/chain_tail_by_content.h"
#include "reference/level_sample.h"

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <optional>

#include "io/cube_writer.h"
#include "products/container_files.h"
#include "stages/irradiance.h"
#include "gpu/opencl_runtime.h"
#include "core/stopwatch.h"

namespace envbake {

using json = nlohmann::ordered_json;

namespace {

// count: the full chain's level count, which the roughness mapping's lod counts (levels: auto may store fewer).
json levelJson(const SpecularLevel& lv, const MapStats& st, const SpecularChain& chain, RoughnessMapping m, int count) {
  const LevelPlan& p = lv.plan;
  const int n0 = chain.levels.front().plan.face_size;
  json j{{"level", p.level}, {"face_size", p.face_size}, {"roughness", p.roughness}, {"alpha", p.alpha},
         {"engine_lod", engineLod(m, p.roughness, count, n0)},
         {"roughness_clamped", levelClamped(m, p.level, count, n0)},
         {"method", name(p.method)},
         {"sample_bright_texels", reference::brightTexels(lv.cube, reference::kVerifySubsets[1] / 2)}};
  if (p.method == LevelMethod::Footprint) {
    const double e = cubeEnergy(lv.cube);
    j["method_detail"] = chain.level0_method;
    j["samples"] = nullptr;
    j["source_refinement"] = chain.resample.refine;
    j["error"] = {{"energy_relative_error", st.energy > 0 ? e / st.energy - 1.0 : 0.0},
                  {"note", "against the brute-force box filter: measured by tests/resample_test.cpp"}};
  } else {
    if (p.method == LevelMethod::Fis) {
      j["method_detail"] = "filtered importance sampling of the remainder's pyramid + exact bright texels";
      j["samples"] = p.samples;
      j["lod_bias"] = p.lod_bias;
    } else if (p.method == LevelMethod::Window) {
      j["method_detail"] = "quadrature over a window of the remainder's pyramid around R (the finest level next to R, "
                           "coarser levels farther out) + exact bright texels";
      j["samples"] = p.samples;
      j["quadrature_face_size"] = p.quadrature_face_size;
    } else {
      j["method_detail"] = "quadrature over every texel of one pyramid level of the remainder + exact bright texels";
      j["samples"] = 6 * p.quadrature_face_size * p.quadrature_face_size;
      j["quadrature_face_size"] = p.quadrature_face_size;
    }
    j["error"] = {{"estimated_rel_rmse", p.estimated_error}, {"basis", p.why}};
  }
  j["kernel_ms"] = lv.kernel_ms;
  return j;
}

json contentJson(const CubeSizeChoice& c) {
  auto list = [](const std::vector<CubeSizeTrial>& ts) {
    json a = json::array();
    for (const CubeSizeTrial& t : ts) a.push_back({{"face_size", t.face_size}, {"rel_rmse", t.rel_rmse}});
    return a;
  };
  return {{"cap", c.cap}, {"min_face_size", c.min_size}, {"error_limit", c.limit},
          {"error_share_of_target", kCubeSizeErrorShare}, {"level0_trials", list(c.trials)},
          {"small_level_trials", list(c.tail_trials)},
          {"rule", "the smallest power of two N whose level 0, read with seamless bilinear filtering at the cap's "
                   "texel centres, is within error_limit (luminance relRMSE) of the cap's, and every size between too "
                   "(level0_trials); then doubled until every level whose face at the cap is 32 or less is within "
                   "error_limit of that level baked at the cap's size (small_level_trials). The chain keeps the cap's "
                   "level count (host/stages/cube_size_by_content.h)"},
          {"ms", c.ms}};
}

json cubeSizeJson(const ProductContext& cx, const CubeSizeChoice& choice, int n0) {
  json j{{"face_size", n0}, {"requested", cx.job.cube_size > 0 ? json(cx.job.cube_size) : json("auto")}};
  if (cx.env.cube_size_rule != CubeSizeRule::Requested) j["cap_rule"] = cubeSizeRuleText(cx.env);
  if (choice.face_size > 0) j["by_content"] = contentJson(choice);
  return j;
}

json brightJson(const BrightSplitSummary& b) {
  return {{"count", b.texels},
          {"threshold_luminance", b.threshold},
          {"threshold_over_mean", b.threshold_over_mean},
          {"energy_fraction", b.energy_fraction},
          {"remainder_max_over_mean", b.remainder_max_over_mean},
          {"remainder_cv", b.remainder_cv},
          {"note", "texels above the threshold are integrated exactly as points on every level with a lobe "
                   "(alpha > 0); the remainder (capped at the threshold) is filtered"}};
}

json mappingJson(RoughnessMapping m, int n0) {
  const int expected = engineLevelCount(m, n0);
  json j{{"name", name(m)}, {"formula", mappingFormula(m)}, {"source", mappingSource(m)},
         {"engine_level_count", expected > 0 ? json(expected) : json("any")}, {"face_size", "N0 >> k"}};
  if (m == RoughnessMapping::Babylon)
    j["babylon"] = {{"lodGenerationScale", kBabylonLodGenerationScale}, {"lodGenerationOffset", 0.0}};
  return j;
}

json sectionJson(const ProductContext& cx, const CubeSizeChoice& choice, const SpecularChain& chain,
                 const json& levels) {
  const RoughnessMapping m = cx.job.specular_settings.roughness_mapping;
  const int n0 = chain.levels.front().plan.face_size;
  return {{"cube_size", cubeSizeJson(cx, choice, n0)},
          {"level_count", chain.levels.size()},
          {"roughness_mapping", mappingJson(m, n0)},
          {"texel_value", "split-sum GGX prefiltered radiance with n = v = R (docs/conventions.md)"},
          {"error_target", cx.job.specular_settings.error_target},
          {"bright_texels", brightJson(chain.bright)},
          {"levels", levels}};
}

// Level 0 comes out of the chain as the footprint filter; where the mapping gives it a lobe (Unreal) it is integrated
// from the prepared source like every other level.
void integrateLevel0(ClRuntime& cl, const SpecularSource& src, SpecularChain& chain) {
  SpecularLevel& lv = chain.levels.front();
  if (lv.plan.method != LevelMethod::Footprint) lv.cube = bakeSpecularLevel(cl, src, lv.plan, &lv.kernel_ms);
}

// A warning when the chain's level count is not the one the engine samples.
void warnLevelCount(const SpecularChain& chain, RoughnessMapping m, int n0, std::vector<std::string>& warnings) {
  const int expected = engineLevelCount(m, n0), count = int(chain.levels.size());
  if (expected > 0 && count != expected)
    warnings.push_back("specular: " + std::to_string(count) + " levels, but " + name(m) + " samples " +
                       std::to_string(expected) + " (set specular.levels: " + std::to_string(expected) + ")");
}

// A level whose rule found no method that meets the error target within its limits (its estimate is above it):
// the bake says so rather than leave envbake verify to find it.
void warnAboveTarget(const SpecularChain& chain, double target, std::vector<std::string>& warnings) {
  for (const SpecularLevel& lv : chain.levels)
    if (lv.plan.method != LevelMethod::Footprint && lv.plan.estimated_error > target) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "specular level %d: estimated %.2f%% relRMSE, above error_target %.2f%% (no method "
                    "meets it within its limits)", lv.plan.level, 100 * lv.plan.estimated_error, 100 * target);
      warnings.push_back(buf);
    }
}

// Why levels: auto keeps the full chain, or "" where it may cut the tail: every reader of the files must take K from
// the manifest (envbake's mapping), not from the mip count (an engine preset, the glTF light).
std::string fullChainReason(const Job& job) {
  if (job.specular_settings.roughness_mapping != RoughnessMapping::Envbake)
    return "the " + std::string(name(job.specular_settings.roughness_mapping)) + " mapping reads lod from the mip count";
  for (const OutputFormat& f : job.formats)
    if (f.engine != Engine::None) return "the " + std::string(name(f.engine)) + " preset reads lod from the mip count";
  if (job.gltf_light) return "the glTF light reads lod from the mip count (gltf_light: false lets levels: auto cut)";
  return "";
}

// levels: auto (host/stages/chain_tail_by_content.h): the chain's tail cut where the last level kept stands for the
// levels dropped within the target; the manifest's record of it.
json cutChainTail(const Job& job, SpecularChain& chain) {
  const int full = int(chain.levels.size());
  json j{{"requested", "auto"}, {"full_count", full}};
  if (const std::string why = fullChainReason(job); !why.empty()) {
    j.update({{"stored", full}, {"why", "the full chain: " + why}});
    return j;
  }
  std::vector<const CubeMap*> cubes;
  std::vector<double> estimates;
  for (const SpecularLevel& lv : chain.levels)
    cubes.push_back(&lv.cube), estimates.push_back(lv.plan.method == LevelMethod::Footprint ? 0 : lv.plan.estimated_error);
  const ChainTailChoice c = chooseChainTail(cubes, estimates, job.specular_settings.error_target);
  j.update({{"stored", c.stored}, {"error_target", c.target}, {"ms", c.ms}, {"trials", json::array()},
            {"dropped", json::array()},
            {"rule", "drop level k when the last level kept, read at k's texel centres, is within error_target of k "
                     "with k's own estimate added; sample at lod = r (full_count - 1), clamped to the levels stored"}});
  for (const ChainTailTrial& t : c.trials)
    j["trials"].push_back({{"level", t.level}, {"read_from", t.read_from}, {"read_error", t.read_error},
                           {"estimated_rel_rmse", t.estimate}});
  for (int k = c.stored; k < full; ++k) {
    const LevelPlan& p = chain.levels[size_t(k)].plan;
    j["dropped"].push_back({{"level", k}, {"face_size", p.face_size}, {"roughness", p.roughness}, {"alpha", p.alpha},
                            {"read_from", c.stored - 1}});
  }
  chain.levels.resize(size_t(c.stored));
  return j;
}

// cube_size: auto sizes level 0 by the map's content (host/stages/cube_size_by_content.h) below the cap, keeping the
// cap's level count (its roughness steps), so the search goes no lower than a last level of one texel; a full chain
// (min_face_size 1, as Babylon and Unreal sample) follows the size down to 1. A size the job gives is not searched.
std::optional<CubeSizeSearch> contentSearch(const ProductContext& cx, int capCount) {
  if (cx.env.cube_size_rule == CubeSizeRule::Requested) return std::nullopt;
  const SpecularSettings& s = cx.job.specular_settings;
  const bool fullChain = s.levels == 0 && s.min_face_size == 1;
  return CubeSizeSearch{fullChain ? 1 : 1 << std::min(capCount - 1, 30), kCubeSizeErrorShare * s.error_target};
}

}  // namespace

SpecularProduct bakeSpecularProduct(const ProductContext& cx) {
  SpecularProduct out;
  const SpecularSettings& s = cx.job.specular_settings;
  const int cap = cx.env.cube_size;
  Stopwatch sw;
  cx.say("specular");
  {
    std::lock_guard lock(cx.cl.deviceMutex());
    const CubeMap* cube = cx.env.inputCube();
    const int count = s.levels > 0 ? s.levels : specularLevelCount(cap, s.min_face_size);
    const std::optional<CubeSizeSearch> search = contentSearch(cx, count);
    const int face = sourceFaceSize(cx.env.image, cube);
    int base = narrowLobeBaseSize(s, cap, count, face);
    if (search) base = std::max(base, narrowLobeBaseSize(s, search->min_size, count, face));
    out.source = prepareSpecularSource(cx.cl, cx.env.image, cap, brightThresholdOverMean(), maxBrightTexels(), cube,
                                       base, search ? &*search : nullptr);
    out.chain = bakeSpecularChain(cx.cl, out.source, contentChainSettings(s, count, cap, out.source.n0));
    if (search) sizeChainByContent(cx.cl, s, count, cap, out.source, out.chain);
    integrateLevel0(cx.cl, out.source, out.chain);
    out.size_choice = out.source.size_choice;
    // What the irradiance product reads of it, and no more: the finer pyramid levels are freed before the writing.
    out.source = pyramidTail(cx.cl, out.source, kIrradianceQuadratureFace);
  }
  const int n0 = out.chain.levels.front().plan.face_size, lodCount = int(out.chain.levels.size());
  const std::optional<json> levelsAuto = s.levels_auto ? std::optional<json>(cutChainTail(cx.job, out.chain)) : std::nullopt;
  out.result.timings_ms.push_back({"specular", sw.lapMs()});
  warnLevelCount(out.chain, s.roughness_mapping, n0, out.result.warnings);
  warnAboveTarget(out.chain, s.error_target, out.result.warnings);
  cx.say("write");
  json files = json::array(), levels = json::array(), encodingChoices = json::array();
  std::vector<const CubeMap*> cubes;
  for (const SpecularLevel& lv : out.chain.levels) {
    requireFinite(lv.cube.rgb, "specular level " + std::to_string(lv.plan.level));
    cubes.push_back(&lv.cube);
  }
  const std::vector<OutputFormat> formats = chooseLeanestEncodings(cx.job.formats, cubes, s.error_target, encodingChoices);
  for (const SpecularLevel& lv : out.chain.levels) {
    writeCubeProduct(cx.dir, {cx.job.name, "specular", lv.plan.level}, lv.cube, formats,
                     {{"product", "specular"}, {"level", lv.plan.level}, {"roughness", lv.plan.roughness},
                      {"alpha", lv.plan.alpha}},
                     files, out.result.warnings);
    levels.push_back(levelJson(lv, cx.env.stats, out.chain, s.roughness_mapping, lodCount));
  }
  out.result.addFiles(files);
  std::vector<ContainerLevel> containerLevels;
  for (const SpecularLevel& lv : out.chain.levels)
    containerLevels.push_back({&lv.cube, {{"level", lv.plan.level}, {"face_size", lv.plan.face_size},
                                          {"roughness", lv.plan.roughness}, {"alpha", lv.plan.alpha}}});
  writeCubeContainers(cx, "specular", containerLevels, out.result);
  out.result.timings_ms.push_back({"write", sw.lapMs()});
  out.result.section = sectionJson(cx, out.size_choice, out.chain, levels);
  if (!encodingChoices.empty()) out.result.section["format_choice"] = encodingChoices;
  if (levelsAuto) out.result.section["levels_auto"] = *levelsAuto;
  return out;
}

}  // namespace envbake
