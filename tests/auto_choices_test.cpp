// What `auto` chose, as a bake's manifest records it: cube_size by content, irradiance.form, a container's pixel, and
// the bytes of every file. Each check bakes through the executable and reads the manifest back.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace envbake {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// An overcast sky (no sun, the ground as bright as the horizon) or the same sky with a sun, 512 x 256 (cap 128).
std::string sky(bool sun) {
  return std::string("{procedural: sky, width: 512, zenith: [0.6, 0.62, 0.66], horizon: [1, 1, 1], ground: [1, 1, 1], "
                     "sun_radiance: ") +
         (sun ? "[50000, 50000, 50000]}" : "[0, 0, 0]}");
}

json bakeOne(const std::string& folder, const std::string& input, const std::string& extra) {
  const fs::path d = test::scratchFolder(folder);
  std::ofstream(d / "job.yaml") << "output_dir: out\njobs:\n  - name: j\n    input: " << input << "\n" << extra;
  const test::CommandResult r = test::runEnvbake("bake -q " + (d / "job.yaml").string());
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream in(d / "out" / "j" / "manifest.json");
  return json::parse(in);
}

TEST(AutoChoices, AnOvercastSkyGetsASmallerCubeAndSh9AloneWhereASunSkyKeepsTheCapAndTheCube) {
  const std::string extra = "    irradiance: {form: auto}\n";
  const json soft = bakeOne("auto_soft", sky(false), extra), sunny = bakeOne("auto_sun", sky(true), extra);
  const json& cs = soft["products"]["specular"]["cube_size"];
  EXPECT_EQ(cs["face_size"], 64);
  EXPECT_EQ(cs["by_content"]["cap"], 128);
  EXPECT_EQ(soft["products"]["specular"]["level_count"], 5);  // the cap's count, down to 4^2
  EXPECT_EQ(sunny["products"]["specular"]["cube_size"]["face_size"], 128);
  EXPECT_EQ(soft["products"]["irradiance"]["form"]["written"], "sh9");
  EXPECT_EQ(sunny["products"]["irradiance"]["form"]["written"], "cube");
  for (const json& f : soft["files"]) EXPECT_NE(f.value("path", ""), "irradiance/px.exr");
  // bytes: every file's size, summed per product and in all
  std::uint64_t sum = 0;
  for (const json& f : soft["files"]) sum += f["bytes"].get<std::uint64_t>();
  EXPECT_EQ(soft["bytes"]["total"].get<std::uint64_t>(), sum);
  EXPECT_LT(soft["bytes"]["total"].get<std::uint64_t>(), sunny["bytes"]["total"].get<std::uint64_t>());
}

TEST(AutoChoices, AGivenCubeSizeIsNotSearched) {
  const json m = bakeOne("auto_given", sky(false), "    cube_size: 128\n");
  EXPECT_EQ(m["products"]["specular"]["cube_size"]["face_size"], 128);
  EXPECT_FALSE(m["products"]["specular"]["cube_size"].contains("by_content"));
  EXPECT_EQ(m["products"]["irradiance"]["form"]["written"], "both");
}

// pixel: auto keeps the fewest bytes that store every level within a quarter of the target: BC6H for the soft sky,
// float for a sun above half-float's range, and the manifest lists every pixel it tried.
TEST(AutoChoices, AContainersPixelIsTheLeanestWithinItsShareOfTheTarget) {
  const std::string ktx = "    cube_size: 32\n    formats: [{format: ktx2, pixel: auto}]\n";
  const json soft = bakeOne("auto_pixel_soft", sky(false), ktx);
  const json bright = bakeOne("auto_pixel_sun", "{procedural: point, width: 256, value: [1e6, 1e6, 1e6]}", ktx);
  auto specular = [](const json& m) {
    for (const json& f : m["files"])
      if (f.value("path", "") == "specular.ktx2") return f;
    return json();
  };
  const json s = specular(soft), b = specular(bright);
  ASSERT_TRUE(s.contains("pixel_choice"));
  EXPECT_EQ(s["pixel"], "bc6h");
  EXPECT_LE(s["pixel_choice"]["trials"][0]["worst_level_rel_rmse"].get<double>(), 0.0025);
  EXPECT_EQ(b["pixel"], "float");
  EXPECT_EQ(b["pixel_choice"]["trials"].size(), 5u);  // bc6h, rgb9e5, b10g11r11, half, float
  for (const json& t : b["pixel_choice"]["trials"])
    if (t["pixel"] != "float") EXPECT_GT(t["worst_level_rel_rmse"].get<double>(), 0.0025) << t["pixel"];
}

// format: auto keeps one encoding per product, the fewest bytes whose every level is within a quarter of the target:
// a PNG for the soft sky, an EXR for the sun sky, and the manifest lists every encoding it tried. The files it
// wrote are that format's, and verify passes them.
TEST(AutoChoices, FormatAutoIsTheLeanestEncodingWithinItsShareOfTheTarget) {
  const std::string formats = "    cube_size: 32\n    formats: [{format: auto}]\n";
  const json soft = bakeOne("auto_format_soft", sky(false), formats);
  const json sunny = bakeOne("auto_format_sun", sky(true), formats);
  for (const json* m : {&soft, &sunny}) {
    const json& choice = (*m)["products"]["specular"]["format_choice"].at(0);
    ASSERT_GE(choice["trials"].size(), 3u);  // float only when nothing leaner meets the limit
    const std::string chosen = choice["chosen"];
    std::uint64_t chosenBytes = 0;
    for (const json& t : choice["trials"])
      if (t["encoding"] == chosen) chosenBytes = t["bytes"].get<std::uint64_t>();
    for (const json& t : choice["trials"]) {
      if (t["encoding"] == chosen && chosen != "float") EXPECT_LE(t["worst_level_rel_rmse"].get<double>(), 0.0025);
      if (t["bytes"].get<std::uint64_t>() < chosenBytes) EXPECT_GT(t["worst_level_rel_rmse"].get<double>(), 0.0025) << t;
    }
    const std::string ext = chosen == "rgbm" || chosen == "rgbd" ? "png" : "exr";
    for (const json& f : (*m)["files"])
      if (f.value("product", "") == "specular") EXPECT_EQ(f["format"], ext) << f["path"];
    std::printf("[ measured ] format: auto chose %s (%llu bytes of specular files)\n", chosen.c_str(),
                static_cast<unsigned long long>(chosenBytes));
  }
  const std::string softChoice = soft["products"]["specular"]["format_choice"][0]["chosen"];
  EXPECT_TRUE(softChoice == "rgbm" || softChoice == "rgbd") << softChoice;
  const std::string sunChoice = sunny["products"]["specular"]["format_choice"][0]["chosen"];
  EXPECT_TRUE(sunChoice == "half" || sunChoice == "float") << sunChoice;  // the sun clips in either PNG
  for (const char* job : {"auto_format_soft", "auto_format_sun"}) {
    const fs::path dir = fs::temp_directory_path() / (std::string("envbake_") + job) / "out" / "j";
    const test::CommandResult v = test::runEnvbake("verify -q " + dir.string());
    EXPECT_EQ(v.code, 0) << v.output;
  }
}

// levels: auto drops the tail where the last level kept, read where the dropped level's texels lie, is within the
// target of it: a constant map keeps level 0 alone, a sun sky keeps every level, and the glTF light (which reads lod
// from the mip count) keeps the full chain. verify checks each dropped level read from the last one kept.
TEST(AutoChoices, LevelsAutoCutsTheTailOnlyWhereTheLastLevelStandsForIt) {
  const std::string cut = "    cube_size: 32\n    specular: {levels: auto}\n    gltf_light: false\n";
  const json flat = bakeOne("auto_levels_flat", "{procedural: constant, width: 256, value: [0.5, 0.6, 0.7]}", cut);
  const json sunny = bakeOne("auto_levels_sun", sky(true), cut);
  const json light = bakeOne("auto_levels_light", sky(false), "    cube_size: 32\n    specular: {levels: auto}\n");
  const json& f = flat["products"]["specular"];
  EXPECT_EQ(f["levels_auto"]["full_count"], 3);  // 32, 16, 8
  EXPECT_EQ(f["levels_auto"]["stored"], 1);
  EXPECT_EQ(f["level_count"], 1);
  EXPECT_EQ(f["levels_auto"]["dropped"].size(), 2u);
  for (const json& file : flat["files"]) EXPECT_NE(file.value("level", 0), 1) << file["path"];
  const json& s = sunny["products"]["specular"];
  EXPECT_EQ(s["levels_auto"]["stored"], s["levels_auto"]["full_count"]);
  EXPECT_GT(s["levels_auto"]["trials"][0]["read_error"].get<double>(), 0.01);
  EXPECT_EQ(light["products"]["specular"]["levels_auto"]["stored"], 3);
  EXPECT_NE(light["products"]["specular"]["levels_auto"]["why"].get<std::string>().find("glTF light"), std::string::npos);
  for (const char* job : {"auto_levels_flat", "auto_levels_sun"}) {
    const fs::path dir = fs::temp_directory_path() / (std::string("envbake_") + job) / "out" / "j";
    const test::CommandResult v = test::runEnvbake("verify " + dir.string());
    EXPECT_EQ(v.code, 0) << v.output;
    if (std::string(job) == "auto_levels_flat") EXPECT_NE(v.output.find("read as level 2"), std::string::npos) << v.output;
  }
}

}  // namespace
}  // namespace envbake
