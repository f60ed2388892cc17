#include "analysis/scene_runs.hpp"

#include <cmath>

#include "arcik/errors.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/seed.hpp"

namespace arcik {

namespace {

Summary summaryOf(const std::vector<double>& values) { return values.empty() ? Summary{} : summarize(values); }

}  // namespace

void SceneRunPlan::validate() const {
  require(runs >= 1, "SceneRunPlan::runs", "must be >= 1 (got " + std::to_string(runs) + ")");
  makeSolver(solver, params);  // throws ParameterError("solver" / <parameter>, ...)
}

SceneRunPlan scenePlan(const Scene& scene) {
  SceneRunPlan plan;
  plan.solver = scene.solver.name;
  plan.params = scene.solver.params;
  plan.options = scene.solver.options;
  return plan;
}

std::uint64_t sceneRunSeed(std::uint64_t base, int run) {
  if (run <= 0) return base;
  return deriveSeed(base, 0, static_cast<std::uint64_t>(run));  // batchSeed(base, run)
}

std::vector<SceneRun> runScene(const SceneSetup& setup, const SceneRunPlan& plan, const SceneRunProgress& progress) {
  plan.validate();
  const auto solver = makeSolver(plan.solver, plan.params);
  // Weight 0 means "no penalty" in CollisionOptions; CollisionPenalty itself needs w > 0.
  const bool penalize = plan.penalize && setup.checker->options().penalty_weight > 0.0;
  auto scratch = setup.obstacle_checker->makeScratch();
  std::vector<SceneRun> out;
  out.reserve(static_cast<std::size_t>(plan.runs));
  for (int i = 0; i < plan.runs; ++i) {
    SolveOptions options = plan.options;
    options.seed = sceneRunSeed(plan.options.seed, i);
    SceneRun r;
    r.run = i;
    r.seed = options.seed;
    r.result = solveCollisionAware(*solver, setup.problem, setup.checker, options, penalize);
    // Both tolerances for a direction or pose goal, as SolveResult::converged() judges them.
    r.within_tolerance = r.result.ik.error_mm <= options.tolerance_mm &&
                         (!setup.problem.goal().hasAngle() || r.result.ik.angle_error_rad <= options.angle_tolerance_rad);
    r.obstacle_clearance_mm = setup.obstacle_checker->clearance(r.result.ik.q, scratch);
    out.push_back(std::move(r));
    if (progress) progress(i + 1, plan.runs);
    if (stopRequested(plan.options.stop)) break;
  }
  return out;
}

int bestRun(const std::vector<SceneRun>& runs) {
  // Rank: success, then collision-free, then (for both) the smallest error; among colliding
  // runs the largest clearance, then the smallest error.
  auto better = [](const SceneRun& a, const SceneRun& b) {
    const auto& x = a.result;
    const auto& y = b.result;
    if (x.success() != y.success()) return x.success();
    if (x.collision_free != y.collision_free) return x.collision_free;
    if (!x.collision_free && x.clearance_mm != y.clearance_mm) return x.clearance_mm > y.clearance_mm;
    return x.ik.error_mm < y.ik.error_mm;
  };
  int best = -1;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (best < 0 || better(runs[i], runs[static_cast<std::size_t>(best)])) best = static_cast<int>(i);
  return best;
}

SceneRunSummary summarizeSceneRuns(const std::vector<SceneRun>& runs) {
  SceneRunSummary s;
  s.runs = runs.size();
  std::vector<double> error, time, evals, clearance, obstacle_clearance;
  for (const SceneRun& r : runs) {
    s.successes += r.result.success() ? 1 : 0;
    s.collision_free += r.result.collision_free ? 1 : 0;
    s.within_tolerance += r.within_tolerance ? 1 : 0;
    error.push_back(r.result.ik.error_mm);
    time.push_back(r.result.ik.time_ms);
    evals.push_back(static_cast<double>(r.result.ik.evaluations));
    if (std::isfinite(r.result.clearance_mm)) clearance.push_back(r.result.clearance_mm);
    if (std::isfinite(r.obstacle_clearance_mm)) obstacle_clearance.push_back(r.obstacle_clearance_mm);
  }
  s.best = bestRun(runs);
  s.error_mm = summaryOf(error);
  s.time_ms = summaryOf(time);
  s.evaluations = summaryOf(evals);
  s.clearance_mm = summaryOf(clearance);
  s.obstacle_clearance_mm = summaryOf(obstacle_clearance);
  return s;
}

}  // namespace arcik
