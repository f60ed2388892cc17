// The rows of docs/errors.md that no other test file covers on its own: every test case name
// starts with its row ("E5 ..."), so the catalogue and the tests can be read side by side.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "analysis/scene_runs.hpp"
#include "arcik/io/scene_setup.hpp"
#include "arcik/collision/collision_world.hpp"
#include "arcik/errors.hpp"
#include "arcik/cost/closeness_term.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/ik/solvers/ga.hpp"
#include "arcik/ik/solvers/pso.hpp"
#include "arcik/io/scene.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/limits.hpp"
#include "arcik/model/presets.hpp"
#include "arcik/planning/motion_planner.hpp"

using namespace arcik;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::shared_ptr<const CollisionChecker> sphereChecker() {
  return std::make_shared<CollisionChecker>(
      dcmSCdcr(5.0), std::make_shared<CollisionWorld>(std::vector<Obstacle>{Obstacle::sphere({30, 0, 180}, 20)}));
}

// A binary STL of a UV sphere of radius r with about 2 * rings * segments triangles.
std::string sphereStl(double r, int rings, int segments) {
  auto point = [&](int i, int j) {
    const double t = M_PI * i / rings, p = 2 * M_PI * j / segments;
    return Eigen::Vector3f(float(r * std::sin(t) * std::cos(p)), float(r * std::sin(t) * std::sin(p)),
                           float(r * std::cos(t)));
  };
  std::vector<std::array<Eigen::Vector3f, 3>> tris;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const auto a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
      if (i > 0) tris.push_back({a, b, d});
      if (i + 1 < rings) tris.push_back({b, c, d});
    }
  std::string out(80, ' ');
  const std::uint32_t n = static_cast<std::uint32_t>(tris.size());
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    const float normal[3] = {0, 0, 0};
    out.append(reinterpret_cast<const char*>(normal), 12);
    for (const auto& v : t) out.append(reinterpret_cast<const char*>(v.data()), 12);
    out.append(2, '\0');
  }
  return out;
}

}  // namespace

TEST_CASE("E5 NaN and inf are refused at every checked library entry point", "[errors][edge]") {
  const Robot robot = dcmSCdcr(5.0);
  const Eigen::VectorXd nan_q = Eigen::VectorXd::Constant(4, kNaN);
  Eigen::VectorXd inf_q = Eigen::VectorXd::Zero(4);
  inf_q[2] = kInf;
  // Robot description, targets, options, obstacles.
  Section s;
  s.length = kInf;
  CHECK_THROWS_AS(Robot({s}), ModelError);
  CHECK_THROWS_AS(IkProblem(robot, Eigen::Vector3d(0, kNaN, 0)), ParameterError);
  SolveOptions o;
  o.tolerance_mm = kInf;
  CHECK_THROWS_AS(makeSolver("pso_lm")->solve(IkProblem(robot, {60, 60, 270}), o), ParameterError);
  CHECK_THROWS_AS(Obstacle::sphere({kNaN, 0, 0}, 1.0).validate(), ParameterError);
  CHECK_THROWS_AS(CollisionWorld({Obstacle::sphere({0, 0, 0}, kInf)}), ParameterError);
  PsoParams p;
  p.inertia = kNaN;
  CHECK_THROWS_AS(PsoSolver(p), ParameterError);
  // Configurations: the checked entry points refuse them instead of calling a NaN pose
  // collision-free (every comparison with NaN is false).
  const IkProblem problem(robot, {60, 60, 270});
  auto ws = problem.makeWorkspace();
  CHECK_THROWS_AS(problem.evaluate(nan_q, ws), ModelError);
  const auto checker = sphereChecker();
  auto scratch = checker->makeScratch();
  CHECK_THROWS_AS(checker->inCollision(nan_q, scratch), ModelError);
  CHECK_THROWS_AS(checker->withinMargin(nan_q, scratch, 2.0), ModelError);
  CHECK_THROWS_AS(checker->clearance(inf_q, scratch), ModelError);
  CHECK_THROWS_WITH(checker->closestPair(nan_q, scratch), Catch::Contains("finite"));
  const MotionPlanner planner(checker);
  CHECK_FALSE(planner.isValid(nan_q));  // OMPL's validity query answers, it does not throw
  const PlanResult r = planner.planToConfiguration(nan_q, Eigen::VectorXd::Zero(4));
  CHECK(r.status == PlanStatus::InvalidStart);
  // The unchecked hot path (tipPosition) propagates: NaN in, NaN out, never a finite lie.
  CHECK_FALSE(tipPosition(robot, nan_q).allFinite());
}

TEST_CASE("E6 targets absurdly far away give a finite, honest failure", "[errors][edge]") {
  const Robot robot = dcmSCdcr();
  // Beyond 1e9 mm (where squared residuals would overflow) the target itself is refused.
  CHECK_THROWS_WITH(IkProblem(robot, Eigen::Vector3d(1e300, 0, 0)), Catch::Contains("within +-1e9 mm"));
  CHECK_THROWS_AS(IkProblem(robot, {0, 0, 0}).withTarget(Eigen::Vector3d(0, -2e9, 0)), ParameterError);
  for (const double far : {1e4, 1e6, 1e9}) {
    const IkProblem problem(robot, Eigen::Vector3d(far, 0, far));
    for (const auto& name : solverNames()) {
      INFO(name << " at " << far);
      SolveOptions o;
      o.iterations = 5;
      const SolveResult r = makeSolver(name)->solve(problem, o);
      CHECK_FALSE(r.converged());
      CHECK(r.status == SolveStatus::BudgetExhausted);
      CHECK(robot.withinBounds(r.q));
      CHECK(std::isfinite(r.error_mm));
      CHECK(r.error_mm >= far);  // at least |target| - reach, reported, not hidden
      CHECK_THAT(r.message, Catch::Contains("best residual"));
    }
  }
}

TEST_CASE("E9 a large mesh (100k triangles) loads and gives correct distances", "[errors][edge][mesh]") {
  const double radius = 40.0;
  const std::string stl = sphereStl(radius, 160, 320);  // 101,760 triangles
  const TriangleMesh mesh = parseStl(stl, "big_sphere.stl");
  CHECK(mesh.triangles.size() > 100000);
  const auto shared = std::make_shared<const TriangleMesh>(mesh);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(100, 0, 200);
  const CollisionWorld world({Obstacle::fromMesh(pose, shared)});
  // The tessellation lies inside the true sphere, at most its sagitta inwards.
  const double sagitta = radius * (1 - std::cos(M_PI / 160));
  for (const Eigen::Vector3d& probe : {Eigen::Vector3d(100, 0, 120), Eigen::Vector3d(0, 0, 200),
                                       Eigen::Vector3d(150, 30, 230)}) {
    Capsule c;
    c.a = c.b = probe;
    c.radius = 1.0;
    const double expected = (probe - pose.translation()).norm() - radius - 1.0;
    const double d = world.distance(c, 0).distance;
    INFO(probe.transpose());
    CHECK(d >= expected - 1e-6);
    CHECK(d <= expected + sagitta + 1e-3);
  }
}

TEST_CASE("E10 zero obstacles: a valid world, infinite clearance, IK and planning work", "[errors][edge]") {
  const Scene scene = parseScene("robot: {preset: dcm_s_cdcr}\ngoal: {position: [60, 60, 270]}\nobstacles: []\n"
                                 "planning: {planner: rrtconnect, time_limit: 5}\n",
                                 "zero_obstacles.yaml");
  CHECK(scene.obstacles.empty());
  const SceneSetup setup = makeSceneSetup(scene);
  CHECK(setup.world->empty());
  SceneRunPlan plan = scenePlan(scene);
  plan.runs = 2;
  const auto runs = runScene(setup, plan);
  REQUIRE(runs.size() == 2);
  for (const auto& r : runs) {
    CHECK(r.result.success());
    CHECK(r.result.collision_free);
    CHECK(r.obstacle_clearance_mm == kInfinity);
  }
  const MotionPlanner planner(setup.checker, scene.planning.options);
  const PlanResult pr = planner.planToConfiguration(scene.start, runs[0].result.ik.q);
  CHECK(pr.status == PlanStatus::Exact);
}

TEST_CASE("E11 absurd but valid solver budgets end by the other limits", "[errors][edge]") {
  const IkProblem problem(dcmSCdcr(), Eigen::Vector3d(300, 0, 300));  // out of reach: never converges
  for (const auto& name : solverNames()) {
    INFO(name);
    SolveOptions o;
    o.iterations = std::numeric_limits<int>::max();
    o.max_evaluations = 5000;
    SolveResult r = makeSolver(name)->solve(problem, o);
    CHECK(r.status == SolveStatus::BudgetExhausted);
    CHECK(r.evaluations <= 5000 + o.population);  // a batch in flight may finish (documented)
    o.max_evaluations = 0;
    o.time_limit_ms = 30;
    r = makeSolver(name)->solve(problem, o);
    CHECK(r.status == SolveStatus::TimeLimit);
    // Generous for sanitizer builds; a solve that reserved per-iteration storage for
    // INT_MAX iterations (17 GB) took seconds under ASan before the reserve was capped.
    CHECK(r.time_ms < 1000.0);
    CHECK(r.history.capacity() < (std::size_t{1} << 20));
  }
  // The largest population the options accept is solved, not refused or crashed on.
  SolveOptions big;
  big.population = 1000000;
  big.iterations = 1;
  const SolveResult r = makeSolver("pso")->solve(IkProblem(dcmSCdcr(), {60, 60, 270}), big);
  CHECK(r.evaluations >= 1000000);
  CHECK(std::isfinite(r.error_mm));
  GaParams g;
  g.crossover_probability = 2.0;
  CHECK_THROWS_AS(GaSolver(g), ParameterError);
}

TEST_CASE("E29 a population too large for memory on a long robot is refused before any allocation", "[errors][edge]") {
  // 10^6 agents of a 1000-section robot (2000 variables) grew to 24 GB and were killed by the
  // kernel; the limit is population x variables <= kMaxPopulationEntries.
  std::vector<Section> secs(1000);
  for (auto& sec : secs) {
    sec.length = 3.0;
    sec.phi_free = true;
  }
  const Robot robot(secs, "long");
  SolveOptions o;
  o.population = 1000000;
  try {
    o.validate(robot);
    FAIL("no ParameterError");
  } catch (const ParameterError& e) {
    CHECK(e.field() == "SolveOptions::population");
    CHECK_THAT(e.what(), Catch::Contains("at most " + std::to_string(kMaxPopulationEntries / 2000)));
  }
  CHECK_THROWS_AS(makeSolver("pso")->solve(IkProblem(robot, {0, 0, 1000}), o), ParameterError);
  o.population = static_cast<int>(kMaxPopulationEntries / 2000);
  CHECK_NOTHROW(o.validate(robot));
  o.population = static_cast<int>(kMaxPopulationEntries / 2000) + 1;
  CHECK_THROWS_AS(o.validate(robot), ParameterError);
  // The paper's robot keeps the full range.
  o.population = 1000000;
  CHECK_NOTHROW(o.validate(dcmSCdcr()));
  // In a scene: at the solver's population key.
  std::string yaml = "robot:\n  sections:\n";
  for (int k = 0; k < 1000; ++k) yaml += "    - {length: 3, phi_free: true}\n";
  yaml += "goal: {position: [0, 0, 1000]}\nsolver: {name: pso, population: 1000000}\n";
  try {
    parseScene(yaml, "long.yaml");
    FAIL("no SceneError");
  } catch (const SceneError& e) {
    CHECK(e.key() == "solver.population");
    CHECK(e.line() == 1004);
    CHECK_THAT(e.what(), Catch::Contains("at most 10000 for this robot"));
  }
}

TEST_CASE("E23 every length, radius, size, angle, margin, weight and tolerance is bounded in the API", "[errors][edge]") {
  // Up to the limit the arithmetic is honest: a capsule of 1e9 mm through the robot collides
  // (one of 1e155 vanished: its squared length overflowed).
  const Eigen::Isometry3d across(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()) *
                                 Eigen::Translation3d(-100, 0, 0));
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = Eigen::Vector3d(0, 0, 100);
  at.linear() = across.linear();
  const auto checker = std::make_shared<CollisionChecker>(
      dcmSCdcr(5.0), std::make_shared<CollisionWorld>(std::vector<Obstacle>{Obstacle::capsule(at, 5.0, 1e9)}));
  auto scratch = checker->makeScratch();
  const double c = checker->clearance(Eigen::VectorXd::Zero(4), scratch);
  CHECK(std::isfinite(c));
  CHECK(c < 0.0);
  CHECK_THROWS_WITH(Obstacle::capsule(at, 5.0, 1e155).validate(), Catch::Contains("Obstacle::length") &&
                                                                       Catch::Contains("[0, 1e9] mm (got 1e+155)"));
  CHECK_THROWS_AS(CollisionWorld({Obstacle::capsule(at, 5.0, 1e155)}), ParameterError);
  CHECK_THROWS_WITH(Obstacle::sphere({0, 0, 0}, 2e9).validate(), Catch::StartsWith("Obstacle::radius"));
  CHECK_THROWS_WITH(Obstacle::box(at, {1, 1e10, 1}).validate(), Catch::StartsWith("Obstacle::size"));
  CHECK_THROWS_WITH(Obstacle::cylinder(at, 1, 1e10).validate(), Catch::StartsWith("Obstacle::length"));
  CHECK_THROWS_WITH(Obstacle::sphere({0, 2e9, 0}, 1).validate(), Catch::StartsWith("Obstacle::pose"));
  auto far_mesh = std::make_shared<TriangleMesh>();
  far_mesh->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 2e9, 0}};
  far_mesh->triangles = {{0, 1, 2}};
  CHECK_THROWS_WITH(Obstacle::fromMesh(Eigen::Isometry3d::Identity(), far_mesh).validate(),
                    Catch::Contains("beyond +-1e9 mm"));
  CollisionOptions co;
  co.safety_margin = 1e10;
  CHECK_THROWS_WITH(co.validate(), Catch::StartsWith("CollisionOptions::safety_margin"));
  co = CollisionOptions();
  co.penalty_weight = 1e13;
  CHECK_THROWS_WITH(co.validate(), Catch::StartsWith("CollisionOptions::penalty_weight"));
  // Sections: lengths in [1e-6, 1e9] mm, radii up to 1e9 mm (1e300 was solved, then failed).
  for (const double bad : {1e300, 2e9, 1e-9, 1e-300}) {
    Section s;
    s.length = bad;
    CHECK_THROWS_WITH(Robot({s}), Catch::StartsWith("sections[0].length: must be ") &&
                                      (Catch::Contains("<= 1e9 mm") || Catch::Contains(">= 1e-6 mm")));
  }
  Section s;
  s.radius = 1e10;
  CHECK_THROWS_AS(Robot({s}), ModelError);
  s = Section();
  s.length = 1e9;
  CHECK_NOTHROW(Robot({s}));
  // Angles: one full turn either way, as in scene files (bounds of 1e300 gave the same useless
  // answer everywhere; 120 is degrees).
  s = Section();
  s.theta_max = 1e300;
  CHECK_THROWS_WITH(Robot({s}), Catch::StartsWith("sections[0].theta_max: 1e+300 is beyond one turn"));
  s = Section();
  s.theta_max = 120;
  CHECK_THROWS_WITH(Robot({s}), Catch::StartsWith("sections[0].theta_max: 120 is beyond one turn"));
  s = Section();
  s.phi = -2e5;
  CHECK_THROWS_WITH(Robot({s}), Catch::StartsWith("sections[0].phi: -200000 is beyond one turn"));
  s = Section();
  s.phi_free = true;
  s.phi_min = -1e6;
  CHECK_THROWS_WITH(Robot({s}), Catch::StartsWith("sections[0].phi_min: -1e+06 is beyond one turn"));
  s = Section();
  s.theta_min = -2.0 * kPi;  // a full turn either way is allowed (a section may curl into a circle)
  s.theta_max = 2.0 * kPi;
  CHECK_NOTHROW(Robot({s}));
  // Options.
  SolveOptions o;
  o.tolerance_mm = 1e10;
  CHECK_THROWS_WITH(o.validate(dcmSCdcr()), Catch::StartsWith("SolveOptions::tolerance_mm"));
  PlannerOptions po;
  po.motion_tolerance_mm = 1e-300;
  CHECK_THROWS_WITH(po.validate(), Catch::StartsWith("PlannerOptions::motion_tolerance_mm"));
  po = PlannerOptions();
  po.waypoint_spacing_rad = 1e-300;  // distance / spacing would overflow the int step count
  CHECK_THROWS_WITH(po.validate(), Catch::StartsWith("PlannerOptions::waypoint_spacing_rad"));
  po = PlannerOptions();
  po.goal.tolerance_mm = 1e10;
  CHECK_THROWS_WITH(po.validate(), Catch::StartsWith("IkGoalOptions::tolerance_mm"));
  ChainOptions ch;
  ch.closeness_weight = 1e300;
  CHECK_THROWS_WITH(ch.validate(), Catch::StartsWith("ChainOptions::closeness_weight"));
  CHECK_THROWS_WITH(ClosenessTerm(Eigen::VectorXd::Zero(4), 1e300), Catch::StartsWith("ClosenessTerm::weight"));
}

TEST_CASE("E23 the largest valid sizes give finite objectives, never null", "[errors][edge]") {
  // A scene at every limit: sections of 1e9 mm would not reach; obstacles of 1e9 mm; margin
  // 1e9 mm and weight 1e12: every cost part finite.
  const Scene scene = parseScene(
      "robot: {preset: dcm_s_cdcr, radius: 1e9}\n"
      "obstacles:\n"
      "  - {type: capsule, center: [0, 0, 100], radius: 1e9, length: 1e9, rpy: [0, 1.5707963, 0]}\n"
      "  - {type: box, center: [1e9, 1e9, 1e9], size: [1e9, 1e9, 1e9]}\n"
      "goal: {position: [1e9, 0, 0], tolerance: 1e9}\n"
      "solver: {name: pso, iterations: 3, population: 8}\n"
      "collision: {safety_margin: 1e9, penalty_weight: 1e12, capsules_per_section: 2}\n",
      "limits.yaml");
  const SceneSetup setup = makeSceneSetup(scene);
  SceneRunPlan plan = scenePlan(scene);
  plan.runs = 1;
  const auto runs = runScene(setup, plan);
  REQUIRE(runs.size() == 1);
  CHECK(std::isfinite(runs[0].result.ik.objective));
  CHECK(std::isfinite(runs[0].result.ik.error_mm));
  CHECK(std::isfinite(runs[0].obstacle_clearance_mm));
}
