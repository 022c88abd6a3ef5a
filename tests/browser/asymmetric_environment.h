// The browser test's environment: a cube whose every face and every corner has its own colour, plus a sun, so that a
// face swapped, flipped or turned, or a level read off by one, changes what a direction reads.
//   face f, texel centre (s, t) in [0, 1]^2:  L = base_f * (0.5 + s) * (0.6 + 0.8 t)  (the gradients make each of
//   a face's corners differ; the six base colours differ from one another);
//   the sun: a 2 x 2 texel block of 2000 on +Z, off its centre and away from its edges.
#pragma once
#include "core/cube_map.h"

namespace envbake::test {

CubeMap asymmetricEnvironment(int faceSize);

}  // namespace envbake::test
