// Resource limits checked before work (docs/reliability.md): a job's estimated memory against the device's largest
// buffer, its global memory and the host's available memory, refused with the figures; and a job file's bounds (its
// size, string lengths, list lengths, include depth and count), each refused with the figure and the limit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "batch/job_schema.h"
#include "batch/memory_estimate.h"
#include "core/out_of_memory.h"
#include "test_support.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

Job skyJob(int cubeSize) {
  Job j;
  j.name = "big";
  j.input.is_procedural = true;
  j.cube_size = cubeSize;
  return j;
}

std::string refusal(const MemoryEstimate& e, const MemoryLimits& l) {
  try {
    checkJobFits(e, l);
  } catch (const NotEnoughMemory& x) {
    return x.what();
  }
  return "";
}

std::string firstError(const fs::path& jobFile) {
  const ParsedJobFile p = parseJobFile(jobFile.string());
  return p.errors.empty() ? "" : p.errors[0].str();
}

}  // namespace

TEST(ResourceLimits, EstimateCountsTheSourceTheChainAndTheCdf) {
  Job j = skyJob(1024);
  const MemoryEstimate e = estimateJobMemory(j, 4096, 2048);
  const size_t wh = 4096 * 2048, level0 = 6 * 1024 * 1024;
  EXPECT_EQ(e.largest_buffer, 16 * wh);  // the source as float4 (128 MiB) is larger than level 0 (96 MiB)
  EXPECT_TRUE(contains(e.largest_what, "4096x2048")) << e.largest_what;
  EXPECT_GE(e.device_bytes, 16 * wh + 2 * level0 * 16 + level0 * 4 / 3 * 16);
  EXPECT_GE(e.host_bytes, 24 * wh + level0 * 4 / 3 * 20);
  j.cdf = true;
  EXPECT_GT(estimateJobMemory(j, 4096, 2048).host_bytes, e.host_bytes);
}

TEST(ResourceLimits, JobOverTheDevicesLargestBufferIsRefusedWithTheFigures) {
  const MemoryEstimate e = estimateJobMemory(skyJob(4096), 16384, 8192);
  MemoryLimits l;
  l.device_max_alloc = size_t(1) << 30;
  const std::string m = refusal(e, l);
  EXPECT_TRUE(contains(m, "not enough device memory")) << m;
  EXPECT_TRUE(contains(m, "1.00 GiB")) << m;          // the limit
  EXPECT_TRUE(contains(m, byteSize(e.largest_buffer))) << m;  // the figure
}

TEST(ResourceLimits, JobOverTheDevicesGlobalMemoryOrTheHostsIsRefusedWithTheFigures) {
  const MemoryEstimate e = estimateJobMemory(skyJob(2048), 8192, 4096);
  MemoryLimits device;
  device.device_global = e.device_bytes - 1;
  EXPECT_TRUE(contains(refusal(e, device), "over the device's " + byteSize(e.device_bytes - 1)));
  MemoryLimits host;
  host.host_available = e.host_bytes + e.device_bytes - 1;
  host.device_is_host = true;  // a CPU device: its buffers are host memory too
  const std::string m = refusal(e, host);
  EXPECT_TRUE(contains(m, "not enough host memory")) << m;
  EXPECT_TRUE(contains(m, byteSize(host.host_available) + " is available")) << m;
  host.device_is_host = false;
  EXPECT_EQ(refusal(e, host), "");
}

// Under ulimit -v 2 GiB the 16k sky into a 4096 cube (about 14 GiB) is refused before it is generated, with the
// figures and the limit, nothing written for it; the next job bakes.
TEST(ResourceLimits, BakeRefusesAJobThatWouldNotFitBeforeMakingItAndGoesOn) {
#ifdef ENVBAKE_SANITIZED
  GTEST_SKIP() << "AddressSanitizer needs more address space than any ulimit -v this test could set";
#endif
  const fs::path d = test::scratchFolder("limits_bake");
  std::ofstream(d / "job.yaml") << "output_dir: out\njobs:\n  - name: big\n    input: {procedural: sky, width: 16384}\n"
                                   "    cube_size: 4096\n"
                                   "  - name: small\n    input: {procedural: sky, width: 64}\n    cube_size: 8\n";
  const test::CommandResult r = test::runShell("ulimit -v 2000000; exec " + std::string(ENVBAKE_EXE) +
                                               " bake -q --preview off " + (d / "job.yaml").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "job big failed: not enough host memory: the job needs about 7.50 GiB on the host "
                                 "and 7.00 GiB on the device")) << r.output;
  EXPECT_TRUE(contains(r.output, "is available (MemAvailable, ulimit -v)")) << r.output;
  EXPECT_TRUE(fs::exists(d / "out" / "small" / "manifest.json")) << r.output;
  size_t written = 0;
  for (const auto& e : fs::recursive_directory_iterator(d / "out" / "big")) written += e.path().filename() != ".envbake.lock";
  EXPECT_EQ(written, 0u);
}

TEST(ResourceLimits, JobFileBoundsAreRefusedWithTheFigureAndTheLimit) {
  const fs::path d = test::scratchFolder("limits_schema");
  std::ofstream(d / "long.yaml") << "jobs:\n  - name: a\n    input: " << std::string(5000, 'x') << ".hdr\n";
  std::string m = firstError(d / "long.yaml");
  EXPECT_TRUE(contains(m, "long.yaml:3:12: jobs[0].input")) << m;
  EXPECT_TRUE(contains(m, "5004 characters, over the limit of 4096")) << m;

  std::ofstream formats(d / "formats.yaml");
  formats << "jobs:\n  - name: a\n    input: {procedural: sky}\n    formats: [";
  for (int k = 0; k < 65; ++k) formats << (k ? ", " : "") << "{format: exr}";
  formats << "]\n";
  formats.close();
  m = firstError(d / "formats.yaml");
  EXPECT_TRUE(contains(m, "a list of 65 entries, over the limit of 64")) << m;

  // A file that includes itself twice would read 2^depth files: depth and count are both bounded.
  std::ofstream(d / "self.yaml") << "include: [self.yaml, self.yaml]\njobs:\n  - {name: a, input: {procedural: sky}}\n";
  const ParsedJobFile self = parseJobFile((d / "self.yaml").string());
  ASSERT_FALSE(self.ok());
  bool depth = false, count = false;
  for (const SchemaError& e : self.errors) {
    depth |= contains(e.str(), "includes nest deeper than 8");
    count |= contains(e.str(), "more than 256 included files in all");
  }
  EXPECT_TRUE(depth && count) << self.errors[0].str();

  std::ofstream(d / "huge.yaml") << "jobs: []\n";
  fs::resize_file(d / "huge.yaml", (size_t(16) << 20) + 1);
  m = firstError(d / "huge.yaml");
  EXPECT_TRUE(contains(m, "a job file of 16777217 bytes, over the limit of 16777216; nothing was read")) << m;
}
