#pragma once
// Ctrl-C (SIGINT), SIGTERM and a wall-clock limit as one stop request for the library
// (SolveOptions::stop, PlannerOptions::stop): the program finishes what it has, writes it
// marked as interrupted, and exits non-zero (docs/errors.md).
//
// One Interruption per process (it owns the signal dispositions). The first signal asks to stop
// and restores the default action, so a second Ctrl-C ends the program at once (outputs are
// written atomically, so even then no output is half-written; its temporary, if any, is removed
// by the next run of that output: removeStaleTemporaries).

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace arcik::app {

constexpr int kExitTimeLimit = 4;  // --time-limit reached; 128 + signal number for a signal

class Interruption {
 public:
  // Installs the SIGINT / SIGTERM handlers; time_limit_s > 0 also starts a watchdog thread that
  // requests the stop when that much wall time has passed (above 1e9 s: no limit, the clock
  // cannot count that far). Throws if another one exists.
  explicit Interruption(double time_limit_s = 0.0);
  ~Interruption();  // restores the previous handlers, stops and joins the watchdog
  Interruption(const Interruption&) = delete;
  Interruption& operator=(const Interruption&) = delete;

  // The flag to hand to SolveOptions::stop / PlannerOptions::stop (valid for this object's life).
  const std::atomic<bool>* flag() const;
  bool requested() const;
  std::string reason() const;  // "SIGINT", "SIGTERM", "time limit", or "" when not requested
  int exitCode() const;        // 128 + signal, kExitTimeLimit, or 0 when not requested

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread watchdog_;
};

}  // namespace arcik::app
