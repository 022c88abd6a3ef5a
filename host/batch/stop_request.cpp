#include "batch/stop_request.h"

#include <csignal>
#include <cstring>

namespace envbake {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void onStopSignal(int sig) {
  g_signal = sig;
  std::signal(sig, SIG_DFL);  // the next one of the same kind ends the process
}

}  // namespace

void installStopHandlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // a read or write under way in another thread goes on as if nothing happened
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int stopSignal() { return g_signal; }

std::string signalName(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(sig);
}

void throwIfStopRequested() {
  if (const int sig = g_signal) throw StopRequested("stopped by " + signalName(sig) + " before it finished");
}

}  // namespace envbake
