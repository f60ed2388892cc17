#pragma once
// Shared checks of solver tests: a solver against a plain sequential implementation of the
// same algorithm (its oracle).

#include <catch2/catch.hpp>

#include "arcik/ik/solver.hpp"

namespace arcik::testing {

// The same solve: evaluations, iterations and status always; the result and history bit for bit
// without FMA contraction, else the initial population's best (in -march=native builds the
// solver's and the oracle's own arithmetic may be fused differently; the FK is the same
// operations in every build, FK test "batched FK equals single FK").
inline void checkSameSolve(const SolveResult& a, const SolveResult& b) {
  INFO(a.report() << "\n" << b.report());
  CHECK(a.evaluations == b.evaluations);
  CHECK(a.iterations == b.iterations);
  CHECK(a.status == b.status);
#if !defined(__FMA__)
  CHECK(a.q == b.q);
  CHECK(a.objective == b.objective);
  CHECK(a.history == b.history);
#else
  CHECK(a.history.front() == b.history.front());
#endif
}

}  // namespace arcik::testing
