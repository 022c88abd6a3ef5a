#include "gpu/fault_injection.h"

#include <atomic>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "gpu/opencl_runtime.h"

namespace envbake {

namespace {

struct FaultPlan {
  FaultPoint point = FaultPoint::Enqueue;
  std::string file;  // builds of this kernel file only; "" for every file
  cl_int code = CL_SUCCESS;
  long count = 1;    // LONG_MAX: all
};

cl_int codeNamed(const std::string& name) {
  for (cl_int c = 0; c >= -70; --c)
    if (name == clErrorName(c)) return c;
  throw std::runtime_error("ENVBAKE_TEST_CL_FAULT: unknown OpenCL error " + name);
}

FaultPoint pointNamed(const std::string& name, std::string& file) {
  if (name == "buffer") return FaultPoint::Buffer;
  if (name == "enqueue") return FaultPoint::Enqueue;
  if (name == "build") return FaultPoint::Build;
  if (name.rfind("build=", 0) == 0) return file = name.substr(6), FaultPoint::Build;
  throw std::runtime_error("ENVBAKE_TEST_CL_FAULT: unknown point " + name + " (build, build=<file>, buffer, enqueue)");
}

// The plan in the environment, read once; nothing when unset.
std::optional<FaultPlan> readPlan() {
  const char* spec = std::getenv("ENVBAKE_TEST_CL_FAULT");
  if (!spec || !*spec) return std::nullopt;
  const std::string s = spec;
  const size_t a = s.find(':'), b = s.find(':', a == std::string::npos ? a : a + 1);
  if (a == std::string::npos) throw std::runtime_error("ENVBAKE_TEST_CL_FAULT: expected <point>:<error>[:<count>]");
  FaultPlan p;
  p.point = pointNamed(s.substr(0, a), p.file);
  p.code = codeNamed(s.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1));
  if (b != std::string::npos) p.count = s.substr(b + 1) == "all" ? LONG_MAX : std::stol(s.substr(b + 1));
  return p;
}

const std::optional<FaultPlan>& plan() {
  static const std::optional<FaultPlan> p = readPlan();
  return p;
}

std::atomic<long> g_fired{0};

}  // namespace

void injectDeviceFault(FaultPoint point, const char* call, const std::string& file) {
  const std::optional<FaultPlan>& p = plan();
  if (!p || p->point != point || (!p->file.empty() && p->file != file)) return;
  if (p->count != LONG_MAX && g_fired.fetch_add(1) >= p->count) return;
  throw cl::Error(p->code, call);
}

}  // namespace envbake
