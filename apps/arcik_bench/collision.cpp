// (5) Collision-aware IK: the default solver with the collision penalty on the paper's confined
// scene (many seeds), and on worlds of 2, 10, 100 and 1000 random spheres around one solvable
// target, to see how the cost grows with the number of obstacles (broad phase).
#include <cmath>

#include "arcik/io/scene_setup.hpp"
#include "arcik/ik/batch.hpp"
#include "arcik/ik/collision_aware.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/io/scene.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "app_support.hpp"
#include "sections.hpp"

namespace arcik::bench {
namespace {

struct Outcome {
  std::vector<double> times;
  int successes = 0, runs = 0;
};

Outcome solveMany(const Solver& solver, const IkProblem& problem, const std::shared_ptr<const CollisionChecker>& checker,
                  SolveOptions o, int runs, std::uint64_t seed) {
  Outcome out;
  for (int i = 0; i < runs; ++i) {
    o.seed = batchSeed(seed, static_cast<std::size_t>(i));
    const double t0 = nowNs();
    const CollisionAwareResult r = solveCollisionAware(solver, problem, checker, o, true);
    out.times.push_back(nowNs() - t0);
    out.successes += r.success() ? 1 : 0;
    ++out.runs;
  }
  return out;
}

// n random spheres (radius 2..6 mm) in a 600 x 600 x 420 mm box, none within 8 mm (beyond both
// radii) of the backbone of the reference configuration, so its tip stays reachable.
std::vector<Obstacle> randomSpheres(const Robot& robot, const Eigen::VectorXd& q_ref, int n, std::uint64_t seed) {
  Rng rng(seed);
  const Matrix3X backbone = backbonePoints(robot, q_ref, 50);
  std::vector<Obstacle> obs;
  while (static_cast<int>(obs.size()) < n) {
    const Eigen::Vector3d c(rng.uniform(-300, 300), rng.uniform(-300, 300), rng.uniform(-20, 400));
    const double r = rng.uniform(2.0, 6.0);
    const double d = (backbone.colwise() - c).colwise().norm().minCoeff();
    if (d > r + robot.section(0).radius + 8.0) obs.push_back(Obstacle::sphere(c, r));
  }
  return obs;
}

}  // namespace

void runCollision(Context& ctx) {
  emit("## 5. Collision-aware IK\n\n");
  const auto solver = makeSolver("pso_lm");

  // The confined scene, as plan_scene solves it: default solver, penalty on, 0.01 mm.
  const Scene scene = loadScene(app::scenePath("paper_confined.yaml"));
  const SceneSetup setup = makeSceneSetup(scene);
  const int seeds = ctx.smoke ? 20 : 1000;
  const Outcome confined = solveMany(*solver, setup.problem, setup.checker, scene.solver.options, seeds, ctx.seed);
  const double rate = static_cast<double>(confined.successes) / confined.runs, tm = median(confined.times);
  emit("Confined scene (`scenes/paper_confined.yaml`: 2 spheres of 80 mm, robot radius 10 mm, goal [40, 100, 180] "
       "mm within 0.01 mm, pso_lm with the penalty), " + std::to_string(seeds) + " seeds:\n\n");
  Table t({"seeds", "collision-free within 0.01 mm", "median time", "p90 time", "p99 time"});
  t.row({std::to_string(seeds), fmt("%.1f %%", 100.0 * rate), duration(tm), duration(percentile(confined.times, 90)),
         duration(percentile(confined.times, 99))});
  emit(t.markdown() + "\n");
  ctx.target("collision-aware, confined scene: >= 99% of seeds collision-free within 0.01 mm", fmt("%.1f %%", 100.0 * rate),
             rate >= 0.99);
  ctx.target("collision-aware, confined scene: median <= 1 ms", duration(tm), tm <= 1e6);

  // Random worlds around one reachable target.
  const auto robot_ptr = std::make_shared<const Robot>(dcmSCdcr(5.0));
  const Robot& robot = *robot_ptr;
  Eigen::VectorXd q_ref(4);
  q_ref << 0.9, 1.2, -1.4, 1.0;
  const IkProblem problem(robot_ptr, tipPosition(robot, q_ref));
  SolveOptions o;
  o.iterations = 200;
  o.stop_at_tolerance = true;  // time to a collision-free solution
  const int runs = ctx.smoke ? 5 : 200;
  Table w({"spheres", "collision-free within 0.01 mm", "median time", "p90 time", "ratio to 2 spheres (median)"});
  double base = 0.0, worst_ratio = 0.0;
  for (int n : {2, 10, 100, 1000}) {
    auto checker = std::make_shared<CollisionChecker>(
        robot_ptr, std::make_shared<CollisionWorld>(randomSpheres(robot, q_ref, n, ctx.seed + static_cast<std::uint64_t>(n))));
    const Outcome r = solveMany(*solver, problem, checker, o, runs, ctx.seed);
    const double m = median(r.times);
    if (n == 2) base = m;
    if (n == 1000) worst_ratio = m / base;
    w.row({std::to_string(n), fmt("%.1f %%", 100.0 * r.successes / r.runs), duration(m), duration(percentile(r.times, 90)),
           fmt("%.2fx", m / base)});
  }
  emit("Random worlds: n spheres of radius 2-6 mm in a 600 x 600 x 420 mm box, none within 8 mm of the backbone of "
       "theta = [0.9, 1.2, -1.4, 1.0] (robot radius 5 mm), whose tip is the target; pso_lm (200 iterations) with the "
       "penalty, " + std::to_string(runs) + " seeds each:\n\n");
  emit(w.markdown() + "\n");
  ctx.target("collision-aware: 1000 obstacles <= 3x the 2-obstacle time", fmt("%.2fx", worst_ratio), worst_ratio <= 3.0);
}

}  // namespace arcik::bench
