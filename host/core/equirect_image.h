// An equirect environment in memory: linear RGB floats, row 0 at the top (docs/conventions.md), plus the rotation
// about +Y that maps the file's own convention and the job's rotation onto ours.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace envbake {

struct EquirectImage {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;  // width * height * 3
  // The environment seen by every product is this image rotated right-handedly by yaw_deg about +Y
  // (conventions.h rotateY): the job's rotation_deg plus the file convention's own turn.
  double yaw_deg = 0.0;

  size_t texels() const { return size_t(width) * size_t(height); }
  float* at(int i, int j) { return &rgb[(size_t(j) * width + i) * 3]; }
  const float* at(int i, int j) const { return &rgb[(size_t(j) * width + i) * 3]; }
};

}  // namespace envbake
