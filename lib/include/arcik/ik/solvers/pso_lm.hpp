#pragma once
// The default solver: a PSO swarm explores, Levenberg-Marquardt polishes (a memetic hybrid).
// After initialisation and then every `polish_every` swarm iterations, LM refines the swarm's
// best (or, when that has not moved since the last polish, a restart from another basin: the
// best of a uniform sample away from the minima found so far, or a uniform point); the polished
// point is handed back to the swarm.
// Spends the whole budget; with SolveOptions::stop_at_tolerance it stops at the first
// evaluation within tolerance.

#include "arcik/ik/solvers/levenberg_marquardt.hpp"
#include "arcik/ik/solvers/pso.hpp"

namespace arcik {

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct PsoLmParams {
  PsoParams pso;           // the global stage (pso.hpp)
  LmParams lm;             // the local stage (levenberg_marquardt.hpp)
  int polish_every = 1;    // swarm iterations between two polishes (>= 1)
  // A restart polishes the best of restart_samples uniform points that lies farther than
  // restart_exclusion (in units of each variable's range, full-turn planes the short way; 0: no
  // exclusion) from the local minima earlier polishes ended at. With restart_samples = 1, on
  // pose goals and problems with terms whatever it says, and once the solve has converged, a
  // restart polishes one uniform point.
  int restart_samples = 20;
  double restart_exclusion = 0.6;

  void validate() const;
};

// The solver named "pso_lm" (ParamSolver, solver.hpp); pso_lm.cpp holds its search.
// Thread safety: immutable after construction; const members may be called from any number of threads.
using PsoLmSolver = ParamSolver<PsoLmParams>;

}  // namespace arcik
