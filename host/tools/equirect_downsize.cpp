#include "tools/equirect_downsize.h"

namespace envbake {

EquirectImage boxDownsize(const EquirectImage& img, int f) {
  if (f <= 1) return img;
  EquirectImage out;
  out.width = img.width / f;
  out.height = img.height / f;
  out.yaw_deg = img.yaw_deg;
  out.rgb.assign(out.texels() * 3, 0.0f);
  for (int j = 0; j < out.height; ++j)
    for (int i = 0; i < out.width; ++i)
      for (int ch = 0; ch < 3; ++ch) {
        double s = 0;
        for (int y = 0; y < f; ++y)
          for (int x = 0; x < f; ++x) s += img.at(i * f + x, j * f + y)[ch];
        out.at(i, j)[ch] = float(s / (f * f));
      }
  return out;
}

}  // namespace envbake
