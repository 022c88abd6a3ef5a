#include "products/engine_files_product.h"

#include <cmath>
#include <filesystem>
#include <set>

#include "batch/engine_presets.h"
#include "batch/path_template.h"
#include "io/atomic_file.h"
#include "io/babylon_env.h"
#include "io/filament_sh.h"
#include "stages/roughness_mapping.h"

namespace envbake {

using json = nlohmann::ordered_json;

namespace {

void writeEnv(const ProductContext& cx, const OutputFormat& f, const SpecularChain& chain, const Sh9& e,
              ProductResult& out) {
  const std::string rel = expandPath(f.path.empty() ? defaultPathTemplate("specular", true) : f.path,
                                     {cx.job.name, "specular", 0, "", name(f.format)});
  createFolder((cx.dir / rel).parent_path());
  std::vector<const CubeMap*> levels;
  for (const SpecularLevel& lv : chain.levels) levels.push_back(&lv.cube);
  // Babylon's chain (the babylon mapping) is read at lod 0.8 log2(N0 alphaG); any other is read right only with
  // linearSpecularLOD, at lodGenerationScale (K-1)/log2(N0), which the .env cannot set (docs/engine_files.md).
  const int k = int(levels.size()), n0 = levels.front()->size;
  const double scale = cx.job.specular_settings.roughness_mapping == RoughnessMapping::Babylon
                           ? kBabylonLodGenerationScale
                           : (n0 > 1 ? (k - 1) / std::log2(double(n0)) : 0.8);
  size_t clipped = 0;
  writeBabylonEnv((cx.dir / rel).string(), levels, e, scale, &clipped);
  json entry{{"path", rel}, {"product", "specular"}, {"format", name(ImageFormat::Env)}, {"pixel", "uint8"},
             {"encoding", "rgbd"}, {"levels", levels.size()}, {"faces", 6}, {"width", levels.front()->size},
             {"height", levels.front()->size}, {"lod_generation_scale", scale},
             {"bytes", std::filesystem::file_size(cx.dir / rel)}, {"clipped_texels", clipped}};
  if (f.engine != Engine::None) entry["engine"] = name(f.engine);
  json info = json::array();
  for (const SpecularLevel& lv : chain.levels)
    info.push_back({{"level", lv.plan.level}, {"face_size", lv.plan.face_size}, {"roughness", lv.plan.roughness},
                    {"alpha", lv.plan.alpha}});
  entry["level_info"] = info;
  out.files.push_back(manifestFile(entry));
  if (clipped)
    out.warnings.push_back(rel + ": " + std::to_string(clipped) + " texels above RGBD's range 255 were clipped");
}

void writeFilamentSh(const ProductContext& cx, const char* rel, const Sh9& e, ProductResult& out) {
  createFolder((cx.dir / rel).parent_path());
  writeTextAtomically((cx.dir / rel).string(), filamentShText(e));
  out.files.push_back(manifestFile({{"path", rel}, {"product", "irradiance"}, {"format", "text"}, {"engine", "filament"},
                                    {"encoding", "cmgen's sh.txt: the irradiance SH9 pre-scaled for "
                                                 "IndirectLight::Builder::irradiance(3, sh), sh_i = E_i c_i / pi"}}));
}

}  // namespace

ProductResult bakeEngineFilesProduct(const ProductContext& cx, const SpecularChain& chain, const Sh9& irradianceE) {
  ProductResult out;
  std::set<std::string> shWritten;
  for (const OutputFormat& f : cx.job.formats) {
    if (f.format == ImageFormat::Env && !chain.levels.empty()) writeEnv(cx, f, chain, irradianceE, out);
    const EnginePreset p = enginePreset(f.engine);
    if (p.sh == ShExport::FilamentText && shWritten.insert(p.sh_path).second)
      writeFilamentSh(cx, p.sh_path, irradianceE, out);
  }
  return out;
}

}  // namespace envbake
