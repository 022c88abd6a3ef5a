#include "batch/memory_estimate.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/out_of_memory.h"
#include "stages/specular.h"

namespace envbake {

namespace {

size_t levelZeroSize(const Job& job, int width) {
  return size_t(job.cube_size > 0 ? job.cube_size : autoCubeSize(width));
}

// The CDF grid's texels (CdfSettings::width: 0 is the source width capped at 2048).
size_t cdfTexels(const Job& job, int width) {
  if (!job.cdf) return 0;
  const size_t w = size_t(job.cdf_settings.width > 0 ? job.cdf_settings.width : std::min(width, 2048));
  return w * (w / 2);
}

// A number from /proc: the value after `key` in the file, times `unit`; 0 when absent.
size_t procValue(const char* file, const std::string& key, size_t unit) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) {
      std::istringstream v(line.substr(key.size()));
      size_t n = 0;
      v >> n;
      return n * unit;
    }
  return 0;
}

std::string words(const MemoryEstimate& e) {
  return "about " + byteSize(e.host_bytes) + " on the host and " + byteSize(e.device_bytes) + " on the device";
}

}  // namespace

MemoryEstimate estimateJobMemory(const Job& job, int width, int height) {
  const size_t wh = size_t(width) * size_t(height);
  const size_t n = levelZeroSize(job, width), level0 = 6 * n * n;
  const bool chain = job.specular || job.irradiance;
  const size_t chainTexels = chain ? level0 * 4 / 3 : 0;
  const size_t cdf = cdfTexels(job, width);
  MemoryEstimate e;
  e.host_bytes = 24 * wh + (job.input.is_procedural ? 16 * wh : 0) + chainTexels * 20 + 24 * cdf;
  e.device_bytes = 16 * wh + (chain ? 2 * level0 * 16 : 0) + chainTexels * 16 + 20 * cdf;
  e.largest_buffer = 16 * wh;
  e.largest_what = "the source, " + std::to_string(width) + "x" + std::to_string(height) + " float4";
  if (chain && level0 * 16 > e.largest_buffer) {
    e.largest_buffer = level0 * 16;
    e.largest_what = "level 0 of the cube, 6 faces of " + std::to_string(n) + "x" + std::to_string(n) + " float4";
  }
  return e;
}

size_t hostAvailableBytes() {
  size_t available = procValue("/proc/meminfo", "MemAvailable:", 1024);
  rlimit as{};
  if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) {
    const size_t used = procValue("/proc/self/status", "VmSize:", 1024);
    const size_t left = size_t(as.rlim_cur) > used ? size_t(as.rlim_cur) - used : 0;
    available = available ? std::min(available, left) : left;
  }
  return available;
}

MemoryLimits memoryLimitsOf(const DeviceInfo& device) {
  MemoryLimits l;
  l.host_available = hostAvailableBytes();
  l.device_global = size_t(device.global_mem_bytes);
  l.device_max_alloc = size_t(device.max_alloc_bytes);
  l.device_is_host = device.type == "cpu";
  return l;
}

void checkJobFits(const MemoryEstimate& e, const MemoryLimits& l) {
  const std::string advice = "; a smaller cube_size, cdf width or input needs less";
  if (l.device_max_alloc && e.largest_buffer > l.device_max_alloc)
    throw NotEnoughMemory("not enough device memory: its largest buffer would be " + byteSize(e.largest_buffer) +
                          " (" + e.largest_what + "), over the device's largest allocation of " +
                          byteSize(l.device_max_alloc) + advice);
  if (l.device_global && e.device_bytes > l.device_global)
    throw NotEnoughMemory("not enough device memory: the job needs " + words(e) + ", over the device's " +
                          byteSize(l.device_global) + advice);
  const size_t host = e.host_bytes + (l.device_is_host ? e.device_bytes : 0);
  if (l.host_available && host > l.host_available)
    throw NotEnoughMemory("not enough host memory: the job needs " + words(e) +
                          (l.device_is_host ? " (a CPU device's buffers are host memory)" : "") + ", and " +
                          byteSize(l.host_available) + " is available (MemAvailable, ulimit -v)" + advice);
}

}  // namespace envbake
