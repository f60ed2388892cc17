// The thread-safety contracts of docs/thread_safety.md that test_concurrency.cpp does not cover:
// kinematics of one shared Robot, one loaded Scene and SceneSetup shared by solving threads,
// the planning validity checker and motion validator, the IK goal region and the lazy goal's
// counters, and concurrent atomic writes of one file. Every threaded result is compared with
// the sequential one; the sanitize stage runs these under ThreadSanitizer.

#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ompl/base/ScopedState.h>
#include <ompl/util/Console.h>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "analysis/scene_runs.hpp"
#include "arcik/io/scene_setup.hpp"
#include "arcik/cost/collision_penalty.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"
#include "arcik/io/atomic_file.hpp"
#include "arcik/io/scene.hpp"
#include "arcik/kinematics/capsule_chain.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "arcik/planning/motion_planner.hpp"
#include "arcik/planning/state_space.hpp"
#include "arcik/planning/validity_checker.hpp"
#include "collision/collision_test_util.hpp"

using namespace arcik;
namespace fs = std::filesystem;

namespace {

constexpr int kThreads = 4;

// Runs job(i) for i in [0, n) on `threads` threads, interleaved.
template <class Job>
void parallelFor(int n, const Job& job, int threads = kThreads) {
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (int i = t; i < n; i += threads) job(i);
    });
  for (auto& th : pool) th.join();
}

std::shared_ptr<const CollisionChecker> twoSpheres() {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  return std::make_shared<const CollisionChecker>(
      dcmSCdcr(10.0), std::make_shared<const CollisionWorld>(std::vector<Obstacle>{
                          Obstacle::sphere({30, 0, 180}, 80), Obstacle::sphere({30, 0, 280}, 80)}));
}

}  // namespace

TEST_CASE("FK, Jacobian and capsule chains of one shared robot from several threads", "[threads][fk]") {
  const Robot robot = dcmSCdcr(5.0);
  Rng rng(3);
  constexpr int n = 48;
  Eigen::MatrixXd qs(robot.numVariables(), n);
  for (int i = 0; i < n; ++i) qs.col(i) = arcik::testing::randomConfig(robot, rng);

  struct Answer {
    Eigen::Vector3d tip;
    Matrix3X jacobian;
    std::vector<Capsule> chain;
  };
  // Output buffers are per thread (reused across its queries, as a hot loop would).
  auto query = [&](int i, Matrix3X& jac, std::vector<Capsule>& caps) {
    Answer a;
    const Eigen::VectorXd q = qs.col(i);
    a.tip = tipPosition(robot, q);
    positionJacobian(robot, q, jac);
    a.jacobian = jac;
    capsuleChain(robot, q, 8, caps);
    a.chain = caps;
    return a;
  };
  std::vector<Answer> sequential, parallel(n);
  {
    Matrix3X jac;
    std::vector<Capsule> caps;
    for (int i = 0; i < n; ++i) sequential.push_back(query(i, jac, caps));
  }
  std::vector<Matrix3X> batches(kThreads);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&, t] {
      Matrix3X jac;
      std::vector<Capsule> caps;
      for (int i = t; i < n; i += kThreads) parallel[static_cast<std::size_t>(i)] = query(i, jac, caps);
      batches[static_cast<std::size_t>(t)] = tipPositions(robot, qs);  // the batched (SIMD) path
    });
  for (auto& th : pool) th.join();
  const Matrix3X batch = tipPositions(robot, qs);
  for (int i = 0; i < n; ++i) {
    const auto& s = sequential[static_cast<std::size_t>(i)];
    const auto& p = parallel[static_cast<std::size_t>(i)];
    INFO("configuration " << i);
    CHECK(p.tip == s.tip);
    CHECK(p.jacobian == s.jacobian);
    REQUIRE(p.chain.size() == s.chain.size());
    for (std::size_t k = 0; k < s.chain.size(); ++k) {
      CHECK(p.chain[k].a == s.chain[k].a);
      CHECK(p.chain[k].b == s.chain[k].b);
      CHECK(p.chain[k].radius == s.chain[k].radius);
    }
  }
  for (const auto& b : batches) CHECK(b == batch);
}

TEST_CASE("scenes load concurrently and one SceneSetup serves several solving threads", "[threads][scene]") {
  // Every shape type, a mesh read from its STL file included.
  const std::string path = std::string(ARCIK_SOURCE_DIR) + "/scenes/example_all_shapes.yaml";
  const Scene scene = loadScene(path);
  std::vector<std::unique_ptr<Scene>> loaded(kThreads);
  parallelFor(kThreads, [&](int i) { loaded[static_cast<std::size_t>(i)] = std::make_unique<Scene>(loadScene(path)); });
  for (const auto& s : loaded) {
    REQUIRE(s->obstacles.size() == scene.obstacles.size());
    for (std::size_t k = 0; k < scene.obstacles.size(); ++k) {
      CHECK(s->obstacles[k].name == scene.obstacles[k].name);
      CHECK(s->obstacles[k].pose.matrix() == scene.obstacles[k].pose.matrix());
      if (scene.obstacles[k].mesh) CHECK(s->obstacles[k].mesh->vertices == scene.obstacles[k].mesh->vertices);
    }
    CHECK(s->goal.position == scene.goal.position);
    CHECK(s->start == scene.start);
  }

  const SceneSetup setup = makeSceneSetup(scene);
  SceneRunPlan plan = scenePlan(scene);
  plan.options.population = 12;
  plan.options.iterations = 20;
  plan.runs = 1;
  constexpr int n = 6;
  auto runOne = [&](int i) {
    SceneRunPlan p = plan;
    p.options.seed = sceneRunSeed(7, i);
    p.penalize = i % 2 == 0;
    return runScene(setup, p).front();
  };
  std::vector<SceneRun> sequential, parallel(n);
  for (int i = 0; i < n; ++i) sequential.push_back(runOne(i));
  parallelFor(n, [&](int i) { parallel[static_cast<std::size_t>(i)] = runOne(i); }, 2);
  for (int i = 0; i < n; ++i) {
    const auto& s = sequential[static_cast<std::size_t>(i)];
    const auto& p = parallel[static_cast<std::size_t>(i)];
    INFO("run " << i);
    CHECK(p.result.ik.q == s.result.ik.q);
    CHECK(p.result.clearance_mm == s.result.clearance_mm);
    CHECK(p.obstacle_clearance_mm == s.obstacle_clearance_mm);
    CHECK(p.result.status == s.result.status);
  }
}

TEST_CASE("the planning validity checker and motion validator are shared by threads", "[threads][planning]") {
  const auto checker = twoSpheres();
  const MotionPlanner mp(checker);
  const auto& si = mp.spaceInformation();
  const Robot& robot = checker->robot();
  Rng rng(11);
  constexpr int n = 40;
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < n + 1; ++i) qs.push_back(arcik::testing::randomConfig(robot, rng, 0.5));

  struct Answer {
    bool valid = false;
    double clearance = 0.0;
    bool motion = false;  // through OMPL's SpaceInformation: TubeMotionValidator
  };
  auto query = [&](int i) {
    Answer a;
    const auto& q = qs[static_cast<std::size_t>(i)];
    a.valid = mp.isValid(q);
    a.clearance = static_cast<const CollisionValidityChecker&>(*si->getStateValidityChecker()).clearance(q);
    ompl::base::ScopedState<> s1(si), s2(si);
    toState(q, s1.get());
    toState(qs[static_cast<std::size_t>(i) + 1], s2.get());
    a.motion = si->checkMotion(s1.get(), s2.get());
    return a;
  };
  std::vector<Answer> sequential, parallel(n);
  for (int i = 0; i < n; ++i) sequential.push_back(query(i));
  parallelFor(n, [&](int i) { parallel[static_cast<std::size_t>(i)] = query(i); });
  int valid = 0;
  for (int i = 0; i < n; ++i) {
    INFO("configuration " << i);
    CHECK(parallel[static_cast<std::size_t>(i)].valid == sequential[static_cast<std::size_t>(i)].valid);
    CHECK(parallel[static_cast<std::size_t>(i)].clearance == sequential[static_cast<std::size_t>(i)].clearance);
    CHECK(parallel[static_cast<std::size_t>(i)].motion == sequential[static_cast<std::size_t>(i)].motion);
    valid += sequential[static_cast<std::size_t>(i)].valid ? 1 : 0;
  }
  // Both outcomes occur, so the threads ran the colliding and the free paths.
  CHECK(valid > 0);
  CHECK(valid < n);
}

TEST_CASE("an IK goal region sampled by two threads keeps the sequential samples", "[threads][planning]") {
  const auto checker = twoSpheres();
  const MotionPlanner mp(checker);
  IkProblem problem(checker->robotPtr(), Eigen::Vector3d(40, 100, 180));
  problem.addTerm(std::make_shared<CollisionPenalty>(checker));
  IkGoalOptions o;
  o.max_samples = 4;
  o.max_attempts = 12;
  const auto solver = std::make_shared<const PsoLmSolver>();
  constexpr int calls = 6;
  IkGoalRegion sequential(mp.spaceInformation(), solver, problem, o);
  {
    ompl::base::ScopedState<> st(mp.spaceInformation());
    for (int i = 0; i < calls; ++i) sequential.sampleGoal(st.get());
  }
  IkGoalRegion shared(mp.spaceInformation(), solver, problem, o);
  std::vector<double> distances(calls);  // Catch's assertions are not thread-safe: check afterwards
  parallelFor(calls, [&](int i) {
    ompl::base::ScopedState<> st(mp.spaceInformation());
    shared.sampleGoal(st.get());
    distances[static_cast<std::size_t>(i)] = shared.distanceGoal(st.get());
    (void)shared.maxSampleCount();
  }, 2);
  for (const double d : distances) CHECK(d <= o.tolerance_mm);
  // Attempts run one at a time under the region's mutex, in attempt order: the same samples.
  CHECK(shared.samples() == sequential.samples());
  CHECK(shared.attempts() == sequential.attempts());
  CHECK(!sequential.samples().empty());
}

TEST_CASE("the lazy goal's attempt count may be read while it samples", "[threads][planning]") {
  const auto checker = twoSpheres();
  const MotionPlanner mp(checker);
  IkProblem problem(checker->robotPtr(), Eigen::Vector3d(40, 100, 180));
  problem.addTerm(std::make_shared<CollisionPenalty>(checker));
  IkGoalOptions o;
  o.max_samples = 2;
  LazyIkGoal goal(mp.spaceInformation(), std::make_shared<const PsoLmSolver>(), problem, o);
  int last = 0;
  bool monotone = true;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);  // sanitizer builds are slow
  while (goal.getStateCount() < 2 && std::chrono::steady_clock::now() < give_up) {
    const int a = goal.attempts();  // read while the sampling thread writes it
    monotone = monotone && a >= last;
    last = a;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  goal.stopSampling();
  CHECK(monotone);
  CHECK(goal.getStateCount() == 2);
  CHECK(goal.attempts() >= 2);
}

TEST_CASE("concurrent atomic writes of one file leave one whole version", "[threads][io]") {
  const fs::path dir = fs::path(ARCIK_BINARY_DIR) / "test_output" / ("threads_atomic_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string path = (dir / "out.txt").string();
  constexpr int writes = 10;
  std::vector<std::string> contents;
  for (int t = 0; t < kThreads; ++t) contents.push_back(std::string(64 * 1024, static_cast<char>('a' + t)));
  parallelFor(kThreads * writes, [&](int i) { writeFileAtomically(path, contents[static_cast<std::size_t>(i % kThreads)]); });
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string got = ss.str();
  bool whole = false;
  for (const auto& c : contents) whole = whole || got == c;
  CHECK(whole);
  int entries = 0;  // no temporary left behind
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++entries;
  }
  CHECK(entries == 1);
  fs::remove_all(dir);
}
