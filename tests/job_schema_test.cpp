// host/batch/job_schema.cpp: keys, types, ranges and where each error points.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "batch/job_schema.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {
ParsedJobFile parse(const std::string& text) {
  return parseJobText(text, (fs::temp_directory_path() / "envbake_schema_test.yaml").string());
}
std::string allErrors(const ParsedJobFile& p) {
  std::string s;
  for (auto& e : p.errors) s += e.str() + "\n";
  return s;
}
}  // namespace

TEST(JobSchema, DefaultsOfAMinimalJob) {
  const ParsedJobFile p = parse("jobs:\n  - name: a\n    input: {procedural: sky}\n");
  ASSERT_TRUE(p.ok()) << allErrors(p);
  const Job& j = p.file.jobs.at(0);
  EXPECT_EQ(j.cube_size, 0);  // auto
  EXPECT_EQ(j.rotation_deg, 0.0);
  EXPECT_TRUE(j.specular && j.irradiance && j.dfg);
  EXPECT_FALSE(j.cdf);
  EXPECT_TRUE(j.gltf_light);
  ASSERT_EQ(j.formats.size(), 1u);
  EXPECT_EQ(j.formats[0].exr.pixel, ExrPixel::Half);
  EXPECT_EQ(j.formats[0].exr.compression, ExrCompression::Zip);
  EXPECT_EQ(p.file.device, "auto");
  EXPECT_EQ(fs::path(p.file.output_dir).filename(), "out");
}

TEST(JobSchema, UnknownKeyNamesLineColumnAndSuggestion) {
  const ParsedJobFile p = parse("jobs:\n  - name: a\n    input: {procedural: sky}\n    cube_sise: 64\n");
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_EQ(p.errors[0].line, 4);
  EXPECT_EQ(p.errors[0].column, 5);
  EXPECT_EQ(p.errors[0].key, "jobs[0].cube_sise");
  EXPECT_NE(p.errors[0].message.find("did you mean 'cube_size'"), std::string::npos) << p.errors[0].message;
}

TEST(JobSchema, WrongTypesAndRangesAreAllReported) {
  const ParsedJobFile p = parse(
      "jobs:\n"
      "  - name: a\n"
      "    input: {procedural: sky, sun_radiance: [1, 2], width: 33}\n"
      "    cube_size: 100\n"
      "    rotation_deg: left\n"
      "    specular: 3\n"
      "    formats: [{format: tga}, {format: exr, pixel: double}]\n");
  const std::string all = allErrors(p);
  EXPECT_EQ(p.errors.size(), 7u) << all;
  EXPECT_NE(all.find("jobs[0].input.sun_radiance: expected a number or [r, g, b]"), std::string::npos) << all;
  EXPECT_NE(all.find("jobs[0].input.width: must be even"), std::string::npos) << all;
  EXPECT_NE(all.find("jobs[0].cube_size: 100 is not a power of two"), std::string::npos) << all;
  EXPECT_NE(all.find("jobs[0].rotation_deg: expected a number, got 'left'"), std::string::npos) << all;
  EXPECT_NE(all.find("jobs[0].specular: expected false or a map"), std::string::npos) << all;
  EXPECT_NE(all.find("jobs[0].formats[0].format: 'tga' is not one of exr png hdr"), std::string::npos) << all;
  EXPECT_NE(all.find("jobs[0].formats[1].pixel: 'double' is not one of half float"), std::string::npos) << all;
}

TEST(JobSchema, MissingKeysInputsAndDuplicateNames) {
  const ParsedJobFile p = parse(
      "output_dir: x\n"
      "jobs:\n"
      "  - name: a\n"
      "    input: no/such/map.hdr\n"
      "  - name: a\n"
      "    input: {procedural: sky}\n"
      "  - input: {procedural: constant}\n"
      "  - name: ../escape\n"
      "    input: {procedural: point}\n");
  const std::string all = allErrors(p);
  EXPECT_NE(all.find("jobs[0].input: file not found"), std::string::npos) << all;
  EXPECT_NE(all.find(":5:11: jobs[1].name: duplicate job name 'a'"), std::string::npos) << all;
  EXPECT_NE(all.find("jobs[2].name: missing"), std::string::npos) << all;
  EXPECT_NE(all.find("jobs[3].name: '../escape' must match"), std::string::npos) << all;
}

TEST(JobSchema, ProductBlocksAndPaths) {
  const fs::path dir = fs::temp_directory_path() / "envbake_schema_paths";
  fs::create_directories(dir / "maps");
  std::ofstream(dir / "maps" / "a.hdr") << "x";
  const std::string file = (dir / "job.yaml").string();
  std::ofstream(file) << "output_dir: baked\ndevice: cpu\njobs:\n  - name: a\n    input: maps/a.hdr\n"
                         "    irradiance: false\n    cdf: {}\n";
  const ParsedJobFile p = parseJobFile(file);
  ASSERT_TRUE(p.ok()) << allErrors(p);
  EXPECT_EQ(p.file.output_dir, (dir / "baked").string());
  EXPECT_EQ(p.file.device, "cpu");
  EXPECT_EQ(p.file.jobs[0].input.path, (dir / "maps" / "a.hdr").string());
  EXPECT_FALSE(p.file.jobs[0].irradiance);
  EXPECT_TRUE(p.file.jobs[0].cdf);
}

TEST(JobSchema, EmptyFormatsListIsAnError) {
  const ParsedJobFile p = parse("jobs:\n  - name: a\n    input: {procedural: sky}\n    formats: []\n");
  ASSERT_EQ(p.errors.size(), 1u) << allErrors(p);
  EXPECT_EQ(p.errors[0].key, "jobs[0].formats");
}

TEST(JobSchema, YamlSyntaxErrorHasAPosition) {
  const ParsedJobFile p = parse("jobs:\n  - name: [unclosed\n");
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_GT(p.errors[0].line, 0);
  EXPECT_NE(p.errors[0].message.find("YAML syntax"), std::string::npos);
}

TEST(JobSchema, ClosestKey) {
  EXPECT_EQ(closestKey("rotaton_deg", {"rotation_deg", "cube_size"}), "rotation_deg");
  EXPECT_EQ(closestKey("zzz", {"rotation_deg", "cube_size"}), "");
}

TEST(JobSchema, TheGltfLightIsAProductThatCanBeLeftOut) {
  const ParsedJobFile off = parse("jobs:\n  - name: a\n    input: {procedural: sky}\n    gltf_light: false\n");
  ASSERT_TRUE(off.ok()) << allErrors(off);
  EXPECT_FALSE(off.file.jobs.at(0).gltf_light);
  const ParsedJobFile bad = parse("jobs:\n  - name: a\n    input: {procedural: sky}\n    gltf_light: {size: 3}\n");
  ASSERT_EQ(bad.errors.size(), 1u);
  EXPECT_EQ(bad.errors[0].key, "jobs[0].gltf_light.size");
}

TEST(JobSchema, TheAutoChoicesOfIrradianceFormAndContainerPixel) {
  const ParsedJobFile p = parse(
      "jobs:\n  - name: a\n    input: {procedural: sky}\n    irradiance: {form: auto}\n"
      "    formats: [{format: ktx2, pixel: auto}, {format: dds, pixel: bc6h}]\n");
  ASSERT_TRUE(p.ok()) << allErrors(p);
  const Job& j = p.file.jobs.at(0);
  EXPECT_EQ(j.irradiance_settings.form, IrradianceForm::Auto);
  EXPECT_TRUE(j.formats.at(0).container.pixel_auto);
  EXPECT_FALSE(j.formats.at(1).container.pixel_auto);
  EXPECT_EQ(j.formats.at(1).container.pixel, GpuPixel::Bc6h);
  EXPECT_EQ(parse("jobs:\n  - name: a\n    input: {procedural: sky}\n").file.jobs.at(0).irradiance_settings.form,
            IrradianceForm::Both);
  const ParsedJobFile bad = parse("jobs:\n  - name: a\n    input: {procedural: sky}\n    irradiance: {form: sh}\n");
  EXPECT_NE(allErrors(bad).find("jobs[0].irradiance.form: 'sh' is not one of both auto sh9 cube"), std::string::npos)
      << allErrors(bad);
}

TEST(JobSchema, FormatAutoChoosesAmongEncodings) {
  const ParsedJobFile p = parse(
      "jobs:\n  - name: a\n    input: {procedural: sky}\n"
      "    formats: [{format: auto}, {format: auto, among: [rgbd, float], path: 'b/{product}{level}_{face}.{ext}'}]\n");
  ASSERT_TRUE(p.ok()) << allErrors(p);
  const Job& j = p.file.jobs.at(0);
  EXPECT_EQ(j.formats.at(0).auto_among,
            (std::vector<StoredEncoding>{StoredEncoding::Rgbm, StoredEncoding::Rgbd, StoredEncoding::Half,
                                         StoredEncoding::Float}));
  EXPECT_EQ(j.formats.at(1).auto_among, (std::vector<StoredEncoding>{StoredEncoding::Rgbd, StoredEncoding::Float}));
  // a key of another format, an unknown encoding, an empty list, an engine, and a name an exr entry also writes
  for (const auto& [entry, message] : std::vector<std::pair<std::string, std::string>>{
           {"{format: auto, pixel: half}", "jobs[0].formats[0].pixel"},
           {"{format: auto, among: [rgbe]}", "jobs[0].formats[0].among[0]: 'rgbe' is not one of rgbm rgbd half float"},
           {"{format: auto, among: []}", "jobs[0].formats[0].among: expected a non-empty list"},
           {"{format: auto, engine: filament}", "jobs[0].formats[0]"},
           {"{format: auto}, {format: exr}", "jobs[0].formats[1]"}}) {
    const ParsedJobFile bad =
        parse("jobs:\n  - name: a\n    input: {procedural: sky}\n    formats: [" + entry + "]\n");
    EXPECT_NE(allErrors(bad).find(message), std::string::npos) << entry << ": " << allErrors(bad);
  }
}

TEST(JobSchema, LevelsAuto) {
  const ParsedJobFile p = parse("jobs:\n  - name: a\n    input: {procedural: sky}\n    specular: {levels: auto}\n");
  ASSERT_TRUE(p.ok()) << allErrors(p);
  EXPECT_TRUE(p.file.jobs.at(0).specular_settings.levels_auto);
  EXPECT_EQ(p.file.jobs.at(0).specular_settings.levels, 0);  // the chain down to min_face_size, then cut
  EXPECT_FALSE(parse("jobs:\n  - name: a\n    input: {procedural: sky}\n").file.jobs.at(0).specular_settings.levels_auto);
}
