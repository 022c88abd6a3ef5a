// A bake asked to stop by SIGINT or SIGTERM (docs/reliability.md). The handler only records the signal; the batch
// looks at it between jobs and a job between its stages, so the file being written is finished (every file is
// written whole or not at all, host/io/atomic_file.h) and the job is abandoned before its manifest: no manifest
// ever describes a half-baked job. envbake bake then writes report.json saying what was left undone and exits
// 128 + the signal (130, 143). A second signal ends the process at once, as the shell's default would.
#pragma once
#include <stdexcept>
#include <string>

namespace envbake {

// What a job that was stopped throws: its message names the signal.
struct StopRequested : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Installs the handlers for SIGINT and SIGTERM (SA_RESTART: no read or write fails for them).
void installStopHandlers();
// The signal that asked to stop, or 0.
int stopSignal();
// "SIGINT", "SIGTERM" or "signal N".
std::string signalName(int sig);
// Throws StopRequested when a signal asked to stop.
void throwIfStopRequested();

}  // namespace envbake
