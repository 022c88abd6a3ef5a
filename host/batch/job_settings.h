// The settings of a job, as the job file's schema (host/batch/job_schema.h) fills them in: plain data with the defaults
// a job file may leave out. The stage drivers read their own block (specular, irradiance, cdf, ...).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "batch/settings_enums.h"
#include "io/gpu_texture.h"
#include "stages/roughness_mapping.h"

namespace envbake {

using Rgb = std::array<float, 3>;

struct ExrSettings {
  ExrPixel pixel = ExrPixel::Half;
  ExrCompression compression = ExrCompression::Zip;
};

// ktx2 and dds: one file per product holding every level and face (host/io/gpu_texture.h).
struct ContainerSettings {
  GpuPixel pixel = GpuPixel::Half;
  Supercompression supercompression = Supercompression::None;  // ktx2 only
  // pixel: auto. Per file, the fewest bytes a texel among BC6H, RGB9E5 and B10G11R11, half and float that stores every
  // level within kPixelErrorShare of the job's error target (host/products/container_files.h); `pixel` is unused.
  bool pixel_auto = false;
};

struct OutputFormat {
  ImageFormat format = ImageFormat::Exr;
  ExrSettings exr;
  ContainerSettings container;
  OutputLayout layout = OutputLayout::Faces;  // strip: EXR only
  Engine engine = Engine::None;  // the preset it started from (host/batch/engine_presets.h)
  CubeFrame frame = CubeFrame::Envbake;
  std::string path;  // a file-name template (host/batch/path_template.h); "": envbake's own names
  // png: 8-bit RGBA with an RGBM or RGBD encoding (host/io/ldr_encoding.h)
  LdrEncoding encoding = LdrEncoding::Rgbm;
  PngPreset preset = PngPreset::ByEncoding;
  double range = 0;        // 0: the preset's; < 0: auto
  double gamma = 0;        // 0: the preset's
  double range_cap = 256;  // the largest range auto may pick
  // format: auto: the encodings to choose among per cube product (host/products/leanest_encoding.h); empty for a
  // format entry that names its format. Until it is chosen, `format` is exr.
  std::vector<StoredEncoding> auto_among;
};

// A map made on the device (host/stages/procedural.h says what each kind draws).
struct ProceduralSpec {
  ProceduralKind kind = ProceduralKind::Sky;
  int width = 1024;  // the equirect is width x width/2
  // sky
  Rgb zenith{0.25f, 0.45f, 1.0f};
  Rgb horizon{1.0f, 1.0f, 1.0f};
  Rgb ground{0.2f, 0.18f, 0.15f};
  Rgb sun_radiance{50000.0f, 50000.0f, 50000.0f};
  double sun_elevation_deg = 30.0;
  double sun_azimuth_deg = 0.0;
  double sun_diameter_deg = 0.53;
  // constant and point
  Rgb value{1.0f, 1.0f, 1.0f};
  Rgb background{0.0f, 0.0f, 0.0f};
  double elevation_deg = 90.0;
  double azimuth_deg = 0.0;
};

struct InputSpec {
  bool is_procedural = false;
  std::string path;  // resolved against the job file's folder; may hold a {face} pattern
  InputLayout layout = InputLayout::Auto;
  double scale = 1.0;  // input_scale: multiplies every texel (LDR inputs after sRGB decoding)
  ProceduralSpec procedural;
};

struct SpecularSettings {
  int levels = 0;  // 0: from cube_size down to min_face_size
  bool levels_auto = false;  // levels: auto: that chain, its tail cut by content (host/stages/chain_tail_by_content.h)
  int min_face_size = 8;
  double error_target = 0.01;  // relative RMSE the rule aims at
  int samples = 0;             // > 0 forces the FIS draw count of every level
  SpecularMethod method = SpecularMethod::Auto;
  RoughnessMapping roughness_mapping = RoughnessMapping::Envbake;  // which engine's lod(roughness) the chain is for
};

struct IrradianceSettings {
  int cube_size = 32;
  ShWindow sh_window = ShWindow::None;
  double sh_window_cutoff = 0;  // ShWindow::Cutoff's cutoff
  double sh_max_error = 0.03;   // relRMSE of SH9 against the cube above which the manifest warns
  IrradianceForm form = IrradianceForm::Both;
};

struct DfgSettings {
  int size = 128;
  bool multiscatter = false;
};

struct CdfSettings {
  int width = 0;  // 0: the source width capped at 2048
  bool alias = false;
  bool mis_compensation = false;
};

// The largest level-0 face size envbake bakes: the schema's limit on cube_size, and auto's.
constexpr int kMaxCubeSize = 4096;

struct Job {
  std::string name;
  InputSpec input;
  double rotation_deg = 0.0;
  int cube_size = 0;  // 0: auto (autoCubeSize of the source width)
  bool specular = true, irradiance = true, dfg = true, cdf = false;
  bool gltf_light = true;  // gltf_light.gltf and its PNGs, where the job bakes specular and irradiance
  SpecularSettings specular_settings;
  IrradianceSettings irradiance_settings;
  CdfSettings cdf_settings;
  DfgSettings dfg_settings;
  std::vector<OutputFormat> formats;
  int line = 0;
  bool generated = false;  // made by an input glob or brought in by include
};

struct JobFile {
  std::string path;
  std::string output_dir;  // resolved
  std::string device = "auto";
  std::vector<Job> jobs;
};

}  // namespace envbake
