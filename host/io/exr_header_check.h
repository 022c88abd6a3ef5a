// A walk over an OpenEXR file's headers before OpenEXR reads them, written from the OpenEXR file layout
// (openexr.com, "OpenEXR File Layout": magic, version, then per part attributes "name\0 type\0 int32 size, value",
// ended by an empty name; a multi-part file ends its list of headers with one more empty name).
//
// OpenEXR 3.1 (Debian 12) allocates an attribute's declared size before it reads it, so an 8-byte header that
// declares a 1.6 GB attribute costs 1.6 GB (found by the map_loader fuzz target, docs/reliability.md). This check
// refuses any attribute larger than what is left of the file, and headers that never end, before OpenEXR sees them.
#pragma once
#include <string>

namespace envbake {

// Throws std::runtime_error "<path>: cannot read: <what is wrong>" when a header's attribute is longer than what
// is left of the file, a name runs past 255 characters, or the headers run past the end of the file.
void checkExrHeaders(const std::string& path);

}  // namespace envbake
