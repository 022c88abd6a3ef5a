// The few brightest source texels, split off so they can be integrated exactly.
//
// A sun is a handful of texels carrying most of a map's energy. Any filter that reads it from a resampled or
// prefiltered copy moves its energy by a fraction of a texel, and at narrow lobes that alone is several percent
// off. So every texel whose luminance Y exceeds a threshold T is split in two:
//
//   remainder = L * T / Y          (at most T: a smooth map, safe to filter and sample)
//   bright    = L * (1 - T / Y)    (kept as a point at the texel centre, with the texel's exact solid angle)
//
// and the specular levels add the bright part as an exact sum over these points (kernels/specular.cl).
// The remainder is what the pyramid and the sampled or quadrature integrals see.
#pragma once
#include <cstddef>
#include <glm/vec3.hpp>
#include <vector>

#include "core/cube_map.h"
#include "core/equirect_image.h"

namespace envbake {

struct BrightTexel {
  glm::vec3 dir;    // unit direction of the texel centre, in the environment's frame (yaw applied)
  float energy[3];  // bright radiance times the texel's exact solid angle
  // Half the texel's extent along its two axes: dir +- du and dir +- dv are about its edge midpoints (unit
  // directions' halved differences). The levels whose lobe is narrower than a texel integrate over this area.
  glm::vec3 du, dv;
};

struct BrightSplit {
  double threshold = 0;          // luminance T; 0 when nothing was split
  std::vector<float> keep;       // per source texel: the fraction of its radiance left in the remainder
  std::vector<BrightTexel> texels;
  double energy_fraction = 0;    // share of the map's luminance energy moved to the bright part
  double remainder_max_over_mean = 0;
  double remainder_cv = 0;       // solid-angle-weighted coefficient of variation of the remainder's luminance
};

// Splits the texels brighter than thresholdOverMean times the solid-angle-weighted mean luminance; when more
// than maxTexels are brighter, T rises to the luminance of the (maxTexels + 1)-th brightest so that at most
// maxTexels are split. thresholdOverMean <= 0 splits nothing.
BrightSplit splitBrightTexels(const EquirectImage& img, double thresholdOverMean, size_t maxTexels);
// The same over the texels of a cube (a cube input read natively); keep is per cube texel, face-major.
BrightSplit splitBrightTexels(const CubeMap& cube, double thresholdOverMean, size_t maxTexels);

}  // namespace envbake
