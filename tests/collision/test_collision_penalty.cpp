#include <catch2/catch.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <string>

#include "arcik/cost/closeness_term.hpp"
#include "arcik/cost/collision_penalty.hpp"
#include "arcik/errors.hpp"
#include "arcik/ik/collision_aware.hpp"
#include "arcik/ik/solvers/pso.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"
#include "arcik/io/scene.hpp"
#include "arcik/io/scene_setup.hpp"
#include "arcik/seed.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "collision/collision_test_util.hpp"
#include "support/test_robots.hpp"

using namespace arcik;
using namespace arcik::testing;

namespace {

// Penalty value 1/2 ||r||^2 and satisfied() of the straight 4-module robot (tube radius 5)
// next to a sphere of radius 10 at (x, 0, 180): its clearance is exactly x - 15.
struct Probe {
  double value;
  double max_residual;
  bool satisfied;
};

Probe probe(double x, const CollisionOptions& opt) {
  const Robot robot = dcmSCdcr(5.0);
  auto world = std::make_shared<CollisionWorld>(std::vector<Obstacle>{Obstacle::sphere(Eigen::Vector3d(x, 0, 180), 10.0)});
  auto checker = std::make_shared<const CollisionChecker>(robot, world, opt);
  IkProblem p(robot, Eigen::Vector3d(0, 0, 360));
  p.addTerm(std::make_shared<CollisionPenalty>(checker));
  auto ws = p.makeWorkspace();
  const Evaluation e = p.evaluate(Eigen::VectorXd::Zero(4), ws);
  return {e.term_values[0], ws.residuals.tail(checker->numCapsules()).maxCoeff(), e.terms_satisfied};
}

}  // namespace

TEST_CASE("collision penalty: zero above the margin, C1 there, growing through penetration", "[collision]") {
  CollisionOptions opt;  // margin 2 mm, weight 1000
  const double m = opt.safety_margin, w = opt.penalty_weight;
  CHECK(probe(15 + m + 1e-9, opt).value == 0.0);
  CHECK(probe(15 + m + 5, opt).value == 0.0);
  CHECK(probe(15 + m + 5, opt).satisfied);
  // The largest residual is the nearest capsule's: sqrt(w) (m - d).
  for (double d : {1.5, 0.5, -0.5, -4.0}) CHECK(probe(15 + d, opt).max_residual == Approx(std::sqrt(w) * (m - d)).epsilon(1e-12));
  // Continuity and a vanishing slope at the margin: the value is O(eps^2) just inside.
  for (double eps : {1e-2, 1e-3, 1e-4}) {
    const double v = probe(15 + m - eps, opt).value;
    CHECK(v > 0.0);
    CHECK(v < 10 * w * eps * eps);  // a few capsules share the contact; each is w/2 eps^2 at most
  }
  // Monotone through the margin and into penetration.
  double previous = 0.0;
  for (double d = m + 1.0; d >= -6.0; d -= 0.25) {
    const Probe p = probe(15 + d, opt);
    if (d < m) CHECK(p.value > previous);
    else CHECK(p.value == 0.0);
    CHECK(p.satisfied == (d > 0));  // inside the margin is allowed, penetration is not
    previous = p.value;
  }
  // Margin 0: satisfied means no residual at all.
  CollisionOptions zero = opt;
  zero.safety_margin = 0.0;
  CHECK(probe(15.5, zero).satisfied);
  CHECK(probe(15.5, zero).value == 0.0);
  CHECK(!probe(14.5, zero).satisfied);
  CHECK(probe(14.5, zero).max_residual == Approx(std::sqrt(w) * 0.5));
  // A penalty needs a positive weight.
  CollisionOptions none = opt;
  none.penalty_weight = 0.0;
  auto c = std::make_shared<const CollisionChecker>(dcmSCdcr(), std::make_shared<CollisionWorld>(), none);
  CHECK_THROWS_AS(CollisionPenalty(c), ParameterError);
  CHECK_THROWS_AS(CollisionPenalty(nullptr), ParameterError);
}

TEST_CASE("collision-aware solve never calls a colliding configuration a success", "[collision]") {
  const Robot robot = dcmSCdcr(5.0);
  const Eigen::VectorXd q0 = (Eigen::VectorXd(4) << 0.9, -0.6, 0.8, 0.5).finished();
  const Eigen::Vector3d target = tipPosition(robot, q0);
  // A sphere around the middle of the robot's body at q0.
  auto world = std::make_shared<CollisionWorld>(
      std::vector<Obstacle>{Obstacle::sphere(backbonePoint(robot, q0, 170.0), 12.0)});
  auto checker = std::make_shared<const CollisionChecker>(robot, world);
  const IkProblem problem(checker->robotPtr(), target);
  const PsoSolver pso;
  SolveOptions opt;
  opt.initial_guess = q0;  // the exact, colliding solution
  opt.stop_at_tolerance = true;

  const CollisionAwareResult plain = solveCollisionAware(pso, problem, checker, opt, false);
  CHECK(plain.ik.converged());
  CHECK(!plain.collision_free);
  CHECK(!plain.success());
  CHECK(plain.status == CollisionAwareStatus::Collides);
  CHECK(plain.clearance_mm < 0);
  CHECK(plain.closest.obstacle == 0);
  CHECK(plain.ik.message.find("collides") != std::string::npos);

  // With the penalty the colliding seed is not converged; the search finds another branch.
  opt.population = 40;
  opt.iterations = 300;
  int successes = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    opt.seed = seed;
    const CollisionAwareResult r = solveCollisionAware(pso, problem, checker, opt, true);
    INFO(r.ik.report() << " clearance " << r.clearance_mm);
    CHECK(r.success() == (r.ik.converged() && r.collision_free));
    CHECK(r.status == (!r.collision_free   ? CollisionAwareStatus::Collides
                       : r.ik.converged() ? CollisionAwareStatus::Success
                                          : CollisionAwareStatus::NotConverged));
    if (r.ik.converged()) CHECK(r.collision_free);  // satisfied() is "no penetration"
    CHECK(r.collision_free == (r.clearance_mm > 0));
    successes += r.success();
    const CollisionAwareResult again = solveCollisionAware(pso, problem, checker, opt, true);
    CHECK(again.ik.q == r.ik.q);  // deterministic
  }
  CHECK(successes >= 1);

  CHECK_THROWS_AS(solveCollisionAware(pso, problem, nullptr, opt), ParameterError);
  auto other = std::make_shared<const CollisionChecker>(Robot(std::vector<Section>(2)), world);
  CHECK_THROWS_AS(solveCollisionAware(pso, problem, other, opt), ParameterError);
  // Another robot object with the same sections (a copy) is another robot: identity, not counting.
  auto copy = std::make_shared<const CollisionChecker>(robot, world);
  CHECK_THROWS_WITH(solveCollisionAware(pso, problem, copy, opt), Catch::Contains("another robot object"));
  // A checker copied from the problem's checker shares its robot.
  auto same = std::make_shared<const CollisionChecker>(*checker);
  CHECK_NOTHROW(solveCollisionAware(pso, problem, same, opt, false));
}

TEST_CASE("an out-of-range solve is NotConverged, not Collides, when collision-free", "[collision]") {
  auto checker = std::make_shared<const CollisionChecker>(dcmSCdcr(5.0), std::make_shared<CollisionWorld>());
  const IkProblem problem(checker->robotPtr(), Eigen::Vector3d(300, 0, 300));  // out of reach
  SolveOptions opt;
  opt.iterations = 20;
  const CollisionAwareResult r = solveCollisionAware(PsoSolver(), problem, checker, opt);
  CHECK(r.collision_free);
  CHECK(r.status == CollisionAwareStatus::NotConverged);
  CHECK(std::string(toString(r.status)) == "not_converged");
  CHECK_FALSE(r.success());
}

TEST_CASE("the penalty's typed scratch gives the residuals of the scratch-free call", "[collision]") {
  const Robot robot = dcmSCdcr(5.0);
  auto world = std::make_shared<CollisionWorld>(std::vector<Obstacle>{Obstacle::sphere(Eigen::Vector3d(8, 0, 180), 10.0)});
  auto checker = std::make_shared<const CollisionChecker>(robot, world);
  const CollisionPenalty penalty(checker);
  auto scratch = penalty.makeScratch();
  REQUIRE(scratch != nullptr);
  Eigen::VectorXd a(penalty.size()), b(penalty.size());
  for (const double bend : {0.0, 0.3, -0.7}) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
    q[0] = bend;
    scratch->residuals(q, tipPosition(robot, q), a);
    penalty.residuals(q, tipPosition(robot, q), b);
    CHECK(a == b);
    // The straight robot (x = 0) passes through the sphere at x = 8, r = 10.
    if (bend == 0.0) CHECK(a.maxCoeff() > 0.0);
  }
  // A term without buffers has no scratch: IkProblem calls its residuals() directly.
  CHECK(ClosenessTerm(Eigen::VectorXd::Zero(4), 1.0).makeScratch() == nullptr);
}

namespace {

// Robots for the Jacobian checks: the paper's robot (tube radius 5), one with free planes,
// extensible sections and a placed base, and a long one that curls onto itself (self pairs).
Robot curlingRobot() {
  std::vector<Section> s(6);
  for (std::size_t k = 0; k < s.size(); ++k) {
    s[k].length = 60.0;
    s[k].phi = (k % 2) ? 0.3 : 0.0;
    s[k].theta_min = -2.5;
    s[k].theta_max = 2.5;
    s[k].radius = 4.0;
  }
  return Robot(s, "curl");
}

}  // namespace

TEST_CASE("collision penalty: the analytic Jacobian matches central differences of its residuals",
          "[collision][penalty][jacobian]") {
  struct Case {
    Robot robot;
    int obstacles;
    std::uint64_t seed;
  };
  const std::vector<Case> cases = {
      {dcmSCdcr(5.0), 60, 11},
      {dcmSCdcr(5.0), 200, 12},
      {extensibleOnPlacedBase(120.0, 60.0, 180.0, Eigen::Vector3d(20.0, -10.0, 5.0), 6.0), 80, 13},
      {curlingRobot(), 0, 14}};
  int compared = 0, self_rows = 0, kinds = 0;
  std::vector<int> by_shape(5, 0);
  for (const Case& k : cases) {
    Rng rng(k.seed);
    std::vector<Obstacle> obs = randomObstacles(k.obstacles, rng, -200, 300);
    if (k.obstacles > 0) {
      Obstacle mesh = Obstacle::fromMesh(at(Eigen::Vector3d(40, 30, 150), Eigen::Vector3d(0.3, 0.2, 0.1)),
                                     cubeMesh(Eigen::Vector3d(40, 30, 50)));
      obs.push_back(mesh);
    }
    auto world = std::make_shared<CollisionWorld>(obs);
    CollisionOptions opt;
    opt.safety_margin = 6.0;
    auto checker = std::make_shared<const CollisionChecker>(k.robot, world, opt);
    const CollisionPenalty penalty(checker);
    auto scratch = penalty.makeScratch();
    const int m = penalty.size(), n = k.robot.numVariables();
    Eigen::VectorXd r(m), r_plain(m), rp(m), rm(m), rp2(m), rm2(m);
    Eigen::MatrixXd jac(m, n);
    CollisionChecker::Scratch cs = checker->makeScratch();
    std::vector<double> plain, with;
    std::vector<CapsuleContact> contacts;
    for (int trial = 0; trial < 150; ++trial) {
      const Eigen::VectorXd q = randomConfig(k.robot, rng);
      const Eigen::Vector3d tip = tipPosition(k.robot, q);
      REQUIRE(scratch->residualsAndJacobian(q, tip, r, jac));
      scratch->residuals(q, tip, r_plain);
      CHECK(r == r_plain);  // the same residuals, bit for bit
      checker->capsuleClearances(q, cs, opt.safety_margin, plain);
      checker->capsuleContacts(q, cs, opt.safety_margin, with, contacts);
      CHECK(plain == with);
      for (int i = 0; i < m; ++i) {
        if (!(r[i] > 0.0)) {
          CHECK(jac.row(i).isZero(0.0));
          continue;
        }
        const CapsuleContact& c = contacts[static_cast<std::size_t>(i)];
        CHECK(c.distance == with[static_cast<std::size_t>(i)]);
        for (int j = 0; j < n; ++j) {
          // Central differences at two steps: where they agree the residual is smooth there (no
          // switch of the nearest pair, no kink of a box's distance), and the Jacobian must match.
          const double h = 1e-5 * std::max(1.0, k.robot.upperBounds()[j] - k.robot.lowerBounds()[j]);
          Eigen::VectorXd qp = q, qm = q, qp2 = q, qm2 = q;
          qp[j] += h, qm[j] -= h, qp2[j] += 2 * h, qm2[j] -= 2 * h;
          scratch->residuals(qp, tip, rp);
          scratch->residuals(qm, tip, rm);
          scratch->residuals(qp2, tip, rp2);
          scratch->residuals(qm2, tip, rm2);
          // A kink between the steps (two pairs tied, a face change) shows in the second
          // differences: at steps h and 2h they agree for a smooth residual, and differ by a
          // factor 2 across a kink (a jump of the slope).
          const double d1 = (rp[i] - rm[i]) / (2 * h), d2 = (rp2[i] - rm2[i]) / (4 * h);
          const double c1 = (rp[i] - 2 * r[i] + rm[i]) / (h * h), c2 = (rp2[i] - 2 * r[i] + rm2[i]) / (4 * h * h);
          const double scale = std::max(1.0, std::abs(d1));
          if (std::abs(d1 - d2) > 1e-6 * scale || std::abs(c1 - c2) > 1e-2 * std::max(1.0, std::abs(c1)) ||
              rp2[i] == 0.0 || rm2[i] == 0.0)
            continue;
          INFO(k.robot.name() << " capsule " << i << " variable " << j << " obstacle " << c.obstacle << " type "
                              << (c.obstacle >= 0 ? toString(obs[static_cast<std::size_t>(c.obstacle)].type) : "self") << " other "
                              << c.other_capsule << " distance " << c.distance);
          CHECK(jac(i, j) == Approx(d1).margin(1e-6 * scale));
          ++compared;
          if (c.other_capsule >= 0) ++self_rows;
          if (c.obstacle >= 0) ++by_shape[static_cast<std::size_t>(obs[static_cast<std::size_t>(c.obstacle)].type)];
        }
      }
    }
  }
  for (const int count : by_shape) kinds += count > 20;
  INFO("compared " << compared << ", self " << self_rows << ", per shape " << by_shape[0] << " " << by_shape[1] << " "
                   << by_shape[2] << " " << by_shape[3] << " " << by_shape[4]);
  CHECK(compared > 2000);
  CHECK(self_rows > 100);
  CHECK(kinds == 5);  // spheres, boxes, cylinders, capsules and the mesh all checked
}

TEST_CASE("collision-aware solve: rejection first, then the penalty", "[collision][penalty][rejection]") {
  const Scene scene = loadScene(std::string(ARCIK_SOURCE_DIR) + "/scenes/paper_confined.yaml");
  const SceneSetup setup = makeSceneSetup(scene);
  const PsoLmSolver solver;
  SolveOptions o = scene.solver.options;  // stop_at_tolerance
  REQUIRE(o.stop_at_tolerance);
  const double margin = setup.checker->options().safety_margin;
  auto scratch = setup.checker->makeScratch();
  std::vector<double> clearances;
  int accepted_first = 0, accepted_later = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    o.seed = seed;
    const CollisionAwareResult r = solveCollisionAware(solver, setup.problem, setup.checker, o);
    REQUIRE(r.success());
    // The same as the attempts by hand: the first free solve that converges clear by the margin.
    long long evaluations = 0;
    bool found = false;
    for (int k = 0; k < kFreeAttempts && !found; ++k) {
      SolveOptions a = o;
      a.seed = deriveSeed(seed, kFreeAttemptStream, static_cast<std::uint64_t>(k));
      const SolveResult s = solver.solve(setup.problem, a);
      evaluations += s.evaluations;
      if (!s.converged()) break;  // as solveCollisionAware: the attempts end
      setup.checker->capsuleClearances(s.q, scratch, margin, clearances);
      if (*std::min_element(clearances.begin(), clearances.end()) < margin) continue;
      found = true;
      CHECK(r.ik.q == s.q);
      (k == 0 ? accepted_first : accepted_later)++;
    }
    REQUIRE(found);  // this scene always finds one within the attempts
    CHECK(r.ik.evaluations == evaluations);
    CHECK(r.clearance_mm >= margin);
    REQUIRE(r.ik.term_values.size() == 1);
    CHECK(r.ik.term_values[0] == 0.0);
  }
  CHECK(accepted_first > 10);  // both cases occur
  CHECK(accepted_later > 3);

  // free_attempts = 0, or a fixed budget (no stop_at_tolerance): the penalised solve alone.
  IkProblem penalised = setup.problem;
  penalised.addTerm(std::make_shared<CollisionPenalty>(setup.checker));
  for (const bool fixed : {false, true}) {
    SolveOptions f = scene.solver.options;
    f.seed = 5;
    f.stop_at_tolerance = !fixed;
    const CollisionAwareResult r = solveCollisionAware(solver, setup.problem, setup.checker, f, true, fixed ? 8 : 0);
    const SolveResult direct = solver.solve(penalised, f);
    CHECK(r.ik.q == direct.q);
    CHECK(r.ik.evaluations == direct.evaluations);
  }
  CHECK_THROWS_AS(solveCollisionAware(solver, setup.problem, setup.checker, o, true, -1), ParameterError);
}

TEST_CASE("collision-aware solve: in clutter where few free solutions clear, the attempts find one",
          "[collision][penalty][rejection]") {
  // 10,000 spheres (radius 2-6 mm) in the workspace, none within 8 mm of one configuration's
  // backbone: only free solutions near it clear the margin, about one in twenty (the benchmark's
  // 10,000-sphere world, arcik_bench section 5).
  const auto robot = std::make_shared<const Robot>(dcmSCdcr(5.0));
  const Eigen::VectorXd q_ref = (Eigen::VectorXd(4) << 0.9, 1.2, -1.4, 1.0).finished();
  const Matrix3X backbone = backbonePoints(*robot, q_ref, 50);
  Rng rng(12024);
  std::vector<Obstacle> spheres;
  while (spheres.size() < 10000) {
    const Eigen::Vector3d c(rng.uniform(-300, 300), rng.uniform(-300, 300), rng.uniform(-20, 400));
    const double radius = rng.uniform(2.0, 6.0);
    if ((backbone.colwise() - c).colwise().norm().minCoeff() > radius + 5.0 + 8.0)
      spheres.push_back(Obstacle::sphere(c, radius));
  }
  auto checker = std::make_shared<const CollisionChecker>(robot, std::make_shared<CollisionWorld>(spheres));
  const IkProblem problem(robot, tipPosition(*robot, q_ref));
  const double margin = checker->options().safety_margin;
  auto scratch = checker->makeScratch();
  std::vector<double> clearances;
  const PsoLmSolver solver;
  SolveOptions o;
  o.iterations = 200;
  o.stop_at_tolerance = true;
  int by_attempts = 0, beyond_eight = 0, tried = 0, cleared = 0;
  double reported_ms = 0.0, wall_ms = 0.0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    o.seed = seed;
    const auto t0 = std::chrono::steady_clock::now();
    const CollisionAwareResult r = solveCollisionAware(solver, problem, checker, o);
    wall_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    reported_ms += r.ik.time_ms;
    // By hand: the first of the default number of free solves that clears the margin.
    int accepted = -1;
    long long attempt_evaluations = 0;
    for (int k = 0; k < kFreeAttempts && accepted < 0; ++k) {
      SolveOptions a = o;
      a.seed = deriveSeed(seed, kFreeAttemptStream, static_cast<std::uint64_t>(k));
      const SolveResult s = solver.solve(problem, a);
      attempt_evaluations += s.evaluations;
      REQUIRE(s.converged());
      checker->capsuleClearances(s.q, scratch, margin, clearances);
      ++tried;
      if (*std::min_element(clearances.begin(), clearances.end()) < margin) continue;
      ++cleared;
      accepted = k;
      CHECK(r.ik.q == s.q);
      CHECK(r.success());
      CHECK(r.clearance_mm >= margin);
    }
    // None cleared: the penalised search followed, after every attempt.
    if (accepted < 0) CHECK(r.ik.evaluations > attempt_evaluations);
    by_attempts += accepted >= 0;
    beyond_eight += accepted >= 8;
  }
  CHECK(reported_ms <= wall_ms);
  INFO(cleared << " of " << tried << " free solutions clear");
  CHECK(cleared * 8 < tried);   // clear free solutions are rare here...
  CHECK(by_attempts >= 36);     // ...yet the attempts find one for nine seeds in ten or more,
  CHECK(beyond_eight >= 10);    // often after more attempts than the previous default of 8
}

TEST_CASE("collision-aware solve: when no free solution clears the margin, the penalised solve follows",
          "[collision][penalty][rejection]") {
  // A margin no configuration can clear: every attempt is rejected.
  const auto robot = std::make_shared<const Robot>(dcmSCdcr(5.0));
  const Eigen::VectorXd q0 = (Eigen::VectorXd(4) << 0.9, -0.6, 0.8, 0.5).finished();
  const Eigen::Vector3d target = tipPosition(*robot, q0);
  auto world = std::make_shared<CollisionWorld>(std::vector<Obstacle>{Obstacle::sphere(Eigen::Vector3d(150, 0, 0), 20.0)});
  CollisionOptions co;
  co.safety_margin = 1000.0;
  auto checker = std::make_shared<const CollisionChecker>(robot, world, co);
  const IkProblem problem(robot, target);
  IkProblem penalised = problem;
  penalised.addTerm(std::make_shared<CollisionPenalty>(checker));
  SolveOptions o;
  o.stop_at_tolerance = true;
  o.tolerance_mm = 0.01;
  o.iterations = 20;
  const PsoLmSolver solver;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    o.seed = seed;
    const CollisionAwareResult r = solveCollisionAware(solver, problem, checker, o, true, 3);
    long long attempts = 0;
    for (int k = 0; k < 3; ++k) {
      SolveOptions a = o;
      a.seed = deriveSeed(seed, kFreeAttemptStream, static_cast<std::uint64_t>(k));
      attempts += solver.solve(problem, a).evaluations;
    }
    const SolveResult direct = solver.solve(penalised, o);
    CHECK(r.ik.q == direct.q);
    CHECK(r.ik.evaluations == attempts + direct.evaluations);
    // A cap is shared, the attempts taking at most half, and never exceeded.
    SolveOptions capped = o;
    capped.max_evaluations = 300;
    const CollisionAwareResult c = solveCollisionAware(solver, problem, checker, capped, true, 8);
    CHECK(c.ik.evaluations <= 300);
    CHECK(c.ik.evaluations > 150);
  }
  // A goal out of reach: the first attempt does not converge and ends the attempts.
  const IkProblem far(robot, Eigen::Vector3d(0, 0, 500));
  IkProblem far_penalised = far;
  far_penalised.addTerm(std::make_shared<CollisionPenalty>(checker));
  o.seed = 7;
  const CollisionAwareResult r = solveCollisionAware(solver, far, checker, o, true, 8);
  SolveOptions a = o;
  a.seed = deriveSeed(7, kFreeAttemptStream, 0);
  const SolveResult first = solver.solve(far, a), direct = solver.solve(far_penalised, o);
  CHECK(!first.converged());
  CHECK(r.ik.evaluations == first.evaluations + direct.evaluations);
  CHECK(r.ik.q == direct.q);
  // Cancelled before it starts: the penalty's value is reported as by the penalised solve.
  std::atomic<bool> stop{true};
  SolveOptions cancelled = o;
  cancelled.stop = &stop;
  const CollisionPenalty penalty(checker);
  auto penalty_scratch = penalty.makeScratch();
  Eigen::VectorXd residuals(penalty.size());
  for (const int attempts : {8, 0}) {
    const CollisionAwareResult x = solveCollisionAware(solver, problem, checker, cancelled, true, attempts);
    CHECK(x.ik.status == SolveStatus::Cancelled);
    REQUIRE(x.ik.term_values.size() == 1);
    // The margin of 1000 mm cannot be cleared: the penalty's value at the result, not 0.
    penalty_scratch->residuals(x.ik.q, x.ik.tip, residuals);
    const double value = 0.5 * residuals.squaredNorm();
    CHECK(value > 0.0);
    CHECK(x.ik.term_values[0] == Approx(value));
    CHECK(x.ik.objective == Approx(0.5 * (x.ik.tip - target).squaredNorm() + value));
  }
}
