// gltf_light.json: a ready glTF 2.0 document carrying one EXT_lights_image_based light (irradiance SH9 plus the
// prefiltered specular cube faces), with the coefficients as Babylon.js's glTF loader, the extension's reference
// implementation, reads them.
//
// Sources:
//  [spec]   KhronosGroup/glTF extensions/2.0/Vendor/EXT_lights_image_based/README.md and schema/light.schema.json
//           https://github.com/KhronosGroup/glTF/blob/main/extensions/2.0/Vendor/EXT_lights_image_based/README.md
//  [loader] BabylonJS/Babylon.js packages/dev/loaders/src/glTF/2.0/Extensions/EXT_lights_image_based.ts
//  [sh]     BabylonJS/Babylon.js packages/dev/core/src/Maths/sphericalPolynomial.ts
//  [cube]   BabylonJS/Babylon.js packages/dev/core/src/Misc/HighDynamicRange/cubemapToSphericalPolynomial.ts
//  [root]   BabylonJS/Babylon.js packages/dev/loaders/src/glTF/2.0/glTFLoader.ts (_createRootNode)
//
// The coefficient convention, established from those sources:
//  * Meaning and scale: the file carries irradiance E_lm = A_l L_lm (A0 = pi, A1 = 2pi/3, A2 = pi/4), the same as
//    envbake's `irradiance` product. [loader] reads them with SphericalHarmonics.FromArray in the order l00, l1-1,
//    l10, l11, l2-2, l2-1, l20, l21, l22, scales by `intensity`, then divides by pi
//    (convertIrradianceToLambertianRadiance); Babylon's own cube-to-SH path [cube] does L_lm -> *A_l -> /pi too, so
//    file = E_lm with no extra factor. The shader (default SPHERICAL_HARMONICS mode) then evaluates
//    sum (E_lm / pi) K_lm p_lm(n): envbake's irradiance texel value.
//  * Signs: [sh] uses constants K = -0.488603 for l1-1 (y) and l11 (x) and K = -1.092548 for l2-1 (yz) and l21 (xz);
//    docs/conventions.md uses the same polynomials with positive constants. So coefficients 1, 3, 5, 7 change sign, and
//    nothing else (toBabylonShSigns).
//  * Frame: Babylon evaluates the SH and samples the cube with the same lookup vector, and its cube-to-SH face
//    table [cube] is exactly the OpenGL table of docs/conventions.md; so coefficients in envbake's world frame belong with
//    envbake's faces as written. Babylon loads glTF content into its left-handed world through a root node with
//    rotation 180 deg about Y and scale (1, 1, -1) [root]: net x -> -x (not a z flip). Relative to a glTF model the
//    environment therefore shows mirrored in x unless the faces are mirrored too; the spec's rule that "each saved
//    image must be flipped about its vertical axis" reads consistently as that mirror (swap +X/-X, mirror every face
//    left-right), which must then be paired with mirrorShX on the coefficients. envbake's faces are not flipped; the
//    document's extras say so.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace envbake {

using Sh9Rgb = std::array<std::array<double, 3>, 9>;  // docs/conventions.md order Y00, Y1-1, Y10, Y11, Y2-2, ..., Y22

// One specular level: its six face image URIs (relative to the document) in the order +X, -X, +Y, -Y, +Z, -Z.
struct GltfSpecularLevel {
  std::vector<std::string> face_uris;
};

// docs/conventions.md coefficients -> Babylon.js's basis: negates entries 1, 3, 5, 7 (l1-1, l11, l2-1, l21). No scaling.
// Its own inverse.
Sh9Rgb toBabylonShSigns(const Sh9Rgb& sh);

// Coefficients of the environment mirrored in x (L'(x, y, z) = L(-x, y, z)): negates the terms odd in x, entries 3, 4, 7
// (Y11 ~ x, Y2-2 ~ xy, Y21 ~ xz). Pair with faces converted to the spec's flipped layout. Its own inverse.
Sh9Rgb mirrorShX(const Sh9Rgb& sh);

// The gltf_light.json document. irradianceE is envbake's `irradiance` SH9 (docs/conventions.md order and signs);
// specularImageSize is level 0's face size; levels[k] is specular level k. intensity is always written (Babylon
// multiplies the SH by it unconditionally). yawDeg is recorded as the light's rotation quaternion, the rotation
// conventions.h rotateY(d, yawDeg) describes, for the engine to apply on top of the baked data (0: identity).
// Throws std::invalid_argument on no levels, a level without exactly 6 faces, size <= 0 or a non-finite number.
nlohmann::ordered_json gltfLightJson(const std::string& name, const Sh9Rgb& irradianceE, int specularImageSize,
                                     const std::vector<GltfSpecularLevel>& levels, double intensity = 1.0,
                                     double yawDeg = 0.0);

}  // namespace envbake
