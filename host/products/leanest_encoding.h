// format: auto for a cube product's image files: the encoding with the fewest bytes, among the entry's `among`
// (RGBM PNG at Karis's preset, RGBD PNG at Babylon's, half and float OpenEXR with ZIP), whose every level, decoded
// again, is within kPixelErrorShare of the product's error target (host/products/container_files.h): the luminance
// relRMSE of the stored level against the floats over every texel (host/products/storage_error.h), which includes
// clipping at an encoding's top. Float stores the floats exactly and ends the list when it is allowed; when no
// allowed encoding meets the limit, the one with the smallest worst-level error. Float is tried only when no leaner
// encoding met the limit (it compresses to more bytes than half, which it holds bit for bit), and is then chosen.
//
// One encoding for the whole product, not per level: an engine uploads a product's levels into one texture, whose
// mips share a pixel format and a decode. The bytes are those of the six face files of every level, encoded in
// memory as they would be written; the frame's remapping of faces changes them by little, and is not measured.
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

#include "batch/job_settings.h"
#include "core/cube_map.h"

namespace envbake {

// The format entry that writes an encoding (the auto entry's path and frame, the faces layout).
OutputFormat formatOfEncoding(const OutputFormat& autoEntry, StoredEncoding e);

// formats with each auto entry replaced by its choice for these levels; choices gets one record per auto entry
// (requested, among, error_limit, trials: encoding, bytes, worst_level_rel_rmse; chosen, rule).
std::vector<OutputFormat> chooseLeanestEncodings(const std::vector<OutputFormat>& formats,
                                                 const std::vector<const CubeMap*>& levels, double errorTarget,
                                                 nlohmann::ordered_json& choices);

}  // namespace envbake
