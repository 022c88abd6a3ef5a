// Two bakes on one output folder (host/batch/job_lock.h): the second waits for the first's job folder, saying for
// whom, and then finds it up to date; bakes of the same job file run side by side leave every job complete and
// consistent, and no temporary file.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {

fs::path twoJobs(const fs::path& d) {
  std::ofstream(d / "job.yaml") << "output_dir: out\ndefaults:\n  input: {procedural: sky, width: 512}\n"
                                   "  cube_size: 64\njobs:\n  - name: a\n  - name: b\n    rotation_deg: 90\n";
  return d / "job.yaml";
}

}  // namespace

TEST(JobLock, ABakeWaitsForTheOneHoldingItsJobFolder) {
  const fs::path d = test::scratchFolder("lock_wait");
  const fs::path job = twoJobs(d);
  fs::create_directories(d / "out" / "a");
  const std::string lockFile = (d / "out" / "a" / ".envbake.lock").string();
  const int fd = ::open(lockFile.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);  // not inherited by envbake
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  ASSERT_EQ(::pwrite(fd, "4242", 4, 0), 4);  // as if pid 4242 held it
  const test::Spawned p = test::spawnEnvbake({"bake", "--only", "a", "--preview", "off", job.string()}, d / "log.txt");
  ASSERT_TRUE(test::waitForLog(p, "waiting for the envbake (pid 4242) that is baking")) << test::readText(p.log);
  ::usleep(300000);
  EXPECT_FALSE(fs::exists(d / "out" / "a" / "manifest.json"));  // nothing written while it waits
  ::close(fd);                                                  // the holder ends
  EXPECT_EQ(test::waitExit(p), 0) << test::readText(p.log);
  EXPECT_TRUE(fs::exists(d / "out" / "a" / "manifest.json"));
}

TEST(JobLock, BakesSideBySideLeaveEveryJobCompleteAndConsistent) {
  const fs::path d = test::scratchFolder("lock_side_by_side");
  const fs::path job = twoJobs(d);
  const test::Spawned first = test::spawnEnvbake({"bake", "--preview", "off", job.string()}, d / "first.txt");
  const test::Spawned second = test::spawnEnvbake({"bake", "--preview", "off", job.string()}, d / "second.txt");
  EXPECT_EQ(test::waitExit(first), 0) << test::readText(first.log);
  EXPECT_EQ(test::waitExit(second), 0) << test::readText(second.log);
  for (const char* name : {"a", "b"}) {
    const test::CommandResult v = test::runEnvbake("verify -q " + (d / "out" / name).string());
    EXPECT_EQ(v.code, 0) << name << ": " << v.output;
  }
  EXPECT_EQ(test::temporaryFiles(d / "out"), 0u);
  // A third bake finds both up to date: neither run left the other's job half-described.
  const test::CommandResult third = test::runEnvbake("bake -q --preview off " + job.string());
  EXPECT_EQ(third.code, 0) << third.output;
  EXPECT_NE(third.output.find("skipped"), std::string::npos) << third.output;
  EXPECT_EQ(third.output.find("baked "), std::string::npos) << third.output;
}

TEST(JobLock, ASignalStopsTheWaitAndTheReportSaysSo) {
  const fs::path d = test::scratchFolder("lock_signal");
  const fs::path job = twoJobs(d);
  fs::create_directories(d / "out" / "a");
  const int fd = ::open((d / "out" / "a" / ".envbake.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  const test::Spawned p = test::spawnEnvbake({"bake", "--preview", "off", job.string()}, d / "log.txt");
  ASSERT_TRUE(test::waitForLog(p, "waiting for the envbake")) << test::readText(p.log);
  ::kill(p.pid, SIGINT);
  EXPECT_EQ(test::waitExit(p), 130) << test::readText(p.log);
  ::close(fd);
  const std::string report = test::readText(d / "out" / "report.json");
  EXPECT_NE(report.find("\"stopped_by\": \"SIGINT\""), std::string::npos) << report;
  EXPECT_NE(report.find("\"interrupted\""), std::string::npos) << report;
  EXPECT_NE(report.find("\"not started\""), std::string::npos) << report;
  EXPECT_FALSE(fs::exists(d / "out" / "a" / "manifest.json"));
}
