// host/io/exr_writer.cpp: half output is clamped to 65504, never Inf; float keeps everything.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "io/exr_writer.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {
std::vector<float> readBack(const std::string& path, std::string* pixelType = nullptr) {
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << OIIO::geterror();
  const auto& spec = in->spec();
  if (pixelType) *pixelType = spec.format.c_str();
  std::vector<float> px(size_t(spec.width) * spec.height * spec.nchannels);
  in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data());
  return px;
}
}  // namespace

TEST(ExrWriter, HalfClampsAboveTheHalfMaximumAndCounts) {
  const fs::path dir = fs::temp_directory_path() / "envbake_exr_test";
  fs::create_directories(dir);
  std::vector<float> rgb = {1e6f, 65504.0f, 70000.0f, 0.5f, 0.0f, 1.0f};  // 2 x 1 texels
  const std::string path = (dir / "half.exr").string();
  const ExrWriteResult r = writeExrRgb(path, 2, 1, rgb.data(), {ExrPixel::Half, ExrCompression::Zip});
  EXPECT_EQ(r.clamped_values, 2u);
  std::string type;
  const auto back = readBack(path, &type);
  EXPECT_EQ(type, "half");
  for (float v : back) EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(back[0], 65504.0f);
  EXPECT_EQ(back[1], 65504.0f);
  EXPECT_EQ(back[2], 65504.0f);
  EXPECT_EQ(back[3], 0.5f);
  // No temporary file is left beside it.
  size_t files = 0;
  for (auto& e : fs::directory_iterator(dir)) files += e.path().filename().string()[0] == '.';
  EXPECT_EQ(files, 0u);
}

TEST(ExrWriter, FloatKeepsLargeValues) {
  const std::string path = (fs::temp_directory_path() / "envbake_exr_float.exr").string();
  std::vector<float> rgb = {1e6f, 2e7f, 3.0f};
  const ExrWriteResult r = writeExrRgb(path, 1, 1, rgb.data(), {ExrPixel::Float, ExrCompression::Piz});
  EXPECT_EQ(r.clamped_values, 0u);
  const auto back = readBack(path);
  EXPECT_EQ(back[0], 1e6f);
  EXPECT_EQ(back[1], 2e7f);
}

TEST(ExrWriter, RefusesNonFiniteInput) {
  const std::string path = (fs::temp_directory_path() / "envbake_exr_nan.exr").string();
  fs::remove(path);
  std::vector<float> rgb = {std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f};
  EXPECT_THROW(writeExrRgb(path, 1, 1, rgb.data(), {}), std::runtime_error);
  EXPECT_FALSE(fs::exists(path));
}
