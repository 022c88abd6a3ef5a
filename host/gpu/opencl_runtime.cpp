#include "gpu/opencl_runtime.h"

#include <algorithm>
#include <cctype>

#include "gpu/fault_injection.h"
#include "gpu/kernel_sources.h"
#include "gpu/program_cache.h"
#include "core/sha256.h"
#include "core/out_of_memory.h"

namespace envbake {

const char* clErrorName(cl_int code) {
  switch (code) {
#define E(x) \
  case x: return #x;
    E(CL_SUCCESS) E(CL_DEVICE_NOT_FOUND) E(CL_DEVICE_NOT_AVAILABLE) E(CL_COMPILER_NOT_AVAILABLE)
    E(CL_MEM_OBJECT_ALLOCATION_FAILURE) E(CL_OUT_OF_RESOURCES) E(CL_OUT_OF_HOST_MEMORY)
    E(CL_PROFILING_INFO_NOT_AVAILABLE) E(CL_MEM_COPY_OVERLAP) E(CL_IMAGE_FORMAT_MISMATCH)
    E(CL_IMAGE_FORMAT_NOT_SUPPORTED) E(CL_BUILD_PROGRAM_FAILURE) E(CL_MAP_FAILURE)
    E(CL_MISALIGNED_SUB_BUFFER_OFFSET) E(CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST)
    E(CL_COMPILE_PROGRAM_FAILURE) E(CL_LINKER_NOT_AVAILABLE) E(CL_LINK_PROGRAM_FAILURE)
    E(CL_DEVICE_PARTITION_FAILED) E(CL_KERNEL_ARG_INFO_NOT_AVAILABLE) E(CL_INVALID_VALUE)
    E(CL_INVALID_DEVICE_TYPE) E(CL_INVALID_PLATFORM) E(CL_INVALID_DEVICE) E(CL_INVALID_CONTEXT)
    E(CL_INVALID_QUEUE_PROPERTIES) E(CL_INVALID_COMMAND_QUEUE) E(CL_INVALID_HOST_PTR)
    E(CL_INVALID_MEM_OBJECT) E(CL_INVALID_IMAGE_FORMAT_DESCRIPTOR) E(CL_INVALID_IMAGE_SIZE)
    E(CL_INVALID_SAMPLER) E(CL_INVALID_BINARY) E(CL_INVALID_BUILD_OPTIONS) E(CL_INVALID_PROGRAM)
    E(CL_INVALID_PROGRAM_EXECUTABLE) E(CL_INVALID_KERNEL_NAME) E(CL_INVALID_KERNEL_DEFINITION)
    E(CL_INVALID_KERNEL) E(CL_INVALID_ARG_INDEX) E(CL_INVALID_ARG_VALUE) E(CL_INVALID_ARG_SIZE)
    E(CL_INVALID_KERNEL_ARGS) E(CL_INVALID_WORK_DIMENSION) E(CL_INVALID_WORK_GROUP_SIZE)
    E(CL_INVALID_WORK_ITEM_SIZE) E(CL_INVALID_GLOBAL_OFFSET) E(CL_INVALID_EVENT_WAIT_LIST)
    E(CL_INVALID_EVENT) E(CL_INVALID_OPERATION) E(CL_INVALID_GL_OBJECT) E(CL_INVALID_BUFFER_SIZE)
    E(CL_INVALID_MIP_LEVEL) E(CL_INVALID_GLOBAL_WORK_SIZE) E(CL_INVALID_PROPERTY)
    E(CL_INVALID_IMAGE_DESCRIPTOR) E(CL_INVALID_COMPILER_OPTIONS) E(CL_INVALID_LINKER_OPTIONS)
    E(CL_INVALID_DEVICE_PARTITION_COUNT)
#undef E
    case -1001: return "CL_PLATFORM_NOT_FOUND_KHR (no OpenCL platform: is pocl-opencl-icd installed?)";
    default: return "unknown OpenCL error";
  }
}

void rethrowCl(const cl::Error& e) {
  throw ClError(std::string(e.what()) + " failed: " + clErrorName(e.err()) + " (" + std::to_string(e.err()) + ")");
}

// clCall without the fault seam's enqueue point: the runtime's own setup (platforms, devices, context, queue).
template <class F>
static auto setupCall(F&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const cl::Error& e) {
    rethrowCl(e);
  }
}

static std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

static std::string typeName(cl_device_type t) {
  if (t & CL_DEVICE_TYPE_GPU) return "gpu";
  if (t & CL_DEVICE_TYPE_CPU) return "cpu";
  if (t & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  return "other";
}

static std::vector<std::pair<DeviceInfo, cl::Device>> enumerate() {
  std::vector<std::pair<DeviceInfo, cl::Device>> out;
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error& e) {
    if (e.err() == -1001) return out;  // no platform at all
    rethrowCl(e);
  }
  for (size_t p = 0; p < platforms.size(); ++p) {
    std::vector<cl::Device> devices;
    try {
      platforms[p].getDevices(CL_DEVICE_TYPE_ALL, &devices);
    } catch (const cl::Error&) {
      continue;  // a platform with no devices
    }
    for (size_t d = 0; d < devices.size(); ++d) {
      DeviceInfo i;
      i.platform = platforms[p].getInfo<CL_PLATFORM_NAME>();
      i.name = devices[d].getInfo<CL_DEVICE_NAME>();
      i.type = typeName(devices[d].getInfo<CL_DEVICE_TYPE>());
      i.version = devices[d].getInfo<CL_DEVICE_VERSION>();
      i.compute_units = devices[d].getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>();
      i.global_mem_bytes = devices[d].getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>();
      i.max_alloc_bytes = devices[d].getInfo<CL_DEVICE_MAX_MEM_ALLOC_SIZE>();
      i.platform_index = int(p);
      i.device_index = int(d);
      out.emplace_back(i, devices[d]);
    }
  }
  return out;
}

std::vector<DeviceInfo> listDevices() {
  std::vector<DeviceInfo> out;
  for (auto& [i, d] : setupCall([] { return enumerate(); })) out.push_back(i);
  return out;
}

ClRuntime::ClRuntime(const std::string& spec) {
  auto all = setupCall([] { return enumerate(); });
  if (all.empty()) throw ClError("no OpenCL device found (is an ICD such as pocl-opencl-icd installed?)");
  const std::pair<DeviceInfo, cl::Device>* chosen = nullptr;
  auto firstOfType = [&](const std::string& t) -> const std::pair<DeviceInfo, cl::Device>* {
    for (auto& e : all)
      if (e.first.type == t) return &e;
    return nullptr;
  };
  const std::string s = lower(spec.empty() ? "auto" : spec);
  if (s == "auto") {
    chosen = firstOfType("gpu");
    if (!chosen) chosen = firstOfType("cpu");
    if (!chosen) chosen = &all.front();
  } else if (s == "cpu" || s == "gpu") {
    chosen = firstOfType(s);
  } else if (auto colon = s.rfind(':'); colon != std::string::npos) {
    const std::string sub = s.substr(0, colon);
    int index = -1;
    try {
      index = std::stoi(s.substr(colon + 1));
    } catch (...) {
    }
    for (auto& e : all)
      if (lower(e.first.platform).find(sub) != std::string::npos && e.first.device_index == index) chosen = &e;
  } else {
    throw ClError("device '" + spec + "' is not auto, cpu, gpu or \"<platform substring>:<index>\"");
  }
  if (!chosen) {
    std::string have;
    for (auto& e : all)
      have += "\n  " + e.first.platform + ":" + std::to_string(e.first.device_index) + " " + e.first.name + " (" +
              e.first.type + ")";
    throw ClError("no OpenCL device matches '" + spec + "'; available:" + have);
  }
  info_ = chosen->first;
  device_ = chosen->second;
  setupCall([&] {
    context_ = cl::Context(device_);
    queue_ = cl::CommandQueue(context_, device_);
    return 0;
  });
}

cl::Buffer ClRuntime::buffer(cl_mem_flags flags, size_t bytes, void* host_ptr) {
  if (info_.max_alloc_bytes > 0 && bytes > info_.max_alloc_bytes)
    throw OutOfMemory(bytes, OutOfMemory::Where::Device, info_.max_alloc_bytes);
  // On a CPU device the buffer's memory is the host's: asking for it at creation (CL_MEM_ALLOC_HOST_PTR) makes a
  // failed allocation an error here, where PoCL would otherwise allocate at first use and abort when it fails.
  if (!host_ptr && info_.type == "cpu") flags |= CL_MEM_ALLOC_HOST_PTR;
  try {
    injectDeviceFault(FaultPoint::Buffer, "clCreateBuffer");
    return cl::Buffer(context_, flags, bytes, host_ptr);
  } catch (const cl::Error& e) {
    if (e.err() == CL_MEM_OBJECT_ALLOCATION_FAILURE || e.err() == CL_OUT_OF_RESOURCES ||
        e.err() == CL_OUT_OF_HOST_MEMORY || e.err() == CL_INVALID_BUFFER_SIZE)
      throw OutOfMemory(bytes, OutOfMemory::Where::Device);
    throw;
  }
}

ClRuntime::~ClRuntime() {
  if (ahead_.joinable()) ahead_.join();
}

void ClRuntime::buildProgramsAhead(std::vector<std::string> files) {
  if (ahead_.joinable()) return;
  ahead_ = std::thread([this, files = std::move(files)] {
    for (const std::string& f : files) {
      try {
        program(f);
      } catch (const std::exception&) {
        // program() reports it again where the bake needs it
      }
    }
  });
}

cl::Program& ClRuntime::program(const std::string& file) {
  const std::lock_guard lock(programs_mutex_);
  if (auto it = programs_.find(file); it != programs_.end()) return it->second;
  const auto& sources = embeddedKernelSources();
  auto src = sources.find(file);
  if (src == sources.end()) throw ClError("kernel file kernels/" + file + " is not embedded");
  return programs_.emplace(file, buildProgram(file, src->second)).first->second;
}

namespace {
// The kernel files prepended to every other one, in order: the conventions' mappings, then the fast inverse
// trigonometric functions (which use PI_F).
const char* const kPreludeFiles[] = {"conventions.cl", "inverse_trig.cl"};
}  // namespace

cl::Program ClRuntime::buildProgram(const std::string& file, const std::string& source) {
  const auto& sources = embeddedKernelSources();
  // #line directives make build-log line numbers refer to the right file.
  std::string text;
  for (const char* prelude : kPreludeFiles) {
    auto it = sources.find(prelude);
    if (it == sources.end()) throw ClError(std::string("kernel file kernels/") + prelude + " is not embedded");
    text += "#line 1 \"kernels/" + std::string(prelude) + "\"\n" + it->second + "\n";
  }
  text += "#line 1 \"kernels/" + file + "\"\n" + source;
  const char* options = "-cl-std=CL1.2";
  const std::string key = programCacheKey(text, options);
  cl::Program program;
  try {
    injectDeviceFault(FaultPoint::Build, "clBuildProgram", file);
    if (std::optional<cl::Program> cached = cachedProgram(key, options)) return *cached;
    program = cl::Program(context_, text);
    program.build({device_}, options);
  } catch (const cl::Error& e) {
    std::string log;
    try {
      log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device_);
    } catch (...) {
    }
    throw ClError("building kernels/" + file + " failed: " + clErrorName(e.err()) + (log.empty() ? "" : "\n" + log));
  }
  storeProgram(key, program);
  return program;
}

std::string ClRuntime::programCacheKey(const std::string& text, const char* options) const {
  std::string what = info_.platform + "\n" + info_.name + "\n" + info_.version + "\n" + options + "\n";
  try {
    what += device_.getInfo<CL_DRIVER_VERSION>() + "\n" + device_.getInfo<CL_DEVICE_VERSION>() + "\n";
  } catch (const cl::Error&) {
  }
  what += text;
  return sha256Bytes(what.data(), what.size());
}

std::string ClRuntime::resultCacheKey(const std::string& file, const std::string& settings) const {
  const auto& sources = embeddedKernelSources();
  std::string text = "result of kernels/" + file + ": " + settings + "\n";
  for (const char* prelude : kPreludeFiles)
    if (auto it = sources.find(prelude); it != sources.end()) text += it->second;
  if (auto it = sources.find(file); it != sources.end()) text += it->second;
  return programCacheKey(text, "");
}

std::optional<cl::Program> ClRuntime::cachedProgram(const std::string& key, const char* options) {
  const std::string binary = readCachedProgram(key);
  if (binary.empty()) return std::nullopt;
  try {
    cl::Program program(context_, {device_}, cl::Program::Binaries{std::vector<unsigned char>(binary.begin(), binary.end())});
    program.build({device_}, options);
    return program;
  } catch (const cl::Error&) {
    return std::nullopt;  // a binary the driver no longer takes: built again from source, and stored anew
  }
}

void ClRuntime::storeProgram(const std::string& key, const cl::Program& program) {
  if (!kernelCacheDir() || !programSeenBefore(key)) return;
  try {
    const std::vector<std::vector<unsigned char>> binaries = program.getInfo<CL_PROGRAM_BINARIES>();
    if (binaries.size() == 1) writeCachedProgram(key, std::string(binaries[0].begin(), binaries[0].end()));
  } catch (const cl::Error&) {
  }
}

}  // namespace envbake
