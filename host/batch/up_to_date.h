// Whether a job's last outputs still hold, so that a batch re-bakes only what changed: the manifest
// (host/batch/manifest.h) records the envbake version, a hash of every effective setting and a hash of the input's
// content; the job is up to date when all three match and every file the manifest lists exists.
#pragma once
#include <string>

#include "batch/job_schema.h"

namespace envbake {

// What the command line decides for every job of a run.
struct BakeRunOptions {
  bool preview = true;  // write preview.png (host/products/preview.h)
};

// The hash of everything a job's outputs depend on besides its input's content and the envbake version: every
// effective setting, in a canonical JSON form.
std::string jobSettingsHash(const Job& job);
// The input's content hash: the file's sha256, or for a {face} pattern the sha256 of the six files' hashes; for a
// procedural input, the hash of its spec. Throws when a file cannot be read.
std::string inputContentHash(const InputSpec& input);

struct UpToDate {
  bool yes = false;
  std::string reason;  // why not, or "unchanged"
};
// The decision for a job whose outputs are in file.output_dir / job.name (and, when run.preview, preview.png must
// be among them).
UpToDate upToDate(const JobFile& file, const Job& job, const BakeRunOptions& run = {});

}  // namespace envbake
