// Query times of the collision layer (not a timed assertion). Run with
//   ./build/tests/arcik_tests "[.bench][collision_bench]" -s
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>

#include "arcik/cost/collision_penalty.hpp"
#include "arcik/ik/problem.hpp"
#include "arcik/collision/collision_world.hpp"
#include "arcik/model/presets.hpp"
#include "collision/collision_test_util.hpp"

using namespace arcik;
using namespace arcik::testing;

namespace {

template <class F>
double nsPerCall(const std::vector<Eigen::VectorXd>& qs, F&& f) {
  double sink = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int rep = 0; rep < 5; ++rep)
    for (const auto& q : qs) sink += f(q);
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  if (sink == 12345.678) std::printf(" ");  // keep the calls
  return ns / (5.0 * static_cast<double>(qs.size()));
}

}  // namespace

TEST_CASE("collision query times", "[.bench][collision_bench]") {
  const Robot robot = dcmSCdcr(5.0);
  Rng rng(2024);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 2000; ++i) qs.push_back(randomConfig(robot, rng));
  std::printf("world                 inCollision_us  clearance_us  capsuleClearances(2mm)_us  withinMargin(2mm)_us  penalty_objective_us  colliding\n");
  struct World {
    const char* name;
    std::vector<Obstacle> obstacles;
    bool self;
  };
  std::vector<World> worlds;
  worlds.push_back({"self only", {}, true});
  for (int n : {2, 100, 1000}) {
    std::vector<Obstacle> s;
    for (int i = 0; i < n; ++i) s.push_back(Obstacle::sphere(randomPoint(rng, -300, 400), rng.uniform(3, 15)));
    worlds.push_back({n == 2 ? "2 spheres" : n == 100 ? "100 spheres" : "1000 spheres", s, true});
  }
  worlds.push_back({"1000 mixed", randomObstacles(1000, rng, -300, 400), true});
  worlds.push_back({"1000 spheres, no self", worlds[3].obstacles, false});
  auto mesh_world = worlds[1].obstacles;
  mesh_world.push_back(Obstacle::fromMesh(at(Eigen::Vector3d(60, 0, 200)), cubeMesh(Eigen::Vector3d(40, 40, 40))));
  worlds.push_back({"2 spheres + mesh cube", mesh_world, true});
  for (const World& w : worlds) {
    CollisionOptions opt;
    opt.self_collision = w.self;
    auto checker = std::make_shared<const CollisionChecker>(robot, std::make_shared<CollisionWorld>(w.obstacles), opt);
    auto s = checker->makeScratch();
    std::vector<double> d;
    d.reserve(64);
    int colliding = 0;
    for (const auto& q : qs) colliding += checker->inCollision(q, s);
    const double t_in = nsPerCall(qs, [&](const Eigen::VectorXd& q) { return checker->inCollision(q, s) ? 1.0 : 0.0; });
    const double t_cl = nsPerCall(qs, [&](const Eigen::VectorXd& q) { return checker->clearance(q, s); });
    const double t_pc = nsPerCall(qs, [&](const Eigen::VectorXd& q) {
      checker->capsuleClearances(q, s, 2.0, d);
      return d[0];
    });
    const double t_wm = nsPerCall(qs, [&](const Eigen::VectorXd& q) { return checker->withinMargin(q, s, 2.0) ? 1.0 : 0.0; });
    IkProblem p(robot, Eigen::Vector3d(60, 60, 270));
    p.addTerm(std::make_shared<CollisionPenalty>(checker));
    auto ws = p.makeWorkspace();
    const double t_obj = nsPerCall(qs, [&](const Eigen::VectorXd& q) { return p.objective(q, ws); });
    std::printf("%-22s %14.2f %13.2f %26.2f %21.2f %21.2f %9.1f%%\n", w.name, t_in / 1e3, t_cl / 1e3, t_pc / 1e3, t_wm / 1e3, t_obj / 1e3,
                100.0 * colliding / static_cast<double>(qs.size()));
  }
}
