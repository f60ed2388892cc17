// Query times against meshes (not a timed assertion). Run with
//   ./build/tests/arcik_tests "[.bench][mesh_bench]" -s
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "arcik/collision/collision_world.hpp"
#include "arcik/model/presets.hpp"
#include "collision/collision_test_util.hpp"

using namespace arcik;
using namespace arcik::testing;

namespace {

// A UV sphere of radius r centred at c: 2 n (n - 1) triangles.
std::shared_ptr<TriangleMesh> sphereMesh(double r, int n) {
  auto m = std::make_shared<TriangleMesh>();
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < n; ++j) {
      const double th = kPi * i / n, ph = 2 * kPi * j / n;
      m->vertices.emplace_back(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th));
    }
  auto id = [&](int i, int j) { return i * n + (j % n); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i > 0) m->triangles.emplace_back(id(i, j), id(i + 1, j), id(i, j + 1));
      if (i + 1 < n) m->triangles.emplace_back(id(i, j + 1), id(i + 1, j), id(i + 1, j + 1));
    }
  return m;
}

template <class F>
double usPerCall(const std::vector<Eigen::VectorXd>& qs, F&& f) {
  double sink = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int rep = 0; rep < 3; ++rep)
    for (const auto& q : qs) sink += f(q);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  if (sink == 12345.678) std::printf(" ");
  return us / (3.0 * static_cast<double>(qs.size()));
}

}  // namespace

TEST_CASE("mesh query times", "[.bench][mesh_bench]") {
  const Robot robot = dcmSCdcr(5.0);
  Rng rng(2025);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 1000; ++i) qs.push_back(randomConfig(robot, rng));
  struct World {
    const char* name;
    std::vector<Obstacle> obstacles;
  };
  auto plate = std::make_shared<TriangleMesh>();
  plate->vertices = {{-200, -200, 1}, {200, -200, 1}, {200, 200, 1}, {-200, 200, 1}};
  plate->triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<World> worlds = {
      {"mesh cube 40", {Obstacle::fromMesh(at(Eigen::Vector3d(60, 0, 200)), cubeMesh(Eigen::Vector3d(40, 40, 40)))}},
      {"plate z=1", {Obstacle::fromMesh(Eigen::Isometry3d::Identity(), plate)}},
      {"sphere mesh 1.2k", {Obstacle::fromMesh(at(Eigen::Vector3d(80, 0, 220)), sphereMesh(40, 25))}},
      {"sphere mesh 20k", {Obstacle::fromMesh(at(Eigen::Vector3d(80, 0, 220)), sphereMesh(40, 100))}},
  };
  std::printf("world               inCollision_us  clearance_us  capsuleClearances(2mm)_us\n");
  for (const World& w : worlds) {
    CollisionOptions opt;
    opt.self_collision = false;
    const CollisionChecker checker(robot, std::make_shared<CollisionWorld>(w.obstacles), opt);
    auto s = checker.makeScratch();
    std::vector<double> d;
    const double t_in = usPerCall(qs, [&](const Eigen::VectorXd& q) { return checker.inCollision(q, s) ? 1.0 : 0.0; });
    const double t_cl = usPerCall(qs, [&](const Eigen::VectorXd& q) { return checker.clearance(q, s); });
    const double t_pc = usPerCall(qs, [&](const Eigen::VectorXd& q) {
      checker.capsuleClearances(q, s, 2.0, d);
      return d[0];
    });
    std::printf("%-19s %14.2f %13.2f %26.2f\n", w.name, t_in, t_cl, t_pc);
  }
}

TEST_CASE("long robot query times", "[.bench][self_bench]") {
  // 50 sections x 1000 capsules (50,000 capsules, 1.25e9 checked self pairs), no obstacles.
  std::vector<Section> sections(50);
  for (auto& s : sections) s.radius = 5.0;
  const Robot robot(sections, "long");
  CollisionOptions opt;
  opt.capsules_per_section = 1000;
  const auto t0 = std::chrono::steady_clock::now();
  const CollisionChecker checker(robot, std::make_shared<CollisionWorld>(), opt);
  const double build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  auto s = checker.makeScratch();
  std::vector<double> d;
  Rng rng(9);
  std::vector<Eigen::VectorXd> qs{robot.straightConfiguration()};
  for (int i = 0; i < 9; ++i) qs.push_back(randomConfig(robot, rng, 0.3));
  const double in = usPerCall(qs, [&](const Eigen::VectorXd& q) { return checker.inCollision(q, s) ? 1.0 : 0.0; });
  const double cl = usPerCall(qs, [&](const Eigen::VectorXd& q) { return checker.clearance(q, s); });
  const double pc = usPerCall(qs, [&](const Eigen::VectorXd& q) {
    checker.capsuleClearances(q, s, 2.0, d);
    return d[0];
  });
  std::printf("50 x 1000 capsules: checker %.1f ms, inCollision %.2f ms, clearance %.2f ms, capsuleClearances(2mm) %.2f ms\n",
              build_ms, in / 1e3, cl / 1e3, pc / 1e3);
}
