// envbake: bakes HDR environment maps into image-based-lighting assets. See README.md.
//
// Exit codes: 0 every job succeeded; 1 some job failed (the others still ran); 2 the job file or the command
// line is invalid (nothing was baked). verify: 0 every check met its target, 1 some did not (or a file is missing or
// not finite), 2 no readable manifest.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>

#include <atomic>
#include <cstdio>
#include <sstream>
#include <mutex>
#include <thread>
#include <future>
#include <optional>
#include <exception>

#include <malloc.h>
#include <unistd.h>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "batch/bake.h"
#include "batch/job_lock.h"
#include "batch/stop_request.h"
#include "core/build_info.h"
#include "tools/chart.h"
#include "batch/job_schema.h"
#include "io/map_loader.h"
#include "core/map_stats.h"
#include "gpu/opencl_runtime.h"
#include "tools/verify.h"
#include "view/view_server.h"

using namespace envbake;

namespace {

constexpr int kExitOk = 0, kExitJobFailed = 1, kExitInvalid = 2;

// FNV-1a of a job name: shards are stable when jobs are added or reordered.
uint64_t nameHash(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

int cmdChart(const std::string& jobFile, const std::string& device, const std::string& samples,
             const std::string& methods, const std::string& outDir, int texels, const std::string& cmgen) {
  ParsedJobFile parsed = parseJobFile(jobFile);
  if (!parsed.ok()) {
    for (auto& e : parsed.errors) std::cerr << "envbake: " << e.str() << "\n";
    return kExitInvalid;
  }
  ChartOptions opt;
  opt.texels = texels;
  opt.cmgen = cmgen;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string t; std::getline(ss, t, ',');)
      if (!t.empty()) out.push_back(t);
    return out;
  };
  if (!samples.empty()) {
    opt.samples.clear();
    for (const std::string& t : split(samples)) {
      char* end = nullptr;
      const long v = std::strtol(t.c_str(), &end, 10);
      if (*end || v < 1 || v > 65536) {
        std::cerr << "envbake: --samples: '" << t << "' is not a draw count from 1 to 65536\n";
        return kExitInvalid;
      }
      opt.samples.push_back(int(v));
    }
  }
  if (!methods.empty()) {
    opt.methods = split(methods);
    for (const std::string& m : opt.methods)
      if (m != "fis" && m != "quadrature" && m != "window" && m != "auto") {
        std::cerr << "envbake: --methods: '" << m << "' is not one of fis, quadrature, window, auto\n";
        return kExitInvalid;
      }
  }
  try {
    ClRuntime cl(device.empty() ? parsed.file.device : device);
    std::vector<const Job*> jobs;
    for (auto& j : parsed.file.jobs)
      if (j.specular) jobs.push_back(&j);
    const ChartResult chart =
        chartJobs(cl, parsed.file, jobs, opt, [](const std::string& s) { std::cerr << "envbake: chart: " << s << "\n"; });
    for (const std::string& n : chart.notes) std::cerr << "envbake: chart: note: " << n << "\n";
    const double target = jobs.empty() ? 0.01 : jobs.front()->specular_settings.error_target;
    for (const std::string& p : writeChart(outDir.empty() ? parsed.file.output_dir + "/chart" : outDir, chart, target))
      std::cout << p << "\n";
    return kExitOk;
  } catch (const std::exception& e) {
    std::cerr << "envbake: chart: " << e.what() << "\n";
    return kExitJobFailed;
  }
}

int cmdVerify(const std::vector<std::string>& dirs, const VerifyOptions& opt, bool quiet) {
  int worst = kExitOk;
  for (const std::string& d : dirs) {
    try {
      const VerifyReport r = verifyBake(d, opt, [&](const std::string& s) {
        if (!quiet) std::cerr << "envbake: verify: " << s << "\n";
      });
      std::cout << "verify " << r.job_dir << "\n";
      std::cout << std::left << std::setw(11) << "product" << std::setw(6) << "level" << std::setw(46) << "files"
                << std::setw(8) << "texels" << std::setw(9) << "measure" << std::setw(11) << "error" << std::setw(11)
                << "worst" << std::setw(18) << "worst at" << std::setw(11) << "target" << "result\n";
      auto num = [](double v) {
        char b[32];
        std::snprintf(b, sizeof b, "%.3g", v);
        return std::string(b);
      };
      for (const VerifyCheck& c : r.checks) {
        const bool relative = c.measure == "relRMSE";
        auto show = [&](double v) { return relative ? num(100 * v) + "%" : num(v); };
        std::cout << std::left << std::setw(11) << c.product << std::setw(6)
                  << (c.level >= 0 ? std::to_string(c.level) : std::string("-")) << std::setw(46) << c.files
                  << std::setw(8) << c.compared << std::setw(9) << c.measure << std::setw(11) << show(c.error)
                  << std::setw(11) << show(c.worst) << std::setw(18) << c.worst_at << std::setw(11) << show(c.target)
                  << (c.pass ? "ok" : "MISSED") << (c.note.empty() ? "" : "  (" + c.note + ")") << "\n";
      }
      for (const std::string& p : r.problems) std::cout << "problem: " << p << "\n";
      for (const std::string& n : r.notes) std::cout << "note: " << n << "\n";
      size_t missed = 0;
      for (const VerifyCheck& c : r.checks) missed += !c.pass;
      std::cout << (r.ok() ? "ok" : "FAILED") << ": " << r.checks.size() - missed << " of " << r.checks.size()
                << " checks met their target, " << r.problems.size() << " problem(s)\n";
      if (!r.ok()) worst = std::max(worst, kExitJobFailed);
    } catch (const VerifyError& e) {
      std::cerr << "envbake: verify: " << e.what() << "\n";
      worst = kExitInvalid;
    } catch (const std::exception& e) {
      std::cerr << "envbake: verify: " << d << ": " << e.what() << "\n";
      worst = std::max(worst, kExitJobFailed);
    }
  }
  return worst;
}

int cmdCheck(const std::string& jobFile) {
  ParsedJobFile parsed = parseJobFile(jobFile);
  if (!parsed.ok()) {
    for (auto& e : parsed.errors) std::cerr << "envbake: " << e.str() << "\n";
    std::cerr << "envbake: " << parsed.errors.size() << " problem(s) in " << jobFile << "\n";
    return kExitInvalid;
  }
  std::cout << jobFile << ": ok, " << parsed.file.jobs.size() << " job(s)";
  for (auto& j : parsed.file.jobs) std::cout << (&j == &parsed.file.jobs.front() ? ": " : ", ") << j.name;
  std::cout << "\n";
  return kExitOk;
}

struct BakeOptions {
  std::string device;
  std::vector<std::string> only;
  bool quiet = false, force = false, verbose = false;
  std::string shard;  // "I/N"
  int jobs = 1;       // host threads: jobs whose files are written while the next one uses the device
  std::string preview = "on";
  std::string out;  // overrides the job file's output_dir (relative to the working folder)
};

// Which jobs of the file this run bakes: those --only names (each must be a job) in this --shard's share.
// kExitOk, or kExitInvalid with the reason on stderr.
int selectJobs(const JobFile& file, const std::string& jobFile, const BakeOptions& opt, std::vector<const Job*>& jobs) {
  const std::vector<std::string>& only = opt.only;
  int shardI = 0, shardN = 1;
  if (!opt.shard.empty()) {
    if (std::sscanf(opt.shard.c_str(), "%d/%d", &shardI, &shardN) != 2 || shardN < 1 || shardI < 1 || shardI > shardN) {
      std::cerr << "envbake: --shard " << opt.shard << ": expected I/N with 1 <= I <= N\n";
      return kExitInvalid;
    }
  }
  for (auto& j : file.jobs)
    if ((only.empty() || std::find(only.begin(), only.end(), j.name) != only.end()) &&
        (shardN == 1 || int(nameHash(j.name) % uint64_t(shardN)) == shardI - 1))
      jobs.push_back(&j);
  for (auto& o : only) {
    bool found = false;
    for (auto& j : file.jobs) found |= j.name == o;
    if (!found) {
      std::cerr << "envbake: --only " << o << ": no job of that name in " << jobFile << "\n";
      return kExitInvalid;
    }
  }
  return kExitOk;
}

// The first job's up-to-date check and, where it will bake a file, its input: made on another thread while the
// device starts (PoCL takes tens of milliseconds), and taken by the job as if it had made them itself.
struct ReadAhead {
  UpToDate current;
  std::optional<Environment> env;
  std::exception_ptr error;  // what reading the input threw
};

std::future<ReadAhead> readAhead(const JobFile& file, const std::vector<const Job*>& jobs, const BakeOptions& opt,
                                 const BakeRunOptions& run) {
  if (jobs.empty()) return {};
  return std::async(std::launch::async, [&file, &job = *jobs.front(), force = opt.force, run] {
    ReadAhead a;
    if (!force) a.current = upToDate(file, job, run);
    if (a.current.yes || job.input.is_procedural) return a;
    try {
      a.env = readFileEnvironment(job);
    } catch (...) {
      a.error = std::current_exception();
    }
    return a;
  });
}

// The kernel files the jobs build programs of, each once, in the order the first job to need one needs it.
std::vector<std::string> kernelFilesOf(const std::vector<const Job*>& jobs) {
  std::vector<std::string> files;
  for (const Job* j : jobs)
    for (const std::string& f : kernelFilesFor(*j))
      if (std::find(files.begin(), files.end(), f) == files.end()) files.push_back(f);
  return files;
}

// The selected jobs baked by opt.jobs host threads sharing one device, each skipped when up to date (unless
// --force). Progress goes to stderr: on a terminal one status line that follows the work, else a line a stage.
class BatchRun {
 public:
  BatchRun(ClRuntime& cl, const JobFile& file, const std::vector<const Job*>& jobs, const BakeOptions& opt,
           const BakeRunOptions& run, std::future<ReadAhead> first)
      : cl_(cl), file_(file), jobs_(jobs), opt_(opt), run_(run), results_(jobs.size()),
        statusLine_(!opt.verbose && !opt.quiet && isatty(2)), first_(std::move(first)) {}

  std::vector<JobResult> bakeAll() {
    std::vector<std::thread> pool;
    for (int t = 0; t < std::max(1, std::min<int>(opt_.jobs, int(jobs_.size()))); ++t)
      pool.emplace_back([this] { work(); });
    for (auto& t : pool) t.join();
    if (statusLine_) std::cerr << "\r\033[K";
    return std::move(results_);
  }

 private:
  void say(const std::string& line) {
    std::lock_guard lock(printMutex_);
    std::cerr << (statusLine_ ? "\r\033[K" : "") << line << "\n";
  }

  void progress(size_t index, const std::string& name, const std::string& stage) {
    if (opt_.quiet) return;
    const std::string line =
        "envbake: [" + std::to_string(index) + "/" + std::to_string(jobs_.size()) + "] " + name + ": " + stage;
    if (statusLine_) {
      // On a terminal: one line that follows the work, with the overall count.
      std::lock_guard lock(printMutex_);
      std::cerr << "\r\033[K" << line << " (" << done_.load() << " of " << jobs_.size() << " done)" << std::flush;
    } else {
      say(line);
    }
  }

  JobResult bakeOne(const Job& j, size_t index) {
    auto progressFn = [&](const std::string& name, const std::string& stage) { progress(index, name, stage); };
    std::optional<ReadAhead> ahead;
    if (index == 1 && first_.valid()) ahead = first_.get();
    JobResult r;
    r.name = j.name;
    r.output_dir = (std::filesystem::path(file_.output_dir) / j.name).string();
    try {
      // One envbake at a time in a job folder (host/batch/job_lock.h): what it found before waiting may be stale.
      const JobFolderLock lock(r.output_dir, [&](const std::string& line) { say("envbake: " + j.name + ": " + line); });
      if (lock.waited()) ahead.reset();
      r = bakeUnlocked(j, ahead, progressFn);
    } catch (const StopRequested& e) {
      r.interrupted = true, r.error = e.what();
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    return r;
  }

  JobResult bakeUnlocked(const Job& j, std::optional<ReadAhead>& ahead, const ProgressFn& progressFn) {
    const UpToDate current = ahead ? ahead->current : opt_.force ? UpToDate{} : upToDate(file_, j, run_);
    const std::string& why = current.reason;
    JobResult r;
    if (current.yes) {
      r.name = j.name;
      r.ok = r.skipped = true;
      r.reason = why;
      r.output_dir = (std::filesystem::path(file_.output_dir) / j.name).string();
      progressFn(j.name, "skipped (" + why + ")");
    } else {
      r = bakeJob(cl_, file_, j, progressFn, run_, [&] {
        if (ahead && ahead->error) std::rethrow_exception(ahead->error);
        if (ahead && ahead->env) return std::move(*ahead->env);
        return resolveEnvironment(&cl_, j.input, j.rotation_deg, j.cube_size);
      });
      r.reason = opt_.force ? "--force" : why;
    }
    return r;
  }

  // Jobs are taken in order until a signal asks the batch to stop (host/batch/stop_request.h); those never begun
  // are reported as not started.
  void work() {
    for (size_t k; (k = next_++) < jobs_.size();) {
      JobResult r;
      if (stopSignal()) {
        r.name = jobs_[k]->name, r.not_started = true;
        r.error = "not started: stopped by " + signalName(stopSignal());
      } else {
        r = bakeOne(*jobs_[k], k + 1);
      }
      if (r.interrupted && !r.not_started) say("envbake: job " + r.name + " " + r.error);
      else if (!r.ok && !r.not_started) say("envbake: job " + r.name + " failed: " + r.error);
      else if (!opt_.quiet)
        for (auto& w : r.warnings) say("envbake: " + r.name + ": warning: " + w);
      results_[k] = std::move(r);
      ++done_;
      // Give the job's freed memory back, so a long batch stays at the size of its largest job.
      malloc_trim(0);
    }
  }

  ClRuntime& cl_;
  const JobFile& file_;
  const std::vector<const Job*>& jobs_;
  const BakeOptions& opt_;
  const BakeRunOptions& run_;
  std::vector<JobResult> results_;
  const bool statusLine_;
  std::mutex printMutex_;
  std::atomic<size_t> next_{0}, done_{0};
  std::future<ReadAhead> first_;
};

// The table of results on stdout.
void printResults(const std::vector<JobResult>& results) {
  std::cout << std::left << std::setw(24) << "job" << std::setw(9) << "status" << std::setw(10) << "seconds"
            << std::setw(10) << "warnings" << "why / manifest or error\n";
  for (auto& r : results) {
    const char* status = statusName(r);
    std::cout << std::left << std::setw(24) << r.name << std::setw(9) << status << std::setw(10) << std::fixed
              << std::setprecision(2) << r.seconds << std::setw(10) << r.warnings.size() << r.reason << ": "
              << (r.ok ? r.output_dir + "/manifest.json" : r.error) << "\n";
  }
}

// The jobs a signal stopped: abandoned before their manifest, or never begun.
std::vector<std::string> leftUndone(const std::vector<JobResult>& results) {
  std::vector<std::string> names;
  for (const JobResult& r : results)
    if (r.interrupted || r.not_started) names.push_back(r.name);
  return names;
}

// <output_dir>/report.json: the run and every job's outcome. A failure to write it is said, not fatal.
void writeReport(const JobFile& file, const std::string& jobFile, const BakeOptions& opt,
                 const std::vector<JobResult>& results, int failed, int stoppedBy) {
  nlohmann::ordered_json report = nlohmann::ordered_json::array();
  for (auto& r : results) {
    report.push_back({{"name", r.name}, {"status", statusName(r)}, {"reason", r.reason}, {"seconds", r.seconds},
                      {"warnings", r.warnings}, {"error", r.ok ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.error)},
                      {"manifest", r.ok ? nlohmann::ordered_json(r.output_dir + "/manifest.json") : nlohmann::ordered_json(nullptr)}});
  }
  try {
    std::filesystem::create_directories(file.output_dir);
    const nlohmann::ordered_json doc{{"envbake_version", ENVBAKE_VERSION},
                                     {"envbake_commit", buildCommit()},
                                     {"job_file", std::filesystem::absolute(jobFile).string()},
                                     {"shard", opt.shard.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(opt.shard)},
                                     {"failed", failed},
                                     {"stopped_by", stoppedBy ? nlohmann::ordered_json(signalName(stoppedBy)) : nlohmann::ordered_json(nullptr)},
                                     {"left_undone", leftUndone(results)},
                                     {"jobs", report}};
    writeTextAtomically((std::filesystem::path(file.output_dir) / "report.json").string(), doc.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::cerr << "envbake: report.json: " << e.what() << "\n";
  }
}

int cmdBake(const std::string& jobFile, const BakeOptions& opt) {
  // Large buffers (maps, cubes, tables) straight from and back to the system, so a long batch of different maps
  // does not leave a fragmented heap behind.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  installStopHandlers();
  ParsedJobFile parsed = parseJobFile(jobFile);
  if (!parsed.ok()) {
    for (auto& e : parsed.errors) std::cerr << "envbake: " << e.str() << "\n";
    std::cerr << "envbake: " << parsed.errors.size() << " problem(s) in " << jobFile << "; nothing was baked\n";
    return kExitInvalid;
  }
  if (!opt.out.empty()) parsed.file.output_dir = std::filesystem::absolute(opt.out).lexically_normal().string();
  std::vector<const Job*> jobs;
  if (selectJobs(parsed.file, jobFile, opt, jobs) != kExitOk) return kExitInvalid;
  const std::string device = opt.device.empty() ? parsed.file.device : opt.device;
  BakeRunOptions run;
  run.preview = opt.preview == "on";
  std::future<ReadAhead> first = readAhead(parsed.file, jobs, opt, run);
  std::unique_ptr<ClRuntime> cl;
  try {
    cl = std::make_unique<ClRuntime>(device);
  } catch (const std::exception& e) {
    std::cerr << "envbake: device: " << e.what() << "\n";
    return kExitJobFailed;
  }
  if (!opt.quiet)
    std::cerr << "envbake: device " << cl->info().name << " (" << cl->info().platform << ", " << cl->info().type
              << ")\n";
  cl->buildProgramsAhead(kernelFilesOf(jobs));
  const std::vector<JobResult> results = BatchRun(*cl, parsed.file, jobs, opt, run, std::move(first)).bakeAll();
  int failed = 0;
  for (const JobResult& r : results) failed += !r.ok && !r.interrupted && !r.not_started;
  printResults(results);
  const int stoppedBy = stopSignal();
  writeReport(parsed.file, jobFile, opt, results, failed, stoppedBy);
  if (stoppedBy) return 128 + stoppedBy;  // as the shell reports a process the signal ended: 130, 143
  return failed ? kExitJobFailed : kExitOk;
}

int cmdInfo(const std::string& path) {
  try {
    LoadedMap m = loadMap(path);
    const MapStats s = computeStats(m.image);
    std::cout << std::setprecision(6);
    std::cout << "file:                " << path << "\n"
              << "format:              " << m.file_format << ", " << m.channels << " channel(s)\n"
              << "resolution:          " << m.image.width << "x" << m.image.height << "\n"
              << "layout guess:        " << layoutGuessName(m.layout_guess)
              << (m.envmap == ExrEnvmap::None ? "" : " (envmap " + std::string(name(m.envmap)) + ")")
              << "\n"
              << "min luminance:       " << s.min_luminance << "\n"
              << "max luminance:       " << s.max_luminance << "\n"
              << "mean luminance:      " << s.mean_luminance << " (solid-angle weighted)\n"
              << "max/mean:            " << s.max_over_mean << "\n"
              << "dynamic range:       " << s.dynamic_range_log10 << " (log10 max / min nonzero)\n"
              << "non-finite texels:   " << m.counts.nonfinite() << " (NaN " << m.counts.nan_texels << ", +Inf "
              << m.counts.posinf_texels << ", -Inf " << m.counts.neginf_texels << ")\n"
              << "negative texels:     " << m.counts.negative_texels << "\n";
    for (auto& w : m.warnings) std::cerr << "envbake: warning: " << w << "\n";
    return kExitOk;
  } catch (const std::exception& e) {
    std::cerr << "envbake: " << e.what() << "\n";
    return kExitJobFailed;
  }
}

// envbake view: serves until SIGINT or SIGTERM, then exits 0 (stopping is how a viewer ends).
int cmdView(const std::vector<std::string>& dirs, int port) {
  try {
    installStopHandlers();
    ViewOptions opt;
    for (const std::string& d : dirs) opt.jobs.emplace_back(d);
    opt.port = port;
    std::cerr << "envbake view: serving " << dirs.size() << " job folder" << (dirs.size() == 1 ? "" : "s")
              << " on 127.0.0.1 until interrupted (Ctrl-C)\n";
    serveViewer(opt, std::cout, [] { return stopSignal() != 0; });
    return kExitOk;
  } catch (const std::exception& e) {
    std::cerr << "envbake view: " << e.what() << "\n";
    return kExitJobFailed;
  }
}

int cmdDevices() {
  try {
    auto devs = listDevices();
    if (devs.empty()) {
      std::cout << "no OpenCL devices (is pocl-opencl-icd installed?)\n";
      return kExitJobFailed;
    }
    for (auto& d : devs)
      std::cout << d.platform << ":" << d.device_index << "  " << d.name << "\n"
                << "    type " << d.type << ", " << d.version << ", " << d.compute_units << " compute units, "
                << d.global_mem_bytes / (1024 * 1024) << " MiB global memory, max allocation "
                << d.max_alloc_bytes / (1024 * 1024) << " MiB\n";
    return kExitOk;
  } catch (const std::exception& e) {
    std::cerr << "envbake: " << e.what() << "\n";
    return kExitJobFailed;
  }
}

CLI::App* addBakeCommand(CLI::App& app, std::string& jobFile, BakeOptions& opt) {
  auto* bake = app.add_subcommand("bake", "Bake every job of a YAML job file (skipping jobs whose outputs are up to date)");
  bake->add_option("JOBFILE", jobFile, "the job file (README.md, \"Job files\")")->required();
  bake->add_option("--device", opt.device, "auto | cpu | gpu | \"<platform substring>:<index>\" (overrides the file)");
  bake->add_option("--only", opt.only, "bake only the named job (repeatable)");
  bake->add_flag("-q,--quiet", opt.quiet, "print only errors and the summary table");
  bake->add_flag("-v,--verbose", opt.verbose, "a line per stage even on a terminal (the default elsewhere)");
  bake->add_flag("--force", opt.force, "re-bake jobs whose outputs are up to date");
  bake->add_option("--shard", opt.shard, "I/N: bake only the I-th of N stable slices of the jobs (by name)");
  bake->add_option("--jobs", opt.jobs, "host threads: while one job uses the device, others load and write files")
      ->check(CLI::Range(1, 64));
  bake->add_option("--preview", opt.preview, "on | off: write each job's preview.png (tone-mapped levels and spheres "
                                             "shaded with the baked maps; default on)")
      ->check(CLI::IsMember({"on", "off"}));
  bake->add_option("--out", opt.out, "write the job folders here instead of the job file's output_dir");
  return bake;
}

// `envbake chart`'s options.
struct ChartArgs {
  std::string samples, methods, out;
  int texels = 1500;
  std::string cmgen = "auto";
};

CLI::App* addChartCommand(CLI::App& app, std::string& jobFile, std::string& device, ChartArgs& a) {
  auto* chart = app.add_subcommand("chart", "Chart speed against accuracy: every method and draw count per level, "
                                            "timed and measured against the CPU reference");
  chart->add_option("JOBFILE", jobFile, "the job file")->required();
  chart->add_option("--samples", a.samples, "FIS draw counts, e.g. 16,32,64 (default 16 ... 4096)");
  chart->add_option("--methods", a.methods, "fis,quadrature,window,auto (default all)");
  chart->add_option("--out", a.out, "output folder (default <output_dir>/chart)");
  chart->add_option("--texels", a.texels, "reference texels per level above face 16 (default 1500)");
  chart->add_option("--device", device, "OpenCL device");
  chart->add_option("--cmgen", a.cmgen, "auto (cmgen on PATH, if any) | off | PATH: Filament's cmgen, run on each "
                                        "file input in the same run, its levels measured the same way");
  return chart;
}

CLI::App* addVerifyCommand(CLI::App& app, std::vector<std::string>& dirs, VerifyOptions& v, bool& quiet) {
  auto* verify = app.add_subcommand(
      "verify", "Check a finished bake against the CPU reference from its files alone: every product's level on a "
                "stratified sample of texels (every bright one; corners, edges, interior); exit 1 when a level misses the manifest's "
                "error target or a file is missing or not finite, 2 when there is no readable manifest");
  verify->add_option("JOBDIR", dirs, "a job's output folder, e.g. out/demo (or its manifest.json); repeatable")
      ->required();
  verify->add_option("--texels", v.texels, "reference texels per level above face 16 (default 600)")
      ->check(CLI::Range(16, 1000000));
  verify->add_option("--input", v.input, "the input map's path, when it moved since the bake");
  verify->add_option("--device", v.device, "OpenCL device, used only to regenerate a procedural input");
  verify->add_flag("-q,--quiet", quiet, "no progress lines");
  return verify;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"envbake " ENVBAKE_VERSION ": bakes HDR environment maps into image-based-lighting assets on OpenCL.\n"
               "Exit codes: 0 all jobs succeeded, 1 some job failed (others still ran), 2 invalid job file or "
               "command line."};
  app.set_version_flag("--version", std::string("envbake " ENVBAKE_VERSION " (commit ") + buildCommit() + ")");
  app.require_subcommand(1);

  std::string jobFile, mapPath;
  BakeOptions opt;
  auto* bake = addBakeCommand(app, jobFile, opt);
  ChartArgs chartArgs;
  auto* chart = addChartCommand(app, jobFile, opt.device, chartArgs);
  std::vector<std::string> verifyDirs;
  VerifyOptions verifyOpt;
  auto* verify = addVerifyCommand(app, verifyDirs, verifyOpt, opt.quiet);
  auto* check = app.add_subcommand("check", "Validate a job file and exit (0 valid, 2 invalid); bakes nothing");
  check->add_option("JOBFILE", jobFile, "the job file")->required();

  auto* info = app.add_subcommand("info", "Print a map's resolution, layout guess and luminance statistics");
  info->add_option("MAP", mapPath, "an environment map (.hdr, .exr, ...)")->required();

  app.add_subcommand("devices", "List OpenCL platforms and devices");

  std::vector<std::string> viewDirs;
  int viewPort = 0;
  auto* view = app.add_subcommand("view", "Serve an interactive viewer of finished bakes on 127.0.0.1 (open the URL it "
                                          "prints first in a browser with WebGL2); runs until interrupted");
  view->add_option("JOBDIR", viewDirs, "a job's output folder, e.g. out/demo; repeatable")->required();
  view->add_option("--port", viewPort, "the port (default: a free one)")->check(CLI::Range(0, 65535));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitInvalid;
  }
  if (*bake) return cmdBake(jobFile, opt);
  if (*check) return cmdCheck(jobFile);
  if (*verify) return cmdVerify(verifyDirs, verifyOpt, opt.quiet);
  if (*chart)
    return cmdChart(jobFile, opt.device, chartArgs.samples, chartArgs.methods, chartArgs.out, chartArgs.texels,
                    chartArgs.cmgen);
  if (*info) return cmdInfo(mapPath);
  if (*view) return cmdView(viewDirs, viewPort);
  return cmdDevices();
}
