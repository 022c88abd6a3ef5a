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
#include <cstddef>
#include <string>
#include <vector>

#include "batch/job_settings.h"

namespace envbake {

// Bounds on what a job file may hold, each refused with its figure and the limit before it costs anything: the file's
// size, a string's length (a path, a name), the lists' lengths, and includes (how deep, how many files in all).
constexpr size_t kMaxJobFileBytes = size_t(16) << 20;
constexpr size_t kMaxJobFileString = 4096;
constexpr struct {
  size_t jobs = 100000, formats = 64, include = 64, among = 16;
} kMaxJobFileList;
constexpr int kMaxIncludeDepth = 8;
constexpr size_t kMaxIncludedFiles = 256;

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
