// Direction (5-DoF) and pose (6-DoF) goals through IkProblem, SearchContext and every solver.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <vector>

#include "arcik/collision/collision_world.hpp"
#include "arcik/cost/closeness_term.hpp"
#include "arcik/errors.hpp"
#include "arcik/ik/batch.hpp"
#include "arcik/ik/collision_aware.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/ik/search_context.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/ik/solvers/levenberg_marquardt.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "support/test_robots.hpp"

using namespace arcik;

namespace {

// The paper's robot with every bending plane free: 4 sections, 8 variables.
Robot freePhiPaper() {
  std::vector<Section> s = dcmSCdcr().sections();
  for (auto& x : s) {
    x.phi = 0.0;
    x.phi_free = true;
  }
  return Robot(s, "dcm_s_cdcr_free_phi");
}

// Three extensible sections of 150-550 mm with free planes (9 variables) on a placed base.
Robot extensible3() { return testing::extensibleOnPlacedBase(300.0, 150.0, 550.0, Eigen::Vector3d(100.0, -50.0, 20.0)); }

Eigen::VectorXd randomConfiguration(const Robot& robot, Rng& rng) {
  Eigen::VectorXd q(robot.numVariables());
  for (int j = 0; j < q.size(); ++j) q[j] = rng.uniform(robot.lowerBounds()[j], robot.upperBounds()[j]);
  return q;
}

TipGoal goalOf(const Robot& robot, const Eigen::VectorXd& q, GoalType type) {
  const Eigen::Isometry3d x = tipPose(robot, q);
  switch (type) {
    case GoalType::direction: return TipGoal::withDirection(x.translation(), x.linear().col(2));
    case GoalType::pose: return TipGoal::atPose(x);
    default: return TipGoal::atPosition(x.translation());
  }
}

// A soft term reading q and the tip (the terms' path with an angle goal).
class Pull final : public ResidualTerm {
 public:
  std::string name() const override { return "pull"; }
  int size() const override { return 2; }
  void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Eigen::Ref<Eigen::VectorXd> out) const override {
    out[0] = 0.5 * (q[0] - 0.2);
    out[1] = 1e-3 * tip.z();
  }
};

}  // namespace

TEST_CASE("goals: residual layout, weight and the goal accessors", "[solver][goals]") {
  const auto robot = std::make_shared<const Robot>(freePhiPaper());
  Rng rng(5);
  const Eigen::VectorXd q = randomConfiguration(*robot, rng);
  IkProblem p(robot, goalOf(*robot, q, GoalType::pose));
  CHECK(p.goal().type == GoalType::pose);
  CHECK(p.goalResiduals() == 12);
  CHECK(p.numResiduals() == 12);
  CHECK(p.angleWeight() == robot->totalLength());
  p.addTerm(std::make_shared<Pull>());
  CHECK(p.numResiduals() == 14);
  // setGoal changes the type and the residual count; the terms stay.
  p.setGoal(goalOf(*robot, q, GoalType::direction));
  CHECK(p.goalResiduals() == 6);
  CHECK(p.numResiduals() == 8);
  CHECK(p.terms().size() == 1);
  const IkProblem pos = p.withGoal(TipGoal::atPosition(Eigen::Vector3d(10, 20, 300)));
  CHECK(pos.numResiduals() == 5);
  CHECK(pos.target() == Eigen::Vector3d(10, 20, 300));
  CHECK(p.goalResiduals() == 6);  // withGoal leaves the original alone
  // withTarget moves the position and keeps the angular part and the weight.
  TipGoal weighted = goalOf(*robot, q, GoalType::pose);
  weighted.angle_weight = 42.0;
  p.setGoal(weighted);
  CHECK(p.angleWeight() == 42.0);
  const IkProblem moved = p.withTarget(Eigen::Vector3d(1, 2, 3));
  CHECK(moved.goal().type == GoalType::pose);
  CHECK(moved.goal().rotation == weighted.rotation);
  CHECK(moved.angleWeight() == 42.0);
  CHECK(moved.target() == Eigen::Vector3d(1, 2, 3));
  // A Vector3d target is a position goal.
  const IkProblem plain(robot, Eigen::Vector3d(0, 0, 300));
  CHECK(plain.goal().type == GoalType::position);
  CHECK(plain.numResiduals() == 3);
  CHECK(plain.angleError(q) == 0.0);
}

TEST_CASE("goals: invalid goals and angle tolerances are refused, naming the field", "[solver][goals]") {
  const auto robot = std::make_shared<const Robot>(freePhiPaper());
  auto fieldOf = [](auto f) -> std::string {
    try {
      f();
    } catch (const ParameterError& e) {
      return e.field();
    }
    return "";
  };
  TipGoal g = TipGoal::withDirection(Eigen::Vector3d(0, 0, 300), Eigen::Vector3d(0, 0, 2));
  CHECK(g.direction == Eigen::Vector3d(0, 0, 1));
  g.direction = Eigen::Vector3d(0, 0, 2);  // not unit
  CHECK(fieldOf([&] { IkProblem p(robot, g); }) == "direction");
  g = TipGoal::atPosition(Eigen::Vector3d(0, 0, 300));
  g.type = GoalType::pose;
  g.rotation(0, 0) = 2.0;
  CHECK(fieldOf([&] { IkProblem p(robot, g); }) == "rotation");
  g = TipGoal::atPose(Eigen::Vector3d(0, 0, 300), Eigen::Matrix3d::Identity());
  g.angle_weight = -1.0;
  CHECK(fieldOf([&] { IkProblem p(robot, g); }) == "angle_weight");
  g.angle_weight = 0.0;
  g.position.x() = NAN;
  CHECK(fieldOf([&] { IkProblem p(robot, g); }) == "target");
  IkProblem p(robot, TipGoal::atPosition(Eigen::Vector3d(0, 0, 300)));
  CHECK(fieldOf([&] { p.setGoal(g); }) == "target");
  CHECK(p.goal().type == GoalType::position);  // unchanged by the refused goal
  CHECK(fieldOf([&] { TipGoal::withDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()); }) == "direction");
  SolveOptions o;
  o.angle_tolerance_rad = -0.1;
  CHECK(fieldOf([&] { o.validate(*robot); }) == "SolveOptions::angle_tolerance_rad");
  o.angle_tolerance_rad = NAN;
  CHECK(fieldOf([&] { o.validate(*robot); }) == "SolveOptions::angle_tolerance_rad");
  o.angle_tolerance_rad = 7.0;
  CHECK(fieldOf([&] { o.validate(*robot); }) == "SolveOptions::angle_tolerance_rad");
  o.angle_tolerance_rad = 0.0;
  CHECK(fieldOf([&] { o.validate(*robot); }).empty());
}

TEST_CASE("goals: the angle residual has norm 2 w sin(a / 2)", "[solver][goals]") {
  const Robot robot = extensible3();
  Rng rng(11);
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd qg = randomConfiguration(robot, rng), q = randomConfiguration(robot, rng);
    for (GoalType type : {GoalType::direction, GoalType::pose}) {
      const IkProblem p(robot, goalOf(robot, qg, type));
      auto ws = p.makeWorkspace();
      const Eigen::Vector3d tip = p.residuals(q, ws);
      const Eigen::Isometry3d x = tipPose(robot, q);
      CHECK((tip - x.translation()).norm() <= 1e-9);
      const double a = angleError(p.goal(), x.linear());
      CHECK(p.angleError(q) == Approx(a).margin(1e-12));
      const double norm = ws.residuals.segment(3, p.goalResiduals() - 3).norm();
      CHECK(norm == Approx(2.0 * p.angleWeight() * std::sin(0.5 * a)).epsilon(1e-9).margin(1e-9));
      // The objective is half the squared residual vector, and evaluate() reports both errors.
      double e2;
      const double f = p.objective(q, ws, &e2);
      CHECK(f == Approx(0.5 * ws.residuals.squaredNorm()).epsilon(1e-12));
      CHECK(e2 == Approx((p.target() - x.translation()).squaredNorm()).epsilon(1e-12));
      const Evaluation e = p.evaluate(q, ws);
      CHECK(e.angle_error_rad == Approx(a).margin(1e-12));
      CHECK((e.tip_rotation - x.linear()).cwiseAbs().maxCoeff() <= 1e-12);
      CHECK(e.objective == Approx(f).epsilon(1e-12));
    }
  }
}

TEST_CASE("goals: the analytic goal Jacobian equals finite differences", "[solver][goals]") {
  for (const Robot& robot : {freePhiPaper(), extensible3()}) {
    Rng rng(21);
    for (int i = 0; i < 20; ++i) {
      const Eigen::VectorXd qg = randomConfiguration(robot, rng);
      // Strictly inside the bounds, so central differences stay within them.
      const Eigen::VectorXd q = 0.9 * randomConfiguration(robot, rng) +
                                0.1 * (0.5 * (robot.lowerBounds() + robot.upperBounds()));
      for (GoalType type : {GoalType::direction, GoalType::pose}) {
        for (int with_term = 0; with_term < 2; ++with_term) {
          IkProblem p(robot, goalOf(robot, qg, type));
          if (with_term) p.addTerm(std::make_shared<Pull>());
          SolveOptions o;
          SearchContext s(p, o);
          Eigen::VectorXd r;
          Eigen::MatrixXd jac;
          REQUIRE(s.residualsAndJacobian(q, r, jac));
          REQUIRE(jac.rows() == p.numResiduals());
          auto ws = p.makeWorkspace();
          p.residuals(q, ws);
          CHECK(r == ws.residuals);
          const int g = p.goalResiduals();
          for (int j = 0; j < robot.numVariables(); ++j) {
            const double h = 1e-6 * std::max(1.0, std::abs(q[j]));
            Eigen::VectorXd qp = q, qm = q;
            qp[j] += h;
            qm[j] -= h;
            p.residuals(qp, ws);
            const Eigen::VectorXd rp = ws.residuals;
            p.residuals(qm, ws);
            const Eigen::VectorXd fd = (rp - ws.residuals) / (2 * h);
            INFO(robot.name() << " " << toString(type) << " variable " << j);
            // Residuals of a few hundred mm: central differences good to about 1e-6 of them.
            CHECK((jac.col(j).head(g) - fd.head(g)).norm() <= 1e-5 * std::max(1.0, fd.head(g).norm()));
          }
        }
      }
    }
  }
}

// The compact pair for Gauss-Newton methods: the same normal equations as the full J and r
// (rounding apart), 6 goal rows for a pose goal, J and r themselves for the other goals.
TEST_CASE("goals: the compact Jacobian gives the full normal equations", "[solver][goals]") {
  for (const Robot& robot : {freePhiPaper(), extensible3()}) {
    Rng rng(23);
    for (int i = 0; i < 20; ++i) {
      const Eigen::VectorXd qg = randomConfiguration(robot, rng), q = randomConfiguration(robot, rng);
      for (GoalType type : {GoalType::position, GoalType::direction, GoalType::pose}) {
        for (int with_term = 0; with_term < 2; ++with_term) {
          IkProblem p(robot, goalOf(robot, qg, type));
          if (with_term) p.addTerm(std::make_shared<Pull>());
          SolveOptions o;
          SearchContext full(p, o), compact(p, o);
          Eigen::VectorXd r, r2, rc;
          Eigen::MatrixXd jac, jc;
          REQUIRE(full.residualsAndJacobian(q, r, jac));
          REQUIRE(compact.residualsAndJacobian(q, r2, jc, &rc));
          INFO(robot.name() << " " << toString(type) << " term " << with_term);
          CHECK(r2 == r);  // the residuals themselves are not compacted
          const int rows = p.numResiduals() - (type == GoalType::pose ? 6 : 0);
          REQUIRE(jc.rows() == rows);
          REQUIRE(rc.size() == rows);
          if (type != GoalType::pose) {
            CHECK(jc == jac);
            CHECK(rc == r);
            continue;
          }
          const Eigen::MatrixXd h = jac.transpose() * jac, hc = jc.transpose() * jc;
          const Eigen::VectorXd g = jac.transpose() * r, gc = jc.transpose() * rc;
          CHECK((hc - h).cwiseAbs().maxCoeff() <= 1e-10 * h.cwiseAbs().maxCoeff());
          CHECK((gc - g).cwiseAbs().maxCoeff() <= 1e-10 * std::max(1.0, g.cwiseAbs().maxCoeff()));
        }
      }
    }
  }
}

TEST_CASE("goals: batched objectives equal the single objective for angle goals", "[solver][goals][batch]") {
  const Robot robot = extensible3();
  Rng rng(8);
  const Eigen::VectorXd qg = randomConfiguration(robot, rng);
  for (GoalType type : {GoalType::direction, GoalType::pose}) {
    for (int with_term = 0; with_term < 2; ++with_term) {
      IkProblem p(robot, goalOf(robot, qg, type));
      if (with_term) p.addTerm(std::make_shared<Pull>());
      auto ws = p.makeWorkspace();
      for (int n : {1, 7, 33}) {
        Eigen::MatrixXd q(robot.numVariables(), n);
        for (int i = 0; i < n; ++i) q.col(i) = randomConfiguration(robot, rng);
        Eigen::VectorXd f(n), e2(n);
        p.objectives(q, ws, f, e2);
        for (int i = 0; i < n; ++i) {
          double e2_single;
          const double f_single = p.objective(q.col(i), ws, &e2_single);
          CHECK(f[i] == f_single);  // the same operations: the same bits
          CHECK(e2[i] == e2_single);
        }
      }
    }
  }
}

TEST_CASE("goals: a position goal as TipGoal solves bit for bit as a Vector3d target", "[solver][goals]") {
  const auto robot = std::make_shared<const Robot>(dcmSCdcr());
  const Eigen::Vector3d target(60, 60, 270);
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      const auto solver = makeSolver(name);
      SolveOptions o;
      o.iterations = 20;
      o.seed = 3;
      const SolveResult a = solver->solve(IkProblem(robot, target), o);
      const SolveResult b = solver->solve(IkProblem(robot, TipGoal::atPosition(target)), o);
      CHECK(a.q == b.q);
      CHECK(a.history == b.history);
      CHECK(a.evaluations == b.evaluations);
      CHECK(a.angle_error_rad == 0.0);
      CHECK(a.goal_type == GoalType::position);
      CHECK((a.tip_rotation - tipPose(*robot, a.q).linear()).cwiseAbs().maxCoeff() <= 1e-12);
    }
  }
}

TEST_CASE("goals: every solver handles direction and pose goals", "[solver][goals]") {
  const auto robot = std::make_shared<const Robot>(freePhiPaper());
  Rng rng(13);
  const Eigen::VectorXd qg = randomConfiguration(*robot, rng);
  for (GoalType type : {GoalType::direction, GoalType::pose}) {
    const IkProblem problem(robot, goalOf(*robot, qg, type));
    auto ws = problem.makeWorkspace();
    const double f_straight = problem.objective(robot->straightConfiguration(), ws);
    for (const auto& name : solverNames()) {
      DYNAMIC_SECTION(name << " " << toString(type)) {
        const auto solver = makeSolver(name);
        SolveOptions o;
        o.seed = 4;
        const SolveResult r = solver->solve(problem, o);
        INFO(r.report() << " " << r.message);
        CHECK(robot->withinBounds(r.q));
        CHECK(r.goal_type == type);
        const Eigen::Isometry3d x = tipPose(*robot, r.q);
        CHECK((r.tip - x.translation()).norm() <= 1e-9);
        CHECK((r.tip_rotation - x.linear()).cwiseAbs().maxCoeff() <= 1e-12);
        CHECK(r.angle_error_rad == Approx(angleError(problem.goal(), x.linear())).margin(1e-12));
        CHECK(r.converged() == (r.error_mm <= o.tolerance_mm && r.angle_error_rad <= o.angle_tolerance_rad));
        // The search improved on the straight robot and on its own start.
        CHECK(r.objective < f_straight);
        CHECK(r.history.back() < r.history.front());
        // Deterministic per seed.
        const SolveResult again = solver->solve(problem, o);
        CHECK(again.q == r.q);
        CHECK(again.evaluations == r.evaluations);
        if (name == "pso_lm" || name == "lm") CHECK(r.converged());
      }
    }
  }
}

TEST_CASE("goals: success needs both tolerances", "[solver][goals]") {
  const auto robot = std::make_shared<const Robot>(freePhiPaper());
  // Straight up to full length, so the only way to reach it points along +z: a direction along
  // +x cannot be had at that position. A tiny weight lets the position win.
  TipGoal g = TipGoal::withDirection(Eigen::Vector3d(0, 0, robot->totalLength()), Eigen::Vector3d::UnitX());
  g.angle_weight = 1e-9;
  SolveOptions o;
  o.stop_at_tolerance = true;
  const SolveResult r = PsoLmSolver().solve(IkProblem(robot, g), o);
  INFO(r.report() << " " << r.message);
  CHECK(r.error_mm <= o.tolerance_mm);
  CHECK(r.angle_error_rad > 1.5);
  CHECK_FALSE(r.converged());
  CHECK_THAT(r.message, Catch::Contains("angle error"));
  CHECK_THAT(r.report(), Catch::Contains("angle"));
  // A loose angle tolerance accepts the same kind of result.
  o.angle_tolerance_rad = 2.0 * kPi;
  CHECK(PsoLmSolver().solve(IkProblem(robot, g), o).converged());
}

TEST_CASE("goals: LM and pso_lm reach random 6-DoF and 5-DoF targets to 1e-6 mm and 1e-6 rad", "[solver][goals][pso_lm][lm]") {
  struct Case {
    Robot robot;
    GoalType type;
  };
  const std::vector<Case> cases = {{freePhiPaper(), GoalType::pose},
                                   {extensible3(), GoalType::pose},
                                   {extensible3(), GoalType::direction}};
  for (const auto& c : cases) {
    const auto robot = std::make_shared<const Robot>(c.robot);
    for (const std::string name : {"pso_lm", "lm"}) {
      const auto solver = makeSolver(name);
      Rng rng(77);
      const int n = 50;
      int converged = 0;
      double worst_mm = 0.0, worst_rad = 0.0;
      for (int i = 0; i < n; ++i) {
        const IkProblem p(robot, goalOf(*robot, randomConfiguration(*robot, rng), c.type));
        SolveOptions o;
        o.seed = static_cast<std::uint64_t>(i + 1);
        o.tolerance_mm = 1e-6;
        o.angle_tolerance_rad = 1e-6;
        o.stop_at_tolerance = true;
        const SolveResult r = solver->solve(p, o);
        CHECK(robot->withinBounds(r.q));
        converged += r.converged();
        if (r.converged()) {
          worst_mm = std::max(worst_mm, r.error_mm);
          worst_rad = std::max(worst_rad, r.angle_error_rad);
        }
      }
      WARN(name << " on " << robot->name() << " " << toString(c.type) << ": " << converged << " of " << n
                << " converged (worst converged: " << worst_mm << " mm, " << worst_rad << " rad)");
      CHECK(converged >= (name == "pso_lm" ? n - 1 : n * 9 / 10));
    }
  }
}

TEST_CASE("goals: solveBatch takes goals and equals the single solves on 1 and 2 threads", "[solver][goals][batch][threads]") {
  const auto robot = std::make_shared<const Robot>(freePhiPaper());
  Rng rng(31);
  std::vector<TipGoal> goals;
  for (int i = 0; i < 6; ++i)
    goals.push_back(goalOf(*robot, randomConfiguration(*robot, rng), i % 2 ? GoalType::pose : GoalType::direction));
  const IkProblem base(robot, Eigen::Vector3d(0, 0, 300));
  SolveOptions o;
  o.stop_at_tolerance = true;
  const PsoLmSolver solver;
  const auto one = solveBatch(solver, base, goals, o, 1);
  const auto two = solveBatch(solver, base, goals, o, 2);
  REQUIRE(one.size() == goals.size());
  for (std::size_t i = 0; i < goals.size(); ++i) {
    SolveOptions oi = o;
    oi.seed = batchSeed(o.seed, i);
    const SolveResult single = solver.solve(base.withGoal(goals[i]), oi);
    CHECK(one[i].q == single.q);
    CHECK(two[i].q == single.q);
    CHECK(one[i].goal_type == goals[i].type);
    CHECK(one[i].converged());
  }
  goals[3].direction = Eigen::Vector3d(1, 1, 0);
  goals[3].type = GoalType::direction;
  try {
    solveBatch(solver, base, goals, o, 2);
    FAIL("a bad goal was accepted");
  } catch (const ParameterError& e) {
    CHECK(e.field() == "direction");
    CHECK_THAT(e.message(), Catch::Contains("entry 3"));
  }
}

TEST_CASE("goals: solveCollisionAware solves pose goals among obstacles", "[solver][goals][collision]") {
  Robot r0 = freePhiPaper();
  std::vector<Section> s = r0.sections();
  for (auto& x : s) x.radius = 3.0;
  const auto robot = std::make_shared<const Robot>(Robot(s, "free_phi_tube"));
  Rng rng(41);
  const auto world = std::make_shared<CollisionWorld>(std::vector<Obstacle>{Obstacle::sphere(Eigen::Vector3d(150, 150, 100), 30)});
  const auto checker = std::make_shared<CollisionChecker>(robot, world);
  int successes = 0;
  for (int i = 0; i < 5; ++i) {
    Eigen::VectorXd qg = randomConfiguration(*robot, rng);
    auto scratch = checker->makeScratch();
    while (checker->clearance(qg, scratch) <= 1.0) qg = randomConfiguration(*robot, rng);
    const IkProblem p(robot, goalOf(*robot, qg, GoalType::pose));
    SolveOptions o;
    o.stop_at_tolerance = true;
    o.seed = static_cast<std::uint64_t>(i + 1);
    const CollisionAwareResult r = solveCollisionAware(PsoLmSolver(), p, checker, o);
    INFO(r.ik.report() << " " << r.ik.message);
    successes += r.success();
    if (r.success()) {
      CHECK(r.ik.angle_error_rad <= o.angle_tolerance_rad);
      CHECK(r.clearance_mm > 0.0);
    }
  }
  CHECK(successes >= 4);
}
