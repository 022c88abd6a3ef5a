// A small photo studio lit by large soft boxes, made in code: the kind of map on which FIS needed thousands of
// draws at level 1 (issue 16), because much of its energy sits in wide regions just under the bright-texel
// threshold, where no exact sum takes it.
//
// A dim room (floor, walls, ceiling, textured by a fixed value noise) and five soft boxes: rectangles on the
// tangent plane of their centre direction, with smoothstep edges and a slight gradient across them. Each box's
// peak luminance is a set multiple (5 to 15) of the whole map's mean, solved for exactly on the texel grid; the
// boxes cover about 5% of the sphere. Deterministic: the same width gives the same texels everywhere.
#pragma once
#include "core/equirect_image.h"

namespace envbake {

EquirectImage makeStudioMap(int width);  // width x width / 2, width even and at least 8

// What the map holds, measured on its texels with exact row solid angles.
struct StudioMapStats {
  double mean_luminance = 0, max_over_mean = 0;
  double sphere_share_over_5x_mean = 0;  // solid angle above 5 x the mean, over 4 pi
  double energy_share_over_5x_mean = 0;  // their share of the luminance energy
};
StudioMapStats studioMapStats(const EquirectImage& img);

}  // namespace envbake
