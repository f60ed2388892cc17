// Scene runs (analysis/scene_runs.hpp) and the regression tests of experiment 3 (paper section
// 4.3, scenes/paper_confined.yaml): collisions are re-checked independently of the capsule
// chain, by sampling the backbone densely and measuring point-to-sphere distances in closed form.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "analysis/scene_runs.hpp"
#include "arcik/io/scene.hpp"
#include "io/scene_internal.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"

using namespace arcik;

namespace {

const std::string kSource = ARCIK_SOURCE_DIR;

// The smallest distance between the tube's surface and the spheres' surfaces, from 200 backbone
// points per section (1 point every 0.45 mm): point-to-centre distance - sphere radius - tube
// radius. Negative: the tube enters a sphere. Sampling can only miss a penetration shallower
// than the sagitta between samples (< 0.01 mm at these bends), far below what is asserted.
double denseSphereClearance(const Scene& scene, const Eigen::VectorXd& q) {
  const Matrix3X pts = backbonePoints(scene.robot, q, 200);
  const int per = 200;
  double best = kInfinity;
  for (int j = 0; j < pts.cols(); ++j) {
    const int section = std::min(j / per, scene.robot.numSections() - 1);
    const double r = scene.robot.section(section).radius;
    for (const Obstacle& o : scene.obstacles) {
      REQUIRE(o.type == ShapeType::Sphere);
      best = std::min(best, (pts.col(j) - o.pose.translation()).norm() - o.radius - r);
    }
  }
  return best;
}

SceneRunPlan confinedPlan(const Scene& scene, const std::string& solver, bool penalize, int runs) {
  SceneRunPlan plan = scenePlan(scene);
  plan.solver = solver;
  plan.penalize = penalize;
  plan.runs = runs;
  plan.options.seed = 1;  // fixed (the scene's and confined_experiment's): these are regression tests
  return plan;
}

}  // namespace

TEST_CASE("scene run seeds: run 0 keeps the base seed, the others differ and are reproducible", "[scene]") {
  CHECK(sceneRunSeed(7, 0) == 7);
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 100; ++i) seen.insert(sceneRunSeed(7, i));
  CHECK(seen.size() == 100);
  CHECK(sceneRunSeed(7, 5) == sceneRunSeed(7, 5));
  CHECK(sceneRunSeed(7, 5) != sceneRunSeed(8, 5));
}

TEST_CASE("scene runs: plan from the scene, validation, determinism, summary and best run", "[scene][collision]") {
  const Scene scene = loadScene(kSource + "/scenes/paper_confined.yaml");
  const SceneSetup setup = makeSceneSetup(scene);
  SceneRunPlan plan = scenePlan(scene);
  CHECK(plan.solver == "pso_lm");
  CHECK(plan.options.tolerance_mm == scene.goal.tolerance);
  CHECK(plan.runs == 1);
  CHECK(plan.penalize);

  SECTION("invalid plans throw ParameterError") {
    plan.runs = 0;
    CHECK_THROWS_AS(runScene(setup, plan), ParameterError);
    plan.runs = 1;
    plan.solver = "no_such_solver";
    CHECK_THROWS_AS(runScene(setup, plan), ParameterError);
  }
  SECTION("same plan, same results; a run alone from its seed repeats it") {
    plan.solver = "pso";
    plan.runs = 3;
    const auto a = runScene(setup, plan);
    const auto b = runScene(setup, plan);
    REQUIRE(a.size() == 3);
    for (int i = 0; i < 3; ++i) {
      CHECK(a[i].seed == sceneRunSeed(plan.options.seed, i));
      CHECK(a[i].result.ik.q == b[i].result.ik.q);
    }
    SceneRunPlan single = plan;
    single.runs = 1;
    single.options.seed = a[2].seed;
    CHECK(runScene(setup, single)[0].result.ik.q == a[2].result.ik.q);
  }
  SECTION("summary counts and the best run") {
    plan.solver = "pso";
    plan.penalize = false;
    plan.runs = 10;
    const auto runs = runScene(setup, plan);
    const SceneRunSummary s = summarizeSceneRuns(runs);
    std::size_t free = 0, within = 0, ok = 0;
    for (const auto& r : runs) {
      free += r.result.collision_free;
      within += r.within_tolerance;
      ok += r.result.success();
      CHECK(r.within_tolerance == (r.result.ik.error_mm <= scene.goal.tolerance));
      CHECK(r.obstacle_clearance_mm >= r.result.clearance_mm);  // self pairs can only lower it
    }
    CHECK(s.runs == 10);
    CHECK(s.collision_free == free);
    CHECK(s.within_tolerance == within);
    CHECK(s.successes == ok);
    REQUIRE(s.best >= 0);
    const auto& best = runs[static_cast<std::size_t>(s.best)].result;
    for (const auto& r : runs) {
      if (ok > 0) {
        REQUIRE(best.success());
        if (r.result.success()) CHECK(best.ik.error_mm <= r.result.ik.error_mm);
      }
    }
    CHECK(bestRun({}) == -1);
  }
}

// A pose goal: within_tolerance needs the angle tolerance too. PSO's runs come within 20 mm of
// the goal but never within 1e-9 rad of its orientation.
TEST_CASE("scene runs: within_tolerance of a pose goal needs both tolerances", "[scene]") {
  const Scene scene = loadScene(kSource + "/scenes/placed_base_6dof.yaml");
  REQUIRE(scene.goal.type == GoalType::pose);
  const SceneSetup setup = makeSceneSetup(scene);
  SceneRunPlan plan = scenePlan(scene);
  plan.runs = 8;
  plan.options.seed = 3;
  const auto runs = runScene(setup, plan);
  for (const auto& r : runs) {
    const bool position = r.result.ik.error_mm <= plan.options.tolerance_mm;
    const bool angle = r.result.ik.angle_error_rad <= plan.options.angle_tolerance_rad;
    CHECK(r.within_tolerance == (position && angle));
    if (r.result.success()) CHECK(r.within_tolerance);
  }
  plan.solver = "pso";
  plan.options.tolerance_mm = 20.0;
  plan.options.angle_tolerance_rad = 1e-9;
  for (const auto& r : runScene(setup, plan)) {
    REQUIRE(r.result.ik.error_mm <= plan.options.tolerance_mm);  // within the position tolerance
    REQUIRE(r.result.ik.angle_error_rad > 1e-9);
    CHECK_FALSE(r.within_tolerance);  // but not the angle's
  }
}

TEST_CASE("scene loader validates obstacles through Obstacle::validate, at the obstacle's key", "[scene]") {
  Scene scene = parseScene("robot: {preset: dcm_s_cdcr}\n"
                           "obstacles:\n"
                           "  - {type: sphere, center: [30, 0, 180], radius: 20}\n"
                           "  - {type: box, center: [0, 0, 0], size: [1, 2, 3]}\n"
                           "goal: {position: [40, 100, 180]}\n",
                           "mem.yaml");
  scene.obstacles[1].size.y() = -1.0;  // past the reader's checks: only validate() sees it
  try {
    detail::validateSceneObstacle(scene, 1);
    FAIL("no SceneError");
  } catch (const SceneError& e) {
    CHECK(e.key() == "obstacles[1].size");
    CHECK(e.line() == 4);  // the nearest written key: the obstacle's map
    CHECK(std::string(e.what()).find("mem.yaml:4:") == 0);
    CHECK(e.message().find("Obstacle::size") == std::string::npos);  // the field is in the key
  }
  scene.obstacles[0].pose.translation().x() = std::nan("");
  CHECK_THROWS_AS(detail::validateSceneObstacle(scene, 0), SceneError);
}

TEST_CASE("experiment 3: unpenalised random PSO solutions include collisions, confirmed by dense sampling",
          "[collision][experiment3]") {
  const Scene scene = loadScene(kSource + "/scenes/paper_confined.yaml");
  const SceneSetup setup = makeSceneSetup(scene);
  const auto runs = runScene(setup, confinedPlan(scene, "pso", false, 20));
  int colliding = 0, colliding_dense = 0;
  for (const auto& r : runs) {
    const double dense = denseSphereClearance(scene, r.result.ik.q);
    colliding += !r.result.collision_free;
    colliding_dense += dense < 0.0;
    // The capsule chain is conservative: whatever it calls free is free.
    if (r.result.collision_free) CHECK(dense > 0.0);
    // And it is tight: a penetration it reports is real beyond its inflation (< 0.5 mm here).
    if (!r.result.collision_free) CHECK(dense < 0.5);
  }
  INFO("colliding: " << colliding << " by the checker, " << colliding_dense << " by dense sampling");
  // The experiment needs both kinds: 20 runs at seed 1 give 5 colliding; over 1,000 base seeds
  // the count ranged from 2 to 16 (docs/experiments.md: 20 of 50).
  CHECK(colliding_dense >= 1);
  CHECK(colliding_dense <= 19);
}

TEST_CASE("experiment 3: every penalised solution is collision-free, confirmed by dense sampling",
          "[collision][experiment3]") {
  const Scene scene = loadScene(kSource + "/scenes/paper_confined.yaml");
  const SceneSetup setup = makeSceneSetup(scene);
  SECTION("pso_lm (the scene's solver): collision-free and within tolerance in every run") {
    const auto runs = runScene(setup, confinedPlan(scene, "pso_lm", true, 20));
    for (const auto& r : runs) {
      INFO("run " << r.run << " seed " << r.seed);
      CHECK(r.result.success());
      CHECK(r.result.ik.error_mm <= scene.goal.tolerance);
      CHECK(denseSphereClearance(scene, r.result.ik.q) > 0.0);
    }
  }
  SECTION("PSO at the paper's budget: collision-free in every run (within tolerance when it converges)") {
    const auto runs = runScene(setup, confinedPlan(scene, "pso", true, 20));
    for (const auto& r : runs) {
      INFO("run " << r.run << " seed " << r.seed);
      CHECK(r.result.collision_free);
      CHECK(denseSphereClearance(scene, r.result.ik.q) > 0.0);
      if (r.result.success()) CHECK(r.result.ik.error_mm <= scene.goal.tolerance);
    }
  }
}
