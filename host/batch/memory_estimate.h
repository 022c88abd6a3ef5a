// What a job will need in memory, estimated from its settings and its source's size before any of it is made, and
// checked against what the device and the host have (docs/reliability.md). A job that would not fit is refused
// with the figures, instead of running into std::bad_alloc, CL_OUT_OF_RESOURCES or the kernel's OOM killer.
//
// The estimate counts the large arrays of a bake, in bytes (W x H the source equirect, N the level-0 face size,
// C the CDF's width x width/2 grid):
//   host    the source as float RGB, twice (read and rotated/sanitised): 24 W H; a procedural source 16 W H more;
//           the specular chain as float RGB and its encoded copy: 6 N^2 x 4/3 x (12 + 8); the CDF 24 C
//   device  the source 16 W H; the resampled level 0 and its remainder 2 x 6 N^2 x 16; the chain 6 N^2 x 4/3 x 16;
//           the CDF grid 20 C
//   largest device buffer: the larger of the source (16 W H) and level 0 (6 N^2 x 16)
// On a CPU device (PoCL) the device's buffers are host memory, so the host must hold both. The estimate errs
// high: the arrays above are never all alive at once.
#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>

#include "batch/job_settings.h"
#include "gpu/opencl_runtime.h"

namespace envbake {

struct MemoryEstimate {
  size_t host_bytes = 0, device_bytes = 0, largest_buffer = 0;
  std::string largest_what;  // which array the largest buffer is
};

struct MemoryLimits {
  size_t host_available = 0;        // bytes the process may still take (MemAvailable, ulimit -v), 0: unknown
  size_t device_global = 0;         // CL_DEVICE_GLOBAL_MEM_SIZE, 0: unknown
  size_t device_max_alloc = 0;      // CL_DEVICE_MAX_MEM_ALLOC_SIZE, 0: unknown
  bool device_is_host = false;      // a CPU device: its buffers are host memory
};

struct NotEnoughMemory : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The source is width x height (an equirect; a cube input counts as its 4N x 2N equirect).
MemoryEstimate estimateJobMemory(const Job& job, int width, int height);
// /proc/meminfo's MemAvailable, lowered to what RLIMIT_AS still allows this process.
size_t hostAvailableBytes();
MemoryLimits memoryLimitsOf(const DeviceInfo& device);
// Throws NotEnoughMemory with the figures when the estimate does not fit.
void checkJobFits(const MemoryEstimate& e, const MemoryLimits& limits);

}  // namespace envbake
