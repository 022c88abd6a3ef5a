#include "products/gltf_light_product.h"

#include <filesystem>
#include <string_view>

#include "core/conventions.h"
#include "core/stopwatch.h"
#include "io/atomic_file.h"
#include "io/babylon_env.h"
#include "io/gltf_light.h"
#include "io/ldr_encoding.h"

namespace envbake {

namespace {

bool powerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

nlohmann::ordered_json faceEntry(const std::string& path, int level, int face, int width) {
  const LdrPreset p = ldrPreset(PngPreset::Babylon);
  return {{"path", path},
          {"product", "gltf_light"},
          {"format", "png"},
          {"level", level},
          {"face", faceName(face)},
          {"width", width},
          {"encoding", "rgbd"},
          {"preset", p.name},
          {"range", p.range},
          {"gamma", p.gamma},
          {"decode", ldrDecodeFormula(p)},
          {"orientation", "EXT_lights_image_based as Babylon.js loads it (left-handed scene): face i is envbake's face "
                          "[-X, +X, +Y, -Y, +Z, -Z][i] turned 180 degrees"}};
}

// Level k's six PNGs into gltf_light/, their uris and manifest entries.
GltfSpecularLevel writeLevel(const ProductContext& cx, const CubeMap& cube, int k, ProductResult& out,
                             size_t& clipped) {
  GltfSpecularLevel level;
  const std::vector<Bytes> pngs = babylonRgbdPngs(cube, "gltf_light level " + std::to_string(k), &clipped);
  for (int f = 0; f < 6; ++f) {
    const std::string uri = "gltf_light/m" + std::to_string(k) + "_" + std::string(faceFileSuffix(f)) + ".png";
    writeFileAtomically((cx.dir / uri).string(),
                        std::string_view(reinterpret_cast<const char*>(pngs[f].data()), pngs[f].size()));
    level.face_uris.push_back(uri);
    out.files.push_back(manifestFile(faceEntry(uri, k, f, cube.size)));
  }
  return level;
}

}  // namespace

ProductResult bakeGltfLightProduct(const ProductContext& cx, const Sh9& irradianceE, const SpecularChain& chain) {
  ProductResult out;
  const int size0 = chain.levels.empty() ? 0 : chain.levels[0].cube.size;
  if (!powerOfTwo(size0)) {
    out.warnings.push_back("gltf_light.gltf is not written: EXT_lights_image_based needs a power-of-two face size, "
                           "and the specular chain's is " + std::to_string(size0));
    return out;
  }
  const Stopwatch sw;
  createFolder(cx.dir / "gltf_light");
  std::vector<GltfSpecularLevel> levels;
  size_t clipped = 0;
  for (size_t k = 0; k < chain.levels.size(); ++k)
    levels.push_back(writeLevel(cx, chain.levels[k].cube, int(k), out, clipped));
  if (clipped > 0)
    out.warnings.push_back("gltf_light: " + std::to_string(clipped) +
                           " specular texels exceed RGBD's top (255) and clip in the glTF light's PNGs");
  const nlohmann::ordered_json doc = gltfLightJson(cx.job.name, irradianceE, size0, levels, 1.0, 0.0, &out.warnings);
  writeTextAtomically((cx.dir / "gltf_light.gltf").string(), doc.dump(2) + "\n");
  out.files.push_back(manifestFile(
      {{"path", "gltf_light.gltf"},
       {"product", "gltf_light"},
       {"format", "gltf"},
       {"encoding", "glTF 2.0 with an EXT_lights_image_based light: irradianceCoefficients are the SH9 E coefficients "
                    "with entries 1, 4, 5 negated (Babylon.js's basis and its left-handed x mirror); the faces are the "
                    "gltf_light/ PNGs (docs/engine_files.md)"}}));
  out.timings_ms.push_back({"gltf_light", sw.ms()});
  return out;
}

}  // namespace envbake
