// manifest.json, the one description of a bake's outputs: one struct, one writer (manifestJson) and one reader
// (readManifest), used by bake, the up-to-date check, verify and the benches.
//
// Format version 1 (docs/conventions.md, README "Outputs"):
//   format_version, envbake_version,
//   job      {name, settings_sha256, job_file, rotation_deg, cube_size}
//   input    {path, [procedural], sha256, [sha256_of], [spec_sha256], format, layout, [cube_face_size, cube_layout,
//             resampled_to], [scale], [envmap], width, height, yaw_deg {file_convention, rotation_deg}, stats {...}}
//   device   {platform, name, type, version}
//   products {specular, irradiance, dfg, cdf}: each product's numbers and the prose that says what they are
//   files    [{path, product, format, ..., bytes}]: every file written, with what it holds and its size
//   bytes    {total, by_product {name: bytes}}: the sizes summed
//   timings_ms, warnings
// The typed fields below are what programs read; each section's `json` is the section as written, prose included,
// so that the writer emits exactly what the products described.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "batch/job_settings.h"
#include "batch/settings_enums.h"

namespace envbake {

constexpr int kManifestFormatVersion = 1;

// What a file belongs to (a file entry's "product").
enum class Product { Specular, Irradiance, Dfg, GltfLight, Cdf, Preview };
template <>
struct EnumNames<Product> {
  static constexpr std::array<EnumEntry<Product>, 6> entries{{{Product::Specular, "specular"},
                                                              {Product::Irradiance, "irradiance"},
                                                              {Product::Dfg, "dfg"},
                                                              {Product::GltfLight, "gltf_light"},
                                                              {Product::Cdf, "cdf"},
                                                              {Product::Preview, "preview"}}};
};

struct ManifestFile {
  std::string path, format, face, pixel, preset, array;
  Product product = Product::Specular;
  std::optional<ImageFormat> image_format;     // when format names an image format (not text, json or binary)
  OutputLayout layout = OutputLayout::Faces;   // a face file, or a strip or lat-long
  LdrEncoding ldr_encoding = LdrEncoding::Rgbm;  // PNG files
  int level = -1;  // -1: not a level of a chain
  double range = 0, gamma = 0;
  nlohmann::ordered_json json;  // the entry as written
};

struct ManifestLevel {
  int level = 0, face_size = 0;
  double roughness = 0, alpha = 0;
  std::string method;
  // The level's bright stratum for verify's sample (host/reference/level_sample.h); nullopt in older manifests.
  std::optional<std::vector<int>> sample_bright_texels;
};

// A level levels: auto dropped (host/stages/chain_tail_by_content.h): read from the last level stored.
struct ManifestDroppedLevel {
  int level = 0, face_size = 0, read_from = 0;
  double roughness = 0, alpha = 0;
};

struct ManifestSpecular {
  double error_target = 0.01;
  std::vector<ManifestLevel> levels;
  std::vector<ManifestDroppedLevel> dropped;  // specular.levels_auto.dropped
};

struct ManifestIrradiance {
  int cube_size = 0;
  double error_target = 0.01;
  std::optional<std::array<std::array<double, 3>, 9>> sh9_irradiance;  // E_lm, when SH9 was baked
  bool cube_written = true;  // false when irradiance.form wrote SH9 alone (form.written)
  std::optional<std::vector<int>> sample_bright_texels;  // as ManifestLevel's, for the cube
};

struct ManifestDfg {
  int size = 0;
  bool multiscatter = false;
  double error_target = 1e-3;
};

struct ManifestCdf {
  int width = 0, height = 0;
  bool mis_compensation = false;
};

struct ManifestInput {
  std::optional<std::string> path;            // null for a procedural input
  std::optional<ProceduralSpec> procedural;
  std::string sha256, spec_sha256;
  InputLayout layout = InputLayout::Auto;
  double scale = 1.0, rotation_deg = 0;
};

// A product's part of the manifest: its section and its files.
struct ManifestProducts {
  std::optional<ManifestSpecular> specular;
  std::optional<ManifestIrradiance> irradiance;
  std::optional<ManifestDfg> dfg;
  std::optional<ManifestCdf> cdf;
};

struct Manifest {
  int format_version = kManifestFormatVersion;
  std::string envbake_version;
  std::string settings_sha256;
  ManifestInput input;
  ManifestProducts products;
  std::vector<ManifestFile> files;
  std::vector<std::string> warnings;

  // As written, in order: job, input, device, products (name -> section), bytes, timings_ms.
  nlohmann::ordered_json job, input_json, device, products_json, bytes, timings_ms;
};

// The JSON of the procedural spec and its inverse (one pair, so that they cannot drift).
nlohmann::ordered_json proceduralJson(const ProceduralSpec& p);
ProceduralSpec proceduralFromJson(const nlohmann::ordered_json& j);

// A file entry's typed fields, from its JSON.
ManifestFile manifestFile(nlohmann::ordered_json entry);

nlohmann::ordered_json manifestJson(const Manifest& m);
// Reads format version 1 (this one). Throws ManifestError naming the file and what is wrong, a name envbake does
// not write included.
Manifest readManifest(const std::string& path);
Manifest manifestFromJson(const nlohmann::ordered_json& j, const std::string& path);

struct ManifestError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace envbake
