// Fuzzes the job-file parser, includes included: the input is a job file and, after a line "#--8<--", the file it
// may include as "inc.yaml" (the seeds do); a job file that includes itself or nests deeper is in reach as well.
#include "batch/job_schema.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace envbake;
  const std::string_view all = fuzz::view(data, size);
  const size_t cut = all.find("#--8<--\n");
  const std::string_view main = all.substr(0, cut);
  fuzz::asFile("inc.yaml", cut == std::string_view::npos ? std::string_view() : all.substr(cut + 8));
  const std::string path = fuzz::asFile("job.yaml", main);
  fuzz::refusalsAllowed([&] {
    const ParsedJobFile parsed = parseJobFile(path);
    for (const SchemaError& e : parsed.errors)
      if (e.str().empty()) __builtin_trap();
  });
  return 0;
}
