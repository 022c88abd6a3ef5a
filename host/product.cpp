#include "product.h"

#include <cmath>
#include <stdexcept>

namespace envbake {

double lapMs(std::chrono::steady_clock::time_point& t) {
  const auto now = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

void requireFinite(const std::vector<float>& values, const std::string& what) {
  for (float v : values)
    if (!std::isfinite(v)) throw std::runtime_error(what + " holds a non-finite value (internal error)");
}

}  // namespace envbake
