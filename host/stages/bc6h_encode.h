// Host driver of kernels/bc6h.cl: BC6H_UF16 blocks (VK_FORMAT_BC6H_UFLOAT_BLOCK, DXGI_FORMAT_BC6H_UF16) of RGB float
// images, every image in one device pass. kernels/bc6h.cl states the fit; host/io/bc6h_decoder.h the format.
//
// An image of w x h texels becomes ceil(w/4) x ceil(h/4) blocks of 16 bytes, row by row; a partial edge block
// repeats the image's last column and row. Channel values outside [0, 65504] (BC6H unsigned's range) are clamped,
// negatives to 0, and counted in clamped_values (the texels inside the image only). Callers pass finite values.
#pragma once
#include <vector>

#include "gpu/opencl_runtime.h"
#include "io/gpu_texture.h"

namespace envbake {

struct RgbImage { int width = 0, height = 0; const float* rgb = nullptr; };  // row-major RGB float
struct Bc6hEncoded { std::vector<Bytes> images; size_t clamped_values = 0; double kernel_ms = 0; };

// Every image in one device pass (or few); images of any size (partial edge blocks replicate edge texels).
// Throws std::runtime_error naming the image when one is empty or has no data.
Bc6hEncoded encodeBc6h(ClRuntime& cl, const std::vector<RgbImage>& images);
// The same with another build of kernels/bc6h.cl (ClRuntime::buildProgram), for benches that compare encoders.
Bc6hEncoded encodeBc6h(ClRuntime& cl, const std::vector<RgbImage>& images, const cl::Program& program);

}  // namespace envbake
