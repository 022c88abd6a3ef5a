#include "stages/procedural.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"

namespace envbake {

namespace {
// Supersamples per texel side for texels the sun disk partly covers: enough that the disk's diameter spans
// about kSunSamplesAcross of them (coverage error ~1/kSunSamplesAcross of the rim), within [16, 256].
constexpr double kSunSamplesAcross = 64.0;
cl_float4 f4(const Rgb& c) { return {{c[0], c[1], c[2], 0.0f}}; }
}  // namespace

Vec3 elevationAzimuthDirection(double e, double a) {
  e *= kPi / 180.0;
  a *= kPi / 180.0;
  return {std::cos(e) * std::cos(a), std::sin(e), std::cos(e) * std::sin(a)};
}

static int texelOf(Vec3 d, int w, int h) {
  const UV uv = directionToEquirect(d);
  const int i = std::min(int(uv.u * w), w - 1), j = std::min(int(uv.v * h), h - 1);
  return j * w + i;
}

EquirectImage generateProcedural(ClRuntime& cl, const ProceduralSpec& s) {
  EquirectImage img;
  img.width = s.width;
  img.height = s.width / 2;
  const int w = img.width, h = img.height;
  std::vector<cl_float4> pixels(img.texels());
  clCall([&] {
    cl::Program& prog = cl.program("procedural.cl");
    cl::Buffer out = cl.buffer(CL_MEM_WRITE_ONLY, pixels.size() * sizeof(cl_float4));
    cl::Kernel k;
    if (s.kind == ProceduralKind::Sky) {
      const Vec3 sd = elevationAzimuthDirection(s.sun_elevation_deg, s.sun_azimuth_deg);
      const double radius = 0.5 * s.sun_diameter_deg * kPi / 180.0;
      const double diskOmega = 2.0 * kPi * (1.0 - std::cos(radius));
      const int sunTexel = texelOf(sd, w, h);
      const double texelOmega = equirectRowSolidAngle(sunTexel / w, w, h);
      // A disk under a quarter of a texel across goes whole into the texel holding its centre (energy exact);
      // a larger one is supersampled with about kSunSamplesAcross samples across its diameter.
      const bool tiny = 2.0 * radius < 0.25 * (kPi / h);
      const int super = std::clamp(int(std::ceil(kSunSamplesAcross * (kPi / h) / (2.0 * radius))), 16, 256);
      k = cl::Kernel(prog, "procedural_sky");
      k.setArg(0, out);
      k.setArg(1, cl_int(w));
      k.setArg(2, cl_int(h));
      k.setArg(3, f4(s.zenith));
      k.setArg(4, f4(s.horizon));
      k.setArg(5, f4(s.ground));
      k.setArg(6, f4(s.sun_radiance));
      k.setArg(7, cl_float4{{float(sd.x), float(sd.y), float(sd.z), 0.0f}});
      k.setArg(8, cl_float(radius));
      k.setArg(9, cl_int(super));
      k.setArg(10, cl_int(tiny ? sunTexel : -1));
      k.setArg(11, cl_float(tiny ? std::min(1.0, diskOmega / texelOmega) : 0.0));
    } else {
      const bool point = s.kind == ProceduralKind::Point;
      const int t = point ? texelOf(elevationAzimuthDirection(s.elevation_deg, s.azimuth_deg), w, h) : -1;
      k = cl::Kernel(prog, "procedural_fill");
      k.setArg(0, out);
      k.setArg(1, cl_int(w));
      k.setArg(2, cl_int(h));
      k.setArg(3, f4(point ? s.background : s.value));
      k.setArg(4, cl_int(t));
      k.setArg(5, f4(s.value));
    }
    cl.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(size_t(w), size_t(h)));
    cl.queue().enqueueReadBuffer(out, CL_TRUE, 0, pixels.size() * sizeof(cl_float4), pixels.data());
    return 0;
  });
  img.rgb.resize(img.texels() * 3);
  for (size_t t = 0; t < img.texels(); ++t)
    for (int ch = 0; ch < 3; ++ch) img.rgb[3 * t + ch] = pixels[t].s[ch];
  return img;
}

}  // namespace envbake
