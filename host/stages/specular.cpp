#include "stages/specular.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/conventions.h"
#include "stages/cube_pyramid.h"
#include "stages/cube_resample.h"
#include "stages/specular_window.h"
#include "core/ggx_sampling.h"
#include "core/stopwatch.h"

namespace envbake {

int specularLevelCount(int cubeSize, int minFaceSize) {
  int k = 1;
  for (int n = cubeSize; n / 2 >= std::max(minFaceSize, 1); n /= 2) ++k;
  return k;
}

int autoCubeSize(int sourceWidth) {
  int n = 1;
  while (n * 2 <= kMaxCubeSize && double(n * 2) <= sourceWidth / kPi) n *= 2;
  return n;
}

namespace {

template <class T>
cl::Buffer upload(ClRuntime& cl, const std::vector<T>& v) {
  if (v.empty()) {
    const T zero{};
    return cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(T), const_cast<T*>(&zero));
  }
  return cl.buffer(CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v);
}

CubeMap readCube(ClRuntime& cl, cl::Buffer& buf, int n) {
  std::vector<cl_float4> out(size_t(6) * n * n);
  cl.queue().enqueueReadBuffer(buf, CL_TRUE, 0, out.size() * sizeof(cl_float4), out.data());
  CubeMap c(n);
  for (size_t t = 0; t < out.size(); ++t)
    for (int ch = 0; ch < 3; ++ch) c.rgb[t * 3 + ch] = out[t].s[ch];
  return c;
}

// The pyramid's level table as kernels/specular.cl reads it: each level's first texel, then each level's face size.
cl::Buffer levelTable(ClRuntime& cl, const std::vector<size_t>& offsets, const std::vector<int>& sizes) {
  std::vector<cl_int> t;
  for (size_t o : offsets) t.push_back(cl_int(o));
  for (int sz : sizes) t.push_back(sz);
  return upload(cl, t);
}

// The FIS draw table: l in the frame n = +z, and 0.5 log2(omega_s), omega_s = 1 / (N pdf).
std::vector<cl_float4> fisTable(int count, double alpha) {
  std::vector<cl_float4> t;
  for (const LobeSample& s : ggxLobeSamples(count, alpha)) {
    const double omegaS = 1.0 / (count * s.pdf);
    t.push_back({{float(s.l.x), float(s.l.y), float(s.l.z), float(0.5 * std::log2(omegaS))}});
  }
  return t;
}

// The draw table as specular_fis_lanes reads it: 5 planes of `count` floats (a multiple of 16), l.x, l.y, l.z,
// 0.5 log2(omega_s) and the weight n.l; padding is l = (0, 0, 1) with weight 0.
std::vector<float> fisLaneTable(const std::vector<cl_float4>& draws, int& count) {
  count = int((draws.size() + 15) / 16 * 16);
  std::vector<float> t(size_t(5) * count, 0.0f);
  for (int k = 0; k < count; ++k) {
    const bool real = size_t(k) < draws.size();
    const cl_float4 l = real ? draws[size_t(k)] : cl_float4{{0.f, 0.f, 1.f, 0.f}};
    for (int c = 0; c < 4; ++c) t[size_t(c) * count + k] = l.s[c];
    t[size_t(4) * count + k] = real ? l.s[2] : 0.0f;
  }
  return t;
}

// How far from R a draw that FIS reads at lod 0 can land: the largest |l.x|, |l.y| over the draws whose lod is 0 at
// a face's centre (it is larger elsewhere), the bound kernels/specular.cl equirect_texel's series rest on.
float sourceReadReach(const std::vector<cl_float4>& table, double lodOffset) {
  float reach = 0;
  for (const cl_float4& l : table)
    if (l.s[3] + lodOffset <= 0) reach = std::max({reach, std::fabs(l.s[0]), std::fabs(l.s[1])});
  return reach;
}

// The texels that specular_fis_pole may have to rewrite: those whose sin theta is below reach ((w / 2 pi) / 0.02)^(1/3)
// (kernels/specular.cl equirect_frame), a square around the centres of faces +Y and -Y (a^2 + b^2 < s^2 / (1 - s^2)
// there), two texels wider than the bound; every texel where the bound reaches the side faces (sin theta >= sqrt(2/3)
// on them). The kernel decides each texel itself, so the range need only hold them all.
struct PoleRange {
  int first, count, face, faces;
};
PoleRange poleRange(int n, int width, double reach) {
  const double s = reach * std::cbrt(width / (2 * kPi) / 0.02);
  if (s >= 0.8) return {0, n, 0, 6};
  const double rho = s / std::sqrt(1 - s * s);
  const int first = std::max(int(std::floor((1 - rho) * n / 2 - 0.5)) - 2, 0);
  const int last = std::min(int(std::ceil((1 + rho) * n / 2 - 0.5)) + 2, n - 1);
  return {first, last - first + 1, 2, 2};
}

// The quadrature's table for pyramid level lv (kernels/specular.cl specular_quadrature): its texels, face-major, as 7
// planes of `count` floats (a multiple of 16, the padding with omega 0): the unit centre direction x, y, z, the exact
// solid angle, and the texel's r, g, b, read back from the device pyramid without its borders.
std::vector<float> quadratureTable(ClRuntime& cl, const SpecularSource& src, size_t lv, int& count) {
  const int np = src.pyramid_sizes[lv], stride = np + 2;
  std::vector<cl_float4> level(size_t(6) * stride * stride);
  cl.queue().enqueueReadBuffer(src.pyramid, CL_TRUE, src.pyramid_offsets[lv] * sizeof(cl_float4),
                               level.size() * sizeof(cl_float4), level.data());
  const int texels = 6 * np * np;
  count = (texels + 15) / 16 * 16;
  std::vector<float> t(size_t(7) * count, 0.0f);
  const std::vector<double> omega = faceTexelSolidAngles(np);  // the same on every face
  int k = 0;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < np; ++j)
      for (int i = 0; i < np; ++i, ++k) {
        const Vec3 d = glm::normalize(cubeDirection(f, texelCoord(i, np), texelCoord(j, np)));
        const cl_float4& v = level[(size_t(f) * stride + j + 1) * stride + i + 1];
        const float plane[7] = {float(d.x), float(d.y), float(d.z), float(omega[size_t(j) * np + i]), v.s[0], v.s[1], v.s[2]};
        for (int c = 0; c < 7; ++c) t[size_t(c) * count + k] = plane[c];
      }
  return t;
}

// kernels/specular.cl's enum BaseRead: how FIS reads the environment at lod 0.
enum class BaseRead : cl_int { Bilinear = 0, BaseTexels = 1, SourceTexels = 2 };

// The equirect remainder on the device, for FIS reads of its own texels (SpecularSource::source_rem).
void uploadEquirectRemainder(ClRuntime& cl, const EquirectImage& img, const std::vector<float>& keep,
                             SpecularSource& src) {
  std::vector<float> rem(img.rgb.size());
  for (size_t t = 0; t < img.texels(); ++t)
    for (int c = 0; c < 3; ++c) rem[3 * t + c] = img.rgb[3 * t + c] * keep[t];
  src.source_rem = upload(cl, rem);
  src.source_width = img.width;
  src.source_height = img.height;
  src.source_yaw_deg = img.yaw_deg;
}

// The remainder's base face size for a cube input: the base (a power of two), or, where the input's texels nest
// into n0, the finest size up to the base that they nest into (no finer than the input).
int remainderCubeSize(int inputSize, int n0, int base) {
  if (!cubeTexelsNest(inputSize, n0)) return base;
  int nb = n0;
  while (nb * 2 <= std::min(base, inputSize) && cubeTexelsNest(inputSize, nb * 2)) nb *= 2;
  return nb;
}

// cube_size: auto by content: level 0 at the size the map needs, from the cap's (which src holds).
void cutLevel0ToContent(const CubeSizeSearch& search, SpecularSource& src) {
  src.size_choice = chooseCubeSizeByContent(src.level0, search.min_size, search.limit);
  if (src.size_choice.face_size == src.n0) return;
  src.cap_level0 = std::move(src.level0);
  cutLevel0(src, src.size_choice.face_size);
}

// A bright texel's angular half-diagonal, about |du + dv| (kernels/specular.cl bright_sum's rho).
float brightRho(const BrightTexel& b) {
  return float(std::max(glm::length(b.du + b.dv), glm::length(b.du - b.dv)));
}

// The bright texels as kernels/specular.cl bright_sum_lanes reads them: 7 planes of `lanes` floats (a multiple of 16),
// direction x, y, z, energy r, g, b, and rho (the angular half-diagonal, as bright_du's w); padding has energy 0,
// rho 0 and direction +Z.
std::vector<float> brightLaneTable(const std::vector<BrightTexel>& texels, int& lanes) {
  lanes = int((texels.size() + 15) / 16 * 16);
  std::vector<float> t(size_t(7) * lanes, 0.0f);
  for (int k = 0; k < lanes; ++k) {
    if (size_t(k) >= texels.size()) {
      t[size_t(2) * lanes + k] = 1.0f;
      continue;
    }
    const BrightTexel& b = texels[size_t(k)];
    const float rho = brightRho(b);
    const float plane[7] = {b.dir.x, b.dir.y, b.dir.z, b.energy[0], b.energy[1], b.energy[2], rho};
    for (int c = 0; c < 7; ++c) t[size_t(c) * lanes + k] = plane[c];
  }
  return t;
}

}  // namespace

SpecularSource prepareSpecularSource(ClRuntime& cl, const EquirectImage& img, int n0, double thresholdOverMean,
                                     size_t maxBright, const CubeMap* native, int minBase,
                                     const CubeSizeSearch* search) {
  SpecularSource src;
  src.n0 = n0;
  const bool cube = native && native->size > 0;
  // 1. The bright texels, split off: the source's own texels, equirect or cube.
  const BrightSplit split = cube ? splitBrightTexels(*native, thresholdOverMean, maxBright)
                                 : splitBrightTexels(img, thresholdOverMean, maxBright);
  src.bright = {split.threshold, thresholdOverMean, split.energy_fraction, split.remainder_max_over_mean,
                split.remainder_cv, split.texels.size()};
  // 2. Level 0 and the remainder's base cube (remainderBaseSize: n0, or 32 for smaller cubes): one pass of the
  // footprint kernel (two when the sizes differ), or the input cube's box filter.
  const int base = std::max(remainderBaseSize(n0), minBase);
  src.base_at_source = 2 * base > sourceFaceSize(img, native);  // narrowLobeBaseSize's bound
  CubeMap remainder;
  if (cube) {
    const Stopwatch boxTime;
    src.level0 = resampleCube(*native, n0);
    CubeMap kept = *native;
    for (size_t t = 0; t < split.keep.size(); ++t)
      for (int c = 0; c < 3; ++c) kept.rgb[3 * t + c] *= split.keep[t];
    remainder = resampleCube(kept, remainderCubeSize(native->size, n0, base));
    src.resample.kernel_ms = boxTime.ms();
    src.resample.refine = 0;
    src.level0_method = "the input cube (" + std::to_string(native->size) + "^2 faces) box-filtered to " +
                        std::to_string(n0) + (cubeTexelsNest(native->size, n0)
                                                  ? ": exact, its texels nest"
                                                  : ": exact, each texel cut by the other grid's edges");
  } else {
    src.level0 = resampleToCube(cl, img, n0, split.keep, remainder, &src.resample);
    if (base > n0) {
      ResampleInfo fine;
      resampleToCube(cl, img, base, split.keep, remainder, &fine);
      src.resample.kernel_ms += fine.kernel_ms;
    }
    src.level0_method = src.resample.symmetric
                            ? "exact box filter: every source texel clipped against each cube texel, each clip "
                              "serving the texel's images under the map's mirrors and quarter turns"
                            : "exact box filter: every source texel clipped against each cube texel";
  }
  if (search) cutLevel0ToContent(*search, src);
  // 3. The remainder's pyramid, and everything on the device.
  const Stopwatch pyramidTime;
  const CubePyramid pyr = buildCubePyramid(remainder);
  src.pyramid_ms = pyramidTime.ms();
  src.pyramid_sizes = pyr.sizes;
  src.pyramid_offsets = pyr.offsets;
  clCall([&] {
    std::vector<cl_float4> bdir, benergy, bdu, bdv;
    for (const BrightTexel& b : split.texels) {
      bdir.push_back({{b.dir.x, b.dir.y, b.dir.z, 0.f}});
      benergy.push_back({{b.energy[0], b.energy[1], b.energy[2], 0.f}});
      const float rho = brightRho(b);
      src.bright.max_rho = std::max(src.bright.max_rho, double(rho));
      bdu.push_back({{b.du.x, b.du.y, b.du.z, rho}});
      bdv.push_back({{b.dv.x, b.dv.y, b.dv.z, rho}});
    }
    src.bright_count = int(bdir.size());
    src.bright_lane_table = upload(cl, brightLaneTable(split.texels, src.bright_lanes));
    src.pyramid = upload(cl, pyr.rgba);
    src.bright_dir = upload(cl, bdir);
    src.bright_energy = upload(cl, benergy);
    src.bright_du = upload(cl, bdu);
    src.bright_dv = upload(cl, bdv);
    src.offsets = levelTable(cl, pyr.offsets, pyr.sizes);
    if (!cube && src.base_at_source) {
      uploadEquirectRemainder(cl, img, split.keep, src);
    } else {
      src.source_rem = upload(cl, std::vector<float>{});
    }
    return 0;
  });
  return src;
}

namespace {

// The bright texels' arguments, which both specular kernels take in this order from argument `first` on.
void setBrightArgs(cl::Kernel& k, cl_uint first, const SpecularSource& src) {
  k.setArg(first, src.bright_dir);
  k.setArg(first + 1, src.bright_energy);
  k.setArg(first + 2, src.bright_du);
  k.setArg(first + 3, src.bright_dv);
  k.setArg(first + 4, cl_int(src.bright_count));
}

// The quadrature over one pyramid level (kernels/specular.cl specular_quadrature), into dst.
void enqueueQuadrature(ClRuntime& cl, cl::Program& prog, const SpecularSource& src, const LevelPlan& p, cl::Buffer& dst) {
  const int n = p.face_size, levels = int(src.pyramid_sizes.size());
  const int lv = int(std::find(src.pyramid_sizes.begin(), src.pyramid_sizes.end(), p.quadrature_face_size) -
                     src.pyramid_sizes.begin());
  if (lv >= levels) throw std::runtime_error("quadrature face size is not a pyramid level (internal error)");
  int count = 0;
  cl::Buffer table = upload(cl, quadratureTable(cl, src, size_t(lv), count));
  cl::Kernel k(prog, "specular_quadrature");
  k.setArg(0, table);
  k.setArg(1, cl_int(count));
  setBrightArgs(k, 2, src);
  k.setArg(7, cl_float(p.alpha * p.alpha));
  k.setArg(8, cl_int(n));
  k.setArg(9, src.bright_lane_table);
  k.setArg(10, cl_int(src.bright_lanes));
  k.setArg(11, dst);
  cl.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(size_t(n), size_t(n), 6));
}

// The window quadrature (kernels/specular.cl specular_window; host/stages/specular_window.h), into dst.
void enqueueWindow(ClRuntime& cl, cl::Program& prog, const SpecularSource& src, const LevelPlan& p, cl::Buffer& dst,
                   std::vector<cl::Buffer>& keep) {
  const int n = p.face_size;
  if (n % 8 != 0) throw std::logic_error("the window quadrature needs faces of a multiple of 8 (internal error)");
  const std::vector<WindowRing> rings = windowRings(p.quadrature_face_size, p.alpha);
  std::vector<WindowLevel> levels;
  for (const WindowRing& r : rings) {
    const size_t lv = size_t(std::find(src.pyramid_sizes.begin(), src.pyramid_sizes.end(), r.face_size) -
                             src.pyramid_sizes.begin());
    if (lv >= src.pyramid_sizes.size()) throw std::runtime_error("window face size is not a pyramid level (internal error)");
    WindowLevel l;
    l.face_size = r.face_size;
    l.planes = quadratureTable(cl, src, lv, l.count);
    levels.push_back(std::move(l));
  }
  const WindowLists lists = windowLists(rings, levels, n);
  keep = {upload(cl, lists.texels), upload(cl, lists.entries), upload(cl, lists.first), upload(cl, lists.bands),
          upload(cl, lists.horizon)};
  cl::Kernel k(prog, "specular_window");
  k.setArg(0, keep[0]);
  k.setArg(1, cl_int(lists.stride));
  k.setArg(2, keep[1]);
  k.setArg(3, keep[2]);
  k.setArg(4, keep[3]);
  k.setArg(5, cl_int(rings.size()));
  k.setArg(6, cl_float(p.alpha * p.alpha));
  k.setArg(7, cl_float((p.alpha * p.alpha / kPi) / ggxLobeIntegral(p.alpha)));
  k.setArg(8, cl_int(n));
  k.setArg(9, src.bright_dir);
  k.setArg(10, src.bright_energy);
  k.setArg(11, cl_int(src.bright_count));
  k.setArg(12, keep[4]);
  k.setArg(13, dst);
  cl.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(size_t(n / 4), size_t(n / 4), 6));
}

// How FIS reads the environment at lod 0 for a lobe of this alpha on a pyramid of base face size nb.
BaseRead fisBaseRead(const SpecularSource& src, double alpha, double nb) {
  // A base at the source's resolution (narrow lobes raise it there) means the lobe's core is read texel by texel
  // where the lobe is narrower than a base texel: alpha < 4 rho, rho the texel's angular half-diagonal at a face's
  // centre (the rule kernels/specular.cl applies to bright texels). The texels read are the source's own: the
  // equirect's where it came as one (a cube resampled from it is another piecewise-constant function), else the
  // base, which is then the input cube's. A coarser base is read bilinearly: it stands for finer texels
  // (measured: nearest reads there were 0.36 -> 0.43% relRMSE worse, a sky at cube 64, level 1).
  const bool narrow = src.base_at_source && alpha < 4 * std::atan(std::sqrt(2.0) / nb);
  // The equirect's own texels pay where the lobe is narrower than one of them (2 pi / w at the equator): measured
  // on forest and pedestrian_overpass, relRMSE 3.7 -> 0.91% and 2.3 -> 0.56% at alpha 0.0031, but 0.82 -> 0.94%
  // and 0.62 -> 0.82% at 0.0098, where the variance of the finer texels outweighs what the base misplaces.
  const bool equirect = narrow && src.source_width > 0 && alpha < 2 * kPi / src.source_width;
  return equirect ? BaseRead::SourceTexels : narrow ? BaseRead::BaseTexels : BaseRead::Bilinear;
}

// FIS with bilinear reads, 16 draws at a time (kernels/specular.cl specular_fis_lanes), into dst.
void enqueueFisLanes(ClRuntime& cl, cl::Program& prog, const SpecularSource& src, const LevelPlan& p,
                     const std::vector<cl_float4>& draws, double lodOffset, double brightScale, cl::Buffer& dst) {
  const int n = p.face_size;
  int count = 0;
  cl::Buffer lanes = upload(cl, fisLaneTable(draws, count));
  cl::Kernel k(prog, "specular_fis_lanes");
  k.setArg(0, src.pyramid);
  k.setArg(1, src.offsets);
  k.setArg(2, cl_int(src.pyramid_sizes.size()));
  k.setArg(3, lanes);
  k.setArg(4, cl_int(count));
  k.setArg(5, cl_float(lodOffset));
  setBrightArgs(k, 6, src);
  k.setArg(11, cl_float(p.alpha * p.alpha));
  k.setArg(12, cl_float(brightScale));
  k.setArg(13, cl_int(n));
  k.setArg(14, src.bright_lane_table);
  k.setArg(15, cl_int(src.bright_lanes));
  k.setArg(16, dst);
  cl.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(size_t(n), size_t(n), 6));
}

// FIS (kernels/specular.cl: specular_fis_lanes for bilinear reads, else specular_fis, and specular_fis_pole for an
// equirect read), into dst.
void enqueueFis(ClRuntime& cl, cl::Program& prog, const SpecularSource& src, const LevelPlan& p, cl::Buffer& dst) {
  const int n = p.face_size, levels = int(src.pyramid_sizes.size());
  const float a2 = float(p.alpha * p.alpha);
  const std::vector<cl_float4> table = fisTable(p.samples, p.alpha);
  cl::Buffer samples = upload(cl, table);
  // lod = 0.5 log2(omega_s) - 0.5 log2((2 / Nb)^2 m^3) + bias, Nb the pyramid's base face size.
  const double nb = src.pyramid_sizes.front();
  const double lodOffset = p.lod_bias - 0.5 * std::log2(4.0 / (nb * nb));
  const double brightScale = (p.alpha * p.alpha / kPi) / ggxLobeIntegral(p.alpha);
  const BaseRead read = fisBaseRead(src, p.alpha, nb);
  const double yaw = src.source_yaw_deg * kPi / 180.0;
  const float reach = sourceReadReach(table, lodOffset);
  if (read == BaseRead::Bilinear) return enqueueFisLanes(cl, prog, src, p, table, lodOffset, brightScale, dst);
  // specular_fis computes every texel; for an equirect read, specular_fis_pole then rewrites those near the poles.
  for (const char* name : {"specular_fis", "specular_fis_pole"}) {
    const bool pole = name == std::string("specular_fis_pole");
    if (pole && read != BaseRead::SourceTexels) continue;
    cl::Kernel k(prog, name);
    k.setArg(0, src.pyramid);
    k.setArg(1, src.offsets);
    k.setArg(2, cl_int(levels));
    k.setArg(3, samples);
    k.setArg(4, cl_int(table.size()));
    k.setArg(5, cl_float(lodOffset));
    setBrightArgs(k, 6, src);
    k.setArg(11, a2);
    k.setArg(12, cl_float(brightScale));
    k.setArg(13, cl_int(n));
    k.setArg(14, cl_int(read));
    k.setArg(15, src.source_rem);
    k.setArg(16, cl_int(src.source_width));
    k.setArg(17, cl_int(src.source_height));
    k.setArg(18, cl_float(std::cos(yaw)));
    k.setArg(19, cl_float(std::sin(yaw)));
    k.setArg(20, cl_float(reach));
    k.setArg(21, dst);
    const PoleRange range = pole ? poleRange(n, src.source_width, reach) : PoleRange{0, n, 0, 6};
    cl.queue().enqueueNDRangeKernel(k, cl::NDRange(range.first, range.first, range.face),
                                    cl::NDRange(range.count, range.count, range.faces));
  }
}

}  // namespace

CubeMap bakeSpecularLevel(ClRuntime& cl, const SpecularSource& src, const LevelPlan& p, double* kernelMs) {
  const int n = p.face_size;
  return clCall([&] {
    cl::Program& prog = cl.program("specular.cl");
    cl::Buffer dst = cl.buffer(CL_MEM_WRITE_ONLY, size_t(6) * n * n * sizeof(cl_float4));
    const Stopwatch kernelTime;
    std::vector<cl::Buffer> windowBuffers;  // alive until the kernel has run
    if (p.method == LevelMethod::Quadrature) enqueueQuadrature(cl, prog, src, p, dst);
    else if (p.method == LevelMethod::Window) enqueueWindow(cl, prog, src, p, dst, windowBuffers);
    else enqueueFis(cl, prog, src, p, dst);
    CubeMap out = readCube(cl, dst, n);
    if (kernelMs) *kernelMs = kernelTime.ms();
    return out;
  });
}

void cutLevel0(SpecularSource& src, int n) {
  const int cap = src.cap_level0.size;
  src.level0 = n == cap ? src.cap_level0 : downsampleCube(src.cap_level0, n);
  src.n0 = src.size_choice.face_size = n;
  const char* cut = "; at the cap, then box-filtered";
  if (const size_t at = src.level0_method.find(cut); at != std::string::npos) src.level0_method.erase(at);
  if (n < cap)
    src.level0_method += cut + (" from " + std::to_string(cap) + "^2 (exact: its texels nest)");
}

SpecularSource pyramidTail(ClRuntime& cl, const SpecularSource& src, int faceSize) {
  const auto at = std::find(src.pyramid_sizes.begin(), src.pyramid_sizes.end(), faceSize);
  if (at == src.pyramid_sizes.end()) return {};
  const size_t first = size_t(at - src.pyramid_sizes.begin()), base = src.pyramid_offsets[first];
  SpecularSource tail;
  tail.n0 = faceSize;
  tail.bright = src.bright;
  tail.bright_count = src.bright_count;
  tail.bright_dir = src.bright_dir;
  tail.bright_energy = src.bright_energy;
  tail.bright_du = src.bright_du;
  tail.bright_dv = src.bright_dv;
  tail.bright_lane_table = src.bright_lane_table;
  tail.bright_lanes = src.bright_lanes;
  tail.source_rem = src.source_rem;  // unread: a tail's base is coarser than the source (base_at_source false)
  tail.pyramid_sizes.assign(at, src.pyramid_sizes.end());
  for (size_t k = first; k < src.pyramid_offsets.size(); ++k) tail.pyramid_offsets.push_back(src.pyramid_offsets[k] - base);
  clCall([&] {
    // The levels are stored finest first, so the tail is one range at the end of the buffer: read back, uploaded.
    const size_t bytes = src.pyramid.getInfo<CL_MEM_SIZE>() - base * 4 * sizeof(float);
    std::vector<float> rgba(bytes / sizeof(float));
    cl.queue().enqueueReadBuffer(src.pyramid, CL_TRUE, base * 4 * sizeof(float), bytes, rgba.data());
    tail.pyramid = upload(cl, rgba);
    tail.offsets = levelTable(cl, tail.pyramid_offsets, tail.pyramid_sizes);
    return 0;
  });
  return tail;
}

SpecularChain bakeSpecularChain(ClRuntime& cl, const EquirectImage& img, int n0, const SpecularSettings& s,
                                const CubeMap* native) {
  SpecularSource src = prepareSpecularSource(cl, img, n0, brightThresholdOverMean(), maxBrightTexels(), native);
  return bakeSpecularChain(cl, src, s);
}

SpecularChain bakeSpecularChain(ClRuntime& cl, SpecularSource& src, const SpecularSettings& s) {
  SpecularChain chain;
  const int n0 = src.n0, count = s.levels > 0 ? s.levels : specularLevelCount(n0, s.min_face_size);
  chain.level0_method = src.level0_method;
  chain.bright = src.bright;
  chain.resample = src.resample;
  chain.pyramid_ms = src.pyramid_ms;
  const std::vector<LevelPlan> plans = planSpecularLevels(n0, count, src.pyramid_sizes.front(), src.bright, s);
  SpecularLevel level0;
  level0.plan = plans[0];
  level0.kernel_ms = src.resample.kernel_ms;
  level0.cube = std::move(src.level0);  // not copied: at 4096 a level is 1.2 GB
  chain.levels.push_back(std::move(level0));
  for (int k = 1; k < count; ++k) {
    SpecularLevel lv;
    lv.plan = plans[k];
    lv.cube = bakeSpecularLevel(cl, src, plans[k], &lv.kernel_ms);
    chain.levels.push_back(std::move(lv));
  }
  return chain;
}

// The settings the chain is baked with: the cap's level count kept at a smaller size.
SpecularSettings contentChainSettings(const SpecularSettings& s, int capCount, int cap, int n0) {
  SpecularSettings c = s;
  if (n0 < cap && !(s.levels == 0 && s.min_face_size == 1)) c.levels = capCount;
  return c;
}

namespace {

// Levels whose faces at the cap are this small or smaller are baked at the cap's sizes too and compared: a rough
// level on a small face is what a smaller cube costs most. An overcast sky (tests/cube_size_by_content_test.cpp, cap
// 128, 5 levels) whose level 0 passed at 16: its small levels were 3.5% off at 16, 1.1% at 32 and 0.31% at 64, where
// level 0 was 0.11% off and level 1, the one level not checked, 0.03%. Above this size level 0's trial stands for a
// level.
constexpr int kTailCheckFace = 32;

// The worst of the chain's small levels against the same levels baked at the cap's face sizes.
double tailError(ClRuntime& cl, const SpecularSource& src, const SpecularChain& chain, int cap,
                 const SpecularSettings& s) {
  const int count = int(chain.levels.size());
  const std::vector<LevelPlan> capPlans = planSpecularLevels(cap, count, src.pyramid_sizes.front(), src.bright, s);
  double worst = 0;
  for (int k = 1; k < count; ++k)
    if (capPlans[size_t(k)].face_size <= kTailCheckFace)
      worst = std::max(worst, magnificationError(chain.levels[size_t(k)].cube,
                                                 bakeSpecularLevel(cl, src, capPlans[size_t(k)])));
  return worst;
}

}  // namespace

// cube_size: auto, second half: the chain at the size level 0 chose, its small levels checked, the size doubled (and
// the chain baked again) until they pass or the size is the cap's.
void sizeChainByContent(ClRuntime& cl, const SpecularSettings& s, int count, int cap, SpecularSource& src,
                        SpecularChain& chain) {
  while (src.n0 < cap) {
    const SpecularSettings cs = contentChainSettings(s, count, cap, src.n0);
    const double e = tailError(cl, src, chain, cap, cs);
    src.size_choice.tail_trials.push_back({src.n0, e});
    if (e <= src.size_choice.limit) break;
    cutLevel0(src, src.n0 * 2);
    chain = bakeSpecularChain(cl, src, contentChainSettings(s, count, cap, src.n0));
  }
  src.cap_level0 = CubeMap();
}

}  // namespace envbake
