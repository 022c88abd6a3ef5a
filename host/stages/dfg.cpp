#include "stages/dfg.h"


#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "io/exr_codec.h"
#include "io/image_encoder.h"
#include "io/png_codec.h"
#include "core/conventions.h"
#include "core/stopwatch.h"

namespace envbake {

namespace {

// Base-2 radical inverse of k: its bits mirrored about the binary point.
double radicalInverse2(uint32_t k) {
  double x = 0, bit = 0.5;
  for (; k; k >>= 1, bit *= 0.5)
    if (k & 1) x += bit;
  return x;
}

void checkLut(const std::string& path, const DfgLut& lut) {
  if (lut.size < 1 || lut.rg.size() != size_t(lut.size) * lut.size * 2)
    throw std::runtime_error(path + ": the DFG table is empty or its data does not match its size (internal error)");
  for (size_t t = 0; t < lut.rg.size(); ++t)
    if (!std::isfinite(lut.rg[t]))
      throw std::runtime_error(path + ": DFG texel " + std::to_string(t / 2) + " is not finite (internal error)");
}

}  // namespace

const char* dfgSamplingName(DfgSampling s) {
  return s == DfgSampling::VisibleNormals ? "ggx-vndf" : "ggx-half-vector";
}

DfgLut bakeDfgLut(ClRuntime& cl, int size, bool multiscatter, int samples, DfgSampling sampling) {
  if (size < 1 || size > kDfgMaxSize)
    throw std::runtime_error("DFG LUT size " + std::to_string(size) + " is outside 1.." + std::to_string(kDfgMaxSize));
  if (samples < 1) throw std::runtime_error("DFG LUT sample count " + std::to_string(samples) + " is below 1");
  // The Hammersley set u1 = (k + 0.5) / N, phi = 2 pi * radical inverse of k, in the form the kernel uses.
  std::vector<cl_float4> table(samples);
  for (int k = 0; k < samples; ++k) {
    const double u1 = (k + 0.5) / samples, phi = 2.0 * kPi * radicalInverse2(uint32_t(k));
    if (sampling == DfgSampling::VisibleNormals) {
      const double t1 = std::sqrt(u1) * std::cos(phi), t2 = std::sqrt(u1) * std::sin(phi);
      table[k] = {{float(t1), float(t2), float(std::sqrt(1.0 - t1 * t1)), 0.0f}};
    } else {
      table[k] = {{float(u1), float(1.0 - u1), float(std::cos(phi)), float(std::sin(phi))}};
    }
  }
  DfgLut lut;
  lut.size = size;
  lut.multiscatter = multiscatter;
  lut.samples = samples;
  lut.sampling = sampling;
  lut.rg.resize(size_t(size) * size * 2);
  clCall([&] {
    cl::Kernel k(cl.program("dfg.cl"), sampling == DfgSampling::VisibleNormals ? "dfg_lut" : "dfg_lut_half_vectors");
    const Stopwatch kernelTime;
    cl::Buffer tableBuf = cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, table);
    cl::Buffer dstBuf = cl.buffer(CL_MEM_WRITE_ONLY, lut.rg.size() * sizeof(float));
    k.setArg(0, tableBuf);
    k.setArg(1, cl_int(samples));
    k.setArg(2, cl_int(size));
    k.setArg(3, cl_int(multiscatter ? 1 : 0));
    k.setArg(4, dstBuf);
    cl.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(size_t(size), size_t(size)));
    cl.queue().enqueueReadBuffer(dstBuf, CL_TRUE, 0, lut.rg.size() * sizeof(float), lut.rg.data());
    lut.kernel_ms = kernelTime.ms();
    return 0;
  });
  return lut;
}

void writeDfgExr(const std::string& path, const DfgLut& lut) {
  checkLut(path, lut);
  ExrImageView v;
  v.width = v.height = lut.size, v.names = {"R", "G"}, v.sample = ExrSample::Float, v.data = lut.rg.data();
  writeImageFile(path, encodeExr(path, v));
}

void writeDfgPng16(const std::string& path, const DfgLut& lut) {
  checkLut(path, lut);
  const size_t texels = size_t(lut.size) * lut.size;
  std::vector<uint16_t> rgb(texels * 3, 0);
  for (size_t t = 0; t < texels; ++t)
    for (int ch = 0; ch < 2; ++ch)
      rgb[3 * t + ch] = uint16_t(std::lround(std::clamp(double(lut.rg[2 * t + ch]), 0.0, 1.0) * 65535.0));
  // The values are data, not colours: the file has no gAMA, sRGB or iCCP chunk that a loader (a browser decoding
  // a texture) could act on.
  writeImageFile(path, encodePng(path, lut.size, lut.size, 3, 16, rgb.data()));
}

}  // namespace envbake
