#include "arcik/ik/collision_aware.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "arcik/cost/collision_penalty.hpp"
#include "arcik/errors.hpp"
#include "arcik/seed.hpp"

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
                                         const SolveOptions& options, bool penalize, int free_attempts) {
  if (!checker) throw ParameterError("checker", "must not be null");
  requireSameRobot(problem, *checker);
  require(free_attempts >= 0, "free_attempts", "must be >= 0 (0: the penalised solve alone)");
  CollisionAwareResult r;
  auto scratch = checker->makeScratch();
  if (penalize) {
    const auto penalty = std::make_shared<CollisionPenalty>(checker);
    long long evaluations = 0;
    double time_ms = 0.0;
    bool found = false;
    if (options.stop_at_tolerance) {
      const double margin = checker->options().safety_margin;
      SolveOptions o = options;
      for (int k = 0; k < free_attempts; ++k) {
        // The attempts and the penalised solve share the budget: the attempts take at most half.
        if (options.max_evaluations > 0) {
          o.max_evaluations = options.max_evaluations / 2 - evaluations;
          if (o.max_evaluations <= 0) break;
        }
        if (options.time_limit_ms > 0.0) {
          o.time_limit_ms = 0.5 * options.time_limit_ms - time_ms;
          if (!(o.time_limit_ms > 0.0)) break;
        }
        o.seed = deriveSeed(options.seed, kFreeAttemptStream, static_cast<std::uint64_t>(k));
        SolveResult attempt = solver.solve(problem, o);
        evaluations += attempt.evaluations;
        time_ms += attempt.time_ms;
        const bool cancelled = attempt.status == SolveStatus::Cancelled;
        // A goal the free problem cannot reach the penalised one cannot either: no more
        // attempts, the penalised solve reports the best residual it finds.
        if (!attempt.converged() && !cancelled) break;
        // The penalty at q is 0 exactly when no capsule comes within the margin; the early-exit
        // test rejects a colliding attempt at its first close pair. Its time is the attempt's.
        const auto test_start = std::chrono::steady_clock::now();
        const bool clear = !checker->withinMargin(attempt.q, scratch, margin);
        time_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - test_start).count();
        if (cancelled || clear) {
          r.ik = std::move(attempt);
          double value = 0.0;
          if (!clear) {
            Eigen::VectorXd residuals(penalty->size());
            penalty->makeScratch()->residuals(r.ik.q, r.ik.tip, residuals);
            value = 0.5 * residuals.squaredNorm();
          }
          r.ik.term_values.push_back(value);
          r.ik.objective += value;
          r.ik.evaluations = evaluations;
          r.ik.time_ms = time_ms;
          found = true;
          break;
        }
      }
    }
    if (!found) {
      IkProblem p = problem;
      p.addTerm(penalty);
      SolveOptions o = options;
      if (options.max_evaluations > 0) o.max_evaluations = options.max_evaluations - evaluations;
      if (options.time_limit_ms > 0.0) o.time_limit_ms = std::max(1e-3, options.time_limit_ms - time_ms);
      r.ik = solver.solve(p, o);
      r.ik.evaluations += evaluations;
      r.ik.time_ms += time_ms;
    }
  } else {
    r.ik = solver.solve(problem, options);
  }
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
