#include "products/product.h"

#include <cmath>
#include <stdexcept>

namespace envbake {

void requireFinite(const std::vector<float>& values, const std::string& what) {
  for (float v : values)
    if (!std::isfinite(v)) throw std::runtime_error(what + " holds a non-finite value (internal error)");
}

}  // namespace envbake
