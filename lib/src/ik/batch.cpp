#include "arcik/ik/batch.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include "arcik/errors.hpp"
#include "arcik/seed.hpp"

namespace arcik {

std::uint64_t batchSeed(std::uint64_t seed, std::size_t index) {
  return deriveSeed(seed, 0, static_cast<std::uint64_t>(index));
}

namespace {

// The pool of solveBatch: problem i is base with set(problem, i) applied, solved with seed(i).
template <class Set, class Seed>
std::vector<SolveResult> solveEach(const Solver& solver, const IkProblem& base, std::size_t count,
                                   const SolveOptions& options, int threads, Set set, Seed seed);

void validateGoals(const std::vector<TipGoal>& goals) {
  for (std::size_t i = 0; i < goals.size(); ++i) {
    try {
      goals[i].validate();
    } catch (const ParameterError& e) {
      throw ParameterError(e.field(), "goals entry " + std::to_string(i) + ": " + e.message());
    }
  }
}

}  // namespace

std::vector<SolveResult> solveBatch(const Solver& solver, const IkProblem& base,
                                    const std::vector<Eigen::Vector3d>& targets, const SolveOptions& options,
                                    int threads) {
  require(threads >= 0, "threads", "must be >= 0 (0 = one per hardware thread)");
  options.validate(base.robot());
  for (std::size_t i = 0; i < targets.size(); ++i)
    if (!targets[i].allFinite())
      throw ParameterError("targets", "entry " + std::to_string(i) + " is not three finite numbers (mm)");
  return solveEach(solver, base, targets.size(), options, threads,
                   [&](IkProblem& p, std::size_t i) { p.setTarget(targets[i]); },
                   [&](std::size_t i) { return batchSeed(options.seed, i); });
}

std::vector<SolveResult> solveBatch(const Solver& solver, const IkProblem& base, const std::vector<TipGoal>& goals,
                                    const SolveOptions& options, int threads) {
  require(threads >= 0, "threads", "must be >= 0 (0 = one per hardware thread)");
  options.validate(base.robot());
  validateGoals(goals);
  return solveEach(solver, base, goals.size(), options, threads,
                   [&](IkProblem& p, std::size_t i) { p.setGoal(goals[i]); },
                   [&](std::size_t i) { return batchSeed(options.seed, i); });
}

std::vector<SolveResult> solveBatch(const Solver& solver, const IkProblem& base, const std::vector<TipGoal>& goals,
                                    const std::vector<std::uint64_t>& seeds, const SolveOptions& options,
                                    int threads) {
  require(threads >= 0, "threads", "must be >= 0 (0 = one per hardware thread)");
  if (seeds.size() != goals.size())
    throw ParameterError("seeds", "has " + std::to_string(seeds.size()) + " entries for " +
                                      std::to_string(goals.size()) + " goals: give one seed per goal");
  options.validate(base.robot());
  validateGoals(goals);
  return solveEach(solver, base, goals.size(), options, threads,
                   [&](IkProblem& p, std::size_t i) { p.setGoal(goals[i]); }, [&](std::size_t i) { return seeds[i]; });
}

namespace {

template <class Set, class Seed>
std::vector<SolveResult> solveEach(const Solver& solver, const IkProblem& base, std::size_t count,
                                   const SolveOptions& options, int threads, Set set, Seed seed) {
  std::vector<SolveResult> results(count);
  if (count == 0) return results;
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), count));

  // Targets are handed out one at a time (solve times vary by orders of magnitude); each
  // worker keeps one problem and retargets it, so the robot is copied once per worker.
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  std::size_t error_index = count;
  auto work = [&]() {
    try {
      IkProblem problem = base;
      SolveOptions o = options;
      for (std::size_t i; !failed.load(std::memory_order_relaxed) && (i = next.fetch_add(1)) < count;) {
        try {
          set(problem, i);
          o.seed = seed(i);
          results[i] = solver.solve(problem, o);
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (i < error_index) {
            error_index = i;
            error = std::current_exception();
          }
          failed = true;
        }
      }
    } catch (...) {  // copying the problem or the options failed (out of memory)
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };

  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  try {
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  } catch (...) {  // no more threads: the ones started and this one do the work
  }
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

}  // namespace

}  // namespace arcik
