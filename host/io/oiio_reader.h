// Input maps in the formats envbake's own readers do not take (TIFF, JPEG and the rest of OpenImageIO's list),
// read by OpenImageIO in a module loaded only when such a file comes (libenvbake_oiio.so, host/oiio_module/).
// OpenImageIO and its 250 shared libraries cost a process half a second to load, on every run, before main; the
// EXR, Radiance and PNG readers (host/io/exr_codec.h, radiance_hdr_codec.h, png_codec.h) do without them.
#pragma once
#include <string>
#include <vector>

namespace envbake {

// What OpenImageIO read: the first subimage, mip level 0, the first three channels as RGB floats (one or two
// channels as grey), with the facts the map loader needs.
struct OiioImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> rgb;
  std::string format;          // OpenImageIO's format name: tiff, jpeg, ...
  std::string textureformat;   // "LatLong Environment", "CubeFace Environment" or ""
  bool srgb_encoded = false;   // 8- or 16-bit samples not marked linear: sRGB-encoded values, not yet decoded
};

// Returns "" when a declared width x height may be read, else the whole error message.
using OiioSizeCheck = std::string (*)(const std::string& path, int width, int height);

// The module's entry point (extern "C", so dlsym finds it by this name): "" on success, else the error message,
// which names the file.
using OiioReadEntry = std::string (*)(const std::string& path, OiioSizeCheck check, OiioImage& out);
constexpr const char* kOiioReadEntry = "envbake_oiio_read_rgb";
constexpr const char* kOiioModuleFile = "libenvbake_oiio.so";

// Loads the module on first use (beside the executable, in the build tree, or in the installed library folder)
// and reads path with it. Throws std::runtime_error naming the file, with OpenImageIO's reason or the module's
// absence.
OiioImage readWithOpenImageIO(const std::string& path, OiioSizeCheck check);

}  // namespace envbake
