// (5) Collision-aware IK: the default solver with the collision penalty on the paper's confined
// scene (many seeds), and on random worlds of 2 to 10,000 spheres around one solvable target (ten
// worlds of 1000), to see how the cost grows with the number of obstacles: evaluations per solve
// and cost per evaluation apart.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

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
                  SolveOptions o, int runs, std::uint64_t seed, int free_attempts = kFreeAttempts) {
  Outcome out;
  for (int i = 0; i < runs; ++i) {
    o.seed = batchSeed(seed, static_cast<std::size_t>(i));
    const double t0 = nowNs();
    const CollisionAwareResult r = solveCollisionAware(solver, problem, checker, o, true, free_attempts);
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
  // The same seeds with the penalised search alone (free_attempts = 0), the previous strategy.
  const Outcome penalty_only =
      solveMany(*solver, setup.problem, setup.checker, scene.solver.options, seeds, ctx.seed, 0);
  const double rate = static_cast<double>(confined.successes) / confined.runs, tm = median(confined.times);
  const double p99 = percentile(confined.times, 99);
  emit("Confined scene (`scenes/paper_confined.yaml`: 2 spheres of 80 mm, robot radius 10 mm, goal [40, 100, 180] "
       "mm within 0.01 mm, pso_lm, solveCollisionAware: up to 128 free solves first, then the penalty; and the "
       "penalty alone), " + std::to_string(seeds) + " seeds:\n\n");
  Table t({"strategy", "seeds", "collision-free within 0.01 mm", "median time", "p90 time", "p99 time", "max time"});
  for (const auto& [name, o] : {std::pair<const char*, const Outcome*>{"rejection first", &confined},
                                {"penalty alone", &penalty_only}})
    t.row({name, std::to_string(seeds), fmt("%.1f %%", 100.0 * o->successes / o->runs), duration(median(o->times)),
           duration(percentile(o->times, 90)), duration(percentile(o->times, 99)),
           duration(*std::max_element(o->times.begin(), o->times.end()))});
  emit(t.markdown() + "\n");
  ctx.target("collision-aware, confined scene: >= 99% of seeds collision-free within 0.01 mm", fmt("%.1f %%", 100.0 * rate),
             rate >= 0.99);
  ctx.target("collision-aware, confined scene: median <= 1 ms", duration(tm), tm <= 1e6);
  ctx.target("collision-aware, confined scene: median <= 50 us", duration(tm), tm <= 50e3);
  ctx.target("collision-aware, confined scene: p99 <= 1 ms", duration(p99), p99 <= 1e6);
  ctx.target("collision-aware, confined scene: p99 <= 4x the median", fmt("%.2fx", p99 / tm), p99 <= 4.0 * tm);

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

  // The worlds: the 2-sphere baseline, 10 worlds of 1000 spheres (seeds seed + 1000 + w) and
  // one of 10,000. Each is solved `runs` times; besides the solve times, the penalty query
  // (capsuleClearances at the margin, what one evaluation costs in collision) is timed alone
  // on 1000 random configurations, so evaluations per solve and cost per evaluation separate.
  struct World {
    std::string name;
    int spheres;
    std::uint64_t seed;
  };
  std::vector<World> worlds{{"2 spheres", 2, ctx.seed + 2}};
  for (int n : {10, 100}) worlds.push_back({std::to_string(n) + " spheres", n, ctx.seed + static_cast<std::uint64_t>(n)});
  const int kWorlds = ctx.smoke ? 2 : 10;
  for (int w = 0; w < kWorlds; ++w)
    worlds.push_back({"1000 spheres, world " + std::to_string(w), 1000, ctx.seed + 1000 + static_cast<std::uint64_t>(w)});
  worlds.push_back({"10000 spheres", 10000, ctx.seed + 10000});

  Rng qrng(ctx.seed + 77);
  std::vector<Eigen::VectorXd> probes;
  for (int i = 0; i < 1000; ++i) {
    Eigen::VectorXd q(robot.numVariables());
    for (int j = 0; j < q.size(); ++j) q[j] = qrng.uniform(robot.lowerBounds()[j], robot.upperBounds()[j]);
    probes.push_back(q);
  }
  std::vector<std::shared_ptr<const CollisionChecker>> checkers;
  std::vector<std::function<double(int)>> query_cases;
  for (const World& wd : worlds) {
    checkers.push_back(std::make_shared<const CollisionChecker>(
        robot_ptr, std::make_shared<const CollisionWorld>(randomSpheres(robot, q_ref, wd.spheres, wd.seed))));
    const auto checker = checkers.back();
    query_cases.push_back([checker, &probes](int calls) {
      thread_local std::vector<double> out;
      auto scratch = checker->makeScratch();
      const double margin = checker->options().safety_margin;
      double sum = 0.0;
      for (int i = 0; i < calls; ++i) {
        checker->capsuleClearances(probes[static_cast<std::size_t>(i) % probes.size()], scratch, margin, out);
        sum += out[0] < kInfinity ? out[0] : 0.0;
      }
      return sum;
    });
  }
  const std::vector<double> query_ns = interleavedMedians(query_cases, ctx.smoke ? 3 : 15, ctx.smoke ? 200 : 2000);

  // Solves, interleaved by rounds across the worlds so slow phases of the machine hit all alike.
  const int rounds = ctx.smoke ? 1 : 5;
  std::vector<Outcome> outcomes(worlds.size());
  std::vector<long long> evaluations(worlds.size(), 0);
  for (int round = 0; round < rounds; ++round)
    for (std::size_t k = 0; k < worlds.size(); ++k)
      for (int i = round * runs / rounds; i < (round + 1) * runs / rounds; ++i) {
        o.seed = batchSeed(ctx.seed, static_cast<std::size_t>(i));
        const double t0 = nowNs();
        const CollisionAwareResult r = solveCollisionAware(*solver, problem, checkers[k], o, true);
        outcomes[k].times.push_back(nowNs() - t0);
        outcomes[k].successes += r.success() ? 1 : 0;
        ++outcomes[k].runs;
        evaluations[k] += r.ik.evaluations;
      }

  const double base = median(outcomes[0].times), base_evals = static_cast<double>(evaluations[0]) / outcomes[0].runs;
  Table w({"world", "collision-free within 0.01 mm", "median time", "p99 time", "evaluations per solve (mean)",
           "time per evaluation", "penalty query (median)", "ratio to 2 spheres (median)"});
  double worst_1000 = 0.0, ratio_10000 = 0.0, worst_rate = 1.0;
  for (std::size_t k = 0; k < worlds.size(); ++k) {
    const Outcome& r = outcomes[k];
    const double m = median(r.times), p99 = percentile(r.times, 99);
    const double evals = static_cast<double>(evaluations[k]) / r.runs;
    double total = 0.0;
    for (double t : r.times) total += t;
    const double rate = static_cast<double>(r.successes) / r.runs;
    if (worlds[k].spheres == 1000) worst_1000 = std::max(worst_1000, m / base);
    if (worlds[k].spheres == 10000) ratio_10000 = m / base;
    if (worlds[k].spheres >= 1000) worst_rate = std::min(worst_rate, rate);
    w.row({worlds[k].name, fmt("%.1f %%", 100.0 * rate), duration(m), duration(p99), fmt("%.1f", evals),
           duration(total / static_cast<double>(evaluations[k])), duration(query_ns[k]), fmt("%.2fx", m / base)});
    ctx.record["collision_worlds"].push_back({{"world", worlds[k].name},
                                              {"spheres", worlds[k].spheres},
                                              {"seed", worlds[k].seed},
                                              {"success", rate},
                                              {"median_ns", m},
                                              {"p99_ns", p99},
                                              {"evaluations", evals},
                                              {"ns_per_evaluation", total / static_cast<double>(evaluations[k])},
                                              {"query_ns", query_ns[k]},
                                              {"times_ns", r.times}});
  }
  emit("Random worlds: n spheres of radius 2-6 mm in a 600 x 600 x 420 mm box, none within 8 mm of the backbone of "
       "theta = [0.9, 1.2, -1.4, 1.0] (robot radius 5 mm), whose tip is the target; pso_lm (200 iterations), "
       "solveCollisionAware (free solves first, then the penalty), " + std::to_string(runs) + " seeds each, in " + std::to_string(rounds) +
       " rounds interleaved across the worlds. Time per evaluation: the solves' total time over their evaluations; "
       "penalty query: capsuleClearances at the margin alone, median over interleaved samples on 1000 random "
       "configurations. Baseline (2 spheres): " + fmt("%.1f", base_evals) + " evaluations per solve.\n\n");
  emit(w.markdown() + "\n");
  ctx.target("collision-aware: worst of " + std::to_string(kWorlds) + " worlds of 1000 spheres <= 3x the 2-sphere median",
             fmt("%.2fx", worst_1000), worst_1000 <= 3.0);
  ctx.target("collision-aware: 10,000 spheres <= 6x the 2-sphere median", fmt("%.2fx", ratio_10000), ratio_10000 <= 6.0);
  ctx.target("collision-aware: >= 99% success in every world of >= 1000 spheres", fmt("%.1f %%", 100.0 * worst_rate),
             worst_rate >= 0.99);
}

}  // namespace arcik::bench
