// Output folders that fail (docs/reliability.md): full (ENOSPC), read-only (EROFS), not writable by the user
// (EACCES), and on another file system than the temporary folder. A job that cannot write fails with the path and the
// operating system's reason, the other jobs of the batch go on, no manifest describes a missing or partial file and
// no temporary file is left; an output on another file system bakes as any other (every temporary file is made
// beside its final name, so the rename never crosses file systems).
#include <gtest/gtest.h>

#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {

// Jobs a (bigger: its files do not fit in 24 KiB) and b, into out/.
fs::path twoJobs(const fs::path& d) {
  std::ofstream(d / "job.yaml") << "output_dir: out\ndefaults:\n  input: {procedural: sky, width: 256}\n"
                                   "  cube_size: 32\n  formats: [{format: exr}, {format: hdr}]\n"
                                   "jobs:\n  - name: a\n  - name: b\n";
  return d / "job.yaml";
}


bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Job a fails naming its folder and `reason`; job b bakes and verifies; a has no manifest; nothing temporary is left.
void expectAFailsAndBGoesOn(const test::CommandResult& r, const fs::path& d, const std::string& reason) {
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "job a failed: " + (d / "out" / "a").string())) << r.output;
  EXPECT_TRUE(contains(r.output, reason)) << r.output;
  EXPECT_FALSE(fs::exists(d / "out" / "a" / "manifest.json"));
  EXPECT_EQ(test::temporaryFiles(d / "out"), 0u);
  const test::CommandResult v = test::runEnvbake("verify -q " + (d / "out" / "b").string());
  EXPECT_EQ(v.code, 0) << v.output;
}

// A tmpfs at dir with the mount options given, or false when this process may not mount (not root).
bool mountTmpfs(const fs::path& dir, unsigned long flags, const char* options) {
  fs::create_directories(dir);
  return ::mount("tmpfs", dir.c_str(), "tmpfs", flags, options) == 0;
}

}  // namespace

TEST(OutputFaults, FullJobFolderFailsThatJobAndTheOthersGoOn) {
  const fs::path d = test::scratchFolder("faults_full");
  ::umount((d / "out" / "a").c_str());
  const fs::path job = twoJobs(d);
  if (!mountTmpfs(d / "out" / "a", 0, "size=24k")) GTEST_SKIP() << "cannot mount a tmpfs: " << std::strerror(errno);
  const test::CommandResult r = test::runEnvbake("bake -q --preview off " + job.string());
  const size_t left = test::temporaryFiles(d / "out" / "a");
  const bool manifest = fs::exists(d / "out" / "a" / "manifest.json");
  ::umount((d / "out" / "a").c_str());
  expectAFailsAndBGoesOn(r, d, "No space left on device");
  EXPECT_EQ(left, 0u);
  EXPECT_FALSE(manifest);
}

TEST(OutputFaults, ReadOnlyJobFolderFailsThatJobAndTheOthersGoOn) {
  const fs::path d = test::scratchFolder("faults_readonly");
  ::umount((d / "out" / "a").c_str());
  const fs::path job = twoJobs(d);
  if (!mountTmpfs(d / "out" / "a", MS_RDONLY, "size=1m")) GTEST_SKIP() << "cannot mount: " << std::strerror(errno);
  const test::CommandResult r = test::runEnvbake("bake -q --preview off " + job.string());
  ::umount((d / "out" / "a").c_str());
  expectAFailsAndBGoesOn(r, d, "Read-only file system");
}

// Permission denied: as a user the folder does not let write. Root writes anywhere, so as root the bake runs as
// nobody (setpriv), with a PoCL cache it may write.
TEST(OutputFaults, UnwritableJobFolderFailsThatJobWithPermissionDenied) {
  const fs::path d = test::scratchFolder("faults_eacces");
  const fs::path job = twoJobs(d);
  fs::create_directories(d / "out" / "a");
  fs::create_directories(d / "pocl");
  fs::permissions(d / "out", fs::perms::all);
  fs::permissions(d / "pocl", fs::perms::all);
  fs::permissions(d / "out" / "a", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                       fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  std::string as = "";
  if (::geteuid() == 0) {
    if (test::runShell("command -v setpriv").code != 0) GTEST_SKIP() << "root, and no setpriv to run as nobody";
    as = "setpriv --reuid=65534 --regid=65534 --clear-groups env HOME=/nonexistent POCL_CACHE_DIR=" +
         (d / "pocl").string() + " ENVBAKE_CACHE_DIR=off ";
  }
  const test::CommandResult r = test::runShell(as + ENVBAKE_EXE + " bake -q --preview off " + job.string());
  expectAFailsAndBGoesOn(r, d, "Permission denied");
}

TEST(OutputFaults, OutputOnAnotherFileSystemThanTheTemporaryFolderBakes) {
  const fs::path shm = "/dev/shm";
  struct stat a{}, b{};
  if (::stat(shm.c_str(), &a) != 0 || ::stat(fs::temp_directory_path().c_str(), &b) != 0 || a.st_dev == b.st_dev)
    GTEST_SKIP() << "no second file system (/dev/shm) beside " << fs::temp_directory_path();
  const fs::path d = test::scratchFolder("faults_xfs");
  const fs::path out = shm / "envbake_faults_xfs";
  fs::remove_all(out);
  const fs::path job = twoJobs(d);
  const test::CommandResult r = test::runEnvbake("bake -q --preview off --out " + out.string() + " " + job.string());
  EXPECT_EQ(r.code, 0) << r.output;
  for (const char* name : {"a", "b"}) {
    const test::CommandResult v = test::runEnvbake("verify -q " + (out / name).string());
    EXPECT_EQ(v.code, 0) << v.output;
  }
  EXPECT_EQ(test::temporaryFiles(out), 0u);
  fs::remove_all(out);
}
