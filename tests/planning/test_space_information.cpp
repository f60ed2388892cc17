// makeSpaceInformation with a user's own SimpleSetup, and MotionPlanner with a user's planner
// allocator and planner parameters (docs/planning.md).
#include <atomic>
#include <catch2/catch.hpp>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "arcik/errors.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "arcik/planning/motion_planner.hpp"
#include "arcik/planning/space_information.hpp"
#include "arcik/planning/state_space.hpp"
#include "arcik/planning/validity_checker.hpp"

using namespace arcik;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr double kTubeRadius = 5.0;
const std::vector<std::pair<Eigen::Vector3d, double>> kSpheres = {{{30, 0, 180}, 20.0}, {{30, 0, 280}, 20.0}};

std::shared_ptr<const CollisionChecker> confinedChecker() {
  std::vector<Obstacle> obs;
  for (const auto& [c, r] : kSpheres) obs.push_back(Obstacle::sphere(c, r));
  return std::make_shared<CollisionChecker>(dcmSCdcr(kTubeRadius), std::make_shared<CollisionWorld>(obs));
}

// Independent of the capsule code: dense backbone points against the analytic spheres.
double denseClearance(const Robot& robot, const Eigen::VectorXd& q) {
  const Matrix3X pts = backbonePoints(robot, q, 200);
  double c = kInfinity;
  for (int i = 0; i < pts.cols(); ++i)
    for (const auto& [centre, r] : kSpheres) c = std::min(c, (pts.col(i) - centre).norm() - r - kTubeRadius);
  return c;
}

// A valid goal beside the spheres: the first section bent away from them.
Eigen::VectorXd goalConfiguration() {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  q[0] = -0.6;
  q[2] = 0.8;
  return q;
}

}  // namespace

TEST_CASE("makeSpaceInformation plans with a plain SimpleSetup and RRTConnect", "[planning]") {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto checker = confinedChecker();
  const Robot& robot = checker->robot();
  const double tolerance = 0.5;
  const ob::SpaceInformationPtr si = makeSpaceInformation(checker, tolerance);
  REQUIRE(si->isSetup());
  REQUIRE(static_cast<int>(si->getStateDimension()) == robot.numVariables());
  // One tolerance: the validity margin and the motion validator's step both come from it.
  const auto* validity = dynamic_cast<const CollisionValidityChecker*>(si->getStateValidityChecker().get());
  REQUIRE(validity != nullptr);
  CHECK(validity->margin() == tolerance);
  const auto* motion = dynamic_cast<const TubeMotionValidator*>(si->getMotionValidator().get());
  REQUIRE(motion != nullptr);
  CHECK(motion->step() == motionStep(robot, tolerance));
  // The same as MotionPlanner's own space information.
  PlannerOptions po;
  po.motion_tolerance_mm = tolerance;
  CHECK(MotionPlanner(checker, po).motionStepRad() == motion->step());

  og::SimpleSetup ss(si);
  ob::ScopedState<> start(si), goal(si);
  toState(robot.straightConfiguration(), start.get());
  toState(goalConfiguration(), goal.get());
  REQUIRE(si->isValid(start.get()));
  REQUIRE(si->isValid(goal.get()));
  ss.setStartAndGoalStates(start, goal);
  ss.setPlanner(std::make_shared<og::RRTConnect>(si));
  const ob::PlannerStatus status = ss.solve(30.0);
  REQUIRE(status == ob::PlannerStatus::EXACT_SOLUTION);
  og::PathGeometric path = ss.getSolutionPath();
  REQUIRE(path.check());
  // Densely re-checked with the independent oracle: the validator's resolution keeps the tube
  // clear between checked states.
  path.interpolate(400);
  double clearance = kInfinity;
  for (std::size_t i = 0; i < path.getStateCount(); ++i)
    clearance = std::min(clearance, denseClearance(robot, toConfiguration(path.getState(static_cast<unsigned>(i)), 4)));
  CHECK(clearance > 0.0);

  CHECK_THROWS_AS(makeSpaceInformation(nullptr, tolerance), ParameterError);
  CHECK_THROWS_AS(makeSpaceInformation(checker, 0.0), ParameterError);
}

TEST_CASE("MotionPlanner plans with a user's planner allocator and parameters", "[planning]") {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto checker = confinedChecker();
  const Robot& robot = checker->robot();
  auto made = std::make_shared<std::atomic<int>>(0);
  const ob::PlannerAllocator allocator = [made](const ob::SpaceInformationPtr& si) {
    ++*made;
    auto p = std::make_shared<og::RRTConnect>(si);
    p->setName("my_rrtconnect");
    return p;
  };
  PlannerOptions po;
  po.planner = "mine";  // with an allocator only a label: no name check
  po.time_limit_s = 30.0;
  po.planner_params = {{"range", "0.25"}};
  const MotionPlanner mp(checker, po, allocator);
  const int at_construction = *made;
  CHECK(at_construction >= 1);  // parameters checked once, up front
  const PlanResult r = mp.planToConfiguration(robot.straightConfiguration(), goalConfiguration());
  INFO(r.message);
  REQUIRE(r.status == PlanStatus::Exact);
  CHECK(*made == at_construction + 1);
  CHECK(r.planner == "mine");
  CHECK(r.min_clearance_mm > po.motion_tolerance_mm);
  // The parameter reached the planner.
  const ob::PlannerPtr p = mp.makeQueryPlanner();
  CHECK(p->getName() == "my_rrtconnect");
  CHECK(p->as<og::RRTConnect>()->getRange() == 0.25);

  // Named planners take parameters too; unknown names and rejected values are ParameterErrors
  // naming the field.
  PlannerOptions named;
  named.planner = "rrt";
  named.planner_params = {{"goal_bias", "0.2"}};
  CHECK_NOTHROW(MotionPlanner(checker, named));
  named.planner_params = {{"no_such_parameter", "1"}};
  CHECK_THROWS_WITH(MotionPlanner(checker, named), Catch::Contains("PlannerOptions::planner_params") &&
                                                     Catch::Contains("no_such_parameter") && Catch::Contains("range"));
  named.planner_params = {{"range", "not-a-number"}};
  CHECK_THROWS_AS(MotionPlanner(checker, named), ParameterError);
  // Without an allocator the name is checked.
  PlannerOptions unknown;
  unknown.planner = "mine";
  CHECK_THROWS_WITH(MotionPlanner(checker, unknown), Catch::Contains("PlannerOptions::planner"));
  // An allocator that returns null.
  CHECK_THROWS_AS(MotionPlanner(checker, PlannerOptions{}, [](const ob::SpaceInformationPtr&) { return ob::PlannerPtr(); }),
                  ParameterError);
}

TEST_CASE("planToTarget refuses a problem of another robot object", "[planning]") {
  const auto checker = confinedChecker();
  const MotionPlanner mp(checker);
  const std::shared_ptr<const Solver> ik = makeSolver("pso_lm");
  const Eigen::VectorXd start = checker->robot().straightConfiguration();
  // The same sections, but a copy: identity, not counting sections, decides.
  const IkProblem copy(checker->robot(), Eigen::Vector3d(40, 100, 180));
  CHECK_THROWS_WITH(mp.planToTarget(start, copy, ik), Catch::Contains("problem") && Catch::Contains("another robot object"));
  CHECK_THROWS_WITH(mp.planToTarget(start, IkProblem(checker->robotPtr(), Eigen::Vector3d(40, 100, 180)), nullptr),
                    Catch::Contains("must not be null"));
}
