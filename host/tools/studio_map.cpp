#include "tools/studio_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <glm/geometric.hpp>

#include "core/conventions.h"

namespace envbake {

namespace {

struct SoftBox {
  double azimuth_deg, elevation_deg;  // centre: phi from +X toward +Z, elevation above the horizon
  double half_x, half_y;              // half extents on the tangent plane at distance 1
  double over_mean;                   // peak luminance over the map's mean
  std::array<double, 3> tint;         // chromaticity, scaled to the luminance
};

constexpr std::array<SoftBox, 5> kBoxes{{
    {30, 35, 0.30, 0.22, 14.0, {1.00, 0.96, 0.90}},   // key
    {-60, 20, 0.22, 0.18, 8.0, {0.92, 0.96, 1.06}},   // fill
    {160, 25, 0.12, 0.30, 12.0, {1.00, 1.00, 1.00}},  // rim
    {0, 85, 0.15, 0.15, 6.0, {1.00, 0.98, 0.95}},     // top
    {-150, 10, 0.06, 0.35, 10.0, {0.95, 1.00, 1.04}}, // strip
}};
constexpr double kEdge = 0.04;  // the soft edge's width on the tangent plane

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

Vec3 directionOf(double azimuthDeg, double elevationDeg) {
  const double a = azimuthDeg * kPi / 180, e = elevationDeg * kPi / 180;
  return {std::cos(e) * std::cos(a), std::sin(e), std::cos(e) * std::sin(a)};
}

// A box's coverage of direction d in [0, 1] and the gradient factor across it (0.93 to 1.0).
struct Coverage {
  double weight, gradient;
};
Coverage coverage(const SoftBox& b, Vec3 d) {
  const Vec3 c = directionOf(b.azimuth_deg, b.elevation_deg);
  const double along = glm::dot(d, c);
  if (along <= 0) return {0, 1};
  const Vec3 up = std::abs(c.y) > 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  const Vec3 ex = glm::normalize(glm::cross(up, c)), ey = glm::cross(c, ex);
  const double x = glm::dot(d, ex) / along, y = glm::dot(d, ey) / along;
  const double w = (1 - smoothstep(b.half_x - kEdge, b.half_x, std::abs(x))) *
                   (1 - smoothstep(b.half_y - kEdge, b.half_y, std::abs(y)));
  return {w, 0.965 + 0.035 * y / b.half_y};
}

// Value noise in [-1, 1] on a lattice of spacing 1 / frequency, trilinear, from an integer hash.
double lattice(int x, int y, int z) {
  uint32_t h = uint32_t(x) * 73856093u ^ uint32_t(y) * 19349663u ^ uint32_t(z) * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return (h & 0xffffu) / 32767.5 - 1.0;
}
double valueNoise(Vec3 p) {
  const Vec3 f = glm::floor(p), t = p - f;
  const int x = int(f.x), y = int(f.y), z = int(f.z);
  double s = 0;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = k >> 2;
    const double w = (dx ? t.x : 1 - t.x) * (dy ? t.y : 1 - t.y) * (dz ? t.z : 1 - t.z);
    s += w * lattice(x + dx, y + dy, z + dz);
  }
  return s;
}

// The room without its boxes: a floor, walls brighter toward the horizon, a dim ceiling, and a texture.
double roomLuminance(Vec3 d) {
  const double floor = 0.16, wall = 0.34, ceiling = 0.22;
  const double below = smoothstep(-0.25, -0.05, -d.y), above = smoothstep(0.55, 0.8, d.y);
  const double base = floor * below + ceiling * above + wall * (1 - below - above * (1 - below));
  const double texture = 0.55 * valueNoise(d * 7.0) + 0.3 * valueNoise(d * 23.0);
  return base * (1 + 0.35 * texture);
}

}  // namespace

EquirectImage makeStudioMap(int width) {
  if (width < 8 || width % 2) throw std::invalid_argument("makeStudioMap: width must be even and at least 8");
  EquirectImage img;
  img.width = width;
  img.height = width / 2;
  img.rgb.assign(img.texels() * 3, 0.f);
  // L = room (1 - w) + k_i m g_i w_i for the box with the largest weight; the mean m then solves
  // 4 pi m = sum(room (1 - w) dOmega) + m sum(k g w dOmega).
  std::vector<double> room(img.texels()), boxPerMean(img.texels());
  std::vector<int> boxOf(img.texels(), -1);
  double roomEnergy = 0, boxEnergyPerMean = 0;
  for (int j = 0; j < img.height; ++j) {
    const double dOmega = equirectRowSolidAngle(j, img.width, img.height);
    for (int i = 0; i < img.width; ++i) {
      const size_t t = size_t(j) * img.width + i;
      const Vec3 d = equirectDirection((i + 0.5) / img.width, (j + 0.5) / img.height);
      double w = 0, gain = 0;
      for (size_t b = 0; b < kBoxes.size(); ++b)
        if (const Coverage c = coverage(kBoxes[b], d); c.weight > w) {
          w = c.weight;
          gain = kBoxes[b].over_mean * c.gradient;
          boxOf[t] = int(b);
        }
      room[t] = roomLuminance(d) * (1 - w);
      boxPerMean[t] = gain * w;
      roomEnergy += room[t] * dOmega;
      boxEnergyPerMean += boxPerMean[t] * dOmega;
    }
  }
  const double mean = roomEnergy / (4 * kPi - boxEnergyPerMean);
  for (size_t t = 0; t < img.texels(); ++t) {
    const std::array<double, 3> tint = boxOf[t] < 0 ? std::array<double, 3>{1, 1, 1} : kBoxes[size_t(boxOf[t])].tint;
    const double y = luminance(tint[0], tint[1], tint[2]);
    const double roomPart = room[t], boxPart = boxPerMean[t] * mean;
    for (int c = 0; c < 3; ++c) img.rgb[t * 3 + c] = float(roomPart + boxPart * tint[c] / y);
  }
  return img;
}

StudioMapStats studioMapStats(const EquirectImage& img) {
  double energy = 0, maxY = 0;
  std::vector<double> ys(img.texels());
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      const float* p = img.at(i, j);
      const double y = luminance(p[0], p[1], p[2]);
      ys[size_t(j) * img.width + i] = y;
      energy += y * equirectRowSolidAngle(j, img.width, img.height);
      maxY = std::max(maxY, y);
    }
  StudioMapStats s;
  s.mean_luminance = energy / (4 * kPi);
  s.max_over_mean = maxY / s.mean_luminance;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i)
      if (const double y = ys[size_t(j) * img.width + i]; y > 5 * s.mean_luminance) {
        const double dOmega = equirectRowSolidAngle(j, img.width, img.height);
        s.sphere_share_over_5x_mean += dOmega / (4 * kPi);
        s.energy_share_over_5x_mean += y * dOmega / energy;
      }
  return s;
}

}  // namespace envbake
