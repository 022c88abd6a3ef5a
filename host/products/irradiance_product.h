// The irradiance product: the irradiance cube and SH9 (host/stages/irradiance.h), the cube's files in every format of the
// job (irradiance/...), irradiance/sh9.txt for people, and the manifest section with SH9's measured error. When the
// job bakes the specular chain too, the pass filters that chain's prepared source (shared).
#pragma once
#include "stages/irradiance.h"
#include "products/product.h"

namespace envbake {

struct IrradianceProduct {
  ProductResult result;
  IrradianceResult baked;  // the cube and coefficients, which the glTF light and the preview use
};

IrradianceProduct bakeIrradianceProduct(const ProductContext& cx, const SpecularSource* shared);

// irradiance/sh9.txt: both coefficient sets, one basis function a line, and SH9's error against the cube.
std::string sh9Text(const std::string& source, const IrradianceResult& ir);

}  // namespace envbake
