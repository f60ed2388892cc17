#pragma once
// A small timing harness for arcik_bench: interleaved samples and medians, so that ratios
// between cases measured in the same run survive a noisy, shared machine; markdown tables.

#include <chrono>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace arcik::bench {

// What the sections share: the run's settings and results later sections use.
struct Context {
  bool smoke = false;
  std::uint64_t seed = 2024;
  double fk_batched_ns = 0.0;   // batched FK, per configuration, batch of one population (20)
  struct Target {
    std::string what, measured;
    bool met = false;
  };
  std::vector<Target> targets;  // the targets, filled by the sections
  void target(std::string what, std::string measured, bool met) {
    targets.push_back({std::move(what), std::move(measured), met});
  }
  // The sections' figures as numbers (times in ns), for --json and scripts/plot_bench.py.
  nlohmann::json record = nlohmann::json::object();
};

inline double nowNs() {
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Runs every case `samples` times, round-robin (case 0, 1, ..., 0, 1, ...), so slow phases of
// the machine hit all of them alike. A case runs its own loop of `calls` operations and returns
// a checksum (kept, so the work cannot be optimised away). Returns the median ns per operation.
std::vector<double> interleavedMedians(const std::vector<std::function<double(int calls)>>& cases, int samples,
                                       int calls);

double median(std::vector<double> v);
// Linear interpolation between order statistics; p in [0, 100].
double percentile(std::vector<double> v, double p);
double fractionBelow(const std::vector<double>& v, double limit);

std::string fmt(const char* format, double value);
// Durations with a unit that keeps three significant digits (ns, us, ms).
std::string duration(double ns);

class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string markdown() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// Where the sections write (stdout and, when asked, a file).
void emit(const std::string& text);

}  // namespace arcik::bench
