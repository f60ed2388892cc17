#pragma once
// Collision-aware IK on a loaded scene, run one or several times with derived seeds: the loop
// behind apps/plan_scene and the confined-environment experiment (paper section 4.3). No files
// and no printing here. Part of the programs (apps/analysis), not of the installed library; the
// setup it runs on (SceneSetup) is the library's: arcik/io/scene_setup.hpp.
//
// Seeds: run 0 uses the base seed itself and run i > 0 deriveSeed(base, 0, i) (arcik/seed.hpp), so a
// single run (`plan_scene --seed S`) is reproducible from its recorded seed alone:
// `--seed <seed of run i> --runs 1` repeats run i exactly.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "analysis/statistics.hpp"
#include "arcik/collision/collision_world.hpp"
#include "arcik/ik/collision_aware.hpp"
#include "arcik/ik/problem.hpp"
#include "arcik/io/scene.hpp"
#include "arcik/io/scene_setup.hpp"

namespace arcik {

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct SceneRunPlan {
  std::string solver = "pso_lm";  // factory name (makeSolver)
  ParamMap params;                // the solver's parameters: makeSolver(solver, params)
  SolveOptions options;           // population, iterations, budgets, tolerance; seed = base seed
  int runs = 1;                   // >= 1
  // Add the collision penalty to the objective. Off: solve the plain reach problem and only
  // check the result (the paper's Fig. 5a). A scene with penalty_weight 0 is never penalised.
  bool penalize = true;

  void validate() const;  // ParameterError("SceneRunPlan::runs" / "solver", ...)
};

// Thread safety: reentrant; the functions below keep no state; progress is called on the calling thread.
// The plan a scene describes: its solver, options and seed, one penalised run.
SceneRunPlan scenePlan(const Scene& scene);

// The seed of run `run` (>= 0) from `base` (see the header comment).
std::uint64_t sceneRunSeed(std::uint64_t base, int run);

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct SceneRun {
  int run = 0;
  std::uint64_t seed = 0;
  CollisionAwareResult result;  // result.ik: theta, tip, error, time, evaluations, status
  // result.ik.error_mm <= tolerance and, for a direction or pose goal, angle_error_rad <=
  // angle_tolerance (whatever the collisions)
  bool within_tolerance = false;
  // Signed clearance to the obstacles alone (kInfinity without obstacles); result.clearance_mm
  // also counts self pairs.
  double obstacle_clearance_mm = kInfinity;
};

// Called after every run with the number done so far and the total.
using SceneRunProgress = std::function<void(int done, int total)>;

// Runs plan.runs collision-aware solves of the scene's goal, one after another. Validates the
// plan (and so the solver name) first. When plan.options.stop is set and becomes true, the
// current solve ends with its best so far (status Cancelled) and no further run starts: the
// result then has fewer than plan.runs entries.
std::vector<SceneRun> runScene(const SceneSetup& setup, const SceneRunPlan& plan,
                               const SceneRunProgress& progress = {});

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct SceneRunSummary {
  std::size_t runs = 0;
  std::size_t successes = 0;         // within tolerance and collision-free
  std::size_t collision_free = 0;
  std::size_t within_tolerance = 0;
  int best = -1;                     // index of bestRun(), -1 when there are no runs
  Summary error_mm;
  Summary time_ms;
  Summary evaluations;
  // Clearances over the runs where they are finite (a scene with nothing to collide with has
  // none: count 0 and zeros). clearance_mm includes self pairs, obstacle_clearance_mm not.
  Summary clearance_mm;
  Summary obstacle_clearance_mm;
};
SceneRunSummary summarizeSceneRuns(const std::vector<SceneRun>& runs);

// The run to report as "the" answer: a success with the smallest error, else a collision-free
// run with the smallest error, else the run with the largest clearance (least penetration);
// -1 when `runs` is empty.
int bestRun(const std::vector<SceneRun>& runs);

}  // namespace arcik
