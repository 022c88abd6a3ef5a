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
#include "stages/environment.h"

namespace envbake {

struct JobResult {
  std::string name;
  bool ok = false;
  bool skipped = false;  // unchanged since the last bake: nothing was done
  std::string reason;    // why it ran or was skipped
  std::string error;  // one line, when !ok
  bool interrupted = false;  // a signal stopped the batch (host/batch/stop_request.h) while this job ran
  bool not_started = false;  // a signal stopped the batch before this job began
  double seconds = 0;
  std::vector<std::string> warnings;
  std::string output_dir;
};

// "baked", "skipped", "FAILED", "interrupted" or "not started".
const char* statusName(const JobResult& r);

using ProgressFn = std::function<void(const std::string& job, const std::string& stage)>;

// Never throws for a job's own failure: the result says what went wrong.
JobResult bakeJob(ClRuntime& cl, const JobFile& file, const Job& job, const ProgressFn& progress = {},
                  const BakeRunOptions& run = {});

// The same with the job's environment from `read` (one read ahead, on another thread, while the device started);
// what read throws fails the job as a failure to read it here would.
using EnvironmentReader = std::function<Environment()>;
JobResult bakeJob(ClRuntime& cl, const JobFile& file, const Job& job, const ProgressFn& progress,
                  const BakeRunOptions& run, const EnvironmentReader& read);

// The environment of a job whose input is a file, read without a device (a procedural input is made on one).
Environment readFileEnvironment(const Job& job);

// The kernel files a job's bake builds programs of, in the order it first needs them (ClRuntime::buildProgramsAhead).
std::vector<std::string> kernelFilesFor(const Job& job);

}  // namespace envbake
