// Regression: the bundled scenes' planning sections give collision-free motions with their
// fixed seeds. The path is re-checked independently of the planner's own checks: every
// segment is subdivided to 1/4 of the motion step and checked with a checker four times finer
// (32 capsules per section), and for the confined scene against the analytic spheres with
// densely sampled backbone points.
#include <algorithm>
#include <catch2/catch.hpp>
#include <ompl/util/Console.h>

#include "arcik/io/scene_setup.hpp"
#include "arcik/cost/collision_penalty.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/io/scene.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/planning/motion_planner.hpp"

using namespace arcik;

namespace {

const std::string kScenes = std::string(ARCIK_SOURCE_DIR) + "/scenes/";

double fineClearance(const Scene& scene, const std::vector<Eigen::VectorXd>& wp, double step) {
  CollisionOptions fine = scene.collision;
  fine.capsules_per_section = 32;
  const CollisionChecker checker(scene.robot, std::make_shared<CollisionWorld>(scene.obstacles), fine);
  auto scratch = checker.makeScratch();
  double c = kInfinity;
  for (std::size_t i = 0; i + 1 < wp.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((wp[i + 1] - wp[i]).norm() / (0.25 * step))));
    for (int j = 0; j <= n; ++j) c = std::min(c, checker.clearance(wp[i] + (wp[i + 1] - wp[i]) * (double(j) / n), scratch));
  }
  return c;
}

PlanResult planScene(const Scene& scene, const SceneSetup& setup, double* step) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  // The scene's limit is for a Release build; the ASan+UBSan Debug build runs about 30x slower
  // (narrow_gap.yaml: 1.8 s in Release, 57 s under ASan beside another job). The planner stops
  // at its first solution, so a generous limit costs nothing when planning works.
  PlannerOptions options = scene.planning.options;
  options.time_limit_s = std::max(options.time_limit_s, 300.0);
  const MotionPlanner planner(setup.checker, options);
  *step = planner.motionStepRad();
  IkProblem goal = setup.problem;
  goal.addTerm(std::make_shared<CollisionPenalty>(setup.checker));
  return planner.planToTarget(scene.start, goal, makeSolver(scene.solver.name));
}

}  // namespace

TEST_CASE("the confined scene's motion is collision-free", "[planning][experiment3][scene]") {
  const Scene scene = loadScene(kScenes + "paper_confined.yaml");
  REQUIRE(scene.planning.enabled);
  const SceneSetup setup = makeSceneSetup(scene);
  double step = 0;
  const PlanResult r = planScene(scene, setup, &step);
  INFO(r.message);
  REQUIRE(r.status == PlanStatus::Exact);
  CHECK(r.waypoints.front() == scene.start);
  CHECK(r.goal_error_mm <= scene.goal.tolerance);
  CHECK(fineClearance(scene, r.waypoints, step) > 0.0);
  // Analytic spheres against dense backbone points, no capsule code.
  double dense = kInfinity;
  const double radius = scene.robot.section(0).radius;
  for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i)
    for (int j = 0; j <= 10; ++j) {
      const Eigen::VectorXd q = r.waypoints[i] + (r.waypoints[i + 1] - r.waypoints[i]) * (j / 10.0);
      const Matrix3X pts = backbonePoints(scene.robot, q, 100);
      for (const Obstacle& o : scene.obstacles)
        for (int k = 0; k < pts.cols(); ++k)
          dense = std::min(dense, (pts.col(k) - o.pose.translation()).norm() - o.radius - radius);
    }
  CHECK(dense > 0.0);
}

TEST_CASE("the harder scenes' motions are collision-free", "[planning][scene][slow]") {
  for (const std::string name : {"cluttered.yaml", "narrow_gap.yaml"}) {
    DYNAMIC_SECTION(name) {
      const Scene scene = loadScene(kScenes + name);
      REQUIRE(scene.planning.enabled);
      const SceneSetup setup = makeSceneSetup(scene);
      double step = 0;
      const PlanResult r = planScene(scene, setup, &step);
      INFO(r.message << " after " << r.planning_time_s << " s");
      REQUIRE(r.status == PlanStatus::Exact);
      CHECK(r.waypoints.front() == scene.start);
      CHECK(r.goal_error_mm <= scene.goal.tolerance);
      CHECK(r.min_clearance_mm > 0.0);
      CHECK(fineClearance(scene, r.waypoints, step) > 0.0);
    }
  }
}
