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
  std::string error;  // one line, when !ok
  double seconds = 0;
  std::vector<std::string> warnings;
  std::string output_dir;
};

using ProgressFn = std::function<void(const std::string& job, const std::string& stage)>;

// Never throws for a job's own failure: the result says what went wrong.
JobResult bakeJob(ClRuntime& cl, const JobFile& file, const Job& job, const ProgressFn& progress = {});

}  // namespace envbake
