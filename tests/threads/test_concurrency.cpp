// Concurrency: one solver, robot, problem and collision world shared by several threads at
// once give exactly the sequential results. Run under ThreadSanitizer by the sanitize stage
// (scripts/quickstart.sh sanitize: `arcik_tests "[threads]"`), where any data race fails.

#include <catch2/catch.hpp>

#include <memory>
#include <thread>
#include <vector>

#include "arcik/collision/collision_world.hpp"
#include "arcik/ik/collision_aware.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/model/presets.hpp"
#include "collision/collision_test_util.hpp"

using namespace arcik;
using arcik::testing::at;

namespace {

constexpr int kThreads = 4;

// Every shape type, the mesh included (FCL's BVH distance is the one non-closed-form query).
std::shared_ptr<const CollisionWorld> mixedWorld() {
  std::vector<Obstacle> obs;
  obs.push_back(Obstacle::sphere(Eigen::Vector3d(40, 0, 200), 15));
  obs.push_back(Obstacle::box(at(Eigen::Vector3d(-60, 40, 150), Eigen::Vector3d(0, 0, 0.4)), Eigen::Vector3d(30, 20, 40)));
  obs.push_back(Obstacle::cylinder(at(Eigen::Vector3d(0, -70, 120), Eigen::Vector3d(0.3, 0, 0)), 8, 80));
  obs.push_back(Obstacle::capsule(at(Eigen::Vector3d(70, 70, 260), Eigen::Vector3d(1.5, 0, 0)), 6, 60));
  obs.push_back(Obstacle::fromMesh(at(Eigen::Vector3d(-40, -40, 300), Eigen::Vector3d(0, 0, 0.7)),
                                   arcik::testing::cubeMesh(Eigen::Vector3d(25, 25, 25))));
  return std::make_shared<const CollisionWorld>(std::move(obs));
}

// Runs job(i) for i in [0, n) on kThreads threads, interleaved.
template <class Job>
void parallelFor(int n, const Job& job) {
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&, t] {
      for (int i = t; i < n; i += kThreads) job(i);
    });
  for (auto& th : pool) th.join();
}

}  // namespace

TEST_CASE("collision-aware IK: one solver, robot and world shared by threads", "[threads][collision][solver]") {
  const Robot robot = dcmSCdcr(5.0);
  const auto checker = std::make_shared<const CollisionChecker>(robot, mixedWorld());
  const std::vector<Eigen::Vector3d> targets = {{60, 60, 270}, {-50, 30, 250}, {20, -80, 230}, {0, 0, 355}};
  for (const std::string name : {"pso_lm", "pso", "lm"}) {
    DYNAMIC_SECTION(name) {
      const auto solver = makeSolver(name);
      const IkProblem base(checker->robotPtr(), targets[0]);
      constexpr int n = 8;
      auto solveOne = [&](int i) {
        SolveOptions o;
        o.seed = static_cast<std::uint64_t>(10 + i);
        o.population = 12;
        o.iterations = 20;
        return solveCollisionAware(*solver, base.withTarget(targets[static_cast<std::size_t>(i) % targets.size()]),
                                   checker, o, i % 2 == 0);
      };
      std::vector<CollisionAwareResult> sequential, parallel(n);
      for (int i = 0; i < n; ++i) sequential.push_back(solveOne(i));
      parallelFor(n, [&](int i) { parallel[static_cast<std::size_t>(i)] = solveOne(i); });
      for (int i = 0; i < n; ++i) {
        const auto& s = sequential[static_cast<std::size_t>(i)];
        const auto& p = parallel[static_cast<std::size_t>(i)];
        INFO("job " << i);
        CHECK(p.ik.q == s.ik.q);
        CHECK(p.ik.error_mm == s.ik.error_mm);
        CHECK(p.ik.status == s.ik.status);
        CHECK(p.clearance_mm == s.clearance_mm);
        CHECK(p.status == s.status);
      }
    }
  }
}

TEST_CASE("CollisionChecker queries from several threads match sequential ones", "[threads][collision]") {
  const Robot robot = dcmSCdcr(5.0);
  CollisionOptions options;
  options.self_collision = true;
  const CollisionChecker checker(robot, mixedWorld(), options);
  Rng rng(99);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 64; ++i) qs.push_back(arcik::testing::randomConfig(robot, rng));
  {
    // And a colliding one drawn on purpose: the 64 random ones hold none for 2 % of seeds.
    auto scratch = checker.makeScratch();
    for (int tries = 0; tries < 10000; ++tries) {
      const Eigen::VectorXd q = arcik::testing::randomConfig(robot, rng);
      if (checker.inCollision(q, scratch)) {
        qs.push_back(q);
        break;
      }
    }
  }

  struct Answer {
    bool collides = false;
    ClosestPair closest;
    std::vector<double> per_capsule;
  };
  auto query = [&](const Eigen::VectorXd& q, CollisionChecker::Scratch& scratch) {
    Answer a;
    a.collides = checker.inCollision(q, scratch);
    a.closest = checker.closestPair(q, scratch);
    checker.capsuleClearances(q, scratch, 30.0, a.per_capsule);
    return a;
  };
  std::vector<Answer> sequential;
  {
    auto scratch = checker.makeScratch();
    for (const auto& q : qs) sequential.push_back(query(q, scratch));
  }
  std::vector<Answer> parallel(qs.size());
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&, t] {
      auto scratch = checker.makeScratch();  // per thread, as documented
      for (std::size_t i = static_cast<std::size_t>(t); i < qs.size(); i += kThreads) parallel[i] = query(qs[i], scratch);
    });
  for (auto& th : pool) th.join();
  int colliding = 0;
  for (std::size_t i = 0; i < qs.size(); ++i) {
    INFO("configuration " << i);
    CHECK(parallel[i].collides == sequential[i].collides);
    CHECK(parallel[i].closest.distance == sequential[i].closest.distance);
    CHECK(parallel[i].closest.obstacle == sequential[i].closest.obstacle);
    CHECK(parallel[i].per_capsule == sequential[i].per_capsule);
    colliding += sequential[i].collides ? 1 : 0;
  }
  // Both outcomes occur, so the queries exercised the penetration paths too.
  CHECK(colliding > 0);
  CHECK(colliding < static_cast<int>(qs.size()));
}

TEST_CASE("CollisionWorld distance queries, mesh included, from several threads", "[threads][collision][mesh]") {
  const auto world = mixedWorld();
  Rng rng(5);
  std::vector<Capsule> caps;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d a = arcik::testing::randomPoint(rng, -100, 320);
    caps.push_back(arcik::testing::makeCapsule(a, a + arcik::testing::randomPoint(rng, -30, 30), rng.uniform(1, 8)));
  }
  const int m = world->size();
  auto all = [&](std::size_t i) {
    std::vector<double> d;
    for (int k = 0; k < m; ++k) d.push_back(world->distance(caps[i], k).distance);
    d.push_back(world->nearest(caps[i]).distance);
    return d;
  };
  std::vector<std::vector<double>> sequential, parallel(caps.size());
  for (std::size_t i = 0; i < caps.size(); ++i) sequential.push_back(all(i));
  parallelFor(static_cast<int>(caps.size()), [&](int i) { parallel[static_cast<std::size_t>(i)] = all(static_cast<std::size_t>(i)); });
  for (std::size_t i = 0; i < caps.size(); ++i) CHECK(parallel[i] == sequential[i]);
}
