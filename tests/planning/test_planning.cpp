#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/Console.h>
#include <thread>

#include "arcik/cost/collision_penalty.hpp"
#include "arcik/errors.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "arcik/planning/ik_goal.hpp"
#include "arcik/planning/motion_planner.hpp"
#include "arcik/planning/trajectory.hpp"
#include "arcik/planning/planner_factory.hpp"
#include "arcik/planning/state_space.hpp"
#include "arcik/planning/validity_checker.hpp"

using namespace arcik;

namespace {

constexpr double kRobotRadius = 5.0;

struct Sphere {
  Eigen::Vector3d c;
  double r;
};

// The paper's confined environment (section 4.3): spheres at [30, 0, 180] and [30, 0, 280].
const std::vector<Sphere> kSpheres = {{{30, 0, 180}, 20.0}, {{30, 0, 280}, 20.0}};

std::shared_ptr<const CollisionChecker> confinedChecker() {
  std::vector<Obstacle> obs;
  for (const auto& s : kSpheres) obs.push_back(Obstacle::sphere(s.c, s.r));
  return std::make_shared<CollisionChecker>(dcmSCdcr(kRobotRadius), std::make_shared<CollisionWorld>(obs));
}

// Independent oracle: dense backbone points against the analytic spheres (no capsule code).
double denseClearance(const Robot& robot, const Eigen::VectorXd& q) {
  const Matrix3X pts = backbonePoints(robot, q, 200);
  double c = kInfinity;
  for (int i = 0; i < pts.cols(); ++i)
    for (const auto& s : kSpheres) c = std::min(c, (pts.col(i) - s.c).norm() - s.r - kRobotRadius);
  return c;
}

double densePathClearance(const Robot& robot, const std::vector<Eigen::VectorXd>& wp) {
  double c = kInfinity;
  for (std::size_t i = 0; i + 1 < wp.size(); ++i)
    for (int j = 0; j <= 20; ++j) c = std::min(c, denseClearance(robot, wp[i] + (wp[i + 1] - wp[i]) * (j / 20.0)));
  return c;
}

struct QuietOmpl {
  QuietOmpl() { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); }
} quiet_ompl;

}  // namespace

TEST_CASE("state space mirrors the robot's variables and bounds", "[planning]") {
  std::vector<Section> s(2);
  s[1].phi_free = true;
  s[1].theta_min = -1;
  s[1].theta_max = 0.5;
  const Robot robot(s);
  const auto space = makeStateSpace(robot);
  REQUIRE(space->getDimension() == 3);
  for (int i = 0; i < 3; ++i) {
    CHECK(space->getBounds().low[i] == robot.lowerBounds()[i]);
    CHECK(space->getBounds().high[i] == robot.upperBounds()[i]);
  }
  CHECK(space->getDimensionName(2) == "phi2");
  ompl::base::ScopedState<> st(space);
  Eigen::VectorXd q(3);
  q << 0.1, -0.2, 0.3;
  toState(q, st.get());
  CHECK(toConfiguration(st.get(), 3) == q);
}

TEST_CASE("validity checker agrees with the collision world", "[planning][collision]") {
  const auto checker = confinedChecker();
  MotionPlanner mp(checker);
  const auto& vc = static_cast<const CollisionValidityChecker&>(*mp.spaceInformation()->getStateValidityChecker());
  Rng rng(3);
  auto scratch = checker->makeScratch();
  int valid = 0, n = 301;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd q(4);
    for (int j = 0; j < 4; ++j) q[j] = rng.uniform(-2.0, 2.0);
    // The last one through the lower sphere (module 1 bent towards +x), so an invalid state is
    // always among them: 300 random ones were all valid for 1 of 1,000 seeds.
    if (i == n - 1) q << 0.35, 0.0, 0.0, 0.0;
    const double c = checker->clearance(q, scratch);
    CHECK(vc.clearance(q) == Approx(std::min(c, 1e9)));
    CHECK(vc.isValid(q) == (c > mp.options().motion_tolerance_mm));
    valid += vc.isValid(q);
    // Conservative: valid for the capsules means valid for the dense oracle.
    if (vc.isValid(q)) CHECK(denseClearance(checker->robot(), q) > 0.0);
  }
  CHECK(valid > 0);
  CHECK(valid < n);
  Eigen::VectorXd out = Eigen::VectorXd::Constant(4, 3.0);  // outside the +-2pi/3 bounds
  CHECK_FALSE(vc.isValid(out));
  // At the boundary: a clearance equal to the margin is invalid, one just above it valid.
  const Eigen::VectorXd q = (Eigen::VectorXd(4) << -1.0, 0.0, 0.0, 0.0).finished();  // the scene's start
  const double c = checker->clearance(q, scratch);
  REQUIRE(c > 0.0);
  const auto si = mp.spaceInformation();
  const CollisionValidityChecker at(si, checker, c), below(si, checker, std::nextafter(c, 0.0));
  CHECK_FALSE(at.isValid(q));
  CHECK(below.isValid(q));
}

TEST_CASE("the motion step bounds how far the tube moves", "[planning]") {
  const Robot robot = dcmSCdcr(kRobotRadius);
  const double lip = tubeLipschitz(robot);
  CHECK(lip == Approx(std::sqrt(365.0 * 365 + 275.0 * 275 + 185.0 * 185 + 95.0 * 95)));
  Rng rng(9);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(4), dq(4);
    for (int j = 0; j < 4; ++j) {
      q[j] = rng.uniform(-2.0, 2.0);
      dq[j] = rng.normal();
    }
    dq *= 1e-3 / dq.norm();
    const Matrix3X a = backbonePoints(robot, q, 50), b = backbonePoints(robot, q + dq, 50);
    const double moved = (a - b).colwise().norm().maxCoeff();
    CHECK(moved <= lip * 1e-3 * (1 + 1e-9));
  }
  CHECK(motionStep(robot, 0.5) == Approx(1.0 / lip));
  CHECK_THROWS_AS(motionStep(robot, 0.0), ParameterError);
}

TEST_CASE("IK goal samples are collision-free, within tolerance and distinct", "[planning]") {
  const auto checker = confinedChecker();
  MotionPlanner mp(checker);
  IkProblem problem(checker->robotPtr(), Eigen::Vector3d(40, 100, 180));
  problem.addTerm(std::make_shared<CollisionPenalty>(checker));
  IkGoalOptions o;
  o.max_samples = 6;
  o.max_attempts = 40;
  o.min_separation = 0.1;
  IkGoalRegion goal(mp.spaceInformation(), std::make_shared<PsoLmSolver>(), problem, o);
  CHECK(goal.maxSampleCount() == 6u);
  ompl::base::ScopedState<> st(mp.spaceInformation());
  for (int i = 0; i < 6; ++i) goal.sampleGoal(st.get());
  const auto samples = goal.samples();
  REQUIRE(samples.size() >= 3);
  CHECK(samples.size() <= 6);
  CHECK(goal.attempts() <= 40);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    CHECK((tipPosition(checker->robot(), samples[i]) - problem.target()).norm() <= 0.01);
    CHECK(denseClearance(checker->robot(), samples[i]) > 0.0);
    toState(samples[i], st.get());
    CHECK(goal.isSatisfied(st.get()));
    for (std::size_t j = 0; j < i; ++j) CHECK((samples[i] - samples[j]).norm() >= 0.1);
  }
  // Deterministic: the same options give the same samples.
  IkGoalRegion again(mp.spaceInformation(), std::make_shared<PsoLmSolver>(), problem, o);
  for (int i = 0; i < 6; ++i) again.sampleGoal(st.get());
  CHECK(again.samples() == samples);
  // A huge separation leaves one sample: duplicates are suppressed.
  o.min_separation = 100.0;
  o.max_attempts = 10;
  IkGoalRegion single(mp.spaceInformation(), std::make_shared<PsoLmSolver>(), problem, o);
  for (int i = 0; i < 3; ++i) single.sampleGoal(st.get());
  CHECK(single.samples().size() == 1);
  CHECK(single.maxSampleCount() == 1u);
}

TEST_CASE("the lazy goal samples in the background and joins on destruction", "[planning][threads]") {
  const auto checker = confinedChecker();
  MotionPlanner mp(checker);
  IkProblem problem(checker->robotPtr(), Eigen::Vector3d(40, 100, 180));
  problem.addTerm(std::make_shared<CollisionPenalty>(checker));
  IkGoalOptions o;
  o.max_samples = 3;
  {
    LazyIkGoal goal(mp.spaceInformation(), std::make_shared<PsoLmSolver>(), problem, o);
    // Up to 10 s: generous for sanitizer builds on a loaded machine (a few ms in a release build).
    for (int i = 0; i < 5000 && goal.getStateCount() < 3; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    CHECK(goal.getStateCount() == 3);
    for (std::size_t i = 0; i < goal.getStateCount(); ++i) {
      const Eigen::VectorXd q = toConfiguration(goal.getState(static_cast<unsigned>(i)), 4);
      CHECK(goal.distanceGoal(goal.getState(static_cast<unsigned>(i))) <= 0.01);
      CHECK(denseClearance(checker->robot(), q) > 0.0);
    }
  }
  // Destroyed while still sampling: the destructor stops and joins the thread first.
  for (int i = 0; i < 5; ++i) LazyIkGoal goal(mp.spaceInformation(), std::make_shared<PsoLmSolver>(), problem, o);
}

TEST_CASE("planning to the confined goal gives a collision-free path", "[planning][experiment3]") {
  const auto checker = confinedChecker();
  const Robot& robot = checker->robot();
  for (const std::string planner : {"rrtconnect", "rrt", "kpiece1", "prm", "rrtstar", "bitstar"}) {
    DYNAMIC_SECTION(planner) {
      PlannerOptions po;
      po.planner = planner;
      // Generous for sanitizer builds (RRT* needed 15-20 s under ASan here); every planner stops at
      // its first solution, so the limit costs nothing when the machine is fast.
      po.time_limit_s = 60.0;
      MotionPlanner mp(checker, po);
      IkProblem problem(checker->robotPtr(), Eigen::Vector3d(40, 100, 180));
      problem.addTerm(std::make_shared<CollisionPenalty>(checker));
      const Eigen::VectorXd start = robot.straightConfiguration();
      const PlanResult r = mp.planToTarget(start, problem, std::make_shared<PsoLmSolver>());
      INFO(r.message);
      REQUIRE(r.status == PlanStatus::Exact);
      REQUIRE(r.waypoints.size() >= 2);
      CHECK(r.waypoints.front() == start);
      CHECK(r.goal_error_mm <= 0.01);
      CHECK(r.min_clearance_mm > 0.0);
      CHECK(densePathClearance(robot, r.waypoints) > 0.0);
      for (const auto& q : r.waypoints) CHECK(robot.withinBounds(q));
      for (std::size_t i = 1; i < r.waypoints.size(); ++i)
        CHECK((r.waypoints[i] - r.waypoints[i - 1]).norm() <= po.waypoint_spacing_rad + 1e-9);
    }
  }
}

TEST_CASE("bad starts, goals and planner names are reported before planning", "[planning]") {
  const auto checker = confinedChecker();
  const Robot& robot = checker->robot();
  MotionPlanner mp(checker);
  IkProblem problem(checker->robotPtr(), Eigen::Vector3d(40, 100, 180));
  problem.addTerm(std::make_shared<CollisionPenalty>(checker));
  auto ik = std::make_shared<PsoLmSolver>();

  // A start through the lower sphere: bend module 1 towards +x.
  Eigen::VectorXd colliding = Eigen::VectorXd::Zero(4);
  colliding[0] = 0.35;
  REQUIRE(denseClearance(robot, colliding) < 0.0);
  PlanResult r = mp.planToTarget(colliding, problem, ik);
  CHECK(r.status == PlanStatus::InvalidStart);
  CHECK_THAT(r.message, Catch::Contains("start collides with obstacles["));
  CHECK(r.planning_time_s < 0.5);

  Eigen::VectorXd out = Eigen::VectorXd::Zero(4);
  out[2] = 2.5;
  r = mp.planToTarget(out, problem, ik);
  CHECK(r.status == PlanStatus::InvalidStart);
  CHECK_THAT(r.message, Catch::Contains("out of bounds: theta3"));

  // A goal inside the lower sphere: no collision-free IK exists; the answer comes within the
  // time limit with the best residual.
  PlannerOptions po;
  po.time_limit_s = 2.0;
  po.goal.max_attempts = 20;
  MotionPlanner limited(checker, po);
  IkProblem inside(checker->robotPtr(), Eigen::Vector3d(30, 0, 180));
  inside.addTerm(std::make_shared<CollisionPenalty>(checker));
  r = limited.planToTarget(robot.straightConfiguration(), inside, ik);
  CHECK(r.status == PlanStatus::InvalidGoal);
  CHECK_THAT(r.message, Catch::Contains("no collision-free IK solution") && Catch::Contains("best: residual"));
  CHECK(r.goal_error_mm > 0.01);
  CHECK(r.planning_time_s < po.time_limit_s + 1.0);  // goal sampling respects the time limit

  try {
    PlannerOptions bad;
    bad.planner = "astar";
    MotionPlanner x(checker, bad);
    FAIL("no exception");
  } catch (const ParameterError& e) {
    CHECK(e.field() == "PlannerOptions::planner");
    CHECK_THAT(e.what(), Catch::Contains("rrtconnect") && Catch::Contains("bitstar"));
  }
  CHECK(makePlanner("RRT-Connect", mp.spaceInformation())->getName() == "RRTConnect");
}

TEST_CASE("a stop request interrupts planning, goal sampling and chains", "[planning][threads]") {
  const auto checker = confinedChecker();
  const Robot& robot = checker->robot();
  IkProblem problem(checker->robotPtr(), Eigen::Vector3d(40, 100, 180));
  problem.addTerm(std::make_shared<CollisionPenalty>(checker));
  auto ik = std::make_shared<PsoLmSolver>();
  std::atomic<bool> stop{true};
  PlannerOptions po;
  po.planner = "rrtstar";
  po.stop_at_first_solution = false;  // would use all 60 s
  po.time_limit_s = 60.0;
  po.stop = &stop;
  const MotionPlanner mp(checker, po);
  const Eigen::VectorXd start = robot.straightConfiguration();

  // Already set: nothing is planned, no goal is sampled.
  PlanResult r = mp.planToTarget(start, problem, ik);
  CHECK(r.status == PlanStatus::Interrupted);
  CHECK(r.planning_time_s < 1.0);
  const Trajectory tr = planThrough(mp, start, {Eigen::Vector3d(40, 100, 180)}, ik);
  CHECK_FALSE(tr.success());
  CHECK(tr.status == PlanStatus::Interrupted);
  CHECK_THAT(tr.message, Catch::Contains("interrupted"));

  // Set during RRT*'s improvement phase: the best path so far is returned, collision-free.
  // How long RRT* needs for a first path depends on the build (sanitizers) and the load, so
  // the stop comes after 1.5 s and, while no path had been found by then, after twice as long
  // again. Every attempt must stop promptly; one must return its exact path.
  bool exact = false;
  for (int delay_ms = 1500; !exact && delay_ms <= 24000; delay_ms *= 2) {
    stop = false;
    std::thread setter([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      stop = true;
    });
    r = mp.planToTarget(start, problem, ik);
    setter.join();
    INFO("stop after " << delay_ms << " ms: " << r.message);
    // Interrupted, or the exact path found before the stop (its message says it was interrupted).
    CHECK((r.status == PlanStatus::Interrupted ||
           (r.status == PlanStatus::Exact && r.message.find("interrupted") != std::string::npos)));
    CHECK(r.planning_time_s < delay_ms / 1000.0 + 10.0);
    exact = r.status == PlanStatus::Exact;
    if (exact) {
      CHECK(r.goal_error_mm <= 0.01);
      CHECK(densePathClearance(robot, r.waypoints) > 0.0);
    } else {
      CHECK(r.status == PlanStatus::Interrupted);
    }
  }
  CHECK(exact);
}

TEST_CASE("a blocked straight motion is planned around the obstacle", "[planning]") {
  const auto checker = confinedChecker();
  const Robot& robot = checker->robot();
  MotionPlanner mp(checker);
  // Bent to either side of the lower sphere in the x-z plane: the straight move sweeps through it.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(4), b = Eigen::VectorXd::Zero(4);
  a[0] = -0.3;
  b[0] = 0.9;
  b[2] = -1.6;
  REQUIRE(mp.isValid(a));
  REQUIRE(mp.isValid(b));
  REQUIRE_FALSE(mp.checkMotion(a, b));
  const PlanResult r = mp.planToConfiguration(a, b);
  INFO(r.message);
  REQUIRE(r.status == PlanStatus::Exact);
  CHECK(r.waypoints.front() == a);
  CHECK(r.waypoints.back() == b);
  CHECK(densePathClearance(robot, r.waypoints) > 0.0);
}

TEST_CASE("chained line trajectory: closest-to-previous IK jumps less", "[planning][trajectory]") {
  const auto checker = confinedChecker();
  const Robot& robot = checker->robot();
  MotionPlanner mp(checker);
  std::vector<Eigen::Vector3d> line;
  for (int t = 1; t <= 10; ++t) line.emplace_back(10.0 * t, 0.0, 360.0 - 10.0 * t);
  auto ik = std::make_shared<PsoLmSolver>();
  ChainOptions close, independent;
  independent.closest_to_previous = false;
  const Trajectory a = planThrough(mp, robot.straightConfiguration(), line, ik, close);
  const Trajectory b = planThrough(mp, robot.straightConfiguration(), line, ik, independent);
  INFO(a.message << " / " << b.message);
  REQUIRE(a.success());
  REQUIRE(b.success());
  CHECK(a.status == PlanStatus::Exact);
  REQUIRE(a.joint_jumps_rad.size() == line.size());
  double max_a = 0, max_b = 0, sum_a = 0, sum_b = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    max_a = std::max(max_a, a.joint_jumps_rad[i]);
    max_b = std::max(max_b, b.joint_jumps_rad[i]);
    sum_a += a.joint_jumps_rad[i];
    sum_b += b.joint_jumps_rad[i];
    CHECK(a.target_errors_mm[i] <= 0.01);
  }
  CHECK(max_a < max_b);
  CHECK(sum_a < 0.5 * sum_b);
  CHECK(densePathClearance(robot, a.waypoints) > 0.0);
  CHECK(a.waypoints.front() == robot.straightConfiguration());
  CHECK((tipPosition(robot, a.waypoints.back()) - line.back()).norm() <= 0.01);
}
