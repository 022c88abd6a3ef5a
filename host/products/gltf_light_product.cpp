#include "products/gltf_light_product.h"

#include "io/atomic_file.h"
#include "io/gltf_light.h"

namespace envbake {

namespace {

// The face files of each specular level in the first format of exr, png, hdr that writes faces.
std::vector<GltfSpecularLevel> faceLevels(const std::vector<ManifestFile>& files, int& size0) {
  std::vector<GltfSpecularLevel> levels;
  for (const ImageFormat format : {ImageFormat::Exr, ImageFormat::Png, ImageFormat::Hdr}) {
    for (const ManifestFile& f : files) {
      if (f.product != Product::Specular || f.image_format != format || f.layout != OutputLayout::Faces) continue;
      if (f.level == 0) size0 = f.json["width"].get<int>();
      if (int(levels.size()) <= f.level) levels.resize(f.level + 1);
      if (levels[f.level].face_uris.size() < 6) levels[f.level].face_uris.push_back(f.path);
    }
    if (!levels.empty()) break;
  }
  return levels;
}

}  // namespace

ProductResult bakeGltfLightProduct(const ProductContext& cx, const Sh9& irradianceE,
                                   const std::vector<ManifestFile>& specularFiles) {
  ProductResult out;
  int size0 = 0;
  const std::vector<GltfSpecularLevel> levels = faceLevels(specularFiles, size0);
  if (levels.empty()) {
    out.warnings.push_back("gltf_light.json is not written: it lists the specular faces, and no format of this "
                           "job writes them (layout: faces)");
    return out;
  }
  const nlohmann::ordered_json light = gltfLightJson(cx.job.name, irradianceE, size0, levels);
  writeTextAtomically((cx.dir / "gltf_light.json").string(), light.dump(2) + "\n");
  out.files.push_back(manifestFile(
      {{"path", "gltf_light.json"},
       {"product", "gltf_light"},
       {"format", "json"},
       {"encoding", "glTF 2.0 EXT_lights_image_based light; irradianceCoefficients are the SH9 E coefficients with "
                    "Y1-1, Y11, Y2-1, Y21 negated (Babylon.js's basis); its extras say how the faces relate to the "
                    "spec's flip rule"}}));
  return out;
}

}  // namespace envbake
