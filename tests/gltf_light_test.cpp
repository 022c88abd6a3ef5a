// host/io/gltf_light.cpp: the EXT_lights_image_based document, the Babylon.js sign change and a physics check that
// Babylon's evaluation of the written coefficients reproduces envbake's irradiance.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <stdexcept>

#include "core/conventions.h"
#include "io/gltf_light.h"
#include "stages/sh9.h"

using namespace envbake;
using nlohmann::ordered_json;

namespace {

// docs/conventions.md basis, all constants positive.
std::array<double, 9> shOurs(Vec3 d) {
  const double x = d.x, y = d.y, z = d.z;
  return {0.282095, 0.488603 * y, 0.488603 * z, 0.488603 * x, 1.092548 * x * y, 1.092548 * y * z,
          0.315392 * (3 * z * z - 1), 1.092548 * x * z, 0.546274 * (x * x - y * y)};
}

// Babylon.js sphericalPolynomial.ts SH3ylmBasisConstants (exact expressions, negative for m = +-1).
const std::array<double, 9> kBabylonK = {
    std::sqrt(1 / (4 * kPi)),  -std::sqrt(3 / (4 * kPi)),  std::sqrt(3 / (4 * kPi)),
    -std::sqrt(3 / (4 * kPi)), std::sqrt(15 / (4 * kPi)),  -std::sqrt(15 / (4 * kPi)),
    std::sqrt(5 / (16 * kPi)), -std::sqrt(15 / (4 * kPi)), std::sqrt(15 / (16 * kPi))};

// The docs/conventions.md constants are rounded to 6 digits; the physics check uses exact ones for both bases so that
// the comparison isolates the signs (1e-12), and the rounded table is checked against them separately.
std::array<double, 9> shOursExact(Vec3 d) {
  std::array<double, 9> y = shOurs(d);
  const std::array<double, 9> rounded = {0.282095, 0.488603, 0.488603, 0.488603, 1.092548,
                                         1.092548, 0.315392, 1.092548, 0.546274};
  for (int i = 0; i < 9; ++i) y[i] *= std::fabs(kBabylonK[i]) / rounded[i];
  return y;
}

// envbake: irradiance texel value = sum E_lm Y_lm(n) / pi.
std::array<double, 3> evalOurs(const Sh9Rgb& e, Vec3 n) {
  const auto y = shOursExact(n);
  std::array<double, 3> out{};
  for (int i = 0; i < 9; ++i)
    for (int c = 0; c < 3; ++c) out[c] += e[i][c] * y[i] / kPi;
  return out;
}

// Babylon.js's path for the file's coefficients, step by step: EXT_lights_image_based.ts FromArray, scaleInPlace
// (intensity), convertIrradianceToLambertianRadiance (/pi); preScaleForRendering (* SH3ylmBasisConstants); the
// SPHERICAL_HARMONICS branch of computeEnvironmentIrradiance (harmonicsFunctions.fx).
std::array<double, 3> evalBabylon(const ordered_json& coeffs, double intensity, Vec3 n) {
  const double x = n.x, y = n.y, z = n.z;
  const double poly[9] = {1, y, z, x, y * x, y * z, 3 * z * z - 1, z * x, x * x - y * y};
  std::array<double, 3> out{};
  for (int i = 0; i < 9; ++i)
    for (int c = 0; c < 3; ++c) {
      const double h = coeffs.at(i).at(c).get<double>() * intensity / kPi;
      out[c] += h * kBabylonK[i] * poly[i];
    }
  return out;
}

// A single directional light of power phi from direction d: E_lm = A_l Y_lm(d) phi (exact constants).
Sh9Rgb directionalE(Vec3 d, std::array<double, 3> phi) {
  const auto y = shOursExact(d);
  Sh9Rgb e{};
  for (int i = 0; i < 9; ++i)
    for (int c = 0; c < 3; ++c) e[i][c] = sh9CosineFactor(i) * y[i] * phi[c];
  return e;
}

std::vector<GltfSpecularLevel> threeLevels() {
  std::vector<GltfSpecularLevel> levels;
  for (int k = 0; k < 3; ++k) {
    GltfSpecularLevel l;
    for (int f = 0; f < 6; ++f)
      l.face_uris.push_back("specular_" + std::to_string(k) + "_" + std::string(faceFileSuffix(f)) + ".exr");
    levels.push_back(l);
  }
  return levels;
}

Sh9Rgb distinctCoeffs() {
  Sh9Rgb e{};
  for (int i = 0; i < 9; ++i)
    for (int c = 0; c < 3; ++c) e[i][c] = 1.0 + i + 0.1 * c;
  return e;
}

const std::vector<Vec3> kNormals = {{0, 1, 0},     {1, 0, 0},     {0, 0, -1},     {0.3, 0.8, 0.52},
                                    {-0.6, 0.2, 0.77}, {0.1, -0.9, -0.4}, {-0.5, -0.5, 0.7071}};

}  // namespace

TEST(GltfLight, DocumentStructure) {
  const auto levels = threeLevels();
  const ordered_json doc = gltfLightJson("studio", distinctCoeffs(), 256, levels, 1.5);
  // It survives a round trip through text.
  const ordered_json j = ordered_json::parse(doc.dump());

  EXPECT_EQ(j.at("asset").at("version"), "2.0");
  EXPECT_EQ(j.at("asset").at("generator"), "envbake");
  ASSERT_EQ(j.at("extensionsUsed").size(), 1u);
  EXPECT_EQ(j.at("extensionsUsed")[0], "EXT_lights_image_based");
  const auto& lights = j.at("extensions").at("EXT_lights_image_based").at("lights");
  ASSERT_EQ(lights.size(), 1u);
  const auto& light = lights[0];
  EXPECT_EQ(light.at("name"), "studio");
  EXPECT_DOUBLE_EQ(light.at("intensity").get<double>(), 1.5);
  EXPECT_EQ(light.at("specularImageSize").get<int>(), 256);
  // Only schema properties on the light (light.schema.json has additionalProperties: false).
  for (const auto& [key, value] : light.items()) {
    (void)value;
    EXPECT_TRUE(key == "name" || key == "rotation" || key == "intensity" || key == "irradianceCoefficients" ||
                key == "specularImageSize" || key == "specularImages")
        << key;
  }
  const auto& rot = light.at("rotation");
  ASSERT_EQ(rot.size(), 4u);
  EXPECT_EQ(rot[0].get<double>(), 0.0);
  EXPECT_EQ(rot[1].get<double>(), 0.0);
  EXPECT_EQ(rot[2].get<double>(), 0.0);
  EXPECT_EQ(rot[3].get<double>(), 1.0);

  const auto& coeffs = light.at("irradianceCoefficients");
  ASSERT_EQ(coeffs.size(), 9u);
  for (const auto& c : coeffs) {
    ASSERT_EQ(c.size(), 3u);
    for (const auto& v : c) EXPECT_TRUE(v.is_number());
  }

  const auto& images = j.at("images");
  ASSERT_EQ(images.size(), 18u);
  const auto& spec = light.at("specularImages");
  ASSERT_EQ(spec.size(), levels.size());
  for (size_t k = 0; k < spec.size(); ++k) {
    ASSERT_EQ(spec[k].size(), 6u);
    for (int f = 0; f < 6; ++f) {
      ASSERT_TRUE(spec[k][f].is_number_integer());
      const int idx = spec[k][f].get<int>();
      ASSERT_GE(idx, 0);
      ASSERT_LT(idx, static_cast<int>(images.size()));
      EXPECT_EQ(images[idx].at("uri"), levels[k].face_uris[f]);
    }
  }

  // The scene references the light, or no loader applies it.
  EXPECT_EQ(j.at("scene").get<int>(), 0);
  EXPECT_EQ(j.at("scenes")[0].at("extensions").at("EXT_lights_image_based").at("light").get<int>(), 0);

  const auto& ex = j.at("extras");
  for (const char* key : {"coefficients", "frame", "faces", "images", "rotation", "intensity"})
    EXPECT_TRUE(ex.at(key).is_string()) << key;
  EXPECT_NE(ex.at("faces").get<std::string>().find("NOT"), std::string::npos);
  EXPECT_NE(ex.at("images").get<std::string>().find("RGBD"), std::string::npos);
  EXPECT_GE(ex.at("sources").size(), 2u);
  EXPECT_TRUE(ex.at("warnings").empty());
}

TEST(GltfLight, SignFlipsExactlyTheOddMTerms) {
  const Sh9Rgb e = distinctCoeffs();
  const Sh9Rgb b = toBabylonShSigns(e);
  for (int i = 0; i < 9; ++i) {
    const bool flipped = i == 1 || i == 3 || i == 5 || i == 7;  // Y1-1, Y11, Y2-1, Y21
    for (int c = 0; c < 3; ++c) EXPECT_EQ(b[i][c], flipped ? -e[i][c] : e[i][c]) << i;
  }
  EXPECT_EQ(toBabylonShSigns(b), e);
  // The document carries exactly these, no scaling.
  const ordered_json doc = gltfLightJson("x", e, 16, threeLevels());
  const auto& coeffs = doc["extensions"]["EXT_lights_image_based"]["lights"][0]["irradianceCoefficients"];
  for (int i = 0; i < 9; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(coeffs[i][c].get<double>(), b[i][c]);
  // Babylon's constants differ from docs/conventions.md's in sign exactly there, and agree in magnitude.
  const std::array<double, 9> ours = shOurs({1, 1, 1});  // x = y = z = 1: the constants times the polynomials
  const double poly[9] = {1, 1, 1, 1, 1, 1, 2, 1, 0};
  for (int i = 0; i < 9; ++i) {
    if (poly[i] == 0) continue;
    const double k = ours[i] / poly[i];
    EXPECT_NEAR(std::fabs(kBabylonK[i]), k, 1e-6) << i;
    EXPECT_EQ(kBabylonK[i] < 0, i == 1 || i == 3 || i == 5 || i == 7) << i;
  }
}

TEST(GltfLight, BabylonEvaluationMatchesOurIrradiance) {
  const Vec3 d = glm::normalize(Vec3(0.3, 0.8, 0.52));
  const std::array<double, 3> phi = {1.0, 0.5, 0.25};
  const Sh9Rgb e = directionalE(d, phi);
  const double intensity = 2.0;
  const ordered_json doc = ordered_json::parse(gltfLightJson("sun", e, 64, threeLevels(), intensity).dump());
  const auto& coeffs = doc["extensions"]["EXT_lights_image_based"]["lights"][0]["irradianceCoefficients"];
  for (Vec3 n : kNormals) {
    n = glm::normalize(n);
    const auto ours = evalOurs(e, n);
    const auto babylon = evalBabylon(coeffs, intensity, n);
    // Closed form of the SH9 irradiance of a directional light: sum_l A_l (2l+1)/(4 pi) P_l(n.d) phi / pi.
    const double t = glm::dot(n, d);
    const double closed = (kPi * 1 + 2 * kPi / 3 * 3 * t + kPi / 4 * 5 * 0.5 * (3 * t * t - 1)) / (4 * kPi) / kPi;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(babylon[c], intensity * ours[c], 1e-12);
      EXPECT_NEAR(ours[c], closed * phi[c], 1e-12);
    }
  }
  // Without the sign change Babylon would light the wrong side: at n = d the result drops.
  ordered_json unflipped = ordered_json::array();
  for (const auto& c : e) unflipped.push_back({c[0], c[1], c[2]});
  EXPECT_LT(evalBabylon(unflipped, 1.0, d)[0], evalOurs(e, d)[0] - 0.01);
}

TEST(GltfLight, BabylonCubeFrameIsOurs) {
  // cubemapToSphericalPolynomial.ts _FileFaces: normal, world axis of file x (right), of file y (down).
  const Vec3 table[6][3] = {{{1, 0, 0}, {0, 0, -1}, {0, -1, 0}},  {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}},
                            {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},    {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}},
                            {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}},   {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}}};
  for (int f = 0; f < 6; ++f)
    for (double u : {-0.75, 0.25})
      for (double v : {-0.25, 0.75}) {
        const Vec3 babylon = table[f][0] + u * table[f][1] + v * table[f][2];
        const Vec3 ours = cubeDirection(f, u, v);
        EXPECT_EQ(babylon.x, ours.x);
        EXPECT_EQ(babylon.y, ours.y);
        EXPECT_EQ(babylon.z, ours.z);
      }
}

TEST(GltfLight, MirrorXForSpecFlippedFaces) {
  const Sh9Rgb e = distinctCoeffs();
  const Sh9Rgb m = mirrorShX(e);
  for (int i = 0; i < 9; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(m[i][c], (i == 3 || i == 4 || i == 7) ? -e[i][c] : e[i][c]);
  EXPECT_EQ(mirrorShX(m), e);
  // Net change against the manifest for mirrored faces: entries 1, 4, 5.
  const Sh9Rgb net = toBabylonShSigns(mirrorShX(e));
  for (int i = 0; i < 9; ++i) EXPECT_EQ(net[i][0], (i == 1 || i == 4 || i == 5) ? -e[i][0] : e[i][0]) << i;
  // Babylon puts a glTF direction n at (-x, y, z); the mirrored coefficients there give our irradiance at n.
  const Sh9Rgb sun = directionalE(glm::normalize(Vec3(0.3, 0.8, 0.52)), {1, 1, 1});
  ordered_json coeffs = ordered_json::array();
  for (const auto& c : toBabylonShSigns(mirrorShX(sun))) coeffs.push_back({c[0], c[1], c[2]});
  for (Vec3 n : kNormals) {
    n = glm::normalize(n);
    EXPECT_NEAR(evalBabylon(coeffs, 1.0, {-n.x, n.y, n.z})[0], evalOurs(sun, n)[0], 1e-12);
  }
}

TEST(GltfLight, RotationQuaternionIsRotateY) {
  for (double yaw : {90.0, 30.0, 135.0}) {
    const ordered_json doc = gltfLightJson("r", distinctCoeffs(), 16, threeLevels(), 1.0, yaw);
    const auto& q = doc["extensions"]["EXT_lights_image_based"]["lights"][0]["rotation"];
    const double qx = q[0], qy = q[1], qz = q[2], qw = q[3];
    EXPECT_NEAR(qx * qx + qy * qy + qz * qz + qw * qw, 1.0, 1e-12);
    // glTF's [x, y, z, w] as a GLM quaternion (its constructor takes w first), applied to v = (0.2, 0.5, 0.84).
    const Vec3 v = {0.2, 0.5, 0.84};
    const Vec3 r = glm::dquat(qw, qx, qy, qz) * v;
    const Vec3 expect = rotateY(v, yaw);
    EXPECT_NEAR(r.x, expect.x, 1e-12);
    EXPECT_NEAR(r.y, expect.y, 1e-12);
    EXPECT_NEAR(r.z, expect.z, 1e-12);
    EXPECT_TRUE(doc["extras"]["warnings"].empty());
  }
  // A negative turn (270 wraps to -90) needs a negative component, which the schema's [0, 1] range flags.
  const ordered_json neg = gltfLightJson("r", distinctCoeffs(), 16, threeLevels(), 1.0, 270.0);
  EXPECT_NEAR(neg["extras"]["yaw_deg"].get<double>(), -90.0, 1e-12);
  EXPECT_LT(neg["extensions"]["EXT_lights_image_based"]["lights"][0]["rotation"][1].get<double>(), 0.0);
  EXPECT_EQ(neg["extras"]["warnings"].size(), 1u);
}

TEST(GltfLight, RejectsMalformedInputAndWarnsOnSize) {
  const Sh9Rgb e = distinctCoeffs();
  EXPECT_THROW(gltfLightJson("x", e, 16, {}), std::invalid_argument);
  auto five = threeLevels();
  five[1].face_uris.pop_back();
  EXPECT_THROW(gltfLightJson("x", e, 16, five), std::invalid_argument);
  EXPECT_THROW(gltfLightJson("x", e, 0, threeLevels()), std::invalid_argument);
  Sh9Rgb bad = e;
  bad[4][1] = std::nan("");
  EXPECT_THROW(gltfLightJson("x", bad, 16, threeLevels()), std::invalid_argument);
  EXPECT_THROW(gltfLightJson("x", e, 16, threeLevels(), INFINITY), std::invalid_argument);
  // Not a power of two, and more levels than a 2 x 2 chain holds: written, with warnings.
  const ordered_json odd = gltfLightJson("x", e, 24, threeLevels());
  EXPECT_EQ(odd["extras"]["warnings"].size(), 1u);
  const ordered_json tiny = gltfLightJson("x", e, 2, threeLevels());
  EXPECT_EQ(tiny["extras"]["warnings"].size(), 1u);
}
