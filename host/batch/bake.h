// Runs one job of a job file, top to bottom: resolve the environment (host/stages/environment.h), run each requested
// product (host/*_product.h: each writes its files and returns them with its manifest section, warnings and
// timings), then write the manifest (host/batch/manifest.h), last, so that no manifest describes files not yet written.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "batch/job_schema.h"
#include "gpu/opencl_runtime.h"
#include "batch/up_to_date.h"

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

// Never throws for a job's own failure: the result says what went wrong.
JobResult bakeJob(ClRuntime& cl, const JobFile& file, const Job& job, const ProgressFn& progress = {},
                  const BakeRunOptions& run = {});

}  // namespace envbake
