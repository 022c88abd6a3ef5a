// The batch runner (host/cli/main.cpp, host/batch/bake.cpp, host/batch/job_schema.cpp): check, defaults, include, globs,
// incremental re-bakes, failure isolation and report.json, sharding, and outputs that survive SIGKILL.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "batch/job_schema.h"
#include "test_support.h"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

int run(const std::string& args) {
  const int rc = std::system((std::string(ENVBAKE_EXE) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

json readJson(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return json::parse(ss.str());
}

void writeMap(const fs::path& p, float value) {
  std::vector<float> px(64 * 32 * 3, value);
  auto out = OIIO::ImageOutput::create(p.string());
  OIIO::ImageSpec spec(64, 32, 3, OIIO::TypeDesc::FLOAT);
  ASSERT_TRUE(out->open(p.string(), spec));
  out->write_image(OIIO::TypeDesc::FLOAT, px.data());
  out->close();
}

std::map<std::string, std::string> statuses(const fs::path& report) {
  std::map<std::string, std::string> s;
  const json r = readJson(report);
  for (const json& j : r["jobs"]) s[j["name"].get<std::string>()] = j["status"].get<std::string>() + ":" + j["reason"].get<std::string>();
  return s;
}

const char* kSmall = "    cube_size: 8\n    dfg: false\n    irradiance: {cube_size: 4}\n";

}  // namespace

TEST(Batch, CheckValidatesOnly) {
  const fs::path d = envbake::test::scratchFolder("batch_check");
  std::ofstream(d / "good.yaml") << "jobs:\n  - name: a\n    input: {procedural: sky, width: 16}\n";
  std::ofstream(d / "bad.yaml") << "jobs:\n  - name: a\n    input: {procedural: sky}\n    cube_size: 12\n";
  EXPECT_EQ(run("check " + (d / "good.yaml").string()), 0);
  EXPECT_EQ(run("check " + (d / "bad.yaml").string()), 2);
  EXPECT_FALSE(fs::exists(d / "out"));  // nothing baked
}

TEST(Batch, DefaultsIncludeAndGlobs) {
  const fs::path d = envbake::test::scratchFolder("batch_reuse");
  fs::create_directories(d / "maps");
  writeMap(d / "maps" / "alpha.exr", 1.0f);
  writeMap(d / "maps" / "beta.exr", 2.0f);
  std::ofstream(d / "more.yaml") << "jobs:\n  - name: extra\n    input: {procedural: constant, width: 16}\n";
  std::ofstream(d / "job.yaml") << "defaults:\n  cube_size: 16\n  specular: {min_face_size: 4}\n  dfg: false\n"
                                   "include: [more.yaml]\njobs:\n  - input: maps/*.exr\n  - name: own\n"
                                   "    input: {procedural: sky, width: 16}\n    cube_size: 8\n";
  const envbake::ParsedJobFile p = envbake::parseJobFile((d / "job.yaml").string());
  ASSERT_TRUE(p.ok()) << (p.errors.empty() ? "" : p.errors[0].str());
  std::map<std::string, const envbake::Job*> byName;
  for (const auto& j : p.file.jobs) byName[j.name] = &j;
  ASSERT_EQ(byName.size(), 4u);
  EXPECT_EQ(byName.at("alpha")->cube_size, 16);                      // from defaults
  EXPECT_EQ(byName.at("alpha")->specular_settings.min_face_size, 4);  // a merged map
  EXPECT_FALSE(byName.at("beta")->dfg);
  EXPECT_EQ(byName.at("own")->cube_size, 8);                          // the job wins
  EXPECT_TRUE(byName.count("extra"));
}

TEST(Batch, IncrementalSkipsAndRebakesForTheRightReasons) {
  const fs::path d = envbake::test::scratchFolder("batch_incremental");
  writeMap(d / "map.exr", 1.0f);
  auto job = [&](const std::string& extra) {
    std::ofstream(d / "job.yaml") << "output_dir: out\njobs:\n  - name: m\n    input: map.exr\n" << kSmall << extra;
  };
  const std::string bake = "bake " + (d / "job.yaml").string();
  job("");
  ASSERT_EQ(run(bake), 0);
  EXPECT_EQ(statuses(d / "out" / "report.json")["m"], "baked:no manifest yet");
  const auto stamp = fs::last_write_time(d / "out" / "m" / "manifest.json");
  ASSERT_EQ(run(bake), 0);
  EXPECT_EQ(statuses(d / "out" / "report.json")["m"], "skipped:unchanged");
  EXPECT_EQ(fs::last_write_time(d / "out" / "m" / "manifest.json"), stamp);  // no work, nothing rewritten
  job("    rotation_deg: 10\n");
  ASSERT_EQ(run(bake), 0);
  EXPECT_EQ(statuses(d / "out" / "report.json")["m"], "baked:settings changed");
  writeMap(d / "map.exr", 3.0f);
  ASSERT_EQ(run(bake), 0);
  EXPECT_EQ(statuses(d / "out" / "report.json")["m"], "baked:input content changed");
  ASSERT_EQ(run(bake + " --force"), 0);
  EXPECT_EQ(statuses(d / "out" / "report.json")["m"], "baked:--force");
  fs::remove(d / "out" / "m" / "irradiance" / "px.exr");
  ASSERT_EQ(run(bake), 0);
  EXPECT_EQ(statuses(d / "out" / "report.json")["m"], "baked:file missing: irradiance/px.exr");
}

TEST(Batch, ACorruptMapFailsOnlyItsJobAndTheReportSaysSo) {
  const fs::path d = envbake::test::scratchFolder("batch_failure");
  writeMap(d / "good.exr", 1.0f);
  std::ofstream(d / "bad.exr") << "not an image";
  std::ofstream(d / "job.yaml") << "output_dir: out\njobs:\n  - name: one\n    input: good.exr\n" << kSmall
                                << "  - name: two\n    input: bad.exr\n" << kSmall
                                << "  - name: three\n    input: {procedural: sky, width: 32}\n" << kSmall;
  EXPECT_EQ(run("bake " + (d / "job.yaml").string()), 1);
  const json r = readJson(d / "out" / "report.json");
  EXPECT_EQ(r["failed"], 1);
  std::map<std::string, std::string> s;
  for (const json& j : r["jobs"]) s[j["name"].get<std::string>()] = j["status"].get<std::string>();
  EXPECT_EQ(s["one"], "baked");
  EXPECT_EQ(s["two"], "FAILED");
  EXPECT_EQ(s["three"], "baked");
  EXPECT_FALSE(fs::exists(d / "out" / "two" / "manifest.json"));
}

TEST(Batch, ShardsAreDisjointAndCoverEveryJob) {
  const fs::path d = envbake::test::scratchFolder("batch_shard");
  std::string jobs = "output_dir: out\njobs:\n";
  for (int k = 0; k < 7; ++k)
    jobs += "  - name: j" + std::to_string(k) + "\n    input: {procedural: constant, width: 8}\n    cube_size: 2\n"
            "    dfg: false\n    irradiance: false\n";
  std::ofstream(d / "job.yaml") << jobs;
  std::multiset<std::string> seen;
  for (int i = 1; i <= 3; ++i) {
    ASSERT_EQ(run("bake --shard " + std::to_string(i) + "/3 " + (d / "job.yaml").string()), 0);
    const json r = readJson(d / "out" / "report.json");
    for (const json& j : r["jobs"]) seen.insert(j["name"].get<std::string>());
  }
  EXPECT_EQ(seen.size(), 7u);
  EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()).size(), 7u);
  EXPECT_EQ(run("bake --shard 4/3 " + (d / "job.yaml").string()), 2);
}

// SIGKILL at several moments: every manifest left points only at complete files that decode.
TEST(Batch, KilledBakesLeaveOnlyCompleteOutputs) {
  const fs::path d = envbake::test::scratchFolder("batch_kill");
  std::string jobs = "output_dir: out\njobs:\n";
  for (int k = 0; k < 4; ++k)
    jobs += "  - name: k" + std::to_string(k) + "\n    input: {procedural: sky, width: 256}\n    cube_size: 32\n"
            "    dfg: false\n    cdf: {}\n    formats: [{format: exr}, {format: png}]\n";
  std::ofstream(d / "job.yaml") << jobs;
  for (double t : {0.3, 0.7, 1.1, 1.6, 2.2}) {
    fs::remove_all(d / "out");
    char cmd[512];
    std::snprintf(cmd, sizeof cmd, "timeout -s KILL %.1f %s bake -q --force %s > /dev/null 2>&1", t, ENVBAKE_EXE,
                  (d / "job.yaml").string().c_str());
    (void)std::system(cmd);
    int manifests = 0;
    for (int k = 0; k < 4; ++k) {
      const fs::path m = d / "out" / ("k" + std::to_string(k)) / "manifest.json";
      if (!fs::exists(m)) continue;
      ++manifests;
      const json mj = readJson(m);
      for (const json& f : mj["files"]) {
        const fs::path p = m.parent_path() / f["path"].get<std::string>();
        ASSERT_TRUE(fs::exists(p)) << p;
        if (f["format"] == "exr" || f["format"] == "png") {
          auto in = OIIO::ImageInput::open(p.string());
          ASSERT_TRUE(in) << p;
          std::vector<float> px(size_t(in->spec().width) * in->spec().height * in->spec().nchannels);
          ASSERT_TRUE(in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, px.data())) << p;
        }
      }
    }
    std::printf("[ measured ] killed after %.1f s: %d complete manifests, all their files decode\n", t, manifests);
  }
}

// Several host threads: the files do not depend on --jobs or on the job order (manifests differ only in timings).
TEST(Batch, FilesAreByteIdenticalWhateverTheThreadCount) {
  const fs::path d = envbake::test::scratchFolder("batch_jobs");
  auto jobs = [](bool reversed) {
    std::string s = "output_dir: out\njobs:\n";
    for (int k = 0; k < 4; ++k) {
      const int i = reversed ? 3 - k : k;
      s += "  - name: p" + std::to_string(i) + "\n    input: {procedural: sky, width: 128, sun_azimuth_deg: " +
           std::to_string(30 * i) + "}\n    cube_size: 16\n    dfg: {size: 16}\n    cdf: {}\n"
           "    formats: [{format: exr}, {format: png, preset: filament}]\n";
    }
    return s;
  };
  auto bytes = [](const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  std::ofstream(d / "a.yaml") << jobs(false);
  fs::create_directories(d / "b");
  std::ofstream(d / "b" / "b.yaml") << jobs(true);
  ASSERT_EQ(run("bake --jobs 1 " + (d / "a.yaml").string()), 0);
  ASSERT_EQ(run("bake --jobs 3 " + (d / "b" / "b.yaml").string()), 0);
  size_t compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(d / "out")) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name == "manifest.json" || name == "report.json" || name == ".envbake.lock") continue;
    const fs::path other = d / "b" / "out" / fs::relative(e.path(), d / "out");
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_EQ(bytes(e.path()), bytes(other)) << e.path();
    ++compared;
  }
  std::printf("[ measured ] --jobs 1 against --jobs 3 in reverse order: %zu files, byte-identical\n", compared);
  EXPECT_GT(compared, 100u);
}
