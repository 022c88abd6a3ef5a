// OpenCL platform and device selection, program building and error reporting.
//
// Device specs: "auto" (a GPU if there is one, else a CPU, else any device), "cpu", "gpu", or
// "<platform substring>:<index>" (case-insensitive substring of the platform name, device index in it).
#pragma once
#include <CL/opencl.hpp>

#include "gpu/fault_injection.h"

#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace envbake {

// An OpenCL failure: names the call that failed and the error code's name.
struct ClError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* clErrorName(cl_int code);
// Rethrows a cl::Error as ClError "<call> failed: <name> (<code>)"; other exceptions pass through.
[[noreturn]] void rethrowCl(const cl::Error& e);

struct DeviceInfo {
  std::string platform, name, type, version;
  cl_uint compute_units = 0;
  cl_ulong global_mem_bytes = 0, max_alloc_bytes = 0;
  int platform_index = 0, device_index = 0;
};

std::vector<DeviceInfo> listDevices();

class ClRuntime {
 public:
  // Throws ClError when no device matches the spec (the message lists what there is).
  explicit ClRuntime(const std::string& deviceSpec);
  ~ClRuntime();  // waits for buildProgramsAhead's thread

  const DeviceInfo& info() const { return info_; }
  cl::Context& context() { return context_; }
  cl::CommandQueue& queue() { return queue_; }
  const cl::Device& device() const { return device_; }

  // A device buffer of `bytes` (host_ptr as for cl::Buffer). A buffer larger than the device's largest allocation,
  // or one the device cannot allocate, throws OutOfMemory naming the size.
  cl::Buffer buffer(cl_mem_flags flags, size_t bytes, void* host_ptr = nullptr);
  template <class T>
  cl::Buffer buffer(cl_mem_flags flags, const std::vector<T>& v) {
    return buffer(flags, v.size() * sizeof(T), const_cast<void*>(static_cast<const void*>(v.data())));
  }

  // Builds kernels/conventions.cl and kernels/inverse_trig.cl followed by kernels/<file> (cached per file). A build
  // failure throws ClError carrying the kernel file name and the full build log. Thread-safe: a program another
  // thread is building is waited for.
  cl::Program& program(const std::string& file);
  // Builds these kernel files' programs on a thread of their own, in order, so that a bake finds them built
  // (tens of milliseconds each on PoCL, even from the cache) while it reads and prepares its input. A failure is
  // left for program() to report where the program is needed. Once per runtime.
  void buildProgramsAhead(std::vector<std::string> files);
  // Builds the same prelude followed by source, reporting failures as from kernels/<file>; from the binary kept
  // by an earlier run when there is one (host/gpu/program_cache.h), and keeps this one's.
  cl::Program buildProgram(const std::string& file, const std::string& source);

  // Held around every piece of device work when jobs run on several host threads (envbake bake --jobs N): the
  // device does one job's work at a time while other threads load, encode and write files.
  std::mutex& deviceMutex() { return device_mutex_; }

  // The key under which a result of kernels/<file> on this device, made with `settings` (every input in words), is
  // kept across runs (host/gpu/program_cache.h): it changes with the platform, device, driver, the kernel's source
  // and the settings.
  std::string resultCacheKey(const std::string& file, const std::string& settings) const;

 private:
  std::string programCacheKey(const std::string& text, const char* options) const;
  std::optional<cl::Program> cachedProgram(const std::string& key, const char* options);
  void storeProgram(const std::string& key, const cl::Program& program);
  DeviceInfo info_;
  cl::Device device_;
  cl::Context context_;
  cl::CommandQueue queue_;
  std::map<std::string, cl::Program> programs_;
  std::mutex programs_mutex_;
  std::mutex device_mutex_;
  std::thread ahead_;
};

// Runs fn, converting cl::Error to ClError with the call name (a stage's device work: the fault seam's enqueue point).
template <class F>
auto clCall(F&& fn) -> decltype(fn()) {
  try {
    injectDeviceFault(FaultPoint::Enqueue, "clEnqueueNDRangeKernel");
    return fn();
  } catch (const cl::Error& e) {
    rethrowCl(e);
  }
}

}  // namespace envbake
