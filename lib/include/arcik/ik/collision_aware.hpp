#pragma once
// A collision-aware IK solve: optionally adds the collision penalty to the problem, solves,
// and re-checks the result against the world. A colliding configuration is never a success,
// whatever the IK status says.

#include <memory>

#include "arcik/collision/collision_world.hpp"
#include "arcik/ik/solver.hpp"

namespace arcik {

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct CollisionAwareResult {
  SolveResult ik;               // the solver's result (its message extended when it collides)
  bool collision_free = false;  // no obstacle or self contact at ik.theta (clearance > 0)
  double clearance_mm = kInfinity;  // minimum signed clearance at ik.theta (negative: penetration)
  ClosestPair closest;          // where that clearance is
  bool success = false;         // ik.converged() && collision_free
};

// `penalize`: add a CollisionPenalty built on `checker` to (a copy of) the problem, so the
// search avoids obstacles; otherwise solve the plain problem and only check the result.
// Throws ParameterError when the checker is null or belongs to a robot with a different
// number of sections or variables.
// Thread safety: reentrant; solver, problem and checker are only read (each call has its own scratch).
CollisionAwareResult solveCollisionAware(const Solver& solver, const IkProblem& problem,
                                         std::shared_ptr<const CollisionChecker> checker,
                                         const SolveOptions& options, bool penalize = true);

}  // namespace arcik
