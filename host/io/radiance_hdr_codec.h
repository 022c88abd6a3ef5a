// Radiance RGBE (.hdr): written through stb_image_write (Debian's libstb), read by a decoder written here from the
// format's description (Ward, "Real Pixels", Graphics Gems II, and Radiance's file-format notes).
//
// The reader is envbake's own because neither packaged one fits: stb_image's loops forever on a truncated file (a
// run of length 0 at the end of the data never advances; found by tests/input_layouts_test.cpp), and
// OpenImageIO's costs half a second of library loading per run (host/io/oiio_reader.h).
//
// A file is a header of text lines ("#?RADIANCE" or "#?RGBE" first, FORMAT=32-bit_rle_rgbe, others ignored) ended
// by an empty line, the resolution line "-Y height +X width" (rows top to bottom), then the rows: flat 4-byte
// texels, the old run-length form (a texel 1,1,1,n repeats the one before n << 8k times), or, for rows 8 to 32767
// wide, the new form: 2, 2, width's two bytes, then each of the four components in runs (a byte n > 128: the next
// byte n - 128 times; n <= 128: n literal bytes). A texel (r, g, b, e) is (r, g, b) * 2^(e - 136), 0 when e = 0.
//
// RGBE keeps a shared 8-bit exponent and three 8-bit mantissas. The encoder truncates each mantissa, so callers
// hand it values already rounded to the texel's exponent grid (host/io/image_writers.h, rgbeRound).
#pragma once
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace envbake {

// True when data starts as a Radiance file does ("#?").
bool isRadianceHdr(const unsigned char* data, size_t size);
// The file's bytes for width x height linear RGB floats (row 0 at the top), run-length encoded.
std::vector<unsigned char> encodeRadianceHdr(const std::string& path, int width, int height, const float* rgb);

struct RadianceLayoutError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RadianceImage {
  int width = 0, height = 0;
  std::vector<float> rgb;
};
// Decodes a whole file. checkSize sees the declared width and height before anything is allocated and may throw.
// Throws std::runtime_error naming path and what is wrong (the row where the data ends or breaks), and
// RadianceLayoutError for a valid file in a form this reader does not take (XYZE, another row order), which
// OpenImageIO may still read.
RadianceImage decodeRadianceHdr(const std::string& path, const unsigned char* data, size_t size,
                                const std::function<void(int, int)>& checkSize = {});

}  // namespace envbake
