// (4) The default solver on random reachable targets: tips of uniformly random configurations
// within the bounds (fixed seed), tolerance 1e-6 mm, one solve each with per-target seeds.
#include <cmath>

#include "arcik/ik/batch.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "sections.hpp"

namespace arcik::bench {

std::vector<Eigen::Vector3d> randomReachableTargets(const Robot& robot, int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Vector3d> targets;
  targets.reserve(static_cast<std::size_t>(n));
  Eigen::VectorXd q(robot.numVariables());
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < q.size(); ++j) q[j] = rng.uniform(robot.lowerBounds()[j], robot.upperBounds()[j]);
    targets.push_back(tipPosition(robot, q));
  }
  return targets;
}

void runRandomTargets(Context& ctx) {
  const Robot robot = dcmSCdcr();
  const int n = ctx.smoke ? 50 : 10000;
  const auto targets = randomReachableTargets(robot, n, ctx.seed);
  IkProblem problem(robot, targets[0]);
  const auto solver = makeSolver("pso_lm");
  SolveOptions o;
  o.tolerance_mm = 1e-6;
  o.stop_at_tolerance = true;  // time to a solution
  std::vector<double> times, errors, evals;
  int ok = 0;
  for (int i = 0; i < n; ++i) {
    problem.setTarget(targets[static_cast<std::size_t>(i)]);
    o.seed = batchSeed(ctx.seed, static_cast<std::size_t>(i));
    const double t0 = nowNs();
    const SolveResult r = solver->solve(problem, o);
    times.push_back(nowNs() - t0);
    errors.push_back(r.error_mm);
    evals.push_back(static_cast<double>(r.evaluations));
    ok += r.converged() ? 1 : 0;
  }
  const double rate = static_cast<double>(ok) / n, tm = median(times), t99 = percentile(times, 99);
  emit("## 4. Default solver (pso_lm) on random reachable targets\n\n");
  emit(std::to_string(n) + " targets: tips of uniform random configurations within the bounds (seed " +
       std::to_string(ctx.seed) + "), tolerance 1e-6 mm, default options otherwise (population 20, at most "
       "80 iterations), per-target seeds batchSeed(seed, i). Each solve timed on its own.\n\n");
  Table t({"targets", "within 1e-6 mm", "median time", "p90 time", "p99 time", "max time", "median evaluations",
           "max error (mm)"});
  t.row({std::to_string(n), fmt("%.2f %%", 100.0 * rate), duration(tm), duration(percentile(times, 90)),
         duration(t99), duration(percentile(times, 100)), fmt("%.0f", median(evals)),
         fmt("%.3g", percentile(errors, 100))});
  emit(t.markdown() + "\n");
  ctx.target("random targets: >= 99.9% within 1e-6 mm", fmt("%.2f %%", 100.0 * rate), rate >= 0.999);
  ctx.target("random targets: median time <= 50 us", duration(tm), tm <= 50e3);
  ctx.target("random targets: p99 time <= 0.5 ms", duration(t99), t99 <= 0.5e6);
}

}  // namespace arcik::bench
