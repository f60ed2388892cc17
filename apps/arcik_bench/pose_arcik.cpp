// arcik's side of the pose sections (7, 8): IkProblem with a TipGoal, the angle tolerance, and
// solveCollisionAware, on the goals the peers get.
#include <stdexcept>

#include "arcik/ik/batch.hpp"
#include "arcik/ik/collision_aware.hpp"
#include "arcik/ik/problem.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "pose_ik.hpp"

namespace arcik::bench {

namespace {

SolveOptions poseOptions() {
  SolveOptions o;
  o.tolerance_mm = kPoseToleranceMm;
  o.angle_tolerance_rad = kPoseToleranceRad;
  o.stop_at_tolerance = true;  // time to a solution
  return o;
}

// The peers' objective uses poseAngleWeight: the same as the problem's, or the comparison is off.
void requireSameWeight(const IkProblem& problem) {
  if (problem.angleWeight() != poseAngleWeight(problem.robot()))
    throw std::logic_error("arcik_bench: the peers' angle weight differs from IkProblem::angleWeight()");
}

}  // namespace

PoseMethod arcikPoseMethod(const std::string& solver, std::shared_ptr<const Robot> robot,
                           const std::vector<TipGoal>& goals, std::uint64_t seed, const ParamMap& params) {
  std::shared_ptr<const Solver> s = makeSolver(solver, params);
  auto problem = std::make_shared<IkProblem>(robot, goals.at(0));
  requireSameWeight(*problem);
  return [s, problem, goals = &goals, seed, o = poseOptions()](std::size_t i, double& work) mutable {
    problem->setGoal((*goals)[i]);
    o.seed = batchSeed(seed, i);
    const SolveResult r = s->solve(*problem, o);
    work = static_cast<double>(r.evaluations);
    return r.converged() && meetsGoal(problem->robot(), (*goals)[i], r.q);
  };
}

PoseMethod arcikCollisionAwareMethod(std::shared_ptr<const Robot> robot, std::shared_ptr<const CollisionChecker> checker,
                                     const std::vector<TipGoal>& goals, std::uint64_t seed) {
  std::shared_ptr<const Solver> s = makeSolver("pso_lm");
  auto problem = std::make_shared<IkProblem>(robot, goals.at(0));
  requireSameWeight(*problem);
  return [s, problem, checker, goals = &goals, seed, o = poseOptions()](std::size_t i, double& work) mutable {
    problem->setGoal((*goals)[i]);
    o.seed = batchSeed(seed, i);
    const CollisionAwareResult r = solveCollisionAware(*s, *problem, checker, o, true);
    work = static_cast<double>(r.ik.evaluations);
    return r.success() && meetsGoal(problem->robot(), (*goals)[i], r.ik.q);
  };
}

}  // namespace arcik::bench
