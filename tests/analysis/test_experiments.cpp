#include <catch2/catch.hpp>
#include <set>

#include "analysis/experiments.hpp"
#include "arcik/errors.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/model/presets.hpp"

using namespace arcik;

namespace {

ExperimentPlan smallPlan() {
  ExperimentPlan plan;
  plan.solvers = {"pso"};
  plan.seed = 7;
  plan.population = 8;
  plan.iterations = 5;
  plan.runs = 3;
  plan.points = 4;
  plan.runs_per_point = 2;
  plan.warm_up = false;
  return plan;
}

}  // namespace

TEST_CASE("experimentSeed is a fixed function of every coordinate", "[experiments]") {
  // Pinned value: the seeds (and so the published records) must not change across platforms.
  // deriveSeed(deriveSeed(1, fnv1a("pso"), 1), 0, 0) (arcik/seed.hpp).
  const std::uint64_t s = experimentSeed(1, "pso", 1, 0, 0);
  CHECK(s == 17202857748154000423ULL);
  std::set<std::uint64_t> seeds{s};
  seeds.insert(experimentSeed(2, "pso", 1, 0, 0));
  seeds.insert(experimentSeed(1, "abc", 1, 0, 0));
  seeds.insert(experimentSeed(1, "pso", 2, 0, 0));
  seeds.insert(experimentSeed(1, "pso", 1, 1, 0));
  seeds.insert(experimentSeed(1, "pso", 1, 0, 1));
  seeds.insert(experimentSeed(1, "pso", 1, 1, 1));
  CHECK(seeds.size() == 7);
}

TEST_CASE("lineTarget is the paper's line [10t, 0, 360 - 10t]", "[experiments]") {
  CHECK(lineTarget(0).isApprox(Eigen::Vector3d(0, 0, 360)));
  CHECK(lineTarget(10).isApprox(Eigen::Vector3d(100, 0, 260)));
}

TEST_CASE("runExperiment1 records each run with its derived seed, reproducibly", "[experiments]") {
  const Robot robot = dcmSCdcr();
  const ExperimentPlan plan = smallPlan();
  int calls = 0, last_done = 0;
  const auto records = runExperiment1(robot, plan, [&](int e, const std::string& s, int done, int total) {
    CHECK(e == 1);
    CHECK(s == "pso");
    CHECK(total == 3);
    last_done = done;
    ++calls;
  });
  REQUIRE(records.size() == 3);
  CHECK(calls == 3);
  CHECK(last_done == 3);
  const IkProblem problem(robot, plan.target1);
  for (int r = 0; r < 3; ++r) {
    const SolveRecord& rec = records[static_cast<std::size_t>(r)];
    CHECK(rec.experiment == 1);
    CHECK(rec.run == r);
    CHECK(rec.point == 0);
    CHECK(rec.seed == experimentSeed(plan.seed, "pso", 1, 0, r));
    CHECK(rec.target.isApprox(plan.target1));
    // Oracle: a direct solve with that seed and the budget, and no initial guess.
    SolveOptions o;
    o.population = plan.population;
    o.iterations = plan.iterations;
    o.seed = rec.seed;
    const SolveResult direct = makeSolver("pso")->solve(problem, o);
    CHECK(direct.q == rec.result.q);
    CHECK(rec.result.evaluations == direct.evaluations);
    CHECK(rec.result.iterations == plan.iterations);  // no early stop at the tolerance
  }
  CHECK(records[0].result.q != records[1].result.q);
  // A warm-up solve changes no record.
  ExperimentPlan warm = plan;
  warm.warm_up = true;
  const auto again = runExperiment1(robot, warm);
  for (std::size_t i = 0; i < records.size(); ++i) CHECK(again[i].result.q == records[i].result.q);
}

TEST_CASE("runExperiment2 walks the line with runs_per_point solves per point", "[experiments]") {
  const Robot robot = dcmSCdcr();
  const ExperimentPlan plan = smallPlan();
  const auto records = runExperiment2(robot, plan);
  REQUIRE(records.size() == 8);  // 4 points x 2 runs
  for (std::size_t i = 0; i < records.size(); ++i) {
    const int t = static_cast<int>(i) / 2, r = static_cast<int>(i) % 2;
    CHECK(records[i].experiment == 2);
    CHECK(records[i].point == t);
    CHECK(records[i].run == r);
    CHECK(records[i].target.isApprox(lineTarget(t)));
    CHECK(records[i].seed == experimentSeed(plan.seed, "pso", 2, t, r));
  }
}

TEST_CASE("summarizeBySolver summarises per solver in the given order", "[experiments]") {
  std::vector<SolveRecord> recs(4);
  const double err[] = {0.005, 0.02, 0.01, 1.0};
  for (int i = 0; i < 4; ++i) {
    auto& r = recs[static_cast<std::size_t>(i)];
    r.solver = i < 3 ? "pso" : "other";
    r.result.error_mm = err[i];
    r.result.time_ms = 1.0 + i;
    r.result.evaluations = 100;
  }
  const auto sums = summarizeBySolver(recs, {"other", "missing", "pso"}, 0.01);
  REQUIRE(sums.size() == 2);  // "missing" has no records
  CHECK(sums[0].solver == "other");
  CHECK(sums[0].within_tolerance == 0);
  CHECK(sums[1].solver == "pso");
  CHECK(sums[1].time_ms.count == 3);
  CHECK(sums[1].time_ms.mean == Approx(2.0));
  CHECK(sums[1].within_tolerance == 2);  // 0.005 and exactly 0.01
  CHECK(sums[1].evaluations.mean == 100.0);
}

TEST_CASE("ExperimentPlan::validate names the bad field", "[experiments]") {
  auto field = [](ExperimentPlan p) {
    try {
      p.validate();
    } catch (const ParameterError& e) {
      return e.field();
    }
    return std::string("none");
  };
  ExperimentPlan ok = smallPlan();
  CHECK(field(ok) == "none");
  ExperimentPlan p = ok;
  p.solvers = {};
  CHECK(field(p) == "ExperimentPlan::solvers");
  p = ok;
  p.solvers = {"no_such_solver"};
  CHECK(field(p) == "solver");
  p = ok;
  p.solvers = {"pso", "pso"};
  CHECK(field(p) == "ExperimentPlan::solvers");
  p = ok;
  p.solvers = {"PSO"};
  CHECK(field(p) == "ExperimentPlan::solvers");
  p = ok;
  p.runs = 0;
  CHECK(field(p) == "ExperimentPlan::runs");
  p = ok;
  p.points = 0;
  CHECK(field(p) == "ExperimentPlan::points");
  p = ok;
  p.runs_per_point = 0;
  CHECK(field(p) == "ExperimentPlan::runs_per_point");
  p = ok;
  p.population = 1;
  CHECK(field(p) == "ExperimentPlan::population");
  p = ok;
  p.iterations = 0;
  CHECK(field(p) == "ExperimentPlan::iterations");
  CHECK_THROWS_AS(runExperiment1(dcmSCdcr(), p), ParameterError);
}
