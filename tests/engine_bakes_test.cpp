// A bake for each engine preset (host/batch/engine_presets.h): its files at the engine's names, in its container and
// pixel format; each level of its chain at the roughness the engine's lod formula gives that level
// (host/stages/roughness_mapping.h); every file read back and passed by envbake verify; every KTX2 valid by Khronos's
// validator where it is present. A corrupted container fails verify, naming the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "batch/engine_presets.h"
#include "stages/roughness_mapping.h"
#include "test_support.h"
#include "tools/verify.h"

using namespace envbake;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// A 64-cube bake of a procedural sky for one engine; returns the job's folder. Each test names its own folder (tag):
// ctest runs tests side by side, and one that corrupts its files must not do it under another's feet.
fs::path bakeFor(Engine e, const std::string& tag) {
  const fs::path d = test::scratchFolder(std::string("engine_bake_") + name(e) + "_" + tag);
  std::ofstream(d / "job.yaml") << "output_dir: .\njobs:\n  - name: sky\n"
                                   "    input: {procedural: sky, width: 1024, sun_diameter_deg: 8}\n"
                                   "    cube_size: 64\n    formats: [{engine: "
                                << name(e) << "}]\n";
  const test::CommandResult r = test::runEnvbake("bake -q --preview off " + (d / "job.yaml").string());
  EXPECT_EQ(r.code, 0) << r.output;
  return d / "sky";
}

std::string validator() { return ENVBAKE_SOURCE_DIR "/../shared/tools/ktx/bin/ktx"; }

}  // namespace

TEST(EngineBakes, EachPresetsFilesHoldItsMappingAndPassVerify) {
  const std::vector<std::pair<Engine, std::vector<std::string>>> engines{
      {Engine::Filament, {"filament/specular.ktx2", "filament/irradiance.ktx2", "filament/dfg.ktx2", "filament/sh.txt"}},
      {Engine::Gltf, {"gltf/specular.ktx2", "gltf/irradiance.ktx2", "gltf/dfg.ktx2", "gltf_light.gltf"}},
      {Engine::Bevy, {"bevy/sky_specular.ktx2", "bevy/sky_irradiance.ktx2"}},
      {Engine::Babylon, {"babylon/sky.env"}},
      {Engine::Unity, {"unity/specular.dds", "unity/irradiance.dds"}},
      {Engine::Unreal, {"unreal/specular.dds", "unreal/irradiance.dds"}},
      {Engine::Three, {"three/specular/m0_px.png", "three/specular/m3_nz.png", "three/irradiance/m0_py.png"}}};
  for (const auto& [engine, files] : engines) {
    SCOPED_TRACE(name(engine));
    const fs::path dir = bakeFor(engine, "verify");
    for (const std::string& f : files) EXPECT_TRUE(fs::exists(dir / f)) << f;
    std::ifstream in(dir / "manifest.json");
    const json m = json::parse(in);
    const RoughnessMapping mapping = enginePreset(engine).mapping;
    const json& levels = m["products"]["specular"]["levels"];
    const int count = int(levels.size());
    EXPECT_EQ(count, engine == Engine::Three ? 4 : 7);  // 64 down to 8 (envbake's default), or to 1 x 1
    EXPECT_EQ(m["products"]["specular"]["roughness_mapping"]["name"], name(mapping));
    for (int k = 0; k < count; ++k) {
      EXPECT_NEAR(levels[k]["roughness"].get<double>(), levelRoughness(mapping, k, count, 64), 1e-12) << k;
      if (!levelClamped(mapping, k, count, 64)) {
        EXPECT_NEAR(engineLod(mapping, levels[k]["roughness"].get<double>(), count, 64), k, 1e-9) << k;
      }
    }
    for (const json& f : m["files"]) {
      if (f["format"] != "ktx2" && f["format"] != "dds" && f["format"] != "env") continue;
      EXPECT_EQ(f["engine"], name(engine));
      EXPECT_EQ(f["levels"].get<int>(), f["product"] == "specular" ? count : 1) << f["path"];
      EXPECT_EQ(f["bytes"].get<size_t>(), fs::file_size(dir / f["path"].get<std::string>())) << f["path"];
      if (f["format"] == "ktx2" && fs::exists(validator())) {
        const test::CommandResult v = test::runShell(validator() + " validate " + (dir / f["path"].get<std::string>()).string());
        EXPECT_EQ(v.code, 0) << f["path"] << ": " << v.output;
      }
    }
    VerifyOptions few;
    few.texels = 150;  // a stratified subset per level: enough to see a level off, a quarter of the default's time
    const VerifyReport report = verifyBake(dir.string(), few);
    // A level may miss only where the bake warned that its estimate is above the target (Filament's level 1 under the
    // 8-degree sun: alpha 0.0076, FIS 4096 estimated 1.44%; measured 1.82-1.84% with half storage on 172-2402
    // texels, docs/accuracy.md "Verifying a bake"), and then by no more than the storage's error and a half point.
    for (const VerifyCheck& c : report.checks) {
      const std::string warned = "specular level " + std::to_string(c.level) + ": estimated";
      const bool known = c.product == "specular" &&
                         std::any_of(m["warnings"].begin(), m["warnings"].end(), [&](const json& w) {
                           return w.get<std::string>().rfind(warned, 0) == 0;
                         });
      if (known && !c.pass) {
        const double estimate = levels[c.level]["error"]["estimated_rel_rmse"].get<double>();
        const double target = m["products"]["specular"]["error_target"].get<double>();
        EXPECT_LE(c.error, c.target - target + estimate + 0.005) << c.files;
        std::printf("[ measured ] %s: %.2f%% against target %.2f%% (the bake warned: estimated %.2f%%)\n",
                    c.files.c_str(), 100 * c.error, 100 * c.target, 100 * estimate);
        continue;
      }
      EXPECT_TRUE(c.pass) << c.files << " " << c.error << " > " << c.target << " " << c.note;
    }
    for (const std::string& p : report.problems) ADD_FAILURE() << p;
  }
}

TEST(EngineBakes, ACorruptedContainerFailsVerifyNamingTheFile) {
  const fs::path dir = bakeFor(Engine::Unity, "corrupted");
  const fs::path dds = dir / "unity/specular.dds";
  fs::resize_file(dds, fs::file_size(dds) - 100);
  const VerifyReport report = verifyBake(dir.string(), VerifyOptions{});
  EXPECT_FALSE(report.ok());
  bool named = false;
  for (const VerifyCheck& c : report.checks) named = named || (!c.pass && c.note.find("specular.dds") != std::string::npos);
  EXPECT_TRUE(named);
}

TEST(EngineBakes, EnginesThatReadTheirMipsDifferentlyNeedTwoJobs) {
  const fs::path d = test::scratchFolder("engine_bake_conflict");
  std::ofstream(d / "job.yaml") << "jobs:\n  - name: a\n    input: {procedural: sky}\n"
                                   "    formats: [{engine: filament}, {engine: unity}]\n";
  const test::CommandResult r = test::runEnvbake("check " + (d / "job.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("jobs[0].formats[1].engine: unity reads its mips by the unity roughness rule, but "
                          "formats[0]'s filament by the filament rule"),
            std::string::npos)
      << r.output;
  std::ofstream(d / "ok.yaml") << "jobs:\n  - name: a\n    input: {procedural: sky}\n"
                                  "    formats: [{engine: gltf}, {engine: bevy}, {engine: three}]\n";
  EXPECT_EQ(test::runEnvbake("check " + (d / "ok.yaml").string()).code, 0);
}
