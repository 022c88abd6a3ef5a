// Errors that say why: an input whose header declares more than the limit is refused before anything is
// allocated, every I/O error carries the path and the operating system's reason, and a job that runs out of memory
// says so and how much it asked for.
#include <gtest/gtest.h>

#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/atomic_file.h"
#include "batch/job_schema.h"
#include "io/map_loader.h"
#include "core/out_of_memory.h"
#include "test_support.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {

// A Radiance file whose header declares width x height and whose body is a few bytes: a reader that believed the
// header would allocate width * height texels.
fs::path hugeHdr(const fs::path& dir, int width, int height) {
  const fs::path p = dir / "huge.hdr";
  std::ofstream(p) << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y " << height << " +X " << width << "\n\x02\x02";
  return p;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A 24 KiB tmpfs at dir, or false when this process may not mount one (not root, or no mount namespace).
bool mountTinyDisk(const fs::path& dir) {
  fs::create_directories(dir);
  return ::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=24k") == 0;
}

}  // namespace

TEST(ErrorMessages, DeclaredSizeOverTheLimitIsRefusedBeforeReading) {
  const fs::path d = test::scratchFolder("errors_huge");
  const fs::path p = hugeHdr(d, 400000, 200000);
  try {
    loadMap(p.string());
    FAIL() << "a 400000x200000 header was accepted";
  } catch (const MapError& e) {
    const std::string m = e.what();
    EXPECT_TRUE(contains(m, p.string())) << m;
    EXPECT_TRUE(contains(m, "400000x200000")) << m;
    EXPECT_TRUE(contains(m, std::to_string(kMaxInputTexels))) << m;
  }
  // The same through a bake: the job fails with that line; the batch goes on.
  std::ofstream(d / "job.yaml") << "output_dir: out\njobs:\n  - name: huge\n    input: huge.hdr\n"
                                   "  - name: fine\n    input: {procedural: constant, width: 16}\n    cube_size: 4\n";
  const test::CommandResult r = test::runEnvbake("bake -q --preview off " + (d / "job.yaml").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "400000x200000")) << r.output;
  EXPECT_TRUE(fs::exists(d / "out" / "fine" / "manifest.json")) << r.output;
}

TEST(ErrorMessages, WritesNameThePathAndTheSystemReason) {
  const fs::path d = test::scratchFolder("errors_io");
  try {
    writeTextAtomically((d / "no" / "such" / "folder" / "x.txt").string(), "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), (d / "no" / "such" / "folder" / "x.txt").string())) << e.what();
    EXPECT_TRUE(contains(e.what(), "No such file or directory")) << e.what();
  }
  fs::create_directories(d / "ro");
  fs::permissions(d / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  if (::geteuid() != 0) {  // root writes anywhere
    try {
      writeTextAtomically((d / "ro" / "x.txt").string(), "x");
      FAIL();
    } catch (const std::runtime_error& e) {
      EXPECT_TRUE(contains(e.what(), "Permission denied")) << e.what();
    }
  }
  fs::permissions(d / "ro", fs::perms::owner_all);
}

TEST(ErrorMessages, ReadsNameThePathAndTheSystemReason) {
  const fs::path d = test::scratchFolder("errors_read");
  auto mapError = [](const std::string& path) {
    try {
      loadMap(path);
    } catch (const MapError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string missing = (d / "missing.hdr").string();
  EXPECT_EQ(mapError(missing), missing + ": cannot read: No such file or directory");
  EXPECT_EQ(mapError(d.string()), d.string() + ": cannot read: is a directory");
  const ParsedJobFile parsed = parseJobFile((d / "missing.yaml").string());
  ASSERT_EQ(parsed.errors.size(), 1u);
  EXPECT_TRUE(contains(parsed.errors[0].str(), "missing.yaml")) << parsed.errors[0].str();
  EXPECT_TRUE(contains(parsed.errors[0].str(), "No such file or directory")) << parsed.errors[0].str();
}

// A bake into a full disk fails with "No space left on device", leaves no manifest and no temporary file, and the
// report says the same. Needs a small tmpfs, so it runs where the tests may mount one (as root).
TEST(ErrorMessages, FullDiskSaysNoSpaceLeftAndLeavesNoManifest) {
  // A run killed while it held the tmpfs leaves it mounted, and the scratch folder could not be emptied.
  ::umount((fs::temp_directory_path() / "envbake_errors_full" / "disk").c_str());
  const fs::path d = test::scratchFolder("errors_full");
  const fs::path disk = d / "disk";
  if (!mountTinyDisk(disk)) GTEST_SKIP() << "cannot mount a tmpfs here (needs root): " << std::strerror(errno);
  std::ofstream(d / "job.yaml") << "output_dir: disk\njobs:\n  - name: sky\n    input: {procedural: sky, width: 256}\n"
                                   "    cube_size: 32\n    formats: [{format: exr}, {format: png, preset: karis}, "
                                   "{format: hdr}]\n";
  const test::CommandResult r = test::runEnvbake("bake -q " + (d / "job.yaml").string());
  const size_t leftovers = test::temporaryFiles(disk);
  ::umount(disk.c_str());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "No space left on device")) << r.output;
  EXPECT_TRUE(contains(r.output, (disk / "sky").string())) << r.output;
  EXPECT_EQ(leftovers, 0u);
  EXPECT_FALSE(fs::exists(disk / "sky" / "manifest.json"));
}

TEST(ErrorMessages, OutOfMemorySaysHowMuch) {
  // Host: operator new, replaced by out_of_memory.cpp, names the size (4 EiB fails everywhere).
  try {
    void* p = ::operator new(size_t(1) << 62);
    ::operator delete(p);
    FAIL() << "a 4 EiB allocation succeeded";
  } catch (const OutOfMemory& e) {
    EXPECT_EQ(e.bytes(), size_t(1) << 62);
    EXPECT_TRUE(contains(e.what(), "out of memory")) << e.what();
    EXPECT_TRUE(contains(e.what(), "4.00 EiB")) << e.what();
  }
  // Device: a buffer over the device's largest allocation.
  const size_t tooBig = size_t(test::runtime().info().max_alloc_bytes) + 1;
  try {
    test::runtime().buffer(CL_MEM_READ_WRITE, tooBig);
    FAIL();
  } catch (const OutOfMemory& e) {
    EXPECT_TRUE(contains(e.what(), "out of device memory")) << e.what();
    EXPECT_TRUE(contains(e.what(), "largest buffer")) << e.what();
  }
}

// A whole bake that would not fit: tests/resource_limits_test.cpp (refused before work, with the figures).
