// Encodes an image into its file's bytes in memory with OpenImageIO (through an in-memory IOProxy), then writes
// them with writeFileAtomically. The encoders never touch the disk, so a full disk or a failing write is reported
// with the operating system's reason and leaves no partial file, whatever the format's library does on errors.
#pragma once
#include <OpenImageIO/imageio.h>

#include <string>
#include <vector>

namespace envbake {

// The bytes of an image file in `format` ("openexr", "png", "hdr", ...). `path` only names the file in errors.
std::vector<unsigned char> encodeImage(const std::string& path, const char* format, const OIIO::ImageSpec& spec,
                                       OIIO::TypeDesc type, const void* pixels);
// encodeImage, then writeFileAtomically(path, bytes).
void writeImageFile(const std::string& path, const char* format, const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
                    const void* pixels);

}  // namespace envbake
