// host/gpu/program_cache.cpp: built kernels kept across runs, only from a program's second build on, checked before
// use, and never in the way of a bake.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "gpu/opencl_runtime.h"
#include "gpu/program_cache.h"
#include "test_support.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {

// ENVBAKE_CACHE_DIR set for one test, restored after.
struct CacheDir {
  std::string old;
  bool had = false;
  explicit CacheDir(const std::string& dir) {
    if (const char* o = std::getenv("ENVBAKE_CACHE_DIR")) {
      old = o;
      had = true;
    }
    setenv("ENVBAKE_CACHE_DIR", dir.c_str(), 1);
  }
  ~CacheDir() { had ? setenv("ENVBAKE_CACHE_DIR", old.c_str(), 1) : unsetenv("ENVBAKE_CACHE_DIR"); }
};

const char* kSource = "kernel void twice(global float* x) { x[get_global_id(0)] *= 2.0f; }\n";

// Runs `twice` on {1, 2, 3} with a program built by a new runtime, as a new process would.
std::vector<float> runTwice() {
  ClRuntime cl("portable:0");
  cl::Program p = cl.buildProgram("cache_probe.cl", kSource);
  std::vector<float> v{1, 2, 3};
  cl::Buffer b = cl.buffer(CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, v);
  cl::Kernel k(p, "twice");
  k.setArg(0, b);
  cl.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(3));
  cl.queue().enqueueReadBuffer(b, CL_TRUE, 0, 3 * sizeof(float), v.data());
  return v;
}

std::vector<fs::path> filesWith(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ext) out.push_back(e.path());
  return out;
}

}  // namespace

TEST(ProgramCache, KeepsABinaryFromTheSecondBuildOnAndRunsFromIt) {
  const fs::path dir = test::scratchFolder("program_cache_keep");
  CacheDir env(dir.string());
  const std::vector<float> want{2, 4, 6};
  EXPECT_EQ(runTwice(), want);
  EXPECT_EQ(filesWith(dir / "kernels", ".bin").size(), 0u) << "the first build stores no binary (PoCL would compile every kernel again)";
  EXPECT_EQ(filesWith(dir / "kernels", ".seen").size(), 1u);
  EXPECT_EQ(runTwice(), want);
  const auto bins = filesWith(dir / "kernels", ".bin");
  ASSERT_EQ(bins.size(), 1u);
  EXPECT_FALSE(readCachedProgram(bins[0].stem().string()).empty());
  EXPECT_EQ(runTwice(), want);  // from the binary
}

TEST(ProgramCache, ADamagedBinaryIsIgnoredAndTheProgramBuiltFromSource) {
  const fs::path dir = test::scratchFolder("program_cache_damaged");
  CacheDir env(dir.string());
  runTwice();
  runTwice();
  const auto bins = filesWith(dir / "kernels", ".bin");
  ASSERT_EQ(bins.size(), 1u);
  const std::string key = bins[0].stem().string();
  {
    std::fstream f(bins[0], std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-10, std::ios::end);
    f.write("XXXXXXXXXX", 10);  // the binary no longer matches its sha256
  }
  EXPECT_TRUE(readCachedProgram(key).empty());
  EXPECT_EQ(runTwice(), (std::vector<float>{2, 4, 6}));
  EXPECT_FALSE(readCachedProgram(key).empty()) << "stored again";
  fs::resize_file(bins[0], 20);  // truncated below its header
  EXPECT_TRUE(readCachedProgram(key).empty());
  EXPECT_EQ(runTwice(), (std::vector<float>{2, 4, 6}));
}

TEST(ProgramCache, OffOrUnwritableCostsNothingButTime) {
  {
    CacheDir env("off");
    EXPECT_FALSE(kernelCacheDir().has_value());
    EXPECT_EQ(runTwice(), (std::vector<float>{2, 4, 6}));
  }
  const fs::path file = test::scratchFolder("program_cache_unwritable") / "a_file";
  std::ofstream(file) << "not a folder";
  CacheDir env(file.string());  // kernels/ cannot be made below a file
  EXPECT_EQ(runTwice(), (std::vector<float>{2, 4, 6}));
  EXPECT_EQ(runTwice(), (std::vector<float>{2, 4, 6}));
}

// The DFG table, which depends only on its settings and the device, is kept at its first making and read back by
// the next run, byte for byte (host/products/dfg_product.cpp).
TEST(ProgramCache, TheDfgTableOfAnEarlierRunIsReadBack) {
  const fs::path dir = test::scratchFolder("program_cache_dfg");
  std::ofstream(dir / "job.yaml") << "output_dir: .\njobs:\n  - name: d\n    input: {procedural: sky, width: 32}\n"
                                     "    specular: false\n    irradiance: false\n    dfg: {size: 32}\n";
  auto bake = [&](const char* name) {
    const std::string cmd = "ENVBAKE_CACHE_DIR=" + (dir / "cache").string() + " " + ENVBAKE_EXE + " bake -q --force " +
                            (dir / "job.yaml").string() + " > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << name;
    std::ifstream m(dir / "d" / "manifest.json");
    const std::string text((std::istreambuf_iterator<char>(m)), std::istreambuf_iterator<char>());
    std::ifstream exr(dir / "d" / "dfg" / "dfg.exr", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(exr)), std::istreambuf_iterator<char>());
    return std::pair{text.find("\"from_cache\": true") != std::string::npos, bytes};
  };
  const auto [firstCached, first] = bake("first");
  const auto [secondCached, second] = bake("second");
  EXPECT_FALSE(firstCached);
  EXPECT_TRUE(secondCached);
  EXPECT_FALSE(first.empty());
  EXPECT_EQ(first, second);
}
