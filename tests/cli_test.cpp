// The envbake executable end to end: exit codes, messages, a failing job in a batch, the half clamp.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

using envbake::test::CommandResult;
CommandResult run(const std::string& args) { return envbake::test::runEnvbake(args); }

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("envbake_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

json manifest(const fs::path& p) {
  std::ifstream f(p);
  return json::parse(f);
}

}  // namespace

TEST(Cli, VersionAndHelp) {
  CommandResult v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.output.find("envbake " ENVBAKE_VERSION " (commit "), std::string::npos) << v.output;
  for (const char* cmd : {"--help", "bake --help", "info --help", "devices --help"}) {
    CommandResult h = run(cmd);
    EXPECT_EQ(h.code, 0) << cmd;
    EXPECT_NE(h.output.find("Usage"), std::string::npos) << cmd << ": " << h.output;
  }
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("bake").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST(Cli, InvalidJobFileExitsTwoNamingTheKey) {
  const fs::path d = scratch("invalid");
  write(d / "job.yaml", "jobs:\n  - name: a\n    input: {procedural: sky}\n    cube_sise: 64\n");
  CommandResult r = run("bake " + (d / "job.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("job.yaml:4:5: jobs[0].cube_sise: unknown key (did you mean 'cube_size'?)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
  // Wrong type, missing input file.
  write(d / "job2.yaml", "jobs:\n  - name: a\n    input: missing.hdr\n    rotation_deg: [1]\n");
  r = run("bake " + (d / "job2.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("jobs[0].input: file not found: " + (d / "missing.hdr").string()), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("jobs[0].rotation_deg: expected a number"), std::string::npos) << r.output;
}

TEST(Cli, AFailingJobDoesNotStopTheBatch) {
  const fs::path d = scratch("batch");
  write(d / "broken.hdr", "#?RADIANCE\nthis is not an image\n");
  write(d / "job.yaml",
        "output_dir: baked\njobs:\n"
        "  - name: first\n    input: broken.hdr\n    cube_size: 8\n"
        "  - name: second\n    input: {procedural: sky, width: 64}\n    cube_size: 8\n");
  CommandResult r = run("bake " + (d / "job.yaml").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("job first failed: " + (d / "broken.hdr").string()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "baked" / "first" / "manifest.json"));
  ASSERT_TRUE(fs::exists(d / "baked" / "second" / "manifest.json")) << r.output;
  const json m = manifest(d / "baked" / "second" / "manifest.json");
  EXPECT_EQ(m["files"].size(), 23u);  // 6 specular faces, 6 irradiance faces, sh9.txt, the DFG LUT twice, glTF + 6 faces, preview
  for (auto& f : m["files"]) EXPECT_TRUE(fs::exists(d / "baked" / "second" / f["path"].get<std::string>()));
}

TEST(Cli, SunAboveHalfMaxIsClampedAndWarnedNeverInf) {
  const fs::path d = scratch("halfmax");
  write(d / "job.yaml",
        "output_dir: .\njobs:\n  - name: sun\n    input: {procedural: point, width: 64, value: 1.0e7,"
        " elevation_deg: 10, azimuth_deg: 20}\n    cube_size: 16\n"
        "  - name: sunfloat\n    input: {procedural: point, width: 64, value: 1.0e7,"
        " elevation_deg: 10, azimuth_deg: 20}\n    cube_size: 16\n    formats: [{format: exr, pixel: float}]\n");
  CommandResult r = run("bake " + (d / "job.yaml").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const json m = manifest(d / "sun" / "manifest.json");
  bool warned = false;
  for (auto& w : m["warnings"]) warned |= w.get<std::string>().find("clamped to 65504") != std::string::npos;
  EXPECT_TRUE(warned) << m["warnings"].dump();
  float maxHalf = 0, maxFloat = 0;
  for (auto [job, maxv] : {std::pair{"sun", &maxHalf}, {"sunfloat", &maxFloat}}) {
    const json jm = manifest(d / job / "manifest.json");
    ASSERT_EQ(jm["files"].size(), 35u);  // cube 16: levels 16 and 8, irradiance, the DFG LUT, glTF + 12 faces, preview
    for (auto& f : jm["files"]) {
      if (f["product"] != "specular") continue;
      auto in = OIIO::ImageInput::open((d / job / f["path"].get<std::string>()).string());
      ASSERT_TRUE(in);
      std::vector<float> px(size_t(in->spec().width) * in->spec().height * 3);
      in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, px.data());
      for (float v : px) {
        ASSERT_TRUE(std::isfinite(v)) << f["path"];
        *maxv = std::max(*maxv, v);
      }
    }
  }
  EXPECT_EQ(maxHalf, 65504.0f);
  EXPECT_GT(maxFloat, 65504.0f);
}

TEST(Cli, ManifestHasWhatTheConventionsAsk) {
  const fs::path d = scratch("manifest");
  write(d / "job.yaml", "output_dir: o\njobs:\n  - name: m\n    input: " ENVBAKE_SOURCE_DIR
                        "/tests/data/potsdamer_platz_512.hdr\n    cube_size: 32\n    rotation_deg: 15\n");
  CommandResult r = run("bake --device cpu " + (d / "job.yaml").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const json m = manifest(d / "o" / "m" / "manifest.json");
  EXPECT_EQ(m["format_version"], 1);
  EXPECT_EQ(m["envbake_version"], ENVBAKE_VERSION);
  EXPECT_EQ(m["job"]["name"], "m");
  EXPECT_EQ(m["input"]["width"], 512);
  EXPECT_EQ(m["input"]["height"], 256);
  EXPECT_EQ(m["input"]["layout"], "equirect");
  EXPECT_EQ(m["input"]["sha256"].get<std::string>().size(), 64u);
  for (const char* k : {"max_luminance", "mean_luminance", "dynamic_range_log10", "nonfinite_texels", "negative_texels"})
    EXPECT_TRUE(m["input"]["stats"].contains(k)) << k;
  EXPECT_EQ(m["device"]["type"], "cpu");
  const json& l0 = m["products"]["specular"]["levels"][0];
  EXPECT_EQ(l0["level"], 0);
  EXPECT_EQ(l0["face_size"], 32);
  EXPECT_EQ(l0["roughness"], 0.0);
  EXPECT_EQ(l0["alpha"], 0.0);
  EXPECT_LT(std::fabs(l0["error"]["energy_relative_error"].get<double>()), 1e-4);
  // cube 32 down to 8: three levels, roughness k / 2.
  const json& levels = m["products"]["specular"]["levels"];
  ASSERT_EQ(levels.size(), 3u);
  for (int k = 1; k < 3; ++k) {
    const json& l = levels[k];
    EXPECT_EQ(l["level"], k);
    EXPECT_EQ(l["face_size"], 32 >> k);
    EXPECT_DOUBLE_EQ(l["roughness"].get<double>(), k / 2.0);
    EXPECT_DOUBLE_EQ(l["alpha"].get<double>(), k * k / 4.0);
    EXPECT_TRUE(l["method"] == "fis" || l["method"] == "quadrature") << l.dump();
    EXPECT_GT(l["samples"].get<int>(), 0);
    EXPECT_GT(l["error"]["estimated_rel_rmse"].get<double>(), 0.0);
    EXPECT_LE(l["error"]["estimated_rel_rmse"].get<double>(), 0.01);
    EXPECT_FALSE(l["error"]["basis"].get<std::string>().empty());
  }
  EXPECT_TRUE(m["products"]["specular"]["bright_texels"].contains("count"));
  ASSERT_EQ(m["files"].size(), 47u);  // 3 levels x 6 faces, 6 irradiance faces and sh9.txt, the DFG LUT, glTF + 18
                                      // faces, preview
  const json& pv = m["files"][46];
  EXPECT_EQ(pv["path"], "preview.png");
  EXPECT_EQ(pv["width"], 824);
  EXPECT_GT(pv["exposure"].get<double>(), 0.0);
  EXPECT_EQ(m["files"][18]["path"], "irradiance/px.exr");
  EXPECT_EQ(m["files"][24]["path"], "irradiance/sh9.txt");
  EXPECT_EQ(m["files"][25]["path"], "dfg/dfg.exr");
  EXPECT_EQ(m["files"][26]["path"], "dfg/dfg.png");
  EXPECT_EQ(m["files"][27]["path"], "gltf_light/m0_px.png");
  EXPECT_EQ(m["files"][45]["path"], "gltf_light.gltf");
  {
    const json g = manifest(d / "o" / "m" / "gltf_light.gltf");
    const json& light = g["extensions"]["EXT_lights_image_based"]["lights"][0];
    ASSERT_EQ(light["irradianceCoefficients"].size(), 9u);
    EXPECT_EQ(light["specularImageSize"], 32);
    EXPECT_EQ(light["specularImages"].size(), 3u);
    // Y1-1 carries Babylon.js's sign: the negated E coefficient of the manifest.
    EXPECT_DOUBLE_EQ(light["irradianceCoefficients"][1][0].get<double>(),
                     -m["products"]["irradiance"]["sh9"]["irradiance"][1][0].get<double>());
  }
  const json& irr = m["products"]["irradiance"];
  EXPECT_EQ(irr["cube_size"], 32);
  ASSERT_EQ(irr["sh9"]["radiance"].size(), 9u);
  ASSERT_EQ(irr["sh9"]["irradiance"].size(), 9u);
  EXPECT_NEAR(irr["sh9"]["irradiance"][0][1].get<double>() / irr["sh9"]["radiance"][0][1].get<double>(), M_PI, 1e-9);
  EXPECT_GT(irr["sh9"]["error"]["rel_rmse"].get<double>(), 0.0);
  EXPECT_TRUE(irr["sh9"]["error"].contains("most_negative"));
  EXPECT_EQ(m["products"]["dfg"]["size"], 128);
  EXPECT_EQ(m["products"]["dfg"]["variant"], "single-scatter");
  EXPECT_TRUE(m["products"]["dfg"]["channels"].contains("R"));
  const char* faces[] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  for (int t = 0; t < 18; ++t) {
    const json& e = m["files"][t];
    EXPECT_EQ(e["face"], faces[t % 6]);
    EXPECT_EQ(e["product"], "specular");
    EXPECT_EQ(e["level"], t / 6);
    EXPECT_EQ(e["width"], 32 >> (t / 6));
    EXPECT_EQ(e["format"], "exr");
    EXPECT_EQ(e["pixel"], "half");
    EXPECT_EQ(e["encoding"], "linear");
    EXPECT_TRUE(fs::exists(d / "o" / "m" / e["path"].get<std::string>())) << e["path"];
  }
  EXPECT_TRUE(m["timings_ms"].contains("specular"));
  EXPECT_TRUE(m["warnings"].is_array());
}

TEST(Cli, PreviewOffSkipsThePreviewAndABakeWithItMakesOne) {
  const fs::path d = scratch("preview");
  write(d / "job.yaml", "output_dir: out\njobs:\n  - {name: p, input: {procedural: sky, width: 128}, cube_size: 8, "
                        "dfg: false}\n");
  CommandResult r = run("bake -q --preview off " + (d / "job.yaml").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(d / "out" / "p" / "preview.png"));
  r = run("bake --preview off " + (d / "job.yaml").string());
  EXPECT_NE(r.output.find("skipped"), std::string::npos) << r.output;
  r = run("bake " + (d / "job.yaml").string());  // the preview is wanted now: the job runs again
  EXPECT_NE(r.output.find("no preview.png yet"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(d / "out" / "p" / "preview.png"));
  EXPECT_EQ(run("bake --preview maybe " + (d / "job.yaml").string()).code, 2);
}

TEST(Cli, TwoFormatsThatWriteTheSameFilesAreRejected) {
  const fs::path d = scratch("sameformat");
  write(d / "job.yaml", "jobs:\n  - name: a\n    input: {procedural: sky}\n    formats:\n"
                        "      - {format: png, preset: karis}\n      - {format: png, encoding: rgbd}\n");
  const CommandResult r = run("check " + (d / "job.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("jobs[0].formats[1]: writes specular/m0_px.png, as jobs[0].formats[0] does"), std::string::npos)
      << r.output;
}

TEST(Cli, InfoAndDevices) {
  CommandResult r = run("info " ENVBAKE_SOURCE_DIR "/tests/data/blender_world_forest_512.exr");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("512x256"), std::string::npos);
  EXPECT_NE(r.output.find("negative texels:     35"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dynamic range"), std::string::npos);
  EXPECT_EQ(run("info /no/such/file.hdr").code, 1);
  CommandResult dv = run("devices");
  EXPECT_EQ(dv.code, 0);
  EXPECT_NE(dv.output.find("compute units"), std::string::npos);
  const fs::path d = scratch("baddevice");
  write(d / "job.yaml", "jobs:\n  - name: a\n    input: {procedural: sky, width: 16}\n    cube_size: 4\n");
  CommandResult bad = run("bake --device nosuch:3 " + (d / "job.yaml").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.output.find("no OpenCL device matches 'nosuch:3'"), std::string::npos) << bad.output;
}

// The README's "Bake your own map" job file, as a newcomer would use it: beside a map named studio.hdr, baked with
// `bake --out`, then verified.
TEST(Cli, ReadmeOwnMapExampleBakesAndVerifies) {
  std::ifstream readme(ENVBAKE_SOURCE_DIR "/README.md");
  std::string line, yaml;
  bool inSection = false, inBlock = false;
  while (std::getline(readme, line)) {
    if (line.rfind("## ", 0) == 0) inSection = line == "## Bake your own map";
    if (!inSection) continue;
    if (line == "```yaml") inBlock = true;
    else if (inBlock && line == "```") break;
    else if (inBlock) yaml += line + "\n";
  }
  ASSERT_FALSE(yaml.empty()) << "README.md has no yaml block under \"## Bake your own map\"";
  const fs::path d = scratch("readme");
  write(d / "studio.yaml", yaml);
  fs::copy_file(envbake::test::dataMap("venice_sunset_512.hdr"), d / "studio.hdr");
  const CommandResult r = run("bake -q --out " + (d / "elsewhere").string() + " " + (d / "studio.yaml").string());
  ASSERT_EQ(r.code, 0) << yaml << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
  const CommandResult v = run("verify -q " + (d / "elsewhere" / "studio").string());
  EXPECT_EQ(v.code, 0) << v.output;
}

// gltf_light.gltf writes its own RGBD PNG faces, whatever formats the job writes.
TEST(Cli, GltfLightWritesItsOwnFacesWhateverTheFormats) {
  const fs::path d = scratch("gltf_faces");
  write(d / "job.yaml",
        "output_dir: .\njobs:\n"
        "  - name: png\n    input: {procedural: sky, width: 64}\n    cube_size: 8\n    dfg: false\n"
        "    formats: [{format: png, preset: babylon}, {format: exr, layout: equirect}]\n"
        "  - name: strip\n    input: {procedural: sky, width: 64}\n    cube_size: 8\n    dfg: false\n"
        "    formats: [{format: exr, layout: strip}]\n");
  const CommandResult r = run("bake -q --preview off " + (d / "job.yaml").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* job : {"png", "strip"}) {
    const json light = manifest(d / job / "gltf_light.gltf");
    const std::string first = light["images"][0]["uri"];
    EXPECT_EQ(first, "gltf_light/m0_px.png") << job;
    EXPECT_TRUE(fs::exists(d / job / first)) << job;
  }
}

// gltf_light: false leaves the light out (its .gltf, its PNGs and their manifest entries); the other products stay.
TEST(Cli, GltfLightFalseWritesNoLight) {
  const fs::path d = scratch("gltf_off");
  write(d / "job.yaml",
        "output_dir: .\njobs:\n"
        "  - name: off\n    input: {procedural: sky, width: 64}\n    cube_size: 8\n    dfg: false\n    gltf_light: false\n");
  const CommandResult r = run("bake -q --preview off " + (d / "job.yaml").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(d / "off" / "gltf_light.gltf"));
  EXPECT_FALSE(fs::exists(d / "off" / "gltf_light"));
  const json m = manifest(d / "off" / "manifest.json");
  for (const json& f : m["files"]) EXPECT_EQ(std::string(f["path"]).find("gltf_light"), std::string::npos) << f["path"];
  EXPECT_TRUE(m["products"].contains("specular") && m["products"].contains("irradiance"));
  EXPECT_FALSE(m["products"].contains("gltf_light"));
}
