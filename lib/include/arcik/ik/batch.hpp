#pragma once
// Many IK targets with one solver, on a pool of threads owned by the call.
//
// Each target gets its own seed, derived from options.seed and its index alone, so the results
// are the same for every thread count (bit-identical to threads = 1) and one target's result
// can be reproduced with a single solve (batchSeed). The pool is created and joined inside the
// call: no thread outlives it.
//
// Thread safety: reentrant; its workers share `solver` and `base` read-only; options.callback must be thread-safe.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "arcik/ik/problem.hpp"
#include "arcik/ik/solver.hpp"

namespace arcik {

// The seed solveBatch uses for target `index`: deriveSeed(seed, 0, index) (arcik/seed.hpp).
std::uint64_t batchSeed(std::uint64_t seed, std::size_t index);

// Solves base.withTarget(targets[i]) (the goal's position moved, its angular part kept) for every i with `options` (seed replaced by
// batchSeed(options.seed, i)) on `threads` threads (0 = std::thread::hardware_concurrency();
// never more than there are targets). results[i] belongs to targets[i]. The calling thread works
// too. options.callback, when set, is called from every worker thread and must be thread-safe.
// Throws ParameterError for invalid options, a non-finite target or threads < 0, before any
// solve; an exception thrown by a solve (a term's) stops the other workers and is rethrown
// (the one of the lowest target index among those that threw) after they are joined.
std::vector<SolveResult> solveBatch(const Solver& solver, const IkProblem& base,
                                    const std::vector<Eigen::Vector3d>& targets, const SolveOptions& options,
                                    int threads = 1);
// The same for goals of any type: base.withGoal(goals[i]) for every i. Throws ParameterError
// for a goal TipGoal::validate refuses (its field, the entry's index in the message), before any solve.
std::vector<SolveResult> solveBatch(const Solver& solver, const IkProblem& base, const std::vector<TipGoal>& goals,
                                    const SolveOptions& options, int threads = 1);
// The same with a seed per goal: solve i uses seeds[i] in place of options.seed. For batches
// made of smaller batches, each with its own seeds (a workspace map's cells, each with its set
// of tip directions), solved in one pool so that no thread waits for the slowest solve of a
// small batch. Throws ParameterError if seeds.size() != goals.size(), before any solve.
std::vector<SolveResult> solveBatch(const Solver& solver, const IkProblem& base, const std::vector<TipGoal>& goals,
                                    const std::vector<std::uint64_t>& seeds, const SolveOptions& options,
                                    int threads = 1);

}  // namespace arcik
