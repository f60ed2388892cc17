#include "arcik/ik/collision_aware.hpp"

#include <cstdio>

#include "arcik/cost/collision_penalty.hpp"
#include "arcik/errors.hpp"

namespace arcik {

const char* toString(CollisionAwareStatus status) {
  switch (status) {
    case CollisionAwareStatus::Success: return "success";
    case CollisionAwareStatus::NotConverged: return "not_converged";
    case CollisionAwareStatus::Collides: return "collides";
  }
  return "unknown";
}

void requireSameRobot(const IkProblem& problem, const CollisionChecker& checker, const char* field) {
  if (problem.robotPtr() == checker.robotPtr()) return;
  const Robot& a = problem.robot();
  const Robot& b = checker.robot();
  throw ParameterError(field, "belongs to another robot object ('" + b.name() + "', " +
                                  std::to_string(b.numSections()) + " sections) than the problem ('" + a.name() +
                                  "', " + std::to_string(a.numSections()) +
                                  " sections): build both from one shared robot (IkProblem(checker->robotPtr(), ...))");
}

CollisionAwareResult solveCollisionAware(const Solver& solver, const IkProblem& problem,
                                         std::shared_ptr<const CollisionChecker> checker,
                                         const SolveOptions& options, bool penalize) {
  if (!checker) throw ParameterError("checker", "must not be null");
  requireSameRobot(problem, *checker);
  CollisionAwareResult r;
  if (penalize) {
    IkProblem p = problem;
    p.addTerm(std::make_shared<CollisionPenalty>(checker));
    r.ik = solver.solve(p, options);
  } else {
    r.ik = solver.solve(problem, options);
  }
  auto scratch = checker->makeScratch();
  r.closest = checker->closestPair(r.ik.q, scratch);
  r.clearance_mm = r.closest.distance;
  r.collision_free = r.clearance_mm > 0.0;
  r.status = !r.collision_free    ? CollisionAwareStatus::Collides
             : r.ik.converged() ? CollisionAwareStatus::Success
                                : CollisionAwareStatus::NotConverged;
  if (!r.collision_free) {
    char buf[200];
    if (r.closest.self())
      std::snprintf(buf, sizeof buf, "; the configuration collides with itself (capsules %d and %d, clearance %.6g mm)",
                    r.closest.capsule, r.closest.other_capsule, r.clearance_mm);
    else
      std::snprintf(buf, sizeof buf, "; the configuration collides with obstacle '%s' (capsule %d, clearance %.6g mm)",
                    checker->world().obstacles()[static_cast<std::size_t>(r.closest.obstacle)].name.c_str(),
                    r.closest.capsule, r.clearance_mm);
    r.ik.message += buf;
  }
  return r;
}

}  // namespace arcik
