// A test seam for device faults (docs/reliability.md, tests/device_faults_test.cpp). The runtime wrapper fails as
// a driver would, at the point named, when the environment says so:
//
//   ENVBAKE_TEST_CL_FAULT=<point>:<error>[:<count>]
//     point  build (every kernel file) or build=<file> (e.g. build=dfg.cl): building a program;
//            buffer: creating a device buffer (ClRuntime::buffer);
//            enqueue: a stage's device work (clCall, which wraps each stage's kernels, copies and waits)
//     error  an OpenCL error name: CL_BUILD_PROGRAM_FAILURE, CL_OUT_OF_RESOURCES, CL_MEM_OBJECT_ALLOCATION_FAILURE,
//            CL_DEVICE_NOT_AVAILABLE, CL_INVALID_COMMAND_QUEUE, ...
//     count  how many calls fail, from the first (default 1), or "all": every call from the first on, as a device
//            that vanished
//
// The failure takes the path a real one takes: a cl::Error with the call's name and the code, which the wrapper
// turns into the same ClError or OutOfMemory. Unset, each check is one load of a flag.
#pragma once
#include <CL/opencl.hpp>

#include <string>

namespace envbake {

enum class FaultPoint { Build, Buffer, Enqueue };

// Throws cl::Error(code, call) when the seam is armed for this point (and, for builds, this kernel file).
void injectDeviceFault(FaultPoint point, const char* call, const std::string& file = "");

}  // namespace envbake
