// gltf_light.json: a glTF 2.0 EXT_lights_image_based light (host/io/gltf_light.h) made of the SH9 irradiance
// coefficients and the specular faces already written. It lists one set of face files: the EXR faces, else the PNG,
// else the HDR ones; a job that writes no specular faces (only strips or lat-longs) gets none, and a warning.
#pragma once
#include "products/product.h"
#include "stages/sh9.h"

namespace envbake {

ProductResult bakeGltfLightProduct(const ProductContext& cx, const Sh9& irradianceE,
                                   const std::vector<ManifestFile>& specularFiles);

}  // namespace envbake
