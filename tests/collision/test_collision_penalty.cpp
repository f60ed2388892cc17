#include <catch2/catch.hpp>
#include <cmath>

#include "arcik/cost/closeness_term.hpp"
#include "arcik/cost/collision_penalty.hpp"
#include "arcik/errors.hpp"
#include "arcik/ik/collision_aware.hpp"
#include "arcik/ik/solvers/pso.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "collision/collision_test_util.hpp"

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
