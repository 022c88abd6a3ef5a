#include "stages/bc6h_encode.h"

#include <cstring>
#include <stdexcept>
#include <string>

#include "core/stopwatch.h"
#include "io/bc6h_decoder.h"

namespace envbake {

namespace {

int blockCount(const RgbImage& im) { return ((im.width + 3) / 4) * ((im.height + 3) / 4); }

void checkImages(const std::vector<RgbImage>& images) {
  for (size_t i = 0; i < images.size(); ++i)
    if (images[i].width < 1 || images[i].height < 1 || !images[i].rgb)
      throw std::runtime_error("BC6H encoding: image " + std::to_string(i) + " (" + std::to_string(images[i].width) +
                               " x " + std::to_string(images[i].height) + ") is empty or has no texels");
}

// The kernel's tables: the header layouts of the 14 modes, the partitions and their anchors.
std::vector<cl_uchar> layoutTable() {
  std::vector<cl_uchar> t;
  for (int m = 0; m < 14; ++m) t.insert(t.end(), bc6hHeaderLayout(m).begin(), bc6hHeaderLayout(m).end());
  return t;
}

}  // namespace

Bc6hEncoded encodeBc6h(ClRuntime& cl, const std::vector<RgbImage>& images) {
  return encodeBc6h(cl, images, cl.program("bc6h.cl"));
}

Bc6hEncoded encodeBc6h(ClRuntime& cl, const std::vector<RgbImage>& images, const cl::Program& program) {
  checkImages(images);
  Bc6hEncoded out;
  if (images.empty()) return out;
  std::vector<cl_int4> info;
  std::vector<cl_int> blockImage;
  std::vector<float> rgb;
  for (size_t i = 0; i < images.size(); ++i) {
    const RgbImage& im = images[i];
    info.push_back({{cl_int(rgb.size() / 3), im.width, im.height, cl_int(blockImage.size())}});
    blockImage.insert(blockImage.end(), size_t(blockCount(im)), cl_int(i));
    rgb.insert(rgb.end(), im.rgb, im.rgb + size_t(im.width) * im.height * 3);
  }
  const size_t blocks = blockImage.size();
  const std::vector<cl_uchar> layout = layoutTable();
  const std::vector<cl_ushort> partitions(bc6hPartitions().begin(), bc6hPartitions().end());
  const std::vector<cl_uchar> anchors(bc6hAnchors().begin(), bc6hAnchors().end());
  std::vector<cl_uint> packed(blocks * 4), clamped(blocks);
  clCall([&] {
    cl::Kernel k(program, "bc6h_encode");
    const Stopwatch kernelTime;
    cl::Buffer rgbBuf = cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, rgb);
    cl::Buffer infoBuf = cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, info);
    cl::Buffer blockImageBuf = cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, blockImage);
    cl::Buffer layoutBuf = cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, layout);
    cl::Buffer partBuf = cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, partitions);
    cl::Buffer anchorBuf = cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, anchors);
    cl::Buffer blocksBuf = cl.buffer(CL_MEM_WRITE_ONLY, packed.size() * sizeof(cl_uint));
    cl::Buffer clampedBuf = cl.buffer(CL_MEM_WRITE_ONLY, clamped.size() * sizeof(cl_uint));
    int a = 0;
    for (cl::Buffer* b : {&rgbBuf, &infoBuf, &blockImageBuf, &layoutBuf, &partBuf, &anchorBuf}) k.setArg(a++, *b);
    k.setArg(a++, cl_int(blocks));
    k.setArg(a++, blocksBuf);
    k.setArg(a++, clampedBuf);
    // One work-group size for every call: PoCL compiles a kernel once per work-group size it is launched with.
    const size_t group = 64, range = (blocks + group - 1) / group * group;
    cl.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(range), cl::NDRange(group));
    cl.queue().enqueueReadBuffer(blocksBuf, CL_TRUE, 0, packed.size() * sizeof(cl_uint), packed.data());
    cl.queue().enqueueReadBuffer(clampedBuf, CL_TRUE, 0, clamped.size() * sizeof(cl_uint), clamped.data());
    out.kernel_ms = kernelTime.ms();
    return 0;
  });
  for (size_t i = 0; i < images.size(); ++i) {
    Bytes bytes(size_t(blockCount(images[i])) * 16);
    std::memcpy(bytes.data(), packed.data() + size_t(info[i].s[3]) * 4, bytes.size());  // little-endian words
    out.images.push_back(std::move(bytes));
  }
  for (cl_uint c : clamped) out.clamped_values += c;
  return out;
}

}  // namespace envbake
