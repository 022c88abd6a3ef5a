// gltf_light.json writer; the convention and its sources are in gltf_light.h.
#include "io/gltf_light.h"

#include <cmath>
#include <stdexcept>

#include "core/conventions.h"

namespace envbake {
namespace {

Sh9Rgb negate(const Sh9Rgb& sh, std::initializer_list<int> which) {
  Sh9Rgb out = sh;
  for (int i : which)
    for (double& c : out[i]) c = 0.0 - c;  // 0.0 - c, so a zero stays +0 in the JSON
  return out;
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

Sh9Rgb toBabylonShSigns(const Sh9Rgb& sh) { return negate(sh, {1, 3, 5, 7}); }

Sh9Rgb mirrorShX(const Sh9Rgb& sh) { return negate(sh, {3, 4, 7}); }

namespace {

using nlohmann::ordered_json;

void requireValid(int specularImageSize, const std::vector<GltfSpecularLevel>& levels, const Sh9Rgb& irradianceE,
                  double intensity, double yawDeg) {
  if (levels.empty()) throw std::invalid_argument("gltfLightJson: no specular levels");
  if (specularImageSize <= 0) throw std::invalid_argument("gltfLightJson: specularImageSize must be positive");
  if (!finite(intensity) || !finite(yawDeg)) throw std::invalid_argument("gltfLightJson: non-finite intensity or yaw");
  for (const auto& c : irradianceE)
    for (double v : c)
      if (!finite(v)) throw std::invalid_argument("gltfLightJson: non-finite irradiance coefficient");
  for (size_t k = 0; k < levels.size(); ++k)
    if (levels[k].face_uris.size() != 6)
      throw std::invalid_argument("gltfLightJson: level " + std::to_string(k) + " does not have 6 faces");
}

// Images, level-major then face order +X..-Z; specularImages refers to them by index.
void imageLists(const std::vector<GltfSpecularLevel>& levels, ordered_json& images, ordered_json& specularImages) {
  images = ordered_json::array();
  specularImages = ordered_json::array();
  for (const GltfSpecularLevel& level : levels) {
    ordered_json faces = ordered_json::array();
    for (const std::string& uri : level.face_uris) {
      faces.push_back(images.size());
      images.push_back(ordered_json{{"uri", uri}});
    }
    specularImages.push_back(std::move(faces));
  }
}

void sizeWarnings(int specularImageSize, size_t levelCount, ordered_json& warnings) {
  const bool pow2 = (specularImageSize & (specularImageSize - 1)) == 0;
  if (!pow2)
    warnings.push_back("specularImageSize " + std::to_string(specularImageSize) +
                       " is not a power of two: the extension requires one and Babylon.js refuses the texture");
  int chain = 1;  // levels a full mip chain from specularImageSize down to 1 x 1 holds
  for (int s = specularImageSize; s > 1; s >>= 1) ++chain;
  if (static_cast<int>(levelCount) > chain)
    warnings.push_back("more specular levels than the mip chain of specularImageSize holds");
}

// Rotation about +Y as a glTF quaternion [x, y, z, w], the rotation conventions.h rotateY(d, yaw) describes
// (right-handed, +Z toward +X). Yaw is wrapped to [-180, 180) so that w >= 0.
ordered_json yawQuaternion(double yawDeg, double& yaw, ordered_json& warnings) {
  yaw = std::fmod(yawDeg, 360.0);
  if (yaw >= 180.0) yaw -= 360.0;
  if (yaw < -180.0) yaw += 360.0;
  const double half = 0.5 * yaw * kPi / 180.0;
  const double qy = std::sin(half) == 0.0 ? 0.0 : std::sin(half);
  if (qy < 0.0)
    warnings.push_back("rotation has a negative component; the extension's light.schema.json limits components to "
                       "[0, 1] (a schema quirk: such a yaw has no quaternion inside it)");
  return {0.0, qy, 0.0, std::cos(half)};
}

// The document around one light: the extension, a scene that references the light, and the images.
ordered_json lightDocument(ordered_json light, ordered_json images) {
  ordered_json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "envbake"}};
  doc["extensionsUsed"] = ordered_json::array({"EXT_lights_image_based"});
  doc["extensions"]["EXT_lights_image_based"]["lights"] = ordered_json::array();
  doc["extensions"]["EXT_lights_image_based"]["lights"].push_back(std::move(light));
  // A light only takes effect when a scene references it (Babylon applies it from its loadSceneAsync hook).
  doc["scene"] = 0;
  ordered_json scene;
  scene["extensions"]["EXT_lights_image_based"]["light"] = 0;
  doc["scenes"] = ordered_json::array();
  doc["scenes"].push_back(std::move(scene));
  doc["images"] = std::move(images);
  return doc;
}

// What the light's numbers mean, for people and loaders: the coefficients' basis, the frame, the faces' orientation
// against the extension's flip rule, the images, the rotation and the sources.
void describe(ordered_json& ex) {
  ex["coefficients"] =
      "irradianceCoefficients are irradiance E_lm = A_l L_lm (A0 = pi, A1 = 2pi/3, A2 = pi/4), RGB, in the order l00, "
      "l1-1, l10, l11, l2-2, l2-1, l20, l21, l22, in Babylon.js's real SH basis, whose constants are negative for "
      "m = +-1: Y1-1 = -0.488603 y, Y11 = -0.488603 x, Y2-1 = -1.092548 yz, Y21 = -1.092548 xz. envbake's manifest "
      "uses the same polynomials with positive constants, so entries 1, 3, 5, 7 are negated here; no other scaling. "
      "A loader multiplies by intensity and divides by pi (Babylon: convertIrradianceToLambertianRadiance) to get the "
      "radiance of a white Lambertian surface, envbake's irradiance texel value.";
  ex["frame"] =
      "Directions are envbake's world (right-handed, +Y up). Faces and coefficients share that frame, so specular and "
      "diffuse agree in an engine that samples the cube and evaluates the SH with the same vector, as Babylon.js "
      "does. Babylon loads glTF content into its left-handed world through a root node (rotation 180 deg about Y, "
      "scale z by -1), a net x -> -x mirror: relative to a glTF model in the same scene this environment therefore "
      "appears mirrored in x (see faces).";
  ex["faces"] =
      "specularImages[k] lists level k's six faces in the order +X, -X, +Y, -Y, +Z, -Z; level k is envbake specular "
      "level k (perceptual roughness k/(K-1)), specularImageSize is level 0's face size. Each face is stored row 0 "
      "at the top in the OpenGL/KTX orientation: texel (i, j), a = 2(i+0.5)/N - 1, b = 2(j+0.5)/N - 1, looks along "
      "+X (1,-b,-a), -X (-1,-b,a), +Y (a,1,b), -Y (a,-1,-b), +Z (a,-b,1), -Z (-a,-b,-1). The extension requires each "
      "saved image to be flipped about its vertical axis relative to that orientation; envbake's faces are NOT "
      "flipped. The consistent reading of that rule, which matches Babylon's x -> -x import, is an x mirror of the "
      "environment: swap the +X and -X faces, mirror every face left-right, and negate coefficients 3, 4, 7 as well "
      "(net, against envbake's manifest: 1, 4, 5 negated).";
  ex["images"] =
      "The images are the linear, scene-referred OpenEXR faces envbake wrote (no encoding). glTF core images must be "
      "PNG or JPEG, and this extension reads a 4-channel PNG as RGBD and a JPEG as LDR; Babylon.js decodes every "
      "face as RGBD PNG and cannot load EXR. An engine needing PNG should use envbake's RGBD PNG outputs when that "
      "feature exists (RGBM is not an encoding this extension defines).";
  ex["rotation"] =
      "rotation is the quaternion [x, y, z, w] of a turn of yaw_deg about +Y (right-handed, +Z toward +X), for the "
      "engine to apply on top of the baked data; the job's rotation_deg is already baked into faces and coefficients. "
      "Babylon inverts it in left-handed scenes so that the turn keeps its sense through the x mirror.";
}

}  // namespace

nlohmann::ordered_json gltfLightJson(const std::string& name, const Sh9Rgb& irradianceE, int specularImageSize,
                                     const std::vector<GltfSpecularLevel>& levels, double intensity, double yawDeg) {
  requireValid(specularImageSize, levels, irradianceE, intensity, yawDeg);
  ordered_json warnings = ordered_json::array(), images, specularImages;
  imageLists(levels, images, specularImages);
  sizeWarnings(specularImageSize, levels.size(), warnings);
  double yaw = 0;
  ordered_json coeffs = ordered_json::array();
  for (const auto& c : toBabylonShSigns(irradianceE)) coeffs.push_back({c[0], c[1], c[2]});
  ordered_json light;
  light["name"] = name;
  light["rotation"] = yawQuaternion(yawDeg, yaw, warnings);
  light["intensity"] = intensity;
  light["irradianceCoefficients"] = std::move(coeffs);
  light["specularImageSize"] = specularImageSize;
  light["specularImages"] = std::move(specularImages);
  ordered_json doc = lightDocument(std::move(light), std::move(images));
  ordered_json& ex = doc["extras"];
  describe(ex);
  ex["yaw_deg"] = yaw;
  ex["intensity"] = "always written: Babylon's loader multiplies the SH by intensity even when it is absent (NaN).";
  ex["sources"] = {
      "https://github.com/KhronosGroup/glTF/blob/main/extensions/2.0/Vendor/EXT_lights_image_based/README.md",
      "https://github.com/KhronosGroup/glTF/blob/main/extensions/2.0/Vendor/EXT_lights_image_based/schema/"
      "light.schema.json",
      "https://github.com/BabylonJS/Babylon.js/blob/master/packages/dev/loaders/src/glTF/2.0/Extensions/"
      "EXT_lights_image_based.ts",
      "https://github.com/BabylonJS/Babylon.js/blob/master/packages/dev/core/src/Maths/sphericalPolynomial.ts",
      "https://github.com/BabylonJS/Babylon.js/blob/master/packages/dev/core/src/Misc/HighDynamicRange/"
      "cubemapToSphericalPolynomial.ts",
      "https://github.com/BabylonJS/Babylon.js/blob/master/packages/dev/loaders/src/glTF/2.0/glTFLoader.ts"};
  ex["warnings"] = std::move(warnings);
  return doc;
}

}  // namespace envbake
