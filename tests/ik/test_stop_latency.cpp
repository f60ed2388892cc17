// Stop requests, time limits and the evaluation count on robots of many sections, where one
// evaluation with the collision penalty costs milliseconds (docs/errors.md E20-E22).
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <thread>

#include "arcik/cost/collision_penalty.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/model/presets.hpp"
#include "arcik/planning/motion_planner.hpp"

using namespace arcik;

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// The latency bounds are the contract of an optimised build. Debug and sanitizer builds run the
// same code several times slower, so their bounds are scaled; and on a loaded machine one attempt
// may be preempted, so each bound must hold in one of kAttempts attempts (a systematic delay
// fails all of them).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || !defined(NDEBUG)
constexpr double kSlack = 10.0;
#else
constexpr double kSlack = 1.0;
#endif
constexpr int kAttempts = 3;

// n sections of 3 mm (bending and bending-plane angles free), two spheres beside the tube, the
// target out of reach so that no solver converges first.
struct LongRobot {
  int sections;
  int capsules_per_section;
  bool self_collision;
};

IkProblem longProblem(const LongRobot& spec) {
  std::vector<Section> secs(static_cast<std::size_t>(spec.sections));
  for (auto& s : secs) {
    s.length = 3.0;
    s.radius = 0.5;
    s.theta_min = -0.5;
    s.theta_max = 0.5;
    s.phi_free = true;
  }
  const auto robot = std::make_shared<const Robot>(secs, "long");
  const double l = robot->totalLength();
  const auto world = std::make_shared<CollisionWorld>(std::vector<Obstacle>{
      Obstacle::sphere(Eigen::Vector3d(20, 0, 0.5 * l), 10), Obstacle::sphere(Eigen::Vector3d(-20, 0, 0.3 * l), 10)});
  CollisionOptions co;
  co.capsules_per_section = spec.capsules_per_section;
  co.self_collision = spec.self_collision;
  IkProblem p(robot, Eigen::Vector3d(2 * l, 0, 0));  // the checker's robot: planToTarget checks identity
  p.addTerm(std::make_shared<CollisionPenalty>(std::make_shared<CollisionChecker>(robot, world, co)));
  return p;
}

// One evaluation: about 3 ms (100 sections, 314,821 self pairs), 3 ms (400 sections), 0.5 ms
// (1000 sections, 2000 variables) on the development machine.
const LongRobot kLongRobots[] = {{100, 8, true}, {400, 2, true}, {1000, 2, false}};

// Counts every evaluation of its residual (thread-safe: an atomic counter).
class CountingTerm final : public ResidualTerm {
 public:
  explicit CountingTerm(std::atomic<long long>* calls) : calls_(calls) {}
  std::string name() const override { return "counting"; }
  int size() const override { return 1; }
  void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d&, Eigen::Ref<Eigen::VectorXd> out) const override {
    ++*calls_;
    out[0] = 0.1 * q[0];
  }

 private:
  std::atomic<long long>* calls_;
};

}  // namespace

TEST_CASE("E20 long robots with the collision penalty stop within 2x the time limit + 50 ms", "[stop][solver]") {
  for (const auto& spec : kLongRobots) {
    const IkProblem problem = longProblem(spec);
    for (const auto& name : solverNames()) {
      DYNAMIC_SECTION(spec.sections << " sections, " << name) {
        SolveOptions o;
        o.iterations = 1000000;
        o.tolerance_mm = 0.0;
        o.time_limit_ms = 100.0;
        const double bound = kSlack * (2 * o.time_limit_ms + 50.0);
        double best_ms = kInfinity;
        for (int attempt = 0; attempt < kAttempts && best_ms > bound; ++attempt) {
          const auto t0 = Clock::now();
          const SolveResult r = makeSolver(name)->solve(problem, o);
          best_ms = std::min(best_ms, msSince(t0));
          INFO(r.report());
          CHECK(r.status == SolveStatus::TimeLimit);
          CHECK(r.evaluations > 0);
          CHECK(problem.robot().withinBounds(r.q));
        }
        CHECK(best_ms <= bound);
      }
    }
  }
}

TEST_CASE("E20 a stop flag set from another thread is honoured within 50 ms on long robots", "[stop][solver][threads]") {
  for (const auto& spec : kLongRobots) {
    const IkProblem problem = longProblem(spec);
    for (const auto& name : solverNames()) {
      DYNAMIC_SECTION(spec.sections << " sections, " << name) {
        const double bound = kSlack * 50.0;
        double best_ms = kInfinity;
        for (int attempt = 0; attempt < kAttempts && best_ms > bound; ++attempt) {
          std::atomic<bool> stop{false};
          SolveOptions o;
          o.iterations = 1000000;
          o.tolerance_mm = 0.0;
          o.stop = &stop;
          Clock::time_point set_at;
          std::thread setter([&] {
            std::this_thread::sleep_for(std::chrono::milliseconds(40));
            set_at = Clock::now();
            stop = true;
          });
          const SolveResult r = makeSolver(name)->solve(problem, o);
          const auto returned = Clock::now();
          setter.join();
          INFO(r.report());
          CHECK(r.status == SolveStatus::Cancelled);
          best_ms = std::min(best_ms, std::chrono::duration<double, std::milli>(returned - set_at).count());
        }
        CHECK(best_ms <= bound);
      }
    }
  }
}

TEST_CASE("E21 evaluations are the real evaluations of the terms; the cap is never exceeded", "[stop][solver]") {
  std::atomic<long long> calls{0};
  IkProblem problem(dcmSCdcr(), Eigen::Vector3d(60, 60, 270));
  problem.addTerm(std::make_shared<CountingTerm>(&calls));
  const long long n = problem.robot().numVariables();
  for (const auto& name : solverNames()) {
    DYNAMIC_SECTION(name) {
      const auto solver = makeSolver(name);
      // lm and pso_lm count an analytic position Jacobian as the n residuals it replaces: n
      // evaluations per Jacobian that call no term.
      const bool jacobians = name == "lm" || name == "pso_lm";
      auto termCallsMatch = [&](const SolveResult& res) {
        if (!jacobians) return calls == res.evaluations + 1;
        const long long uncalled = res.evaluations + 1 - calls;
        return uncalled >= 0 && uncalled % n == 0;
      };
      SolveOptions o;
      o.iterations = 30;
      o.tolerance_mm = 0.0;  // no convergence check re-evaluates the terms at a new best
      calls = 0;
      SolveResult r = solver->solve(problem, o);
      INFO(r.report());
      // Every counted evaluation called the term once (but the Jacobians' analytic part), and so
      // did the report of the best.
      CHECK(termCallsMatch(r));
      CHECK(r.evaluations > o.iterations);

      for (const long long cap : {1LL, 7LL, 97LL, 1000LL}) {
        o.max_evaluations = cap;
        calls = 0;
        r = solver->solve(problem, o);
        INFO("cap " << cap << ": " << r.report());
        CHECK(termCallsMatch(r));
        CHECK(r.evaluations <= cap);
        // lm and pso_lm stop before a residual with its Jacobian (1 + n) that the cap cannot pay.
        if (r.status == SolveStatus::BudgetExhausted && r.message.find("evaluation cap") != std::string::npos)
          CHECK(r.evaluations > cap - (jacobians ? 1 + n : 1));
      }
    }
  }
  // One LM run: the start (1 evaluation, 1 term call), then whole Jacobians, each 1 + 2n
  // evaluations (r(q) with the analytic position Jacobian as 1 + n, n difference columns of the
  // term) and 1 + n term calls; and the report of the best.
  const auto lm = makeSolver("lm");
  SolveOptions o;
  o.iterations = 1;
  o.tolerance_mm = 0.0;
  calls = 0;
  const SolveResult r = lm->solve(problem, o);
  CHECK(r.evaluations % (1 + 2 * n) == 1);
  const long long steps = r.evaluations / (1 + 2 * n);
  CHECK(steps > 0);
  CHECK(calls == 1 + steps * (1 + n) + 1);
}

TEST_CASE("E22 time limits at the extremes mean what they say", "[stop][solver][planning]") {
  const IkProblem problem(dcmSCdcr(), Eigen::Vector3d(300, 0, 300));  // out of reach
  SECTION("solvers: huge limits are no limit, the smallest positive stops at once") {
    for (const auto& name : solverNames()) {
      DYNAMIC_SECTION(name) {
        const auto solver = makeSolver(name);
        SolveOptions o;
        o.iterations = 5;
        o.tolerance_mm = 0.0;
        for (const double huge : {1e18, 1e308, DBL_MAX}) {
          o.time_limit_ms = huge;
          const SolveResult r = solver->solve(problem, o);
          INFO(huge << ": " << r.report());
          CHECK(r.status == SolveStatus::BudgetExhausted);
          CHECK(r.iterations == 5);
        }
        for (const double tiny : {std::numeric_limits<double>::denorm_min(), DBL_MIN, 1e-300}) {
          o.iterations = 1000000;
          o.time_limit_ms = tiny;
          const auto t0 = Clock::now();
          const SolveResult r = solver->solve(problem, o);
          INFO(tiny << ": " << r.report());
          CHECK(r.status == SolveStatus::TimeLimit);
          CHECK(msSince(t0) < kSlack * 50.0);
          CHECK(problem.robot().withinBounds(r.q));
        }
      }
    }
  }
  SECTION("planner: huge limits plan to the goal, the smallest positive times out at once") {
    const auto checker = std::make_shared<CollisionChecker>(
        dcmSCdcr(5.0), std::make_shared<CollisionWorld>(std::vector<Obstacle>{Obstacle::sphere({30, 0, 180}, 20)}));
    const auto ik = std::shared_ptr<const Solver>(makeSolver("pso_lm"));
    IkProblem target(checker->robotPtr(), Eigen::Vector3d(40, 100, 180));
    target.addTerm(std::make_shared<CollisionPenalty>(checker));
    for (const double huge : {1e18, 1e308, DBL_MAX}) {
      PlannerOptions po;
      po.time_limit_s = huge;
      const MotionPlanner mp(checker, po);
      CHECK(mp.timeLimitS() == PlannerOptions::kMaxTimeLimitS);
      const PlanResult r = mp.planToTarget(checker->robot().straightConfiguration(), target, ik);
      INFO(huge << ": " << r.message);
      CHECK(r.status == PlanStatus::Exact);
      // An unreachable goal: the diagnosis solve after the failed sampling takes a finite limit.
      po.goal.max_attempts = 2;
      const MotionPlanner few(checker, po);
      IkProblem inside(checker->robotPtr(), Eigen::Vector3d(30, 0, 180));
      inside.addTerm(std::make_shared<CollisionPenalty>(checker));
      CHECK(few.planToTarget(checker->robot().straightConfiguration(), inside, ik).status == PlanStatus::InvalidGoal);
    }
    for (const double tiny : {std::numeric_limits<double>::denorm_min(), DBL_MIN}) {
      PlannerOptions po;
      po.time_limit_s = tiny;
      const MotionPlanner mp(checker, po);
      const PlanResult r = mp.planToTarget(checker->robot().straightConfiguration(), target, ik);
      INFO(tiny << ": " << r.message);
      CHECK(r.status != PlanStatus::Exact);
      CHECK(r.planning_time_s < 0.5);
    }
  }
}

TEST_CASE("E20 a stop request ends motion checks and planning of a long robot promptly", "[stop][planning][threads]") {
  const IkProblem problem = longProblem({100, 8, true});
  const auto& term = static_cast<const CollisionPenalty&>(*problem.terms().front());
  std::atomic<bool> stop{false};
  PlannerOptions po;
  po.stop = &stop;
  po.time_limit_s = 60.0;
  const MotionPlanner mp(term.checkerPtr(), po);
  // A straight motion of thousands of states (the motion step of a 300 mm, 200-variable tube).
  const Eigen::VectorXd a = Eigen::VectorXd::Zero(problem.robot().numVariables());
  Eigen::VectorXd b = a;
  b[1] = 3.0;  // the first section's bending plane turns, the tube stays straight
  REQUIRE(std::ceil((b - a).norm() / mp.motionStepRad()) > 1000);
  stop = true;
  auto t0 = Clock::now();
  CHECK_FALSE(mp.checkMotion(a, b));  // not checked: not called valid
  CHECK(msSince(t0) < kSlack * 50.0);

  // Planning (goal sampling by IK, then RRT-Connect) stopped from another thread.
  double best_ms = kInfinity;
  for (int attempt = 0; attempt < kAttempts && best_ms > kSlack * 50.0; ++attempt) {
    stop = false;
    Clock::time_point set_at;
    std::thread setter([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      set_at = Clock::now();
      stop = true;
    });
    const PlanResult r = mp.planToTarget(a, problem, std::shared_ptr<const Solver>(makeSolver("pso_lm")));
    const auto returned = Clock::now();
    setter.join();
    INFO(r.message);
    // Interrupted, or an exact path found before the stop (its message says it was interrupted).
    CHECK((r.status == PlanStatus::Interrupted ||
           (r.status == PlanStatus::Exact && r.message.find("interrupted") != std::string::npos)));
    best_ms = std::min(best_ms, std::chrono::duration<double, std::milli>(returned - set_at).count());
  }
  CHECK(best_ms <= kSlack * 50.0);
}
