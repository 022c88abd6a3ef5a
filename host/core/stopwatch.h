// Wall time on the steady clock, for the timings a bake reports (manifest "timings", kernel_ms, host_ms, ...):
//
//   elapsed = now - start, in milliseconds (ms, lapMs) or seconds (seconds)
//
// lapMs() also restarts the stopwatch, so consecutive laps add up to the whole.
#pragma once
#include <chrono>

namespace envbake {

class Stopwatch {
 public:
  double ms() const { return std::chrono::duration<double, std::milli>(Clock::now() - start_).count(); }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  // The milliseconds since the start or the last lap; the next lap starts now.
  double lapMs() {
    const Clock::time_point now = Clock::now();
    const double elapsed = std::chrono::duration<double, std::milli>(now - start_).count();
    start_ = now;
    return elapsed;
  }
  void restart() { start_ = Clock::now(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now();
};

}  // namespace envbake
