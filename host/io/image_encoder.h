// Image files are encoded into their bytes in memory (host/io/exr_codec.h, png_codec.h, radiance_hdr_codec.h), then
// written with writeFileAtomically. The encoders never touch the disk, so a full disk or a failing write is
// reported with the operating system's reason and leaves no partial file, whatever the format's library does on
// errors.
#pragma once
#include <string>
#include <vector>

namespace envbake {

// writeFileAtomically(path, bytes).
void writeImageFile(const std::string& path, const std::vector<unsigned char>& bytes);

}  // namespace envbake
