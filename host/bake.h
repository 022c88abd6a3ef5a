// Runs one job of a job file: load or generate the environment, resample it into the level-0 cube on the
// device, write the files and the manifest (manifest last, every file written atomically).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "job_schema.h"
#include "opencl_runtime.h"

namespace envbake {

struct JobResult {
  std::string name;
  bool ok = false;
  bool skipped = false;  // unchanged since the last bake: nothing was done
  std::string reason;    // why it ran or was skipped
  std::string error;  // one line, when !ok
  double seconds = 0;
  std::vector<std::string> warnings;
  std::string output_dir;
};

using ProgressFn = std::function<void(const std::string& job, const std::string& stage)>;

// What the command line decides for every job of a run.
struct BakeRunOptions {
  bool preview = true;  // write preview.png (host/preview.h)
};

// Never throws for a job's own failure: the result says what went wrong.
JobResult bakeJob(ClRuntime& cl, const JobFile& file, const Job& job, const ProgressFn& progress = {},
                  const BakeRunOptions& run = {});

// The hash of everything a job's outputs depend on besides its input's content and the envbake version: every
// effective setting, in a canonical JSON form.
std::string jobSettingsHash(const Job& job);
// The input's content hash: the file's sha256, or for a {face} pattern the sha256 of the six files' hashes; for a
// procedural input, the hash of its spec. Throws when a file cannot be read.
std::string inputContentHash(const Job& job);
// Whether the job's last outputs still hold: same input content, settings and envbake version, and every file its
// manifest lists exists (and, when run.preview, preview.png is among them). reason says why not (or "unchanged").
bool upToDate(const JobFile& file, const Job& job, std::string& reason, const BakeRunOptions& run = {});

}  // namespace envbake
