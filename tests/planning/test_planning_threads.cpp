// Concurrency of the planning layer: one MotionPlanner (one SpaceInformation, one validity
// checker, one collision world) used by several threads, and OMPL's multi-threaded pRRT
// calling arcik's validity checker and goal sampler from its own threads. Run under TSan by
// the sanitizer stage.
#include <catch2/catch.hpp>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/planners/rrt/pRRT.h>
#include <ompl/util/Console.h>
#include <thread>

#include "arcik/cost/collision_penalty.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"
#include "arcik/model/presets.hpp"
#include "arcik/planning/motion_planner.hpp"
#include "arcik/planning/state_space.hpp"

using namespace arcik;

namespace {
std::shared_ptr<const CollisionChecker> twoSpheres() {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  return std::make_shared<CollisionChecker>(
      dcmSCdcr(5.0), std::make_shared<CollisionWorld>(std::vector<Obstacle>{Obstacle::sphere({30, 0, 180}, 20),
                                                                            Obstacle::sphere({30, 0, 280}, 20)}));
}
}  // namespace

TEST_CASE("one motion planner serves two planning threads", "[planning][threads]") {
  const auto checker = twoSpheres();
  const MotionPlanner mp(checker);
  IkProblem problem(checker->robotPtr(), Eigen::Vector3d(40, 100, 180));
  problem.addTerm(std::make_shared<CollisionPenalty>(checker));
  const auto ik = std::make_shared<PsoLmSolver>();
  PlanResult results[2];
  auto work = [&](int i) { results[i] = mp.planToTarget(checker->robot().straightConfiguration(), problem, ik); };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  for (const auto& r : results) {
    INFO(r.message);
    CHECK(r.status == PlanStatus::Exact);
    CHECK(r.min_clearance_mm > 0.0);
    CHECK(r.goal_error_mm <= 0.01);
  }
}

TEST_CASE("OMPL's parallel RRT with arcik's checker and lazy IK goal", "[planning][threads]") {
  const auto checker = twoSpheres();
  PlannerOptions po;
  po.lazy_goal = true;
  const MotionPlanner mp(checker, po);
  const auto& si = mp.spaceInformation();
  IkProblem problem(checker->robotPtr(), Eigen::Vector3d(40, 100, 180));
  problem.addTerm(std::make_shared<CollisionPenalty>(checker));
  auto goal = std::make_shared<LazyIkGoal>(si, std::make_shared<PsoLmSolver>(), problem);
  auto pdef = std::make_shared<ompl::base::ProblemDefinition>(si);
  ompl::base::ScopedState<> start(si);
  toState(checker->robot().straightConfiguration(), start.get());
  pdef->addStartState(start);
  pdef->setGoal(goal);
  auto planner = std::make_shared<ompl::geometric::pRRT>(si);
  planner->setThreadCount(2);
  planner->setGoalBias(0.2);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ompl::base::PlannerStatus status = static_cast<ompl::base::Planner&>(*planner).solve(10.0);
  goal->stopSampling();
  CHECK(status == ompl::base::PlannerStatus::EXACT_SOLUTION);
  CHECK(goal->getStateCount() >= 1);
  if (status == ompl::base::PlannerStatus::EXACT_SOLUTION) {
    auto& path = *pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
    std::vector<Eigen::VectorXd> wp;
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
      wp.push_back(toConfiguration(path.getState(static_cast<unsigned>(i)), 4));
    CHECK(mp.pathClearance(wp) > 0.0);
  }
}
