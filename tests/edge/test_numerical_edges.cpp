// Numerical edge cases: targets at the straight pose (the workspace boundary), at the joint
// bounds, beyond reach, next to an obstacle; tolerances of 0 and huge; sections of 1 mm and
// 500 mm; robots of 1 and 12 sections. Every solver must return an honest result: finite,
// within bounds, tip and error recomputable from theta, and a status consistent with the error.

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "arcik/collision/collision_world.hpp"
#include "arcik/errors.hpp"
#include "arcik/ik/collision_aware.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"

using namespace arcik;

namespace {

// What "honest" means for a result of a problem without extra terms.
void requireHonest(const SolveResult& r, const IkProblem& problem, const SolveOptions& o) {
  const Robot& robot = problem.robot();
  INFO(r.solver << ": " << r.report());
  REQUIRE(r.q.size() == robot.numVariables());
  REQUIRE(r.q.allFinite());
  CHECK(robot.withinBounds(r.q));
  REQUIRE(r.tip.allFinite());
  const Eigen::Vector3d tip = tipPosition(robot, r.q);
  CHECK((r.tip - tip).norm() <= 1e-9 * (1.0 + robot.totalLength()));
  CHECK(std::isfinite(r.error_mm));
  CHECK(r.error_mm == Approx((problem.target() - tip).norm()).margin(1e-9 * (1.0 + robot.totalLength())));
  CHECK(std::isfinite(r.objective));
  for (const double h : r.history) CHECK(std::isfinite(h));
  CHECK(r.evaluations > 0);
  // No extra terms: converged exactly when within tolerance (the run uses its whole budget).
  if (r.status == SolveStatus::Converged) CHECK(r.error_mm <= o.tolerance_mm);
  if (r.status == SolveStatus::BudgetExhausted) CHECK(r.error_mm > o.tolerance_mm);
}

void solveAllHonestly(const IkProblem& problem, const SolveOptions& o) {
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      const SolveResult r = makeSolver(name)->solve(problem, o);
      requireHonest(r, problem, o);
    }
  }
}

Robot robotOf(const std::vector<double>& lengths, bool phi_free = false) {
  std::vector<Section> s;
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    Section k;
    k.length = lengths[i];
    k.phi = (i % 2 == 0) ? 0.0 : kPi / 2;  // the DCM's alternating planes
    k.phi_free = phi_free;
    s.push_back(k);
  }
  return Robot(s, "edge");
}

}  // namespace

TEST_CASE("target exactly at the straight pose: the workspace boundary", "[edge][solver]") {
  const Robot robot = dcmSCdcr();
  // The straight tip is the only reachable point at distance totalLength from the base.
  const IkProblem problem(robot, Eigen::Vector3d(0, 0, robot.totalLength()));
  SolveOptions o;
  solveAllHonestly(problem, o);
  SECTION("LM from the straight pose stays there: the Jacobian is rank deficient but finite") {
    o.initial_guess = robot.straightConfiguration();
    const SolveResult r = makeSolver("lm")->solve(problem, o);
    requireHonest(r, problem, o);
    CHECK(r.converged());
  }
}

TEST_CASE("target just beyond the workspace boundary is an honest failure", "[edge][solver]") {
  const Robot robot = dcmSCdcr();
  const IkProblem problem(robot, Eigen::Vector3d(0, 0, robot.totalLength() + 1e-3));
  SolveOptions o;
  o.tolerance_mm = 1e-4;
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      const SolveResult r = makeSolver(name)->solve(problem, o);
      requireHonest(r, problem, o);
      CHECK_FALSE(r.converged());
      CHECK(r.error_mm >= 1e-3 - 1e-9);  // no point of the workspace is nearer
    }
  }
}

TEST_CASE("targets reached only at the joint bounds", "[edge][solver]") {
  const Robot robot = dcmSCdcr();
  for (const bool upper : {true, false}) {
    DYNAMIC_SECTION((upper ? "upper" : "lower")) {
      const Eigen::VectorXd q = upper ? robot.upperBounds() : robot.lowerBounds();
      const IkProblem problem(robot, tipPosition(robot, q));
      SolveOptions o;
      o.tolerance_mm = 0.5;
      solveAllHonestly(problem, o);
    }
  }
}

TEST_CASE("tolerance 0 and a huge tolerance", "[edge][solver]") {
  const IkProblem problem(dcmSCdcr(), Eigen::Vector3d(60, 60, 270));
  SECTION("0: converged only at error exactly 0") {
    SolveOptions o;
    o.tolerance_mm = 0.0;
    solveAllHonestly(problem, o);
  }
  SECTION("1e9 (the largest allowed): everything converges, nothing overflows") {
    SolveOptions o;
    o.tolerance_mm = 1e9;
    o.stop_at_tolerance = true;
    for (const auto& name : solverNames()) {
      DYNAMIC_SECTION(name) {
        const SolveResult r = makeSolver(name)->solve(problem, o);
        requireHonest(r, problem, o);
        CHECK(r.converged());
      }
    }
  }
  SECTION("infinite, NaN, negative and too large tolerances are refused") {
    for (const double t : {kInfinity, std::nan(""), -1e-12, 1.000001e9, 1e300}) {
      SolveOptions o;
      o.tolerance_mm = t;
      CHECK_THROWS_AS(makeSolver("pso")->solve(problem, o), ParameterError);
    }
  }
}

TEST_CASE("sections of 1 mm and 500 mm", "[edge][solver]") {
  const Robot robot = robotOf({1.0, 500.0, 1.0, 500.0});
  Eigen::VectorXd q(4);
  q << 1.0, 0.4, -2.0, 0.3;
  const IkProblem problem(robot, tipPosition(robot, q));
  SolveOptions o;
  o.tolerance_mm = 0.5;
  solveAllHonestly(problem, o);
  SECTION("pso_lm reaches it to machine-level precision relative to 1 m of robot") {
    o.tolerance_mm = 1e-6;
    const SolveResult r = makeSolver("pso_lm")->solve(problem, o);
    requireHonest(r, problem, o);
    CHECK(r.converged());
  }
}

TEST_CASE("robots of 1 and 12 sections", "[edge][solver]") {
  SECTION("1 section, fixed plane: a 1-D problem") {
    const Robot robot = robotOf({90.0});
    Eigen::VectorXd q(1);
    q << 0.7;
    const IkProblem problem(robot, tipPosition(robot, q));
    SolveOptions o;
    o.tolerance_mm = 1e-3;
    solveAllHonestly(problem, o);
  }
  SECTION("1 section with a free plane") {
    const Robot robot = robotOf({90.0}, true);
    const IkProblem problem(robot, Eigen::Vector3d(20, -20, 80));
    SolveOptions o;
    o.tolerance_mm = 1e-2;
    solveAllHonestly(problem, o);
  }
  SECTION("12 sections") {
    const Robot robot = robotOf(std::vector<double>(12, 30.0));
    REQUIRE(robot.numVariables() == 12);
    const IkProblem problem(robot, Eigen::Vector3d(80, 60, 250));
    SolveOptions o;
    o.tolerance_mm = 0.1;
    solveAllHonestly(problem, o);
  }
}

TEST_CASE("targets extremely close to an obstacle", "[edge][collision][solver]") {
  const Robot robot = dcmSCdcr(2.0);
  const Eigen::Vector3d target(60, 60, 270);
  const Eigen::Vector3d out = target.normalized();
  // A sphere whose surface passes 1e-3 mm beyond the tube's surface at the target, and one
  // whose inside holds the target: the first may succeed, the second never.
  for (const double gap : {1e-3, -1.0}) {
    DYNAMIC_SECTION("gap " << gap) {
      const double r = 20.0;
      std::vector<Obstacle> obs{Obstacle::sphere(target + out * (r + 2.0 + gap), r)};
      const auto checker = std::make_shared<const CollisionChecker>(robot, std::make_shared<const CollisionWorld>(obs));
      for (const std::string name : {"pso_lm", "pso", "lm"}) {
        DYNAMIC_SECTION(name) {
          SolveOptions o;
          o.tolerance_mm = 0.05;
          const CollisionAwareResult res = solveCollisionAware(*makeSolver(name), IkProblem(checker->robotPtr(), target), checker, o);
          INFO(res.ik.report());
          REQUIRE(res.ik.q.allFinite());
          CHECK(robot.withinBounds(res.ik.q));
          CHECK(std::isfinite(res.clearance_mm));
          auto scratch = checker->makeScratch();
          CHECK(res.clearance_mm == checker->clearance(res.ik.q, scratch));
          CHECK(res.collision_free == (res.clearance_mm > 0.0));
          CHECK(res.success() == (res.ik.converged() && res.collision_free));
          if (gap < 0) CHECK_FALSE(res.success());
        }
      }
    }
  }
}

TEST_CASE("FK and the Jacobian stay finite at theta = 0 and at tiny angles", "[edge][fk]") {
  const Robot robot = robotOf({1.0, 500.0});
  for (const double t : {0.0, 1e-300, 1e-12, -1e-8, 1e-4}) {
    Eigen::VectorXd q = Eigen::VectorXd::Constant(2, t);
    const Eigen::Vector3d tip = tipPosition(robot, q);
    REQUIRE(tip.allFinite());
    const Matrix3X j = positionJacobian(robot, q);
    REQUIRE(j.allFinite());
    // Continuity with the straight pose: every Jacobian column is at most the total length
    // long (a bend rotates at most the whole robot), so the tip moves at most |q|_1 * 501 mm.
    CHECK((tip - Eigen::Vector3d(0, 0, 501)).norm() <= 501.0 * q.lpNorm<1>() + 1e-9);
    CHECK(j.colwise().norm().maxCoeff() <= 501.0 + 1e-9);
  }
}
