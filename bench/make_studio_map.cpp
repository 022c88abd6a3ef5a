// Writes the soft-box studio of host/tools/studio_map.h as a float OpenEXR latlong map, for the benches and for
// cmgen, and prints what it holds.
//
//   envbake_make_studio OUT.exr [WIDTH]     (WIDTH default 1024: a 1024 x 512 map)
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "io/exr_writer.h"
#include "tools/studio_map.h"

using namespace envbake;

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s OUT.exr [WIDTH]\n", argv[0]);
    return 2;
  }
  try {
    const EquirectImage img = makeStudioMap(argc == 3 ? std::atoi(argv[2]) : 1024);
    ExrSettings s;
    s.pixel = ExrPixel::Float;
    writeExrRgb(argv[1], img.width, img.height, img.rgb.data(), s, ExrEnvmap::Latlong);
    const StudioMapStats st = studioMapStats(img);
    std::printf("%s: %dx%d, mean Y %.4f, max %.2f x mean, %.2f%% of the sphere above 5 x mean holding %.1f%% of "
                "the energy\n",
                argv[1], img.width, img.height, st.mean_luminance, st.max_over_mean,
                100 * st.sphere_share_over_5x_mean, 100 * st.energy_share_over_5x_mean);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "envbake_make_studio: %s\n", e.what());
    return 1;
  }
}
