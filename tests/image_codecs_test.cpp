// host/io/png_codec.cpp, exr_codec.cpp, radiance_hdr_codec.cpp and oiio_reader.cpp: every file envbake's own codecs
// write is read back by OpenImageIO, an independent decoder, sample for sample; every file OpenImageIO writes is
// read by envbake's readers the same; the PNG's chunks are checked with a reader written from the PNG
// specification (ISO/IEC 15948, section 5: signature, then length, type, data and CRC per chunk).
#include <gtest/gtest.h>

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>

#include <zlib.h>

#include <cmath>
#include <set>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "io/exr_codec.h"
#include "io/image_reader.h"
#include "io/map_loader.h"
#include "io/oiio_reader.h"
#include "io/png_codec.h"
#include "io/radiance_hdr_codec.h"
#include "test_support.h"

using namespace envbake;
namespace fs = std::filesystem;

namespace {

std::string tempPath(const std::string& name) { return (fs::temp_directory_path() / name).string(); }

void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// The chunk types of a PNG, in order.
std::vector<std::string> pngChunks(const std::vector<unsigned char>& b) {
  std::vector<std::string> types;
  for (size_t at = 8; at + 12 <= b.size();) {
    const size_t length = size_t(b[at]) << 24 | size_t(b[at + 1]) << 16 | size_t(b[at + 2]) << 8 | b[at + 3];
    types.emplace_back(reinterpret_cast<const char*>(&b[at + 4]), 4);
    at += 12 + length;
  }
  return types;
}

uint32_t be32(const unsigned char* p) { return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]; }

// CRC-32 as ISO/IEC 15948 Annex D states it (polynomial 0xedb88320, bit by bit), over a chunk's type and data.
uint32_t specCrc(const unsigned char* p, size_t n) {
  uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xffffffffu;
}

// Every chunk's CRC checks out; the IDAT data, concatenated.
std::vector<unsigned char> checkedIdat(const std::vector<unsigned char>& b) {
  std::vector<unsigned char> idat;
  for (size_t at = 8; at + 12 <= b.size();) {
    const size_t length = be32(&b[at]);
    EXPECT_EQ(be32(&b[at + 8 + length]), specCrc(&b[at + 4], length + 4)) << "chunk at byte " << at;
    if (std::string(reinterpret_cast<const char*>(&b[at + 4]), 4) == "IDAT")
      idat.insert(idat.end(), b.begin() + long(at + 8), b.begin() + long(at + 8 + length));
    at += 12 + length;
  }
  return idat;
}

template <class T>
std::vector<T> oiioRead(const std::string& path, OIIO::TypeDesc type, OIIO::ImageSpec* specOut = nullptr) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const OIIO::ImageSpec& s = in->spec();
  if (specOut) *specOut = s;
  std::vector<T> v(size_t(s.width) * s.height * s.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, s.nchannels, type, v.data()));
  return v;
}

void oiioWrite(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc type, const void* data) {
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out && out->open(path, spec)) << OIIO::geterror();
  ASSERT_TRUE(out->write_image(type, data));
  ASSERT_TRUE(out->close());
}

}  // namespace

TEST(PngCodec, EightBitRgbaIsStoredByteForByteWithoutColourChunks) {
  const int w = 7, h = 3;
  std::vector<uint8_t> rgba(size_t(w) * h * 4);
  for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = uint8_t(i * 37 + 11);
  rgba[3] = 0;  // alpha 0 keeps its RGB: nothing is premultiplied
  const std::vector<unsigned char> png = encodePng("t.png", w, h, 4, 8, rgba.data());
  const std::vector<std::string> chunks = pngChunks(png);
  ASSERT_FALSE(chunks.empty());
  EXPECT_EQ(chunks.front(), "IHDR");
  EXPECT_EQ(chunks.back(), "IEND");
  for (const std::string& c : chunks) EXPECT_TRUE(c == "IHDR" || c == "tEXt" || c == "IDAT" || c == "IEND") << c;
  const std::string path = tempPath("envbake_codec_rgba8.png");
  writeBytes(path, png);
  EXPECT_EQ(oiioRead<uint8_t>(path, OIIO::TypeDesc::UINT8), rgba);
  const PngImage back = decodePng(path, png.data(), png.size());
  EXPECT_EQ(back.width, w);
  EXPECT_EQ(back.channels, 4);
  EXPECT_EQ(back.bytes, rgba);
  EXPECT_EQ(readImagePixels(path, SampleRead::U8).bytes, rgba);
}

// The writer's own filters and deflate (host/io/png_encoder.cpp): every chunk's CRC against the specification's,
// the rows inflated by zlib (another deflate implementation) carry valid filter types, several of them on an image
// of mixed content, and 1 to 4 channels at 8 and 16 bits read back by OpenImageIO sample for sample.
TEST(PngCodec, FilteredRowsAndChunksFollowTheSpecificationAtEveryLayout) {
  const int w = 33, h = 17;
  for (int channels = 1; channels <= 4; ++channels)
    for (int depth : {8, 16}) {
      const size_t n = size_t(w) * h * channels;
      std::vector<uint16_t> words(n);
      std::vector<uint8_t> bytes(n);
      for (size_t i = 0; i < n; ++i) {
        const size_t y = i / (size_t(w) * channels), x = i % (size_t(w) * channels);
        // rows of noise, of ramps, of flat runs: each favours another filter
        const uint32_t v = y % 3 == 0 ? uint32_t(i * 2654435761u >> 7) : y % 3 == 1 ? uint32_t(x * 517 + y) : uint32_t(y * 4099);
        words[i] = uint16_t(v);
        bytes[i] = uint8_t(v);
      }
      const void* samples = depth == 8 ? static_cast<const void*>(bytes.data()) : words.data();
      const std::vector<unsigned char> png = encodePng("t.png", w, h, channels, depth, samples);
      const std::vector<unsigned char> idat = checkedIdat(png);
      const size_t stride = size_t(w) * channels * depth / 8 + 1;
      std::vector<unsigned char> rows(stride * h);
      uLongf size = rows.size();
      ASSERT_EQ(uncompress(rows.data(), &size, idat.data(), idat.size()), Z_OK);
      ASSERT_EQ(size, rows.size());
      std::set<int> filters;
      for (int y = 0; y < h; ++y) {
        EXPECT_LE(rows[size_t(y) * stride], 4);
        filters.insert(rows[size_t(y) * stride]);
      }
      EXPECT_GE(filters.size(), 2u) << channels << " channels, " << depth << " bits";
      const std::string path = tempPath("envbake_codec_layout.png");
      writeBytes(path, png);
      if (depth == 8) EXPECT_EQ(oiioRead<uint8_t>(path, OIIO::TypeDesc::UINT8), bytes) << channels;
      else EXPECT_EQ(oiioRead<uint16_t>(path, OIIO::TypeDesc::UINT16), words) << channels;
    }
}

TEST(PngCodec, SixteenBitSamplesKeepEveryBit) {
  const int w = 5, h = 4;
  std::vector<uint16_t> rgb(size_t(w) * h * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint16_t(i * 3001 + 7);
  const std::vector<unsigned char> png = encodePng("t16.png", w, h, 3, 16, rgb.data());
  const std::string path = tempPath("envbake_codec_rgb16.png");
  writeBytes(path, png);
  EXPECT_EQ(oiioRead<uint16_t>(path, OIIO::TypeDesc::UINT16), rgb);
  EXPECT_EQ(decodePng(path, png.data(), png.size()).words, rgb);
  const ImagePixels f = readImagePixels(path);
  EXPECT_FLOAT_EQ(f.f[5], rgb[5] / 65535.0f);
}

TEST(PngCodec, ReadsWhatOpenImageIoWritesAndRefusesDamage) {
  const int w = 6, h = 2;
  std::vector<uint8_t> ga(size_t(w) * h * 2);
  for (size_t i = 0; i < ga.size(); ++i) ga[i] = uint8_t(200 - i * 9);
  const std::string path = tempPath("envbake_codec_ga.png");
  OIIO::ImageSpec spec(w, h, 2, OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 1;
  spec.attribute("oiio:UnassociatedAlpha", 1);
  oiioWrite(path, spec, OIIO::TypeDesc::UINT8, ga.data());
  const ImagePixels p = readImagePixels(path, SampleRead::U8);
  EXPECT_EQ(p.channels, 2);
  EXPECT_EQ(p.bytes, ga);
  // A file cut short fails with the name, not a crash or a partial image.
  std::vector<unsigned char> bytes = encodePng("x", w, h, 2, 8, ga.data());
  bytes.resize(bytes.size() / 2);
  try {
    decodePng("cut.png", bytes.data(), bytes.size());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.png: cannot decode"), std::string::npos) << e.what();
  }
  // The declared size is seen before any pixel buffer exists.
  const std::vector<unsigned char> whole = encodePng("x", w, h, 2, 8, ga.data());
  EXPECT_THROW(decodePng("big.png", whole.data(), whole.size(), [](int, int) { throw std::length_error("no"); }),
               std::length_error);
}

TEST(ExrCodec, HalfFloatAndUintChannelsAsOpenImageIoReadsThem) {
  const int w = 4, h = 3;
  std::vector<float> rgb(size_t(w) * h * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = 0.1f + float(i) * 1.37f;
  ExrImageView v;
  v.width = w, v.height = h, v.names = {"R", "G", "B"}, v.sample = ExrSample::Half, v.data = rgb.data();
  const std::string halfPath = tempPath("envbake_codec_half.exr");
  writeBytes(halfPath, encodeExr(halfPath, v));
  OIIO::ImageSpec spec;
  const std::vector<float> half = oiioRead<float>(halfPath, OIIO::TypeDesc::FLOAT, &spec);
  EXPECT_EQ(spec.format, OIIO::TypeDesc::HALF);
  ASSERT_EQ(half.size(), rgb.size());
  for (size_t i = 0; i < rgb.size(); ++i) EXPECT_EQ(half[i], float(Imath::half(rgb[i]))) << i;  // nearest half
  EXPECT_EQ(readExr(halfPath).f, half);

  v.sample = ExrSample::Float, v.compression = ExrCompression::Piz;
  const std::string floatPath = tempPath("envbake_codec_float.exr");
  writeBytes(floatPath, encodeExr(floatPath, v));
  EXPECT_EQ(oiioRead<float>(floatPath, OIIO::TypeDesc::FLOAT), rgb);

  std::vector<uint32_t> index(size_t(w) * h);
  for (size_t i = 0; i < index.size(); ++i) index[i] = uint32_t(i * 1000003u + 4000000000u * (i & 1));
  ExrImageView u;
  u.width = w, u.height = h, u.names = {"Y"}, u.sample = ExrSample::Uint, u.data = index.data();
  const std::string uintPath = tempPath("envbake_codec_uint.exr");
  writeBytes(uintPath, encodeExr(uintPath, u));
  EXPECT_EQ(oiioRead<uint32_t>(uintPath, OIIO::TypeDesc::UINT32), index);
  EXPECT_EQ(readImagePixels(uintPath, SampleRead::U32).u32, index);
}

TEST(ExrCodec, ReadsTiledFilesWithADataWindowAndTheEnvmapAttribute) {
  const int w = 40, h = 20;
  std::vector<float> rgba(size_t(w) * h * 4);
  for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = float(i % 97) * 0.25f;
  OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::HALF);
  spec.x = 3, spec.y = -2;  // a data window that does not start at 0
  spec.tile_width = spec.tile_height = 16;
  spec.attribute("textureformat", "LatLong Environment");
  const std::string path = tempPath("envbake_codec_tiled.exr");
  oiioWrite(path, spec, OIIO::TypeDesc::FLOAT, rgba.data());
  int channels = 0;
  const ExrImage e = readExrRgb(path, channels, {});
  EXPECT_EQ(channels, 4);
  EXPECT_EQ(e.width, w);
  EXPECT_EQ(e.envmap, ExrEnvmap::Latlong);
  const std::vector<float> ref = oiioRead<float>(path, OIIO::TypeDesc::FLOAT);
  for (size_t t = 0; t < size_t(w) * h; ++t)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(e.f[3 * t + c], ref[4 * t + c]) << t;
}

TEST(RadianceCodec, ValuesOnTheExponentGridSurviveBothReaders) {
  const int w = 9, h = 2;
  std::vector<float> rgb(size_t(w) * h * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = std::ldexp(float(64 + i * 7 % 190), int(i % 11) - 12);
  for (size_t t = 0; t < rgb.size(); t += 3)  // RGBE's grid: multiples of 2^(e-8) under the texel's max
    for (int c = 1; c < 3; ++c) rgb[t + c] = rgb[t];
  const std::string path = tempPath("envbake_codec_rgbe.hdr");
  writeBytes(path, encodeRadianceHdr(path, w, h, rgb.data()));
  EXPECT_EQ(oiioRead<float>(path, OIIO::TypeDesc::FLOAT), rgb);
  EXPECT_EQ(readImagePixels(path).f, rgb);
}

TEST(RadianceCodec, EveryCutOfAFileFailsWithItsRowAndTheOldRunsDecode) {
  const int w = 20, h = 5;  // 8 to 32767 wide: the new run-length form
  std::vector<float> rgb(size_t(w) * h * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = (i / 30) % 2 ? 4.0f : float(i % 13);  // runs and literals
  const std::vector<unsigned char> file = encodeRadianceHdr("cut.hdr", w, h, rgb.data());
  EXPECT_EQ(decodeRadianceHdr("whole.hdr", file.data(), file.size()).rgb, rgb);
  for (size_t n = 0; n < file.size(); ++n) {
    try {
      decodeRadianceHdr("cut.hdr", file.data(), n);
      ADD_FAILURE() << "a file cut to " << n << " of " << file.size() << " bytes decoded";
    } catch (const std::runtime_error& e) {
      ASSERT_EQ(std::string(e.what()).rfind("cut.hdr: cannot ", 0), 0u) << e.what();
    }
  }
  // Flat texels with the old run form: (1, 1, 1, 2) repeats the texel before twice.
  const std::string old = std::string("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 3\n") +
                          std::string("\x40\x20\x10\x81\x01\x01\x01\x02", 8);
  const RadianceImage o = decodeRadianceHdr("old.hdr", reinterpret_cast<const unsigned char*>(old.data()), old.size());
  ASSERT_EQ(o.rgb.size(), 9u);
  for (int t = 0; t < 3; ++t) EXPECT_EQ(o.rgb[3 * t], 64.0f / 128.0f) << t;  // 64 * 2^(129 - 136)
  // A valid file in another row order is not this reader's: the map loader hands it to OpenImageIO.
  const std::string flipped = "#?RADIANCE\n\n+Y 1 +X 1\n\x40\x20\x10\x81";
  EXPECT_THROW(decodeRadianceHdr("f.hdr", reinterpret_cast<const unsigned char*>(flipped.data()), flipped.size()),
               RadianceLayoutError);
}

TEST(OiioModule, ReadsTheFormatsTheCoreDoesNot) {
  const int w = 8, h = 4;
  std::vector<float> rgb(size_t(w) * h * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = float(i) / 7.0f;
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  const std::string path = tempPath("envbake_codec_module.tif");
  oiioWrite(path, spec, OIIO::TypeDesc::FLOAT, rgb.data());
  const OiioImage img = readWithOpenImageIO(path, [](const std::string&, int, int) { return std::string(); });
  EXPECT_EQ(img.format, "tiff");
  EXPECT_EQ(img.rgb, rgb);
  const LoadedMap m = loadMap(path);
  EXPECT_EQ(m.file_format, "tiff");
  EXPECT_EQ(m.image.rgb, rgb);
  // The module applies the core's size limit before it allocates.
  try {
    readWithOpenImageIO(path, [](const std::string& p, int, int) { return p + ": too big"; });
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": too big");
  }
}

// The executable does not load OpenImageIO at start (host/io/oiio_reader.h): ldd lists none of its libraries.
TEST(OiioModule, TheExecutableDoesNotLinkOpenImageIo) {
  const envbake::test::CommandResult r = envbake::test::runShell(std::string("ldd ") + ENVBAKE_EXE);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("libOpenEXR"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("libOpenImageIO"), std::string::npos) << r.output;
}
