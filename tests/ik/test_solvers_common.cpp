// Behaviour every solver shares, run for every name the factory knows, so a new solver is
// covered as soon as it is registered.
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "arcik/errors.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"

using namespace arcik;

namespace {

const Eigen::Vector3d kPaperTarget(60, 60, 270);

// Records every configuration the solver evaluates (single-threaded use only).
class Recorder : public ResidualTerm {
 public:
  explicit Recorder(std::vector<Eigen::VectorXd>* seen) : seen_(seen) {}
  std::string name() const override { return "recorder"; }
  int size() const override { return 1; }
  void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d&, Eigen::Ref<Eigen::VectorXd> out) const override {
    seen_->push_back(q);
    out[0] = 0.0;
  }

 private:
  std::vector<Eigen::VectorXd>* seen_;
};

}  // namespace

TEST_CASE("every solver reaches the paper's target within the bounds", "[solver]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      const auto solver = makeSolver(name);
      CHECK(solver->name() == name);
      double best = std::numeric_limits<double>::infinity();
      for (std::uint64_t seed : {1u, 2u, 3u}) {
        SolveOptions o;
        o.seed = seed;
        const SolveResult r = solver->solve(problem, o);
        INFO(r.report());
        best = std::min(best, r.error_mm);
        CHECK(problem.robot().withinBounds(r.q));
        CHECK((tipPosition(problem.robot(), r.q) - r.tip).norm() < 1e-12);
        CHECK(r.error_mm == Approx((r.tip - kPaperTarget).norm()).margin(1e-12));
        CHECK(r.objective == Approx(0.5 * r.error_mm * r.error_mm).margin(1e-15));
        CHECK(r.evaluations > 0);
        CHECK(r.history.size() == static_cast<std::size_t>(r.iterations) + 1);
        for (std::size_t i = 1; i < r.history.size(); ++i) CHECK(r.history[i] <= r.history[i - 1]);
        CHECK(r.history.back() == Approx(r.objective).margin(1e-15));
        CHECK(r.converged() == (r.error_mm <= o.tolerance_mm));
      }
      // ABC in Karaboga's form does not get below 0.5 mm within the paper's budget on this
      // target (median 1.95 mm over 50 seeds; pagmo's bee_colony: 2.96 mm): see
      // test_abc_aco.cpp and docs/solvers.md. Every other solver must, in the best of 3 seeds:
      // single solves end in local minima for 0.4 % (ACO) to 1.8 % (GA) of 10,000 seeds, so at
      // least one of 3 seeds did in 8.6 % of windows; the best of 3 never missed (3,333 windows).
      if (name != "abc") CHECK(best < 0.5);
    }
  }
}

TEST_CASE("every evaluated configuration lies within the bounds", "[solver]") {
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      std::vector<Eigen::VectorXd> seen;
      IkProblem problem(dcmSCdcr(), Eigen::Vector3d(200, -150, 60));  // pushes towards the bounds
      problem.addTerm(std::make_shared<Recorder>(&seen));
      SolveOptions o;
      o.iterations = 30;
      makeSolver(name)->solve(problem, o);
      REQUIRE(!seen.empty());
      for (const auto& q : seen) REQUIRE(problem.robot().withinBounds(q));
    }
  }
}

TEST_CASE("same seed gives bit-identical results, another seed another", "[solver]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      const auto solver = makeSolver(name);
      SolveOptions o;
      o.seed = 42;
      const SolveResult a = solver->solve(problem, o), b = solver->solve(problem, o);
      CHECK(a.q == b.q);
      CHECK(a.history == b.history);
      CHECK(a.evaluations == b.evaluations);
      o.seed = 43;
      const SolveResult c = solver->solve(problem, o);
      CHECK(c.q != a.q);
    }
  }
}

TEST_CASE("an unreachable target is an outcome with the best residual", "[solver]") {
  const IkProblem problem(dcmSCdcr(), Eigen::Vector3d(0, 0, 1000));
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      // The paper's budget (80 iterations): over 10,000 seeds every solver ended within 3.2 mm
      // of the optimum there but BA once (6.9 mm). (With 20 iterations ABC, BA and GA ended
      // beyond 645 mm for 13-35 % of seeds: a check at that budget passed or failed with the seed.)
      SolveOptions o;
      const SolveResult r = makeSolver(name)->solve(problem, o);
      CHECK(r.status == SolveStatus::BudgetExhausted);
      CHECK(!r.converged());
      CHECK(std::isfinite(r.error_mm));
      // The straight robot (640 mm away) is the closest pose.
      CHECK(r.error_mm >= 640.0 - 1e-9);
      CHECK(r.error_mm < 645.0);
      CHECK_THAT(r.message, Catch::Contains("best residual"));
    }
  }
}

TEST_CASE("budget, time limit and cancellation stop every solver", "[solver]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      const auto solver = makeSolver(name);
      SolveOptions o;
      o.tolerance_mm = 0.0;  // nothing converges: the stop conditions must end the run
      o.max_evaluations = 57;
      // Out of reach (|target| = 424 mm, the robot is 360 mm long: at least 64 mm away). On a
      // reachable target LM and the hybrid land exactly on it (error 0 <= 0, converged) within
      // 57 evaluations for 3 % and 0.7 % of seeds.
      const IkProblem far(dcmSCdcr(), Eigen::Vector3d(300, 0, 300));
      SolveResult r = solver->solve(far, o);
      CHECK(r.evaluations <= 57);
      CHECK(r.error_mm >= 64.0 - 1e-9);
      CHECK(r.status == SolveStatus::BudgetExhausted);
      CHECK_THAT(r.message, Catch::Contains("evaluation cap"));

      o.max_evaluations = 0;
      o.time_limit_ms = 1e-9;
      r = solver->solve(problem, o);
      CHECK(r.status == SolveStatus::TimeLimit);
      CHECK(r.evaluations <= 1);

      o.time_limit_ms = 0;
      int calls = 0;
      o.callback = [&](const IterationInfo& info) {
        CHECK(info.iteration == calls);
        CHECK(std::isfinite(info.best_error_mm));
        return ++calls < 3;
      };
      r = solver->solve(problem, o);
      CHECK(r.status == SolveStatus::Cancelled);
      CHECK(calls == 3);
      CHECK(r.iterations == 2);
      CHECK(problem.robot().withinBounds(r.q));
    }
  }
}

TEST_CASE("a stop request ends every solver promptly with the best so far", "[solver][threads]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      const auto solver = makeSolver(name);
      std::atomic<bool> stop{true};
      SolveOptions o;
      o.tolerance_mm = 0.0;
      o.seed = 2;
      o.stop = &stop;
      // Set before the solve: nothing beyond the first check (evaluation 0 or the first batch).
      SolveResult r = solver->solve(problem, o);
      CHECK(r.status == SolveStatus::Cancelled);
      CHECK_THAT(r.message, Catch::Contains("stopped on request"));
      CHECK(r.evaluations <= o.population);
      CHECK(problem.robot().withinBounds(r.q));
      CHECK(std::isfinite(r.error_mm));

      // Set from another thread during a long solve (of a target out of reach, so that nothing
      // converges first): it ends long before its budget, with the best so far.
      const IkProblem far(dcmSCdcr(), Eigen::Vector3d(300, 0, 300));
      stop = false;
      o.iterations = 1000000;
      std::thread setter([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        stop = true;
      });
      r = solver->solve(far, o);
      setter.join();
      CHECK(r.status == SolveStatus::Cancelled);
      CHECK(r.iterations < o.iterations);
      CHECK(far.robot().withinBounds(r.q));
      CHECK(r.error_mm < (far.target() - tipPosition(far.robot(), far.robot().straightConfiguration())).norm());
    }
  }
}

TEST_CASE("stop_at_tolerance ends the search early", "[solver]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      SolveOptions o;
      o.tolerance_mm = 1.0;
      o.stop_at_tolerance = true;
      // ABC needs more than 1000 iterations to reach 1 mm for 1.8 % of seeds, none of 10,000 more
      // than 4000 (median 214); the others stop within a few dozen.
      o.iterations = 4000;
      const SolveResult r = makeSolver(name)->solve(problem, o);
      CHECK(r.converged());
      CHECK(r.error_mm <= 1.0);
      CHECK(r.iterations < 4000);
    }
  }
}

TEST_CASE("one solver object serves two threads at once", "[solver][threads]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      const auto solver = makeSolver(name);
      std::vector<SolveResult> sequential, parallel(8);
      for (int i = 0; i < 8; ++i) {
        SolveOptions o;
        o.seed = static_cast<std::uint64_t>(100 + i);
        sequential.push_back(solver->solve(problem, o));
      }
      auto work = [&](int first) {
        for (int i = first; i < 8; i += 2) {
          SolveOptions o;
          o.seed = static_cast<std::uint64_t>(100 + i);
          parallel[static_cast<std::size_t>(i)] = solver->solve(problem, o);
        }
      };
      std::thread t0(work, 0), t1(work, 1);
      t0.join();
      t1.join();
      for (int i = 0; i < 8; ++i) CHECK(parallel[static_cast<std::size_t>(i)].q == sequential[static_cast<std::size_t>(i)].q);
    }
  }
}

TEST_CASE("invalid options and names throw typed errors naming the field", "[solver]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  const auto solver = makeSolver("pso");
  auto field_of = [&](SolveOptions o) -> std::string {
    try {
      solver->solve(problem, o);
    } catch (const ParameterError& e) {
      return e.field();
    }
    return "";
  };
  SolveOptions o;
  o.population = 1;
  CHECK(field_of(o) == "SolveOptions::population");
  o = {};
  o.iterations = 0;
  CHECK(field_of(o) == "SolveOptions::iterations");
  o = {};
  o.max_evaluations = -1;
  CHECK(field_of(o) == "SolveOptions::max_evaluations");
  o = {};
  o.time_limit_ms = NAN;
  CHECK(field_of(o) == "SolveOptions::time_limit_ms");
  o = {};
  o.tolerance_mm = -1;
  CHECK(field_of(o) == "SolveOptions::tolerance_mm");
  o = {};
  o.initial_guess = Eigen::VectorXd::Zero(3);
  CHECK(field_of(o) == "SolveOptions::initial_guess");
  o.initial_guess = Eigen::VectorXd::Constant(4, INFINITY);
  CHECK(field_of(o) == "SolveOptions::initial_guess");

  CHECK_THROWS_AS(IkProblem(dcmSCdcr(), Eigen::Vector3d(NAN, 0, 0)), ParameterError);
  CHECK_THROWS_AS(problem.withTarget(Eigen::Vector3d(0, INFINITY, 0)), ParameterError);
  try {
    makeSolver("simulated_annealing");
    FAIL("no exception");
  } catch (const ParameterError& e) {
    CHECK(e.field() == "solver");
    CHECK_THAT(e.what(), Catch::Contains("known solvers: ") && Catch::Contains("pso"));
  }
  CHECK(makeSolver("PSO")->name() == "pso");
}

TEST_CASE("an initial guess that already solves the problem is kept", "[solver]") {
  const Robot robot = dcmSCdcr();
  Eigen::VectorXd q(4);
  q << 0.3, -0.4, 0.5, 0.2;
  const IkProblem problem(robot, tipPosition(robot, q));
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      SolveOptions o;
      o.initial_guess = q;
      o.iterations = 3;
      const SolveResult r = makeSolver(name)->solve(problem, o);
      CHECK(r.error_mm < 1e-9);
      CHECK(r.converged());
    }
  }
}
