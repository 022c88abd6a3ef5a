// SIGINT and SIGTERM during a bake (host/batch/stop_request.h): the file being written is finished, the job it
// belongs to is abandoned before its manifest, report.json says what was left undone, the exit code is 130 or 143,
// and no temporary file is left. A second bake finishes what the first left.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "test_support.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {

// Four jobs of about a second each on PoCL, so that a signal sent once the second has begun finds work left.
fs::path fourJobs(const fs::path& d) {
  std::ofstream f(d / "job.yaml");
  f << "output_dir: out\ndefaults:\n  input: {procedural: sky, width: 1024}\n  cube_size: 128\n"
       "  formats: [{format: exr}, {format: png, preset: karis}]\njobs:\n";
  for (int k = 1; k <= 4; ++k) f << "  - name: j" << k << "\n";
  return d / "job.yaml";
}


void stopsCleanly(int sig, int expectedExit, const char* name) {
  const fs::path d = test::scratchFolder(std::string("stop_") + name);
  const fs::path job = fourJobs(d);
  const test::Spawned p = test::spawnEnvbake({"bake", "-v", "--preview", "off", job.string()}, d / "log.txt",
                                             {"ENVBAKE_CACHE_DIR=off"});
  ASSERT_TRUE(test::waitForLog(p, "[2/4] j2")) << test::readText(p.log);
  ::kill(p.pid, sig);
  EXPECT_EQ(test::waitExit(p), expectedExit) << test::readText(p.log);

  const nlohmann::json report = nlohmann::json::parse(std::ifstream(d / "out" / "report.json"));
  EXPECT_EQ(report["stopped_by"], name);
  std::set<std::string> undone;
  for (const auto& n : report["left_undone"]) undone.insert(n.get<std::string>());
  EXPECT_TRUE(undone.count("j4")) << report.dump(2);
  for (const auto& j : report["jobs"]) {
    const std::string status = j["status"], jobName = j["name"];
    const bool manifest = fs::exists(d / "out" / jobName / "manifest.json");
    if (status == "baked") EXPECT_TRUE(manifest) << jobName;
    else EXPECT_TRUE(undone.count(jobName) && !manifest) << jobName << ": " << status;
  }
  EXPECT_EQ(report["jobs"][0]["status"], "baked");
  EXPECT_EQ(test::temporaryFiles(d), 0u);

  // The next bake skips what was baked and bakes what was left.
  const test::CommandResult again = test::runEnvbake("bake -q --preview off " + job.string());
  EXPECT_EQ(again.code, 0) << again.output;
  for (int k = 1; k <= 4; ++k) EXPECT_TRUE(fs::exists(d / "out" / ("j" + std::to_string(k)) / "manifest.json"));
  const test::CommandResult verify = test::runEnvbake("verify -q " + (d / "out" / "j2").string());
  EXPECT_EQ(verify.code, 0) << verify.output;
}

}  // namespace

TEST(StopSignals, SigintFinishesTheFileAbandonsTheJobAndExits130) { stopsCleanly(SIGINT, 130, "SIGINT"); }

TEST(StopSignals, SigtermFinishesTheFileAbandonsTheJobAndExits143) { stopsCleanly(SIGTERM, 143, "SIGTERM"); }
