// (3) Side by side with pagmo2 on the same objective (paper Eq. 16 on the DCM-S-CDCR), the same
// bounds and the same budget in evaluations: pagmo's pso, bee_colony and sga against arcik's
// pso, abc and ga, and pagmo's bounded cmaes against arcik's default solver pso_lm.
// Built only with pagmo (ARCIK_WITH_PAGMO); the pagmo side lives in pagmo_runner.cpp.
#include <cmath>

#include "arcik/ik/solver_factory.hpp"
#include "arcik/ik/solvers/ga.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "pagmo_runner.hpp"
#include "sections.hpp"

namespace arcik::bench {

namespace {

struct Runs {
  std::vector<double> times, errors, evals;
};

std::vector<std::string> errorCells(const std::vector<double>& e) {
  return {fmt("%.3g", median(e)), fmt("%.3g", percentile(e, 90)), fmt("%.0f %%", 100.0 * fractionBelow(e, 0.1)),
          fmt("%.0f %%", 100.0 * fractionBelow(e, 1e-3))};
}

}  // namespace

void runPagmo(Context& ctx) {
  const Robot robot = dcmSCdcr();
  const Eigen::Vector3d target(60, 60, 270);
  const IkProblem problem(robot, target);
  PagmoProblem pp;
  pp.lower.assign(robot.lowerBounds().data(), robot.lowerBounds().data() + robot.numVariables());
  pp.upper.assign(robot.upperBounds().data(), robot.upperBounds().data() + robot.numVariables());
  // Eq. 16 with arcik's fast FK: the comparison is of the algorithms' machinery, not of the FK.
  pp.objective = [&robot, target, q = Eigen::VectorXd(robot.numVariables())](const double* x) mutable {
    for (int j = 0; j < q.size(); ++j) q[j] = x[j];
    return 0.5 * (target - tipPosition(robot, q)).squaredNorm();
  };
  const int runs = ctx.smoke ? 2 : 100;

  struct Pair {
    std::string arcik, pagmo;
    int arcik_iterations;      // arcik's budget (population 20)
    unsigned pagmo_population, pagmo_generations;
    double tolerance_mm;
    double speedup_target;
  };
  // The GA keeps 2 elites unevaluated: 89 generations of 18 children spend pagmo's 20 x 81.
  // ABC: pagmo's population is the number of food sources (arcik's 20 bees = 10 sources).
  const std::vector<Pair> pairs = {
      {"pso", "pso", 80, 20, 80, 0.01, 5.0},
      {"abc", "bee_colony", 80, 10, 80, 0.01, 5.0},
      {"ga", "sga", 89, 20, 80, 0.01, 5.0},
      {"pso_lm", "cmaes", 80, 20, 80, 1e-6, 10.0},
  };
  emit("## 3. Side by side with pagmo2 " + pagmoVersion() + "\n\n");
  emit("Target (60, 60, 270) mm, the same objective (1/2 squared distance, arcik's fast FK in both), bounds "
       "and budget in evaluations; " + std::to_string(runs) + " runs each, seeds 1.." + std::to_string(runs) +
       ", arcik and pagmo interleaved. pagmo: pso variant 5 (constriction) with gbest topology, chi 0.7298, "
       "eta 2.05, max_vel 0.2; bee_colony limit 40; sga SBX (eta_c 1, cr 1), polynomial mutation (p 0.5, "
       "eta_m 100), tournament 4; cmaes default adaptation, sigma0 0.5, ftol = xtol = 1e-6, force_bounds. "
       "arcik's paper solvers run the whole budget; pso_lm stops at 1e-6 mm.\n\n");
  Table t({"solver", "median time", "speed-up", "evaluations", "median error (mm)", "p90 error", "< 0.1 mm",
           "< 1e-3 mm"});
  for (const auto& pair : pairs) {
    const auto solver = makeSolver(pair.arcik);
    Runs a, p;
    for (int run = 1; run <= runs; ++run) {
      SolveOptions o;
      o.seed = static_cast<std::uint64_t>(run);
      o.iterations = pair.arcik_iterations;
      o.tolerance_mm = pair.tolerance_mm;
      double t0 = nowNs();
      const SolveResult r = solver->solve(problem, o);
      a.times.push_back(nowNs() - t0);
      a.errors.push_back(r.error_mm);
      a.evals.push_back(static_cast<double>(r.evaluations));

      t0 = nowNs();
      const PagmoOutcome out = runPagmo(pair.pagmo, pp, pair.pagmo_population, pair.pagmo_generations,
                                        static_cast<unsigned>(run));
      p.times.push_back(nowNs() - t0);
      const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(out.x.data(), robot.numVariables());
      p.errors.push_back((target - tipPosition(robot, x)).norm());
      p.evals.push_back(static_cast<double>(out.evaluations));
    }
    const double speedup = median(p.times) / median(a.times);
    auto row = [&](const std::string& name, const Runs& r, const std::string& s) {
      std::vector<std::string> cells{name, duration(median(r.times)), s, fmt("%.0f", median(r.evals))};
      for (auto& c : errorCells(r.errors)) cells.push_back(c);
      t.row(cells);
    };
    row("arcik " + pair.arcik, a, fmt("%.1fx", speedup));
    row("pagmo " + pair.pagmo, p, "1.0x");
    ctx.record["pagmo"].push_back({{"arcik", pair.arcik},
                                   {"pagmo", pair.pagmo},
                                   {"arcik_median_time_ns", median(a.times)},
                                   {"pagmo_median_time_ns", median(p.times)},
                                   {"speedup", speedup},
                                   {"speedup_target", pair.speedup_target},
                                   {"arcik_median_error_mm", median(a.errors)},
                                   {"pagmo_median_error_mm", median(p.errors)}});
    const bool errors_ok = median(a.errors) <= median(p.errors) && percentile(a.errors, 90) <= percentile(p.errors, 90);
    ctx.target("arcik " + pair.arcik + " >= " + fmt("%.0f", pair.speedup_target) + "x faster than pagmo " + pair.pagmo +
                   ", errors (median and p90) at least as small",
               fmt("%.1fx", speedup) + ", median " + fmt("%.3g", median(a.errors)) + " vs " + fmt("%.3g", median(p.errors)) +
                   " mm, p90 " + fmt("%.3g", percentile(a.errors, 90)) + " vs " + fmt("%.3g", percentile(p.errors, 90)) +
                   " mm",
               speedup >= pair.speedup_target && errors_ok);
  }
  emit(t.markdown() + "\n");
}

}  // namespace arcik::bench
