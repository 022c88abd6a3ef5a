// The GPU-container files of a bake (formats ktx2 and dds, host/io/gpu_texture.h): one file per cube product with
// every level and face, packed into the format's pixel (host/io/gpu_pixels.h) or BC6H-encoded on the device
// (host/stages/bc6h_encode.h), in the format's frame (host/io/cube_orientation.h), at its path
// (host/batch/path_template.h); and the DFG LUT as a 2D KTX2. Each file's manifest entry says what it holds.
//
// pixel: auto tries the pixels by bytes a texel, BC6H (1), RGB9E5 and B10G11R11 (4), half (8) and float (16), and
// keeps the first that stores every level within kPixelErrorShare of the job's error target: the luminance relRMSE of
// the level decoded again against the floats (host/products/storage_error.h), which includes any clamping. Of two
// pixels of the same size, the one with the smaller error. The manifest entry lists every pixel tried (pixel_choice).
// The DFG table, whose target is 1e-3 absolute, tries half and then float against kPixelErrorShare x 1e-3.
#pragma once
#include <vector>

#include "core/cube_map.h"
#include "products/product.h"

namespace envbake {

// The share of the error target a pixel: auto file's storage may take; the level's own error keeps the rest.
constexpr double kPixelErrorShare = 0.25;

struct ContainerLevel {
  const CubeMap* cube = nullptr;
  nlohmann::ordered_json info;  // what the manifest says of the level: {level, roughness, alpha...}
};

// Writes product's levels in every ktx2 and dds entry of the job's formats; appends the files to out.
void writeCubeContainers(const ProductContext& cx, const std::string& product, const std::vector<ContainerLevel>& levels,
                         ProductResult& out);

// Writes the DFG LUT (R, G; B = 0, A = 1) as a 2D KTX2 for every ktx2 entry of the job's formats.
void writeDfgContainers(const ProductContext& cx, int size, const std::vector<float>& rg, ProductResult& out);

}  // namespace envbake
