// host/gpu/opencl_runtime.cpp: device selection and how failures are reported.
#include <gtest/gtest.h>

#include "gpu/opencl_runtime.h"
#include "test_support.h"

using namespace envbake;

TEST(OpenClRuntime, SelectsDevicesBySpec) {
  EXPECT_EQ(ClRuntime("cpu").info().type, "cpu");
  EXPECT_FALSE(ClRuntime("auto").info().name.empty());
  EXPECT_EQ(ClRuntime("portable:0").info().platform, "Portable Computing Language");
  EXPECT_THROW(ClRuntime("portable:7"), ClError);
  EXPECT_THROW(ClRuntime("fastest"), ClError);
}

TEST(OpenClRuntime, BuildFailureNamesTheKernelFileAndPrintsTheLog) {
  try {
    test::runtime().buildProgram("broken.cl", "kernel void f(global float* x) {\n  x[0] = undefined_thing;\n}\n");
    FAIL();
  } catch (const ClError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("building kernels/broken.cl failed: CL_BUILD_PROGRAM_FAILURE"), std::string::npos) << msg;
    EXPECT_NE(msg.find("undefined_thing"), std::string::npos) << msg;  // the build log
    EXPECT_NE(msg.find("broken.cl:2"), std::string::npos) << msg;      // line numbers of the file itself
  }
}

TEST(OpenClRuntime, ErrorsNameTheCallAndTheCode) {
  try {
    clCall([] { return cl::Kernel(test::runtime().program("resample.cl"), "no_such_kernel"); });
    FAIL();
  } catch (const ClError& e) {
    EXPECT_STREQ(e.what(), "clCreateKernel failed: CL_INVALID_KERNEL_NAME (-46)");
  }
}
