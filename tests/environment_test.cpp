// host/stages/environment.cpp: the one resolution of a job's input that bake, chart and verify share: the cube size and
// its rule (the 4096 clamp included), the input cube kept unless turned, the file's yaw convention, sanitising,
// and the black-map warning. Verify and bake agreeing on a cube input end to end: tests/cube_input_test.cpp.
#include <gtest/gtest.h>

#include "core/conventions.h"
#include "stages/environment.h"
#include "io/exr_writer.h"
#include "stages/specular.h"
#include "test_support.h"

using namespace envbake;
using namespace envbake::test;

namespace {

InputSpec fileInput(const std::string& name) {
  InputSpec in;
  in.path = dataMap(name);
  return in;
}

bool hasWarning(const Environment& env, const std::string& part) {
  for (const std::string& w : env.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(Environment, AnEquirectGetsTheCubeSizeOfItsWidth) {
  const Environment env = resolveEnvironment(nullptr, fileInput("venice_sunset_512.hdr"), 0, 0);
  EXPECT_EQ(env.image.width, 512);
  EXPECT_EQ(env.cube_size, autoCubeSize(512));
  EXPECT_EQ(env.cube_size, 128);  // 512 / pi = 163
  EXPECT_EQ(env.cube_size_rule, CubeSizeRule::SourceWidth);
  EXPECT_EQ(env.inputCube(), nullptr);
  const Environment asked = resolveEnvironment(nullptr, fileInput("venice_sunset_512.hdr"), 0, 32);
  EXPECT_EQ(asked.cube_size, 32);
  EXPECT_EQ(asked.cube_size_rule, CubeSizeRule::Requested);
}

TEST(Environment, ACubeInputIsKeptUnlessTurned) {
  const Environment env = resolveEnvironment(nullptr, fileInput("StageEnvCube_64.exr"), 0, 0);
  ASSERT_NE(env.inputCube(), nullptr);
  EXPECT_EQ(env.cube.size, 64);
  EXPECT_EQ(env.cube_size, 64);
  EXPECT_EQ(env.cube_size_rule, CubeSizeRule::InputCube);
  EXPECT_EQ(env.image.width, 4 * 64);  // the equirect that the CDFs read
  const Environment turned = resolveEnvironment(nullptr, fileInput("StageEnvCube_64.exr"), 30, 0);
  EXPECT_EQ(turned.inputCube(), nullptr);
  EXPECT_EQ(turned.cube_size, 64);  // still the input cube's face size
  EXPECT_TRUE(hasWarning(turned, "rotation_deg turns a cube input"));
}

TEST(Environment, ACubeInputOfAnyFaceSizeGetsAPowerOfTwo) {
  const auto dir = scratchFolder("env_faces_96");
  CubeMap cube(96);
  for (float& v : cube.rgb) v = 0.5f;
  for (int f = 0; f < 6; ++f)
    writeExrRgb((dir / ("c_" + std::string(faceFileSuffix(f)) + ".exr")).string(), 96, 96, cube.at(f, 0, 0), {});
  InputSpec in;
  in.path = (dir / "c_{face}.exr").string();
  const Environment env = resolveEnvironment(nullptr, in, 0, 0);
  EXPECT_EQ(env.cube.size, 96);
  EXPECT_EQ(env.cube_size, 64);  // not above the input, and a power of two the pyramid can halve down to 1
  EXPECT_NE(cubeSizeRuleText(env).find("(96)"), std::string::npos);
}

TEST(Environment, TheFileConventionAndTheRotationAddUp) {
  const Environment env = resolveEnvironment(nullptr, fileInput("KernerEnvLatLong_512.exr"), 30, 0);
  EXPECT_EQ(env.file_yaw_deg, -90.0);  // OpenEXR latlong
  EXPECT_EQ(env.image.yaw_deg, -60.0);
}

TEST(Environment, ABlackProceduralMapIsSanitisedAndWarned) {
  InputSpec in;
  in.is_procedural = true;
  in.procedural.kind = ProceduralKind::Constant;
  in.procedural.width = 16;
  in.procedural.value = {0, 0, 0};
  const Environment env = resolveEnvironment(&runtime(), in, 0, 0);
  EXPECT_EQ(env.stats.max_luminance, 0);
  EXPECT_TRUE(hasWarning(env, "the environment is black"));
  EXPECT_EQ(env.cube_size_rule, CubeSizeRule::SourceWidth);
  EXPECT_THROW(resolveEnvironment(nullptr, in, 0, 0), std::exception);  // a procedural input needs a device
}

TEST(Environment, TheNegativeTexelsOfAMapAreCounted) {
  const Environment env = resolveEnvironment(nullptr, fileInput("blender_world_forest_512.exr"), 0, 0);
  EXPECT_GT(env.counts.negative_texels, 0u);
  EXPECT_GE(env.stats.min_luminance, 0.0);
}
