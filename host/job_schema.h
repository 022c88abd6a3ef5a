// The job file (YAML), version 1: every key, its type, default and range, checked in one place.
// README.md ("Job files") documents the same keys; a key added here is added there.
//
//   output_dir: out            # relative to the job file
//   device: auto               # auto | cpu | gpu | "<platform substring>:<index>"
//   jobs:
//     - name: demo             # unique, [A-Za-z0-9_.-]+
//       input: maps/a.hdr      # path relative to the job file, or {procedural: sky|constant|point, ...}
//       rotation_deg: 0
//       cube_size: auto        # auto (from the source's resolution) or a power of two, 1 ... 4096
//       specular: {levels: 0, min_face_size: 8, error_target: 0.01, samples: 0, method: auto}
//       irradiance: {cube_size: 32, sh_window: none, sh_max_error: 0.03}   # product blocks: settings, or false
//       dfg: {size: 128, multiscatter: false}
//       cdf: {width: 0, alias: false, mis_compensation: false}   # skipped unless present
//       formats: [{format: exr, pixel: half, compression: zip, layout: faces}]
//
// Every problem is collected (file, line, column, key, what is wrong) before any job runs.
#pragma once
#include <string>
#include <vector>

#include "cdf.h"
#include "exr_writer.h"
#include "irradiance.h"
#include "procedural.h"
#include "specular_plan.h"

namespace envbake {

struct OutputFormat {
  std::string format = "exr";   // exr | png | hdr
  ExrSettings exr;
  std::string layout = "faces";  // faces | strip (exr) | equirect
  // png: 8-bit RGBA with an RGBM or RGBD encoding (host/ldr_encoding.h)
  std::string encoding = "rgbm";  // rgbm | rgbd
  std::string preset = "";        // karis | three | three16 | playcanvas | filament | babylon | custom; "" = by encoding
  double range = 0;               // 0: the preset's; < 0: auto
  double gamma = 0;               // 0: the preset's
  double range_cap = 256;         // the largest range auto may pick
};

struct InputSpec {
  bool is_procedural = false;
  std::string path;             // resolved against the job file's folder; may hold a {face} pattern
  std::string layout = "auto";  // auto | equirect | cross | strip | faces
  double scale = 1.0;           // input_scale: multiplies every texel (LDR inputs after sRGB decoding)
  ProceduralSpec procedural;
};

struct DfgSettings {
  int size = 128;
  bool multiscatter = false;
};

struct Job {
  std::string name;
  InputSpec input;
  double rotation_deg = 0.0;
  int cube_size = 0;  // 0: auto (autoCubeSize of the source width)
  bool specular = true, irradiance = true, dfg = true, cdf = false;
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

struct SchemaError {
  std::string file;
  int line = 0, column = 0;  // 1-based; 0 when unknown
  std::string key;           // dotted path, e.g. jobs[1].cube_size
  std::string message;
  std::string str() const;   // "file:line:column: key: message"
};

struct ParsedJobFile {
  JobFile file;
  std::vector<SchemaError> errors;
  bool ok() const { return errors.empty(); }
};

ParsedJobFile parseJobFile(const std::string& path);
ParsedJobFile parseJobText(const std::string& text, const std::string& path);

// The known key closest to a misspelt one, or "" when none is close.
std::string closestKey(const std::string& key, const std::vector<std::string>& known);

}  // namespace envbake
