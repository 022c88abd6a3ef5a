// OpenEXR scanline files with ZIP or ZIPS compression, written here from the OpenEXR file layout specification
// ("OpenEXR File Layout", openexr.com) because Debian 12's OpenEXR 3.1 compresses through zlib: libdeflate
// compresses the same blocks several times faster (docs/performance.md). encodeExr (host/io/exr_codec.h) sends these
// here; OpenEXR itself reads them back in the tests.
#pragma once
#include <vector>

#include "io/exr_codec.h"

namespace envbake {

// True for what encodeExrZip writes: ZIP or ZIPS, half or float channels.
bool exrZipEncodes(const ExrImageView& image);
// The file's bytes: the magic number and version 2 (single-part scanline), the header (channels, compression,
// data and display windows, line order, pixel aspect ratio, screen window, and envmap where set, in the alphabetical
// order OpenEXR writes them), the line offset table and the chunks. A chunk is 16 scanlines (ZIP) or one (ZIPS):
// each line's channels in alphabetical order, the bytes split into even and odd halves, each byte stored as its
// difference from the one before plus 128, and that zlib-compressed; stored raw where compression does not make it
// smaller, as OpenEXR does.
std::vector<unsigned char> encodeExrZip(const ExrImageView& image);

}  // namespace envbake
