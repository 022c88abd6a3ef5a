// kernels/inverse_trig.cl: each function against the double-precision one, on the device, within its stated bound
// plus float rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "gpu/opencl_runtime.h"
#include "test_support.h"

using namespace envbake;

namespace {

// out[4 i .. 4 i + 3] = fast_acos(x), fast_asin(x), sin_upper(r), fast_atan2(y, x') for input i.
const char* kProbe = R"(
kernel void probe(global const float4* in, global float4* out) {
  const int i = get_global_id(0);
  const float4 a = in[i];
  out[i] = (float4)(fast_acos(a.x), fast_asin(a.x), sin_upper(a.y), fast_atan2(a.z, a.w));
}
)";

struct Errors {
  double acos = 0, asin = 0, sinBelow = 0, sinAbove = 0, atan2 = 0;
};

Errors probe(const std::vector<cl_float4>& in) {
  ClRuntime& cl = test::runtime();
  cl::Program prog = cl.buildProgram("inverse_trig_probe.cl", kProbe);
  std::vector<cl_float4> out(in.size());
  cl::Buffer inBuf = cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, in);
  cl::Buffer outBuf = cl.buffer(CL_MEM_WRITE_ONLY, out.size() * sizeof(cl_float4));
  cl::Kernel k(prog, "probe");
  k.setArg(0, inBuf);
  k.setArg(1, outBuf);
  cl.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(in.size()));
  cl.queue().enqueueReadBuffer(outBuf, CL_TRUE, 0, out.size() * sizeof(cl_float4), out.data());
  Errors e;
  for (size_t i = 0; i < in.size(); ++i) {
    const double x = in[i].s[0], r = in[i].s[1], y = in[i].s[2], xx = in[i].s[3];
    e.acos = std::max(e.acos, std::fabs(out[i].s[0] - std::acos(x)));
    e.asin = std::max(e.asin, std::fabs(out[i].s[1] - std::asin(x)));
    e.sinBelow = std::max(e.sinBelow, std::sin(r) - out[i].s[2]);
    e.sinAbove = std::max(e.sinAbove, out[i].s[2] - std::sin(r));
    double d = std::fabs(out[i].s[3] - std::atan2(y, xx));
    e.atan2 = std::max(e.atan2, std::min(d, 2 * M_PI - d));  // -pi and pi are the same direction
  }
  return e;
}

}  // namespace

TEST(InverseTrig, EachFunctionIsWithinItsStatedBound) {
  // x over [-1, 1] with its ends and the values next to them; r over [0, 1.1]; (y, x') around the circle, with the
  // axes, the diagonals and the origin.
  std::vector<cl_float4> in;
  const int steps = 20001;
  for (int k = 0; k < steps; ++k) {
    const double t = double(k) / (steps - 1), phi = 2 * M_PI * t - M_PI;
    in.push_back({{float(2 * t - 1), float(1.1 * t), float(std::sin(phi) * (1 + 7 * t)), float(std::cos(phi) * (1 + 7 * t))}});
  }
  for (float x : {-1.0f, 1.0f, std::nextafter(1.0f, 0.0f), std::nextafter(-1.0f, 0.0f), 0.0f, 1e-7f})
    in.push_back({{x, 0.0f, x, 1.0f - std::fabs(x)}});
  in.push_back({{0.5f, 1e-6f, 0.0f, 0.0f}});
  in.push_back({{0.5f, 0.5f, 1.0f, -1.0f}});
  in.push_back({{0.5f, 0.5f, -1.0f, -1.0f}});
  const Errors e = probe(in);
  // The polynomials' bounds (2e-8 rad, 2e-6 rad, sin's Taylor remainder) plus float rounding of results near pi.
  EXPECT_LT(e.acos, 2e-8 + 5e-7) << e.acos;
  EXPECT_LT(e.asin, 2e-8 + 5e-7) << e.asin;
  EXPECT_LT(e.atan2, 2e-6 + 5e-7) << e.atan2;
  // sin_upper bounds sin from above to float rounding, and stays within 1e-7 plus rounding of it.
  EXPECT_LT(e.sinBelow, 2e-7) << e.sinBelow;
  EXPECT_LT(e.sinAbove, 1e-7 + 2e-7) << e.sinAbove;
  std::printf("inverse_trig: acos %.2e, asin %.2e, atan2 %.2e rad; sin_upper -%.2e +%.2e\n", e.acos, e.asin, e.atan2,
              e.sinBelow, e.sinAbove);
}
