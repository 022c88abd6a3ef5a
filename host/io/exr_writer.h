// Writes linear RGB float images as OpenEXR (host/io/exr_codec.h), half or float.
//
// Half output never holds Inf or NaN: values above the half maximum (65504) are clamped to it and counted.
#pragma once
#include <string>

#include "batch/job_settings.h"
#include "io/exr_codec.h"

namespace envbake {

constexpr float kHalfMax = 65504.0f;

struct ExrWriteResult {
  size_t clamped_values = 0;  // channel values clamped to 65504 (half only)
};

// Writes width x height RGB floats (row 0 at the top) to path, atomically. Throws std::runtime_error naming
// the file on failure. Rejects non-finite input (a bug upstream).
ExrWriteResult writeExrRgb(const std::string& path, int width, int height, const float* rgb,
                           const ExrSettings& settings, ExrEnvmap envmap = ExrEnvmap::None);

}  // namespace envbake
