// Host driver of kernels/procedural.cl: environments made on the device, so a job needs no file.
//
//   sky      sky gradient (horizon -> zenith by sqrt of the height), constant ground, and a sun disk
//            (sun_elevation_deg above the horizon, sun_azimuth_deg from +X toward +Z, i.e. phi,
//            sun_diameter_deg, sun_radiance) that replaces the sky where it covers it.
//   constant every texel = value (the white furnace).
//   point    every texel = background except the one holding the direction (elevation_deg, azimuth_deg),
//            which is value.
// Directions: elevation e, azimuth a give (cos e cos a, sin e, cos e sin a) (docs/conventions.md world space).
#pragma once
#include "core/conventions.h"
#include "core/equirect_image.h"
#include "batch/job_settings.h"
#include "gpu/opencl_runtime.h"

namespace envbake {

// The direction of (elevation, azimuth) in degrees.
Vec3 elevationAzimuthDirection(double elevationDeg, double azimuthDeg);

EquirectImage generateProcedural(ClRuntime& cl, const ProceduralSpec& spec);

}  // namespace envbake
