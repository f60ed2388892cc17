#include "interruption.hpp"

#include <csignal>
#include <chrono>
#include <stdexcept>

namespace arcik::app {

namespace {

// Process-wide because a signal handler can reach nothing else. std::atomic<bool> and
// std::atomic<int> are lock-free on every target arcik builds for, so the handler may store them.
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};      // the signal that asked to stop, 0 = none
std::atomic<bool> g_installed{false};
struct sigaction g_old_int, g_old_term;

extern "C" void onStopSignal(int sig) {
  g_signal.store(sig, std::memory_order_relaxed);
  g_stop.store(true, std::memory_order_relaxed);
}

}  // namespace

Interruption::Interruption(double time_limit_s) {
  static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
                "the signal handler needs lock-free atomics");
  if (g_installed.exchange(true)) throw std::logic_error("Interruption: only one may exist at a time");
  g_stop = false;
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;  // a second signal takes the default action (ends the process)
  // A signal the parent set to be ignored stays ignored (a shell's background job ignores
  // SIGINT, so Ctrl-C on the terminal is not meant for it; nohup).
  sigaction(SIGINT, nullptr, &g_old_int);
  sigaction(SIGTERM, nullptr, &g_old_term);
  if (g_old_int.sa_handler != SIG_IGN) sigaction(SIGINT, &sa, nullptr);
  if (g_old_term.sa_handler != SIG_IGN) sigaction(SIGTERM, &sa, nullptr);
  // A limit beyond ~31 years would overflow the clock's nanoseconds inside wait_for and fire at
  // once (the opposite of what was asked): it is no limit. The programs refuse such values.
  if (time_limit_s > 0.0 && time_limit_s <= 1e9) {
    watchdog_ = std::thread([this, time_limit_s] {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!wake_.wait_for(lock, std::chrono::duration<double>(time_limit_s), [this] { return done_; })) {
        g_stop = true;
      }
    });
  }
}

Interruption::~Interruption() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();
  if (watchdog_.joinable()) watchdog_.join();
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  g_installed = false;
}

const std::atomic<bool>* Interruption::flag() const { return &g_stop; }

bool Interruption::requested() const { return g_stop.load(); }

std::string Interruption::reason() const {
  if (!g_stop.load()) return "";
  switch (g_signal.load()) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "time limit";
  }
}

int Interruption::exitCode() const {
  if (!g_stop.load()) return 0;
  const int sig = g_signal.load();
  return sig != 0 ? 128 + sig : kExitTimeLimit;
}

}  // namespace arcik::app
