#pragma once
// Projected Levenberg-Marquardt on the stacked residuals of an IkProblem (Levenberg 1944,
// Marquardt 1963; damping update after Nielsen 1999), with the analytic position Jacobian.
// Bounds are kept by projecting each step onto the box and freezing variables that sit on a
// bound with the gradient pointing outwards (a simple active set); free bending planes spanning
// a whole turn wrap around. The damping is scaled per variable (1 for angles, 1 / l^2 for the
// length of a section of home length l: docs/solvers.md, "Mixed units"). Small problems solve
// the damped normal equations densely (Cholesky, LDLT); large ones (many sections, many
// capsules) by conjugate gradients, which can stop between iterations (docs/solvers.md).

#include "arcik/ik/solver.hpp"

namespace arcik {

// The longest window of LmParams::stall_iterations.
inline constexpr int kMaxStallIterations = 32;

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct LmParams {
  int max_iterations = 40;         // Jacobian evaluations per local run
  double initial_damping = 1e-3;   // lambda_0 as a fraction of max diag(J^T J) (Marquardt 1963)
  double min_step = 1e-13;         // rad: a run ends when the projected step is shorter
  double max_damping = 1e10;       // a run ends when lambda grows past this (no descent found)
  // A run that will not converge ends early, so that its budget goes to a fresh start:
  int stall_iterations = 8;        // ... when its objective fell by less than stall_decrease
  double stall_decrease = 0.1;     //     (a fraction) over the last stall_iterations, checked
                                   //     from 2 stall_iterations on (0: off)
  double gradient_tolerance = 3e-3;  // ... when the residual is this nearly orthogonal to every
                                   // free Jacobian column (MINPACK's gtol: |J_j^T r| <= gtol
                                   // |J_j| |r|) and the objective fell by less than half over
                                   // the last two iterations, from the 8th iteration on (0: off)

  void validate() const;
};

// Multi-start LM: initialisation evaluates one start (the initial guess when given, else uniform
// random); iteration 1 refines it, every later iteration refines a fresh uniform random start.
// Spends the whole budget like the population-based solvers; with SolveOptions::
// stop_at_tolerance it stops at the first evaluation within tolerance. Evaluations count
// residual vectors: 1 per point with its analytic position Jacobian, plus 1 per forward-
// difference column of extra terms (docs/solvers.md). SolveOptions::population is not used.
// The solver named "lm" (ParamSolver, solver.hpp); levenberg_marquardt.cpp holds its search.
// Thread safety: immutable after construction; const members may be called from any number of threads.
using LmSolver = ParamSolver<LmParams>;

}  // namespace arcik
