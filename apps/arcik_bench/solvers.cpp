// (2) Every solver at the paper's budget (population 20, 80 iterations) on its target
// (60, 60, 270) mm: time per solve, evaluations, and the overhead over the bare FK cost.
#include <cmath>

#include "arcik/ik/rng.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "sections.hpp"

namespace arcik::bench {

void runSolvers(Context& ctx) {
  const IkProblem problem(dcmSCdcr(), Eigen::Vector3d(60, 60, 270));
  const int runs = ctx.smoke ? 3 : 200;
  const auto names = solverNames();
  std::vector<std::unique_ptr<Solver>> solvers;
  for (const auto& name : names) solvers.push_back(makeSolver(name));
  std::vector<std::vector<double>> times(names.size()), evals(names.size()), errors(names.size());
  // The FK cost the overhead is measured against, timed between the solves (a solve's worth:
  // 81 batches of 20 configurations), so that the machine's drift between sections does
  // not enter the ratio.
  const Robot& robot = problem.robot();
  Rng rng(ctx.seed);
  Eigen::MatrixXd population(robot.numVariables(), 20);
  for (Eigen::Index i = 0; i < population.size(); ++i) {
    const Eigen::Index j = i % population.rows();
    population.data()[i] = rng.uniform(robot.lowerBounds()[j], robot.upperBounds()[j]);
  }
  Matrix3X tips(3, 20);
  std::vector<double> fk_ns;
  for (int run = 1; run <= runs; ++run) {
    const double fk_start = nowNs();
    for (int batch = 0; batch < 81; ++batch) {
      population(0, batch % 20) += 1e-9;  // not the same input twice (an out-of-line call: not elided)
      tipPositions(robot, population, tips);
    }
    fk_ns.push_back((nowNs() - fk_start) / (81.0 * 20.0));
    for (std::size_t i = 0; i < names.size(); ++i) {
      SolveOptions o;
      o.seed = static_cast<std::uint64_t>(run);
      o.stop_at_tolerance = names[i] == "lm" || names[i] == "pso_lm";  // the local methods: time to tolerance
      const double t0 = nowNs();
      const SolveResult r = solvers[i]->solve(problem, o);
      times[i].push_back(nowNs() - t0);
      evals[i].push_back(static_cast<double>(r.evaluations));
      errors[i].push_back(r.error_mm);
    }
  }
  const double fk = median(fk_ns);
  emit("## 2. Solvers at the paper's budget\n\n");
  emit("Target (60, 60, 270) mm, population 20, 80 iterations, default parameters, tolerance 0.01 mm "
       "(lm and pso_lm stop once within it; the paper's five run the whole budget). " +
       std::to_string(runs) + " solves per solver, seeds 1.." + std::to_string(runs) +
       ", solvers interleaved. Overhead = median time / (median evaluations x batched-FK time per "
       "configuration, batch of 20, timed between the solves: " + duration(fk) + "; section 1 measured " +
       duration(ctx.fk_batched_ns) + ").\n\n");
  Table t({"solver", "median time", "p90 time", "evaluations (median)", "time per evaluation", "overhead",
           "median error (mm)"});
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double tm = median(times[i]), ev = median(evals[i]);
    const double overhead = tm / (ev * fk);
    t.row({names[i], duration(tm), duration(percentile(times[i], 90)), fmt("%.0f", ev), duration(tm / ev),
           fmt("%.2fx", overhead), fmt("%.3g", median(errors[i]))});
    const bool paper = names[i] == "abc" || names[i] == "aco" || names[i] == "ba" || names[i] == "ga" || names[i] == "pso";
    ctx.record["solvers"].push_back({{"name", names[i]},
                                     {"median_time_ns", tm},
                                     {"evaluations", ev},
                                     {"overhead", overhead},
                                     {"median_error_mm", median(errors[i])},
                                     {"paper", paper}});
    if (paper)
      ctx.target(names[i] + ": time per solve <= 1.5 x (evaluations x batched-FK cost)", fmt("%.2fx", overhead),
                 overhead <= 1.5);
  }
  emit(t.markdown() + "\n");
  ctx.record["fk_batched_ns"] = fk;
}

}  // namespace arcik::bench
