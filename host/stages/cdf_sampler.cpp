#include "stages/cdf_sampler.h"


#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <type_traits>

#include "io/file_reading.h"
#include "io/image_reader.h"

namespace envbake {

namespace {

template <class T>
std::vector<T> readLittleEndian(const std::string& bytes, size_t offset, size_t count, const std::string& path) {
  if (offset > bytes.size() || count > (bytes.size() - offset) / sizeof(T))
    throw std::runtime_error(path + ": array runs past the end of the file");
  std::vector<T> v(count);
  if (count > 0) std::memcpy(v.data(), bytes.data() + offset, count * sizeof(T));  // memcpy from null is undefined
  if constexpr (std::endian::native == std::endian::big)
    for (T& x : v) {
      auto* p = reinterpret_cast<unsigned char*>(&x);
      std::reverse(p, p + sizeof(T));
    }
  return v;
}

// The first channel of a one-channel EXR (float, or uint32 for T = uint32_t).
template <class T>
std::vector<T> readChannel(const std::string& path, int& rows, int& cols) {
  constexpr bool index = std::is_same_v<T, uint32_t>;
  ImagePixels p = readImagePixels(path, index ? SampleRead::U32 : SampleRead::Float);
  if (p.channels != 1) throw std::runtime_error(path + ": has " + std::to_string(p.channels) + " channels, not 1");
  rows = p.height;
  cols = p.width;
  if constexpr (index) return std::move(p.u32);
  else return std::move(p.f);
}

// A header value that must be an integer in [lo, hi]; `what` names it in the error.
size_t integerValue(const nlohmann::json& v, const std::string& what, size_t lo, size_t hi, const std::string& path) {
  if (!v.is_number_unsigned() || v.get<uint64_t>() < lo || v.get<uint64_t>() > hi)
    throw std::runtime_error(path + ": header field '" + what + "' is " + v.dump() + ", not an integer in [" +
                             std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return size_t(v.get<uint64_t>());
}

size_t integerField(const nlohmann::json& j, const char* key, size_t lo, size_t hi, const std::string& path) {
  return integerValue(j.at(key), key, lo, hi, path);
}

// True when the n + 1 values are finite and never decrease: a CDF sample() may search.
bool isCdf(const float* c, size_t n) {
  for (size_t k = 0; k <= n; ++k)
    if (!std::isfinite(c[k]) || (k > 0 && c[k] < c[k - 1])) return false;
  return true;
}

// The index k with cdf[k] <= u < cdf[k + 1] among cdf[0..n], skipping empty intervals.
int findInterval(const float* cdf, int n, double u) {
  const float* it = std::upper_bound(cdf, cdf + n + 1, float(u));
  return std::clamp(int(it - cdf) - 1, 0, n - 1);
}

}  // namespace

// Everything sample(), sampleAlias() and pdf() rely on: shapes that agree, CDFs that never decrease, alias entries
// inside the grid with probabilities in [0, 1].
void EnvironmentSampler::check(const std::string& where) const {
  if (w_ < 1 || h_ < 1 || w_ > kMaxGridSide || h_ > kMaxGridSide ||
      conditional_.size() != size_t(h_) * (size_t(w_) + 1) || marginal_.size() != size_t(h_) + 1)
    throw std::runtime_error(where + ": the tables' shapes do not agree");
  if (!isCdf(marginal_.data(), size_t(h_)))
    throw std::runtime_error(where + ": the marginal CDF is not finite and non-decreasing");
  for (size_t j = 0; j < size_t(h_); ++j)
    if (!isCdf(&conditional_[j * (size_t(w_) + 1)], size_t(w_)))
      throw std::runtime_error(where + ": row " + std::to_string(j) + "'s conditional CDF is not finite and non-decreasing");
  if (alias_index_.empty()) return;
  if (alias_index_.size() != size_t(w_) * h_ || alias_probability_.size() != alias_index_.size())
    throw std::runtime_error(where + ": the alias table's shape does not match the grid");
  for (size_t k = 0; k < alias_index_.size(); ++k)
    if (alias_index_[k] >= alias_index_.size() || !(alias_probability_[k] >= 0.0f && alias_probability_[k] <= 1.0f))
      throw std::runtime_error(where + ": alias entry " + std::to_string(k) + " points outside the grid or has a "
                               "probability outside [0, 1]");
}

EnvironmentSampler EnvironmentSampler::fromBinary(const std::string& path) {
  const std::string bytes = readFileBytes(path);
  if (bytes.size() < 12 || bytes.compare(0, 8, "ENVBKCDF") != 0)
    throw std::runtime_error(path + ": not an envbake CDF file (no ENVBKCDF magic)");
  const uint32_t len = readLittleEndian<uint32_t>(bytes, 8, 1, path)[0];
  if (12 + size_t(len) > bytes.size()) throw std::runtime_error(path + ": header runs past the end of the file");
  const auto header = nlohmann::json::parse(bytes.substr(12, len));
  if (!header.is_object() || !header.at("arrays").is_array())
    throw std::runtime_error(path + ": the header is not an object with an 'arrays' list");
  EnvironmentSampler s;
  s.w_ = int(integerField(header, "width", 1, kMaxGridSide, path));
  s.h_ = int(integerField(header, "height", 1, kMaxGridSide, path));
  for (const auto& a : header.at("arrays")) {
    const std::string name = a.at("name");
    const nlohmann::json& shape = a.at("shape");
    if (!shape.is_array() || shape.size() != 2) throw std::runtime_error(path + ": array '" + name + "' has no 2-D shape");
    const size_t side = EnvironmentSampler::kMaxGridSide + 1;
    const size_t count = integerValue(shape[0], name + ".shape[0]", 0, side, path) *
                         integerValue(shape[1], name + ".shape[1]", 0, side, path);
    const size_t off = integerField(a, "offset", 0, bytes.size(), path);
    if (name == "conditional") s.conditional_ = readLittleEndian<float>(bytes, off, count, path);
    else if (name == "marginal") s.marginal_ = readLittleEndian<float>(bytes, off, count, path);
    else if (name == "alias_probability") s.alias_probability_ = readLittleEndian<float>(bytes, off, count, path);
    else if (name == "alias_index") s.alias_index_ = readLittleEndian<uint32_t>(bytes, off, count, path);
  }
  s.check(path);
  return s;
}

EnvironmentSampler EnvironmentSampler::fromExr(const std::string& conditional, const std::string& marginal,
                                               const std::string& aliasProbability, const std::string& aliasIndex) {
  EnvironmentSampler s;
  int rows = 0, cols = 0, r2 = 0, c2 = 0;
  s.conditional_ = readChannel<float>(conditional, rows, cols);
  s.marginal_ = readChannel<float>(marginal, r2, c2);
  s.h_ = rows;
  s.w_ = cols - 1;
  if (!aliasProbability.empty()) {
    s.alias_probability_ = readChannel<float>(aliasProbability, r2, c2);
    s.alias_index_ = readChannel<uint32_t>(aliasIndex, r2, c2);
  }
  s.check(conditional);
  return s;
}

double EnvironmentSampler::pdfUv(int i, int j) const {
  const float* c = &conditional_[size_t(j) * (w_ + 1)];
  return double(h_) * (double(marginal_[j + 1]) - marginal_[j]) * double(w_) * (double(c[i + 1]) - c[i]);
}

EnvironmentSampler::Sample EnvironmentSampler::at(int i, int j, double du, double dv) const {
  const double u = (i + du) / w_, v = (j + dv) / h_;
  const double theta = kPi * v, phi = 2.0 * kPi * u - kPi, st = std::sin(theta);
  Sample s;
  s.dir = {st * std::cos(phi), std::cos(theta), st * std::sin(phi)};
  s.pdf = st > 0 ? pdfUv(i, j) / (2.0 * kPi * kPi * st) : 0.0;
  return s;
}

EnvironmentSampler::Sample EnvironmentSampler::sample(double u1, double u2) const {
  const int j = findInterval(marginal_.data(), h_, u2);
  const double m0 = marginal_[j], m1 = marginal_[j + 1];
  const double dv = m1 > m0 ? std::clamp((u2 - m0) / (m1 - m0), 0.0, 1.0) : 0.5;
  const float* c = &conditional_[size_t(j) * (w_ + 1)];
  const int i = findInterval(c, w_, u1);
  const double du = c[i + 1] > c[i] ? std::clamp((u1 - c[i]) / (double(c[i + 1]) - c[i]), 0.0, 1.0) : 0.5;
  return at(i, j, du, dv);
}

EnvironmentSampler::Sample EnvironmentSampler::sampleAlias(double u1, double u2) const {
  if (alias_index_.empty()) throw std::runtime_error("sampleAlias: these tables have no alias table");
  const size_t n = alias_index_.size();
  const double x = u1 * double(n);
  size_t k = std::min(size_t(x), n - 1);
  double f = std::clamp(x - double(k), 0.0, 1.0);
  const double q = alias_probability_[k];
  if (f < q) f = f / q;
  else {
    f = q < 1 ? (f - q) / (1.0 - q) : f;
    k = alias_index_[k];
  }
  return at(int(k % w_), int(k / w_), f, u2);
}

double EnvironmentSampler::pdf(Vec3 d) const {
  const double len = glm::length(d);
  if (!(len > 0)) return 0;
  d = (1.0 / len) * d;
  const double st = std::sqrt(d.x * d.x + d.z * d.z);
  if (st <= 0) return 0;
  const UV uv = directionToEquirect(d);
  const int i = std::clamp(int(uv.u * w_), 0, w_ - 1), j = std::clamp(int(uv.v * h_), 0, h_ - 1);
  return pdfUv(i, j) / (2.0 * kPi * kPi * st);
}

}  // namespace envbake
