// host/io/ldr_encoding.cpp and host/io/image_writers.cpp: RGBM / RGBD presets round-trip within their quantisation,
// clip exactly what lies above their top, and the PNG / Radiance writers keep what they are given.
//
// Every check decodes with formulas written again here from each engine's decoder (not decodeLdr), and the PNG
// bytes are read back both through OpenImageIO and through a small PNG decoder of this file (its own inflate).
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>

#include "io/image_writers.h"
#include "io/ldr_encoding.h"
#include "io/map_loader.h"
#include "test_support.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------------------------
// The presets as their sources define them, and their decoders, written out independently of ldr_encoding.cpp.
struct RefPreset {
  bool rgbd;
  double range, gamma, m_floor;
  // Linear RGB from four bytes, as the engine's shader computes it.
  std::function<std::array<double, 3>(const uint8_t*)> decode;
};

double c8(uint8_t b) { return b / 255.0; }

std::array<double, 3> each(const uint8_t* q, const std::function<double(double C, double a)>& f) {
  return {f(c8(q[0]), c8(q[3])), f(c8(q[1]), c8(q[3])), f(c8(q[2]), c8(q[3]))};
}

const std::map<std::string, RefPreset>& refPresets() {
  static const std::map<std::string, RefPreset> p{
      // Karis: 6 * rgb * a is gamma-space colour; linear = that^2.2.
      {"karis", {false, 6, 2.2, 0, [](const uint8_t* q) {
                   return each(q, [](double C, double a) { return std::pow(6.0 * C * a, 2.2); });
                 }}},
      // three.js RGBMToLinear(value, 7.0): value.rgb * value.a * maxRange.
      {"three", {false, 7, 1, 0, [](const uint8_t* q) {
                   return each(q, [](double C, double a) { return C * a * 7.0; });
                 }}},
      {"three16", {false, 16, 1, 0, [](const uint8_t* q) {
                     return each(q, [](double C, double a) { return C * a * 16.0; });
                   }}},
      // PlayCanvas decodeRGBM: color = (8.0 * raw.a) * raw.rgb; return color * color.
      {"playcanvas", {false, 8, 2, 0, [](const uint8_t* q) {
                        return each(q, [](double C, double a) {
                          const double c = (8.0 * a) * C;
                          return c * c;
                        });
                      }}},
      // Filament RGBMtoLinear: linear = rgb * a * 16; return linear * linear (its encoder keeps a >= 1/16).
      {"filament", {false, 16, 2, 1.0 / 16, [](const uint8_t* q) {
                      return each(q, [](double C, double a) {
                        const double l = C * a * 16.0;
                        return l * l;
                      });
                    }}},
      // Babylon fromRGBD: toLinearSpace(rgbd.rgb) / rgbd.a = pow(rgb, 2.2) / a.
      {"babylon", {true, 255, 2.2, 0, [](const uint8_t* q) {
                     return each(q, [](double C, double a) { return a == 0 ? 0.0 : std::pow(C, 2.2) / a; });
                   }}},
  };
  return p;
}

RefPreset refCustom(bool rgbd, double range, double gamma) {
  RefPreset r{rgbd, range, gamma, 0, nullptr};
  r.decode = [=](const uint8_t* q) {
    return each(q, [=](double C, double a) {
      return rgbd ? std::pow(C, gamma) * (range / 255.0) / a : std::pow(C * a * range, gamma);
    });
  };
  return r;
}

double lum(double r, double g, double b) { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }

// The largest linear value each form holds: range^gamma (RGBM), range (RGBD).
double refTop(const RefPreset& r) { return r.rgbd ? r.range : std::pow(r.range, r.gamma); }

// Log-uniform magnitudes from 1e-4 to 2 x the top, random hues (the largest channel carries the magnitude), with
// black texels, greys and single-channel texels mixed in.
std::vector<float> syntheticMap(double top, size_t texels, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<float> rgb(texels * 3);
  const double lo = std::log(1e-4), hi = std::log(2.0 * top);
  for (size_t t = 0; t < texels; ++t) {
    const double mag = std::exp(lo + (hi - lo) * u(rng));
    const int kind = int(t % 16);
    double c[3] = {u(rng), u(rng), u(rng)};
    if (kind == 0) c[0] = c[1] = c[2] = 0;                 // black
    if (kind == 1) c[0] = c[1] = c[2] = 1;                 // grey
    if (kind == 2) c[0] = 1, c[1] = c[2] = 0;              // one channel
    if (kind >= 3) c[t % 3] = 1;                           // the largest channel is the magnitude
    for (int k = 0; k < 3; ++k) rgb[t * 3 + k] = float(mag * c[k]);
  }
  return rgb;
}

struct RoundTrip {
  size_t clipped = 0, in_range = 0, below = 0;
  double max_rel_in_range = 0, max_abs_below = 0, energy_lost = 0;
};

// Encodes with the library, decodes with the reference, and checks every texel against the quantisation rules.
RoundTrip checkRoundTrip(const std::string& what, const LdrPreset& p, const RefPreset& ref, const float* rgb,
                         size_t texels) {
  const LdrEncoded e = encodeLdr(rgb, texels, p);
  EXPECT_EQ(e.rgba.size(), texels * 4);
  std::vector<float> libDecoded(texels * 3);
  decodeLdr(e.rgba.data(), texels, p, libDecoded.data());

  const double R = ref.range, g = ref.gamma, floorLinear = ldrPrecisionFloor(p);
  const int aFloor = std::max(1, int(std::ceil(ref.m_floor * 255.0 - 1e-9)));
  RoundTrip r;
  double totalY = 0, lostY = 0;
  size_t bad = 0, lastBad = texels;  // texels failing some rule (each counted once)
  std::string firstBad;
  auto fail = [&](size_t t, const std::string& rule) {
    if (bad == 0) firstBad = "texel " + std::to_string(t) + ": " + rule;
    if (t != lastBad) ++bad, lastBad = t;
  };
  std::vector<double> belowRel;  // below the floor the error is absolute; its relative size, for the record
  for (size_t t = 0; t < texels; ++t) {
    const float* in = rgb + t * 3;
    const uint8_t* q = &e.rgba[t * 4];
    const std::array<double, 3> dec = ref.decode(q);
    const double l = std::max({double(in[0]), double(in[1]), double(in[2])});
    const double yIn = lum(in[0], in[1], in[2]);
    totalY += yIn;
    for (int c = 0; c < 3; ++c)
      if (std::abs(libDecoded[t * 3 + c] - dec[c]) > 1e-6 * std::max(1.0, dec[c])) fail(t, "decodeLdr disagrees");

    const int a = q[3];
    bool clipped;
    if (!ref.rgbd) {
      // RGBM: in the range's units v = linear^(1/g); the multiplier covers max(v) and is the smallest that does.
      const double vmax = std::pow(l, 1.0 / g);
      clipped = vmax > R;
      const double step = R * a / 255.0 / 255.0;  // one RGB byte, in v
      if (clipped) {
        if (a != 255) fail(t, "clipped texel without the largest multiplier");
      } else {
        if (vmax > R * a / 255.0 * (1 + 1e-12)) fail(t, "multiplier rounded down: an RGB byte clips");
        if (a > aFloor && vmax <= R * (a - 1) / 255.0 * (1 - 1e-12)) fail(t, "multiplier not the smallest that covers the texel");
        if (a < aFloor) fail(t, "multiplier below the preset's floor");
      }
      for (int c = 0; c < 3; ++c) {
        const double want = std::min(std::pow(double(in[c]), 1.0 / g), R);  // clipped channels stop at R
        if (std::abs(c8(q[c]) * (a / 255.0) * R - want) > 0.5 * step * (1 + 1e-9) + 1e-15)
          fail(t, "channel " + std::to_string(c) + " further than half a step from its input");
      }
    } else {
      // RGBD: the divider keeps linear * D / range <= 1 and is the largest that does.
      clipped = l > R;
      if (clipped) {
        if (a != 1) fail(t, "clipped texel without the smallest divider");
      } else {
        if (l * a > R * (1 + 1e-12)) fail(t, "divider rounded up: an RGB byte clips");
        if (a < 255 && l * (a + 1) <= R) fail(t, "divider not the largest that fits");
      }
      for (int c = 0; c < 3; ++c) {
        const double want = std::pow(std::min(double(in[c]) * a / R, 1.0), 1.0 / g);
        if (std::abs(c8(q[c]) - want) > 0.5 / 255.0 * (1 + 1e-9))
          fail(t, "channel " + std::to_string(c) + " further than half a step from its input");
      }
    }
    double err = 0;
    for (int c = 0; c < 3; ++c) err = std::max(err, std::abs(dec[c] - double(in[c])));
    if (clipped) {
      ++r.clipped;
      lostY += yIn - lum(dec[0], dec[1], dec[2]);
    } else if (l >= floorLinear) {
      ++r.in_range;
      r.max_rel_in_range = std::max(r.max_rel_in_range, err / l);
    } else if (l > 0) {
      ++r.below;
      r.max_abs_below = std::max(r.max_abs_below, err);
      belowRel.push_back(err / l);
    } else {
      EXPECT_EQ(dec[0] + dec[1] + dec[2], 0.0) << what << ": black texel " << t << " does not decode to black";
    }
  }
  r.energy_lost = totalY > 0 ? lostY / totalY : 0;
  EXPECT_EQ(bad, 0u) << what << " " << p.name << ": " << bad << " texels break a rule, first " << firstBad;

  // The library's own accounting agrees with the independent one.
  EXPECT_EQ(e.clipped_texels, r.clipped) << what << " " << p.name;
  EXPECT_EQ(e.in_range_texels, r.in_range) << what << " " << p.name;
  EXPECT_EQ(e.below_texels, r.below) << what << " " << p.name;
  EXPECT_NEAR(e.energy_lost_fraction, r.energy_lost, 1e-9) << what << " " << p.name;
  EXPECT_NEAR(e.max_rel_error_in_range, r.max_rel_in_range, 1e-9) << what << " " << p.name;
  EXPECT_NEAR(e.max_abs_error_below, r.max_abs_below, 1e-9 * std::max(1.0, r.max_abs_below)) << what;

  // The header's bound for the in-range window (g >= 1): half an RGB step at the smallest largest-channel byte,
  // 127.5 (RGBM, multiplier >= 2) or 255 * 0.5^(1/g) (RGBD, v >= 1/2).
  const double minByte = ref.rgbd ? 255.0 * std::pow(0.5, 1.0 / g) : 127.5;
  const double bound = std::pow(1 + 0.5 / minByte, g) - 1;
  EXPECT_LE(r.max_rel_in_range, bound * (1 + 1e-9)) << what << " " << p.name;
  auto quantile = [&](double q) {
    if (belowRel.empty()) return 0.0;
    auto it = belowRel.begin() + std::ptrdiff_t(q * (belowRel.size() - 1));
    std::nth_element(belowRel.begin(), it, belowRel.end());
    return *it;
  };
  const double belowMedian = quantile(0.5), below99 = quantile(0.99);
  std::printf("[ measured ] %s %-10s top %-8.4g: in-range %7zu texels max rel err %.4f%% (bound %.4f%%); "
              "%zu below the floor %.3g: max abs err %.3g, rel err median %.3f%% p99 %.3f%%; %zu clipped, "
              "energy lost %.4f%%\n",
              what.c_str(), p.name.c_str(), refTop(ref), r.in_range, 100 * r.max_rel_in_range, 100 * bound, r.below,
              floorLinear, r.max_abs_below, 100 * belowMedian, 100 * below99, r.clipped, 100 * r.energy_lost);
  return r;
}

// ---------------------------------------------------------------------------------------------------------------
// A small PNG reader of its own (chunks, CRC, zlib inflate with stored / fixed / dynamic blocks, Adler-32, the
// five row filters): 8-bit RGBA, non-interlaced only. Independent of OpenImageIO and libpng.
struct Bits {
  const std::vector<uint8_t>& d;
  size_t pos = 0;
  uint32_t buf = 0;
  int cnt = 0;
  int bit() {
    if (cnt == 0) {
      if (pos >= d.size()) throw std::runtime_error("inflate: out of data");
      buf = d[pos++];
      cnt = 8;
    }
    const int b = buf & 1;
    buf >>= 1;
    --cnt;
    return b;
  }
  uint32_t bits(int n) {
    uint32_t v = 0;
    for (int i = 0; i < n; ++i) v |= uint32_t(bit()) << i;
    return v;
  }
};

struct Huffman {
  std::array<int, 16> count{};
  std::vector<int> symbol;
  explicit Huffman(const std::vector<int>& lengths) : symbol(lengths.size()) {
    for (int l : lengths) ++count[l];
    count[0] = 0;
    std::array<int, 16> offs{};
    for (int l = 1; l < 16; ++l) offs[l] = offs[l - 1] + count[l - 1];
    for (size_t s = 0; s < lengths.size(); ++s)
      if (lengths[s]) symbol[offs[lengths[s]]++] = int(s);
  }
  int decode(Bits& b) const {
    int code = 0, first = 0, index = 0;
    for (int l = 1; l < 16; ++l) {
      code |= b.bit();
      if (code - first < count[l]) return symbol[index + code - first];
      index += count[l];
      first = (first + count[l]) << 1;
      code <<= 1;
    }
    throw std::runtime_error("inflate: bad code");
  }
};

std::vector<uint8_t> inflateZlib(const std::vector<uint8_t>& z) {
  if (z.size() < 6 || (z[0] & 15) != 8 || ((z[0] << 8) | z[1]) % 31 != 0 || (z[1] & 32))
    throw std::runtime_error("zlib: bad header");
  static const int lbase[] = {3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31, 35, 43, 51, 59, 67, 83, 99,
                              115, 131, 163, 195, 227, 258};
  static const int lext[] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
  static const int dbase[] = {1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129, 193, 257, 385, 513, 769, 1025,
                              1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
  static const int dext[] = {0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12,
                             12, 13, 13};
  std::vector<uint8_t> out;
  Bits b{z, 2};
  for (bool last = false; !last;) {
    last = b.bit();
    const int type = int(b.bits(2));
    if (type == 0) {
      b.cnt = 0;
      if (b.pos + 4 > z.size()) throw std::runtime_error("inflate: short stored block");
      const size_t len = z[b.pos] | (z[b.pos + 1] << 8), nlen = z[b.pos + 2] | (z[b.pos + 3] << 8);
      if (len != (~nlen & 0xFFFF)) throw std::runtime_error("inflate: stored length check");
      b.pos += 4;
      if (b.pos + len > z.size()) throw std::runtime_error("inflate: short stored block");
      out.insert(out.end(), z.begin() + b.pos, z.begin() + b.pos + len);
      b.pos += len;
      continue;
    }
    if (type == 3) throw std::runtime_error("inflate: bad block type");
    std::vector<int> ll(288), dl(30);
    if (type == 1) {
      for (int i = 0; i < 288; ++i) ll[i] = i < 144 ? 8 : i < 256 ? 9 : i < 280 ? 7 : 8;
      std::fill(dl.begin(), dl.end(), 5);
    } else {
      const int hlit = int(b.bits(5)) + 257, hdist = int(b.bits(5)) + 1, hclen = int(b.bits(4)) + 4;
      static const int order[] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
      std::vector<int> cl(19);
      for (int i = 0; i < hclen; ++i) cl[order[i]] = int(b.bits(3));
      const Huffman clh(cl);
      std::vector<int> lens;
      while (int(lens.size()) < hlit + hdist) {
        const int s = clh.decode(b);
        if (s < 16) {
          lens.push_back(s);
        } else {
          int rep = 0, val = 0;
          if (s == 16) {
            if (lens.empty()) throw std::runtime_error("inflate: repeat without a length");
            val = lens.back(), rep = 3 + int(b.bits(2));
          } else {
            rep = s == 17 ? 3 + int(b.bits(3)) : 11 + int(b.bits(7));
          }
          lens.insert(lens.end(), rep, val);
        }
      }
      if (int(lens.size()) != hlit + hdist) throw std::runtime_error("inflate: too many lengths");
      ll.assign(lens.begin(), lens.begin() + hlit);
      dl.assign(lens.begin() + hlit, lens.end());
    }
    const Huffman lh(ll), dh(dl);
    for (;;) {
      const int s = lh.decode(b);
      if (s < 256) {
        out.push_back(uint8_t(s));
      } else if (s == 256) {
        break;
      } else {
        if (s > 285) throw std::runtime_error("inflate: bad length symbol");
        const int len = lbase[s - 257] + int(b.bits(lext[s - 257]));
        const int ds = dh.decode(b);
        if (ds > 29) throw std::runtime_error("inflate: bad distance symbol");
        const size_t dist = size_t(dbase[ds]) + b.bits(dext[ds]);
        if (dist > out.size()) throw std::runtime_error("inflate: distance too far");
        for (int i = 0; i < len; ++i) out.push_back(out[out.size() - dist]);
      }
    }
  }
  // Adler-32 of the output, big-endian, after the last block (byte aligned).
  const size_t at = b.pos;
  if (at + 4 > z.size()) throw std::runtime_error("zlib: no Adler-32");
  uint32_t s1 = 1, s2 = 0;
  for (uint8_t v : out) s1 = (s1 + v) % 65521, s2 = (s2 + s1) % 65521;
  const uint32_t want = (uint32_t(z[at]) << 24) | (uint32_t(z[at + 1]) << 16) | (uint32_t(z[at + 2]) << 8) | z[at + 3];
  if (((s2 << 16) | s1) != want) throw std::runtime_error("zlib: Adler-32 mismatch");
  return out;
}

uint32_t crc32(const uint8_t* p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

struct PngImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
  std::vector<std::string> chunks;  // chunk types in file order
};

PngImage readPngOurselves(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  const std::vector<uint8_t> d((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  static const uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (d.size() < 8 || !std::equal(sig, sig + 8, d.begin())) throw std::runtime_error(path + ": not a PNG");
  auto be32 = [&](size_t i) {
    return (uint32_t(d[i]) << 24) | (uint32_t(d[i + 1]) << 16) | (uint32_t(d[i + 2]) << 8) | d[i + 3];
  };
  PngImage img;
  std::vector<uint8_t> idat;
  for (size_t i = 8; i + 12 <= d.size();) {
    const uint32_t len = be32(i);
    if (i + 12 + len > d.size()) throw std::runtime_error(path + ": truncated chunk");
    const std::string type(d.begin() + i + 4, d.begin() + i + 8);
    if (crc32(&d[i + 4], len + 4) != be32(i + 8 + len)) throw std::runtime_error(path + ": CRC of " + type);
    img.chunks.push_back(type);
    const uint8_t* body = &d[i + 8];
    if (type == "IHDR") {
      img.width = int(be32(i + 8));
      img.height = int(be32(i + 12));
      if (body[8] != 8 || body[9] != 6 || body[12] != 0)
        throw std::runtime_error(path + ": not 8-bit non-interlaced RGBA (depth " + std::to_string(body[8]) +
                                 ", colour type " + std::to_string(body[9]) + ")");
    }
    if (type == "IDAT") idat.insert(idat.end(), body, body + len);
    i += 12 + len;
    if (type == "IEND") break;
  }
  const std::vector<uint8_t> raw = inflateZlib(idat);
  const size_t stride = size_t(img.width) * 4;
  if (raw.size() != (stride + 1) * img.height) throw std::runtime_error(path + ": wrong amount of pixel data");
  img.rgba.resize(stride * img.height);
  for (int y = 0; y < img.height; ++y) {
    const uint8_t filter = raw[y * (stride + 1)];
    const uint8_t* src = &raw[y * (stride + 1) + 1];
    uint8_t* row = &img.rgba[y * stride];
    const uint8_t* up = y > 0 ? row - stride : nullptr;
    for (size_t x = 0; x < stride; ++x) {
      const int a = x >= 4 ? row[x - 4] : 0, b = up ? up[x] : 0, c = (up && x >= 4) ? up[x - 4] : 0;
      int pred = 0;
      switch (filter) {
        case 0: pred = 0; break;
        case 1: pred = a; break;
        case 2: pred = b; break;
        case 3: pred = (a + b) / 2; break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          pred = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
          break;
        }
        default: throw std::runtime_error(path + ": bad filter " + std::to_string(filter));
      }
      row[x] = uint8_t(src[x] + pred);
    }
  }
  return img;
}

std::vector<uint8_t> readPngThroughOiio(const std::string& path, bool unassociated, int* w = nullptr,
                                        int* h = nullptr) {
  OIIO::ImageSpec config;
  if (unassociated) config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const auto& spec = in->spec();
  EXPECT_EQ(spec.nchannels, 4);
  if (w) *w = spec.width;
  if (h) *h = spec.height;
  std::vector<uint8_t> px(size_t(spec.width) * spec.height * spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, px.data())) << in->geterror();
  return px;
}

size_t tempFilesIn(const fs::path& dir) {
  size_t n = 0;
  for (auto& e : fs::directory_iterator(dir)) n += e.path().filename().string()[0] == '.';
  return n;
}

fs::path testDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------------

TEST(LdrEncoding, PresetsMatchTheirSources) {
  EXPECT_EQ(ldrNamedPresets().size(), refPresets().size());
  for (const PngPreset id : ldrNamedPresets()) {
    const std::string name = envbake::name(id);
    const LdrPreset p = ldrPreset(id);
    const RefPreset& r = refPresets().at(name);
    EXPECT_EQ(p.name, name);
    EXPECT_EQ(p.encoding, r.rgbd ? LdrEncoding::Rgbd : LdrEncoding::Rgbm) << name;
    EXPECT_EQ(p.range, r.range) << name;
    EXPECT_EQ(p.gamma, r.gamma) << name;
    EXPECT_EQ(p.m_floor, r.m_floor) << name;
  }
  EXPECT_EQ(ldrDecodeFormula(ldrPreset(PngPreset::Karis)), "linear = (C.rgb * C.a * 6)^2.2, C = byte/255");
  EXPECT_EQ(ldrDecodeFormula(ldrPreset(PngPreset::Three)), "linear = C.rgb * C.a * 7, C = byte/255");
  EXPECT_EQ(ldrDecodeFormula(ldrPreset(PngPreset::Three16)), "linear = C.rgb * C.a * 16, C = byte/255");
  EXPECT_EQ(ldrDecodeFormula(ldrPreset(PngPreset::PlayCanvas)), "linear = (C.rgb * C.a * 8)^2, C = byte/255");
  EXPECT_EQ(ldrDecodeFormula(ldrPreset(PngPreset::Filament)), "linear = (C.rgb * C.a * 16)^2, C = byte/255");
  EXPECT_EQ(ldrDecodeFormula(ldrPreset(PngPreset::Babylon)), "linear = C.rgb^2.2 / C.a, C = byte/255");
  EXPECT_EQ(ldrDecodeFormula(ldrCustomPreset(LdrEncoding::Rgbd, 64, 1)), "linear = C.rgb * (64/255) / C.a, C = byte/255");
  EXPECT_NEAR(ldrTop(ldrPreset(PngPreset::Karis)), 51.5, 0.05);  // Karis: "a linear range of 51.5"
  EXPECT_EQ(ldrTop(ldrPreset(PngPreset::Babylon)), 255.0);
  EXPECT_EQ(ldrPrecisionFloor(ldrPreset(PngPreset::Filament)), 1.0);  // (16 * 1/16)^2
  EXPECT_EQ(ldrPrecisionFloor(ldrPreset(PngPreset::Babylon)), 1.0);   // 255 / 255

  try {
    ldrPreset(PngPreset::Custom);
    ADD_FAILURE() << "custom accepted as a named preset";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("custom"), std::string::npos) << msg;
    for (const PngPreset id : ldrNamedPresets()) EXPECT_NE(msg.find(envbake::name(id)), std::string::npos) << msg;
  }
  EXPECT_THROW(ldrPreset(PngPreset::ByEncoding), std::runtime_error);
  EXPECT_THROW(ldrCustomPreset(LdrEncoding::Rgbm, 0, 1), std::runtime_error);
  EXPECT_THROW(ldrCustomPreset(LdrEncoding::Rgbm, 8, 0), std::runtime_error);
  EXPECT_THROW(ldrCustomPreset(LdrEncoding::Rgbd, std::nan(""), 1), std::runtime_error);
}

TEST(LdrEncoding, AutoRangeIsThePowerOfTwoAboveTheMaximumUpToTheCap) {
  EXPECT_EQ(autoRange(0, 64), 1);
  EXPECT_EQ(autoRange(0.3, 64), 1);
  EXPECT_EQ(autoRange(1, 64), 1);
  EXPECT_EQ(autoRange(1.0001, 64), 2);
  EXPECT_EQ(autoRange(5.1, 64), 8);
  EXPECT_EQ(autoRange(8, 64), 8);
  EXPECT_EQ(autoRange(100, 64), 64);
  EXPECT_EQ(autoRange(100, 48), 48);
  EXPECT_THROW(autoRange(std::nan(""), 64), std::runtime_error);
  EXPECT_THROW(autoRange(-1, 64), std::runtime_error);
  EXPECT_THROW(autoRange(2, 0.5), std::runtime_error);
  // The range applies after the inverse gamma for RGBM and to linear values for RGBD.
  EXPECT_NEAR(ldrRangeNeeded(ldrPreset(PngPreset::Karis), 51.5), 6.0, 0.01);
  EXPECT_EQ(autoRange(ldrRangeNeeded(ldrPreset(PngPreset::Karis), 51.5), 64), 8);
  EXPECT_EQ(ldrRangeNeeded(ldrPreset(PngPreset::PlayCanvas), 100), 10);
  EXPECT_EQ(ldrRangeNeeded(ldrPreset(PngPreset::Babylon), 100), 100);
}

TEST(LdrEncoding, RefusesNonFiniteAndNegativeInput) {
  std::vector<float> rgb = {1, 1, 1, 0.5f, std::nanf(""), 0};
  try {
    encodeLdr(rgb.data(), 2, ldrPreset(PngPreset::Three));
    ADD_FAILURE() << "NaN accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("texel 1"), std::string::npos) << e.what();
  }
  rgb[4] = -1;
  EXPECT_THROW(encodeLdr(rgb.data(), 2, ldrPreset(PngPreset::Babylon)), std::runtime_error);
}

TEST(LdrEncoding, SyntheticRoundTripsPerPreset) {
  std::vector<std::pair<LdrPreset, RefPreset>> cases;
  for (const PngPreset id : ldrNamedPresets()) cases.push_back({ldrPreset(id), refPresets().at(envbake::name(id))});
  cases.push_back({ldrCustomPreset(LdrEncoding::Rgbm, 32, 2.2), refCustom(false, 32, 2.2)});
  cases.push_back({ldrCustomPreset(LdrEncoding::Rgbd, 64, 1), refCustom(true, 64, 1)});
  for (const auto& [p, ref] : cases) {
    const double top = refTop(ref);
    const size_t n = 1 << 16;
    const std::vector<float> rgb = syntheticMap(top, n, 7);
    // The independent clip count: texels whose largest channel lies above the top (in the range's own units).
    size_t above = 0;
    for (size_t t = 0; t < n; ++t) {
      const double l = std::max({double(rgb[t * 3]), double(rgb[t * 3 + 1]), double(rgb[t * 3 + 2])});
      above += ref.rgbd ? l > ref.range : std::pow(l, 1.0 / ref.gamma) > ref.range;
    }
    const RoundTrip r = checkRoundTrip("synthetic", p, ref, rgb.data(), n);
    EXPECT_EQ(r.clipped, above) << p.name;
    // Magnitudes are log-uniform up to 2 x the top: about log(2) / log(2 top / 1e-4) of the texels (less the
    // black ones) lie above it, and they lose energy.
    EXPECT_GT(r.clipped, n / 40) << p.name;
    EXPECT_GT(r.energy_lost, 0.01) << p.name;
    EXPECT_GT(r.in_range, n / 4) << p.name;
  }
}

TEST(LdrEncoding, RealMapRoundTripsPerPreset) {
  const LoadedMap m = loadMap(test::dataMap("potsdamer_platz_512.hdr"));
  const size_t n = m.image.texels();
  for (const PngPreset id : ldrNamedPresets()) {
    const std::string name = envbake::name(id);
    const LdrPreset p = ldrPreset(id);
    const RefPreset& ref = refPresets().at(name);
    size_t above = 0;
    for (size_t t = 0; t < n; ++t) {
      const float* c = &m.image.rgb[t * 3];
      const double l = std::max({double(c[0]), double(c[1]), double(c[2])});
      above += ref.rgbd ? l > ref.range : std::pow(l, 1.0 / ref.gamma) > ref.range;
    }
    const RoundTrip r = checkRoundTrip("potsdamer_platz_512", p, ref, m.image.rgb.data(), n);
    EXPECT_EQ(r.clipped, above) << name;
    if (r.clipped == 0) {
      EXPECT_EQ(r.energy_lost, 0.0) << name;
    }
  }
}

TEST(LdrEncoding, PngKeepsEveryByteIncludingSmallAlpha) {
  const fs::path dir = testDir("envbake_ldr_png_test");
  // 64 x 32 texels: every alpha value 0..255, each with several RGB patterns; alpha 1 and 0 with bright RGB
  // are where an associated-alpha round trip would destroy RGB.
  const int w = 64, h = 32;
  std::vector<uint8_t> rgba(size_t(w) * h * 4);
  std::mt19937 rng(3);
  for (size_t t = 0; t < size_t(w) * h; ++t) {
    rgba[t * 4 + 0] = uint8_t(rng());
    rgba[t * 4 + 1] = uint8_t(rng());
    rgba[t * 4 + 2] = uint8_t(t % 7 == 0 ? 255 : rng());
    rgba[t * 4 + 3] = uint8_t(t % 256);
  }
  for (int t = 0; t < 16; ++t) rgba[size_t(t) * 4 * 256 / 16 + 3] = uint8_t(t % 2);  // more alpha 0 and 1 texels
  const std::string path = (dir / "bytes.png").string();
  writePngRgba8(path, w, h, rgba.data());
  EXPECT_EQ(tempFilesIn(dir), 0u);

  int rw = 0, rh = 0;
  const std::vector<uint8_t> viaOiio = readPngThroughOiio(path, true, &rw, &rh);
  EXPECT_EQ(rw, w);
  EXPECT_EQ(rh, h);
  EXPECT_TRUE(viaOiio == rgba) << "OpenImageIO (unassociated) read-back differs";
  const PngImage own = readPngOurselves(path);
  EXPECT_EQ(own.width, w);
  EXPECT_EQ(own.height, h);
  size_t diff = 0, smallAlpha = 0;
  for (size_t i = 0; i < rgba.size(); ++i) diff += own.rgba[i] != rgba[i];
  for (size_t t = 0; t < size_t(w) * h; ++t) smallAlpha += rgba[t * 4 + 3] <= 1;
  EXPECT_EQ(diff, 0u) << "bytes in the file differ from the input";
  // No colour-space chunk: the bytes are an encoding.
  for (const auto& c : own.chunks) EXPECT_TRUE(c != "gAMA" && c != "sRGB" && c != "iCCP" && c != "cHRM") << c;
  // Read without the hint, OpenImageIO premultiplies: the small-alpha texels show that the hint is what matters.
  const std::vector<uint8_t> premult = readPngThroughOiio(path, false);
  size_t changed = 0;
  for (size_t i = 0; i < rgba.size(); ++i) changed += premult[i] != rgba[i];
  std::string chunks;
  for (const auto& c : own.chunks) chunks += c + " ";
  std::printf("[ measured ] PNG %dx%d: 0 of %zu bytes differ (own decoder and OpenImageIO), %zu texels with "
              "alpha <= 1; without the hint OpenImageIO changes %zu bytes; chunks %s\n",
              w, h, rgba.size(), smallAlpha, changed, chunks.c_str());
  EXPECT_GT(changed, 0u);
}

TEST(LdrEncoding, RealMapRgbmThroughPngDecodesAsEncoded) {
  const fs::path dir = testDir("envbake_ldr_png_map_test");
  const LoadedMap m = loadMap(test::dataMap("potsdamer_platz_512.hdr"));
  for (const PngPreset id : {PngPreset::Karis, PngPreset::Babylon}) {
    const std::string name = envbake::name(id);
    const LdrPreset p = ldrPreset(id);
    const LdrEncoded e = encodeLdr(m.image.rgb.data(), m.image.texels(), p);
    const std::string path = (dir / (name + ".png")).string();
    writePngRgba8(path, m.image.width, m.image.height, e.rgba.data());
    const PngImage own = readPngOurselves(path);
    ASSERT_EQ(own.rgba.size(), e.rgba.size());
    EXPECT_TRUE(own.rgba == e.rgba) << name << ": the file's bytes differ from the encoding";
    EXPECT_TRUE(readPngThroughOiio(path, true) == e.rgba) << name;
    std::printf("[ measured ] PNG %s %dx%d: %ju bytes on disk, identical on read-back\n", name.c_str(),
                m.image.width, m.image.height, std::uintmax_t(fs::file_size(path)));
  }
}

TEST(LdrEncoding, RadianceHdrRoundTripsWithinRgbePrecision) {
  const fs::path dir = testDir("envbake_hdr_writer_test");
  const int w = 128, h = 64;
  std::vector<float> rgb = syntheticMap(5e4, size_t(w) * h, 11);  // 1e-4 ... 1e5, greys, blacks, pure hues
  const std::string path = (dir / "map.hdr").string();
  writeRadianceHdr(path, w, h, rgb.data());
  EXPECT_EQ(tempFilesIn(dir), 0u);
  {
    std::ifstream f(path, std::ios::binary);
    std::string head(64, '\0');
    f.read(head.data(), head.size());
    EXPECT_EQ(head.rfind("#?", 0), 0u) << head;
    EXPECT_NE(head.find("FORMAT=32-bit_rle_rgbe"), std::string::npos) << head;
  }
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in) << OIIO::geterror();
  ASSERT_EQ(in->spec().width, w);
  ASSERT_EQ(in->spec().height, h);
  ASSERT_EQ(in->spec().nchannels, 3);
  std::vector<float> back(rgb.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, back.data()));
  // RGBE: one exponent per texel, 8-bit mantissas. Each channel comes back within a mantissa step of the texel's
  // exponent, 2^e / 256 with max in [2^(e-1), 2^e): at most 1/128 of the largest channel.
  double worst = 0, worstMaxChannel = 0;
  for (size_t t = 0; t < size_t(w) * h; ++t) {
    const double l = std::max({double(rgb[t * 3]), double(rgb[t * 3 + 1]), double(rgb[t * 3 + 2])});
    for (int c = 0; c < 3; ++c) {
      const double d = std::abs(double(back[t * 3 + c]) - rgb[t * 3 + c]);
      if (l == 0) {
        EXPECT_EQ(back[t * 3 + c], 0.0f) << "texel " << t;
        continue;
      }
      worst = std::max(worst, d / l);
      if (rgb[t * 3 + c] == l) worstMaxChannel = std::max(worstMaxChannel, d / l);
    }
  }
  std::printf("[ measured ] Radiance HDR %dx%d: max |err| / max channel %.4f%% (largest channel %.4f%%, bound "
              "%.4f%%)\n",
              w, h, 100 * worst, 100 * worstMaxChannel, 100.0 / 128);
  EXPECT_LE(worst, 1.0 / 128);

  // Non-finite and negative input is refused, naming the texel, and leaves no file.
  const std::string bad = (dir / "bad.hdr").string();
  rgb[3 * 77 + 1] = std::numeric_limits<float>::infinity();
  try {
    writeRadianceHdr(bad, w, h, rgb.data());
    ADD_FAILURE() << "Inf accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("texel 77"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  rgb[3 * 77 + 1] = -1;
  EXPECT_THROW(writeRadianceHdr(bad, w, h, rgb.data()), std::runtime_error);
  EXPECT_FALSE(fs::exists(bad));
  EXPECT_EQ(tempFilesIn(dir), 0u);
}
