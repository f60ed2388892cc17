// A user's own OMPL planning program with arcik's continuum-robot model: arcik provides the
// state space, the collision validity checker, the motion validator and an IK goal sampler;
// the planner (BiTRRT here) and its set-up are the user's.
#include <cstdio>
#include <memory>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/util/Console.h>

#include "arcik/cost/collision_penalty.hpp"
#include "arcik/collision/collision_world.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "arcik/planning/ik_goal.hpp"
#include "arcik/planning/state_space.hpp"
#include "arcik/planning/validity_checker.hpp"

namespace ob = ompl::base;

int main() {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  // The paper's robot (4 x 90 mm) with a 5 mm tube, between two spheres.
  const arcik::Robot robot = arcik::dcmSCdcr(5.0);
  auto world = std::make_shared<arcik::CollisionWorld>(std::vector<arcik::Obstacle>{
      arcik::Obstacle::sphere({30, 0, 180}, 20), arcik::Obstacle::sphere({30, 0, 280}, 20)});
  auto checker = std::make_shared<arcik::CollisionChecker>(robot, world);

  // OMPL's side, assembled by hand.
  auto si = std::make_shared<ob::SpaceInformation>(arcik::makeStateSpace(robot));
  const double tolerance_mm = 0.5;  // motion check resolution and clearance kept
  si->setStateValidityChecker(std::make_shared<arcik::CollisionValidityChecker>(si, checker, tolerance_mm));
  si->setMotionValidator(std::make_shared<arcik::TubeMotionValidator>(si, arcik::motionStep(robot, tolerance_mm)));
  si->setup();

  // The goal: the tip within 0.01 mm of [40, 100, 180], sampled by arcik's PSO+LM IK with the
  // collision penalty, so samples avoid the spheres.
  arcik::IkProblem ik_problem(robot, Eigen::Vector3d(40, 100, 180));
  ik_problem.addTerm(std::make_shared<arcik::CollisionPenalty>(checker));
  auto goal = std::make_shared<arcik::IkGoalRegion>(si, std::make_shared<arcik::PsoLmSolver>(), ik_problem);

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si);
  arcik::toState(robot.straightConfiguration(), start.get());
  pdef->addStartState(start);
  pdef->setGoal(goal);

  ob::PlannerPtr planner = std::make_shared<ompl::geometric::BiTRRT>(si);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerStatus status = planner->solve(5.0);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    std::printf("plan_with_arcik: no exact solution: %s\n", status.asString().c_str());
    return 1;
  }
  auto& path = *pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
  const Eigen::VectorXd last = arcik::toConfiguration(path.getState(path.getStateCount() - 1), robot.numVariables());
  const Eigen::Vector3d tip = arcik::tipPosition(robot, last);
  std::printf("plan_with_arcik: %zu states, joint-space length %.3f rad, tip at [%.3f, %.3f, %.3f] mm "
              "(%.2g mm from the target), %d goal samples\n",
              path.getStateCount(), path.length(), tip.x(), tip.y(), tip.z(),
              (tip - ik_problem.target()).norm(), static_cast<int>(goal->samples().size()));
  return path.check() ? 0 : 1;
}
