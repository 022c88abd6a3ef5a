// Device faults, injected through the runtime wrapper's seam (host/gpu/fault_injection.h): a kernel build failure,
// CL_OUT_OF_RESOURCES and CL_MEM_OBJECT_ALLOCATION_FAILURE at enqueue or allocation, and a device that vanishes.
// Each fails its job with the call and the error's name; the batch goes on, and no manifest describes a failed job.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "test_support.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {

struct FaultRun {
  int code = 0;
  std::string log;
  nlohmann::json report;
  fs::path out;
};

// Two jobs (the first with the DFG table, the second without) under ENVBAKE_TEST_CL_FAULT=spec, the kernel cache
// off so that every program is built.
FaultRun bakeWithFault(const std::string& name, const std::string& spec) {
  const fs::path d = test::scratchFolder("fault_" + name);
  std::ofstream(d / "job.yaml") << "output_dir: out\ndefaults:\n  input: {procedural: sky, width: 128}\n"
                                   "  cube_size: 16\njobs:\n  - name: first\n  - name: second\n    dfg: false\n";
  const test::Spawned p = test::spawnEnvbake({"bake", "--preview", "off", (d / "job.yaml").string()},
                                             d / "log.txt", {"ENVBAKE_TEST_CL_FAULT=" + spec, "ENVBAKE_CACHE_DIR=off"});
  FaultRun r;
  r.code = test::waitExit(p);
  r.log = test::readText(p.log);
  r.report = nlohmann::json::parse(std::ifstream(d / "out" / "report.json"));
  r.out = d / "out";
  return r;
}

void expectFailedWith(const FaultRun& r, int job, const std::string& text) {
  const nlohmann::json& j = r.report["jobs"][job];
  EXPECT_EQ(j["status"], "FAILED") << r.log;
  EXPECT_NE(j["error"].get<std::string>().find(text), std::string::npos) << j["error"];
  EXPECT_NE(r.log.find(text), std::string::npos) << r.log;
  EXPECT_FALSE(fs::exists(r.out / j["name"].get<std::string>() / "manifest.json"));
}

void expectBaked(const FaultRun& r, int job) {
  EXPECT_EQ(r.report["jobs"][job]["status"], "baked") << r.log;
  const test::CommandResult v = test::runEnvbake("verify -q " + (r.out / r.report["jobs"][job]["name"]).string());
  EXPECT_EQ(v.code, 0) << v.output;
}

}  // namespace

TEST(DeviceFaults, OutOfResourcesAtEnqueueFailsTheJobAndTheBatchGoesOn) {
  const FaultRun r = bakeWithFault("enqueue", "enqueue:CL_OUT_OF_RESOURCES:1");
  EXPECT_EQ(r.code, 1);
  expectFailedWith(r, 0, "clEnqueueNDRangeKernel failed: CL_OUT_OF_RESOURCES (-5)");
  expectBaked(r, 1);
}

TEST(DeviceFaults, AllocationFailureFailsTheJobWithTheSizeAndTheBatchGoesOn) {
  const FaultRun r = bakeWithFault("buffer", "buffer:CL_MEM_OBJECT_ALLOCATION_FAILURE:1");
  EXPECT_EQ(r.code, 1);
  expectFailedWith(r, 0, "out of device memory: a buffer of");
  expectBaked(r, 1);
}

TEST(DeviceFaults, KernelBuildFailureFailsTheJobsThatNeedItAndNoOthers) {
  const FaultRun r = bakeWithFault("build", "build=dfg.cl:CL_BUILD_PROGRAM_FAILURE:all");
  EXPECT_EQ(r.code, 1);
  expectFailedWith(r, 0, "building kernels/dfg.cl failed: CL_BUILD_PROGRAM_FAILURE");
  expectBaked(r, 1);  // the second job bakes no DFG table
}

TEST(DeviceFaults, VanishedDeviceFailsEveryJobWithTheErrorAndNothingCrashes) {
  const FaultRun r = bakeWithFault("vanished", "enqueue:CL_DEVICE_NOT_AVAILABLE:all");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.report["failed"], 2);
  expectFailedWith(r, 0, "failed: CL_DEVICE_NOT_AVAILABLE (-2)");
  expectFailedWith(r, 1, "failed: CL_DEVICE_NOT_AVAILABLE (-2)");
}
