#pragma once
// A collision-aware IK solve: optionally adds the collision penalty to the problem, solves,
// and re-checks the result against the world. A colliding configuration is never a success,
// whatever the IK status says.
//
// Needs the collision layer (FCL): part of arcik's collision component, not of the IK core.

#include <cstdint>
#include <memory>

#include "arcik/collision/collision_world.hpp"
#include "arcik/ik/solver.hpp"

namespace arcik {

// The outcome of a collision-aware solve. Collides wins over NotConverged: a result that
// misses the tolerance and collides is reported as colliding.
enum class CollisionAwareStatus {
  Success,       // converged within the tolerance and collision-free
  NotConverged,  // collision-free, but the solver did not reach the tolerance (see ik.status)
  Collides,      // the configuration touches an obstacle or itself (clearance <= 0)
};
const char* toString(CollisionAwareStatus status);

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct CollisionAwareResult {
  CollisionAwareStatus status = CollisionAwareStatus::NotConverged;
  SolveResult ik;               // the solver's result (its message extended when it collides)
  bool collision_free = false;  // no obstacle or self contact at ik.q (clearance > 0)
  double clearance_mm = kInfinity;  // minimum signed clearance at ik.q (negative: penetration)
  ClosestPair closest;          // where that clearance is
  bool success() const { return status == CollisionAwareStatus::Success; }
};

// The default number of penalty-free attempts of solveCollisionAware: enough for goals whose
// free solutions clear the margin only one time in twenty (1 - 0.95^128 > 99.8 %). A goal none
// of whose free solutions clears pays 128 free solves and rejection tests before the penalised
// search: little where that search is slow (cluttered worlds), but where it is quick (a few
// large obstacles) the attempts can cost more than it; pass 8 there (docs/collision.md).
constexpr int kFreeAttempts = 128;

// `penalize`: add a CollisionPenalty built on `checker` to (a copy of) the problem, so the
// search avoids obstacles; otherwise solve the plain problem and only check the result.
//
// Rejection first. With `penalize` and options.stop_at_tolerance (a solve that wants the first
// solution, not a fixed budget), up to `free_attempts` solves of the problem without the
// penalty come first, attempt k with the seed deriveSeed(options.seed, kFreeAttemptStream, k).
// The first that converges with every capsule clear of the obstacles and of itself by the
// safety margin is the result: the penalty is 0 there, so it is a converged solution of the
// penalised problem too (term_values gets the penalty's 0). Such a solve costs a few free IK
// solves and one early-exit rejection test each (CollisionChecker::withinMargin), where the
// penalised search queries the clearances at every evaluation. An attempt that does not
// converge ends the attempts (the goal is out of the free problem's reach too). Otherwise, and
// when no attempt clears, the penalised solve with
// options.seed follows: the result of free_attempts = 0 when there is no evaluation cap or
// time limit; with one, the attempts use at most half of it and the penalised solve the rest.
// The result's evaluations and time_ms count every attempt (time_ms with its rejection test,
// as does the half of a time limit); its iterations and history are
// its last solve's. A cancelled attempt (options.stop) ends the call with its result, the
// penalty's value added to its objective and term_values.
//
// Throws ParameterError when the checker is null or belongs to another robot object than the
// problem (problem.robotPtr() != checker->robotPtr(): build both from one shared robot), or
// free_attempts < 0.
// Thread safety: reentrant; solver, problem and checker are only read (each call has its own scratch).
CollisionAwareResult solveCollisionAware(const Solver& solver, const IkProblem& problem,
                                         std::shared_ptr<const CollisionChecker> checker,
                                         const SolveOptions& options, bool penalize = true,
                                         int free_attempts = kFreeAttempts);
// The seed stream of the penalty-free attempts (arcik/seed.hpp).
constexpr std::uint64_t kFreeAttemptStream = 0x66726565;  // "free"

// Throws ParameterError(field, ...) unless the problem and the checker share one robot object.
void requireSameRobot(const IkProblem& problem, const CollisionChecker& checker, const char* field = "checker");

}  // namespace arcik
