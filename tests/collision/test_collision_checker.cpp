#include <catch2/catch.hpp>
#include <cmath>
#include <thread>

#include "arcik/collision/collision_world.hpp"
#include "arcik/errors.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "collision/collision_test_util.hpp"

using namespace arcik;
using namespace arcik::testing;

namespace {

Robot coplanarRobot(double radius) {
  std::vector<Section> s(4);
  for (auto& x : s) x.radius = radius;
  return Robot(s, "coplanar");
}

std::shared_ptr<const CollisionWorld> emptyWorld() { return std::make_shared<CollisionWorld>(); }

// Brute force over every pair the exclusion rule accepts: brute[i] = min(brute[i], d(i, j)).
void addSelfPairs(const CollisionChecker& checker, const std::vector<Capsule>& caps, std::vector<double>& brute) {
  for (int i = 0; i < checker.numCapsules(); ++i)
    for (int j = i + 1; j < checker.numCapsules(); ++j) {
      if (!checker.selfPairChecked(i, j)) continue;
      const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
      const double x = CollisionChecker::capsuleDistance(caps[a], caps[b]).distance;
      brute[a] = std::min(brute[a], x);
      brute[b] = std::min(brute[b], x);
    }
}

}  // namespace

TEST_CASE("checker clearance matches brute force from dense backbone points to spheres", "[collision]") {
  const double r = 4.0;
  const Robot robot = dcmSCdcr(r);
  Rng rng(21);
  std::vector<Eigen::VectorXd> configs;
  for (int t = 0; t < 60; ++t) configs.push_back(randomConfig(robot, rng));
  // Random spheres clear of the base (one there would touch every configuration), and a small
  // one on the last quarter of the backbone of every 8th configuration, so both colliding and
  // free configurations are compared whatever the seed (random spheres alone gave 4 colliding
  // configurations here, and 3 or fewer for 3 of 4 other seeds).
  std::vector<Obstacle> obs;
  while (obs.size() < 12) {
    const Eigen::Vector3d c = randomPoint(rng, -150, 300);
    const double radius = rng.uniform(5, 25);
    if (c.norm() > radius + r + 20.0) obs.push_back(Obstacle::sphere(c, radius));
  }
  for (std::size_t t = 0; t < configs.size(); t += 8) {
    const Matrix3X on = backbonePoints(robot, configs[t], 10);
    const int n = static_cast<int>(on.cols());
    obs.push_back(Obstacle::sphere(on.col(n - 1 - rng.index(n / 4)), rng.uniform(3, 6)));
  }
  auto world = std::make_shared<CollisionWorld>(obs);
  CollisionOptions opt;
  opt.self_collision = false;
  const CollisionChecker checker(robot, world, opt);
  auto scratch = checker.makeScratch();
  const double h = maxCapsuleInflation(robot, opt.capsules_per_section);
  int negative = 0;
  for (const Eigen::VectorXd& q : configs) {
    const Matrix3X pts = backbonePoints(robot, q, 400);  // 0.225 mm spacing
    double truth = kInfinity;
    for (int j = 0; j < pts.cols(); ++j)
      for (const auto& o : obs) truth = std::min(truth, (pts.col(j) - o.pose.translation()).norm() - o.radius - r);
    const ClosestPair cp = checker.closestPair(q, scratch);
    INFO("q " << q.transpose());
    // Conservative: never more clearance than the tube has; at most 2 sagittas less.
    CHECK(cp.distance <= truth + 1e-9);
    CHECK(cp.distance >= truth - 2 * h - 0.25);
    CHECK(cp.obstacle >= 0);
    CHECK(!cp.self());
    CHECK((cp.on_robot - cp.on_other).norm() == Approx(std::abs(cp.distance)).margin(1e-9));
    CHECK(checker.inCollision(q, scratch) == (cp.distance <= 0));
    negative += cp.distance < 0;
  }
  CHECK(negative >= 8);
  CHECK(negative < 57);
}

TEST_CASE("self-collision: folded robots collide, straight and gentle bends do not", "[collision]") {
  for (double radius : {0.0, 3.0, 8.0}) {
    for (int n : {4, 8, 16}) {
      INFO("radius " << radius << " n " << n);
      CollisionOptions opt;
      opt.capsules_per_section = n;
      const Robot flat = coplanarRobot(radius);
      const CollisionChecker checker(flat, emptyWorld(), opt);
      auto s = checker.makeScratch();
      // 4 x 2 rad = 8 rad > 2 pi: the robot curls past a full circle of radius 45 mm onto itself.
      const Eigen::VectorXd folded = Eigen::VectorXd::Constant(4, 2.0);
      CHECK(checker.inCollision(folded, s));
      const ClosestPair cp = checker.closestPair(folded, s);
      CHECK(cp.self());
      CHECK(cp.obstacle == -1);
      CHECK(cp.distance < 0);
      CHECK(checker.clearance(Eigen::VectorXd::Zero(4), s) > 0);
      CHECK(!checker.inCollision(Eigen::VectorXd::Zero(4), s));
      // Gentle bends of both robots: no self-collision.
      const Robot dcm = dcmSCdcr(radius);
      const CollisionChecker dcm_checker(dcm, emptyWorld(), opt);
      Rng rng(4);
      for (int t = 0; t < 100; ++t) {
        const Eigen::VectorXd q = randomConfig(dcm, rng, 0.5);  // |theta| <= pi / 3
        CHECK(!dcm_checker.inCollision(q, s));
        CHECK(!checker.inCollision(q, s));
        CHECK(dcm_checker.clearance(q, s) > 0);
      }
      // A U-turn in one plane (2 modules at +pi/2 and the other 2 straight) is smooth: no hit.
      CHECK(!checker.inCollision((Eigen::VectorXd(4) << kPi / 2, kPi / 2, 0, 0).finished(), s));
    }
  }
  // The rule itself: neighbours within 2 (r_i + r_j) of arc length are not paired.
  CollisionOptions opt;
  const CollisionChecker c(coplanarRobot(5.0), emptyWorld(), opt);
  std::int64_t pairs = 0;
  for (int i = 0; i < c.numCapsules(); ++i)
    for (int j = 0; j < c.numCapsules(); ++j) {
      // The rule of the header: j > i + 1 and an arc gap (j - i - 1) l/n of at least 2 (r + r).
      const bool rule = j > i + 1 && (j - i - 1) * 90.0 / 8 >= 20.0 - 1e-9;
      CHECK(c.selfPairChecked(i, j) == (rule || (i > j + 1 && (i - j - 1) * 90.0 / 8 >= 20.0 - 1e-9)));
      pairs += rule;
    }
  CHECK(pairs > 0);
  CHECK(c.numSelfPairs() == pairs);
  opt.self_collision = false;
  const CollisionChecker off(coplanarRobot(5.0), emptyWorld(), opt);
  CHECK(off.numSelfPairs() == 0);
  CHECK(!off.selfPairChecked(0, 20));
  auto s = off.makeScratch();
  CHECK(!off.inCollision(Eigen::VectorXd::Constant(4, 2.0), s));
  CHECK(off.clearance(Eigen::VectorXd::Constant(4, 2.0), s) == kInfinity);
}

TEST_CASE("per-capsule clearances match brute force and the minimum", "[collision]") {
  const Robot robot = coplanarRobot(4.0);
  Rng rng(8);
  auto world = std::make_shared<CollisionWorld>(randomObstacles(60, rng, -200, 300));
  const CollisionChecker checker(robot, world);
  auto s = checker.makeScratch();
  std::vector<double> d;
  d.reserve(64);
  for (int t = 0; t < 80; ++t) {
    const Eigen::VectorXd q = randomConfig(robot, rng, 1.3);
    const double cutoff = t % 2 ? 5.0 : kInfinity;
    checker.capsuleClearances(q, s, cutoff, d);
    REQUIRE(static_cast<int>(d.size()) == checker.numCapsules());
    const std::vector<Capsule> caps = capsuleChain(robot, q, 8);
    std::vector<double> brute(caps.size(), kInfinity);
    for (std::size_t i = 0; i < caps.size(); ++i)
      for (int o = 0; o < world->size(); ++o) brute[i] = std::min(brute[i], world->distance(caps[i], o).distance);
    addSelfPairs(checker, caps, brute);
    double min_brute = kInfinity;
    for (std::size_t i = 0; i < caps.size(); ++i) {
      CHECK(d[i] == (brute[i] < cutoff ? brute[i] : kInfinity));
      min_brute = std::min(min_brute, brute[i]);
    }
    CHECK(checker.clearance(q, s) == min_brute);
    CHECK(checker.inCollision(q, s) == (min_brute <= 0));
  }
}

TEST_CASE("per-section broad phase of the clearances equals brute force", "[collision]") {
  // capsuleClearances with a finite cutoff queries the tree once per section and then filters
  // per capsule, and withinMargin stops at the first pair below it; against every obstacle of a
  // dense world, several cutoffs (negative and 0 included) and capsule counts, with and without
  // self pairs.
  const Robot robot = dcmSCdcr(5.0);
  Rng rng(31);
  std::vector<Obstacle> obs = randomObstacles(300, rng, -150, 250);
  for (int i = 0; i < 300; ++i) obs.push_back(Obstacle::sphere(randomPoint(rng, -200, 400), rng.uniform(1, 8)));
  auto world = std::make_shared<CollisionWorld>(obs);
  int below = 0, within_yes = 0, within_no = 0;
  for (int per : {1, 3, 8}) {
    CollisionOptions opt;
    opt.capsules_per_section = per;
    opt.self_collision = per != 3;
    const CollisionChecker checker(robot, world, opt);
    auto s = checker.makeScratch();
    std::vector<double> d;
    for (int t = 0; t < 40; ++t) {
      const Eigen::VectorXd q = randomConfig(robot, rng);
      const std::vector<Capsule> caps = capsuleChain(robot, q, per);
      std::vector<double> brute(caps.size(), kInfinity);
      for (std::size_t i = 0; i < caps.size(); ++i)
        for (int o = 0; o < world->size(); ++o) {
          const double x = world->distance(caps[i], o).distance;
          CHECK(world->signedDistance(caps[i], o) == x);
          brute[i] = std::min(brute[i], x);
        }
      addSelfPairs(checker, caps, brute);
      const double min_brute = *std::min_element(brute.begin(), brute.end());
      for (double cutoff : {-1.0, 0.0, 2.0, 30.0}) {
        checker.capsuleClearances(q, s, cutoff, d);
        REQUIRE(d.size() == caps.size());
        for (std::size_t i = 0; i < caps.size(); ++i) {
          CHECK(d[i] == (brute[i] < cutoff ? brute[i] : kInfinity));
          below += brute[i] < cutoff;
        }
        // The early-exit rejection test: yes exactly when some capsule is below the margin.
        const bool within = checker.withinMargin(q, s, cutoff);
        CHECK(within == (min_brute < cutoff));
        (within ? within_yes : within_no) += 1;
      }
      // A clearance equal to the margin is not within it (the penalty is 0 there); the next
      // larger margin is.
      if (min_brute < kInfinity) {
        CHECK(!checker.withinMargin(q, s, min_brute));
        CHECK(checker.withinMargin(q, s, std::nextafter(min_brute, kInfinity)));
      }
    }
  }
  CHECK(below > 100);  // the worlds are dense enough for the cutoffs to matter
  CHECK(within_yes > 100);  // both answers occur (36 of the 480 are no)
  CHECK(within_no > 20);
}

TEST_CASE("concurrent queries from two threads give identical results", "[collision]") {
  const Robot robot = dcmSCdcr(5.0);
  Rng rng(99);
  auto obstacles = randomObstacles(150, rng);
  obstacles.push_back(Obstacle::fromMesh(at(Eigen::Vector3d(20, 0, 200)), cubeMesh(Eigen::Vector3d(30, 30, 30))));
  const auto checker = std::make_shared<const CollisionChecker>(robot, std::make_shared<CollisionWorld>(obstacles));
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 300; ++i) qs.push_back(randomConfig(robot, rng));
  auto run = [&](std::vector<double>& out) {
    auto s = checker->makeScratch();
    std::vector<double> d;
    for (const auto& q : qs) {
      const ClosestPair cp = checker->closestPair(q, s);
      out.push_back(cp.distance);
      out.push_back(cp.capsule + 1000.0 * cp.obstacle);
      out.push_back(checker->inCollision(q, s));
      checker->capsuleClearances(q, s, 3.0, d);
      for (double x : d) out.push_back(x);
    }
  };
  std::vector<double> serial, a, b;
  run(serial);
  std::thread ta([&] { run(a); });
  std::thread tb([&] { run(b); });
  ta.join();
  tb.join();
  CHECK(a == serial);
  CHECK(b == serial);
}

TEST_CASE("withinMargin at a margin equal to a clearance: no pair is skipped by rounding", "[collision]") {
  // A margin equal to a pair's distance is not within it, the next double up is, whatever the
  // bounds the skips compare (boxes, bounding spheres) round to. Obstacles just beyond a
  // capsule's box face (where a box gap and the distance nearly agree), and self pairs of the
  // straight robot (distance exactly 89, 44 and 29 mm).
  const Robot robot = dcmSCdcr(5.0);
  Rng rng(7);
  CollisionOptions no_self;
  no_self.self_collision = false;
  int placed = 0;
  for (int t = 0; t < 400; ++t) {
    const Eigen::VectorXd q = randomConfig(robot, rng);
    const std::vector<Capsule> caps = capsuleChain(robot, q, no_self.capsules_per_section);
    const Capsule& c = caps[caps.size() - 1 - static_cast<std::size_t>(rng.index(3))];
    const int axis = rng.index(2) ? 0 : 2;
    const bool up = rng.index(2);
    Eigen::Vector3d centre = (up ? (c.a[axis] > c.b[axis]) : (c.a[axis] < c.b[axis])) ? c.a : c.b;
    const double radius = rng.uniform(1, 20);
    centre[axis] += (up ? 1 : -1) * (c.radius + radius + rng.uniform(0.1, 5));
    const Obstacle o = t % 2 ? Obstacle::sphere(centre, radius) : Obstacle::capsule(at(centre), radius, 0.0);
    const auto world = std::make_shared<CollisionWorld>(std::vector<Obstacle>{o});
    const CollisionChecker checker(robot, world, no_self);
    auto s = checker.makeScratch();
    double d = kInfinity;
    for (const Capsule& k : caps) d = std::min(d, world->distance(k, 0).distance);
    CHECK(checker.clearance(q, s) == d);  // (negative where the obstacle reaches another capsule)
    CHECK_FALSE(checker.withinMargin(q, s, d));
    CHECK(checker.withinMargin(q, s, std::nextafter(d, kInfinity)));
    placed += d > 0.0;
  }
  CHECK(placed > 200);  // most just beyond the face
  for (const int per : {1, 2, 3}) {
    CollisionOptions opt;
    opt.capsules_per_section = per;
    const CollisionChecker checker(dcmSCdcr(0.5), emptyWorld(), opt);
    auto s = checker.makeScratch();
    const Eigen::VectorXd q = checker.robot().straightConfiguration();
    const double d = checker.clearance(q, s);
    INFO(per << " capsules per section: clearance " << d);
    CHECK(d > 0.0);
    CHECK_FALSE(checker.withinMargin(q, s, d));
    CHECK(checker.withinMargin(q, s, std::nextafter(d, kInfinity)));
  }
}

TEST_CASE("checker rejects invalid inputs", "[collision]") {
  CHECK_THROWS_AS(CollisionChecker(dcmSCdcr(), nullptr), ParameterError);
  CollisionOptions bad;
  bad.capsules_per_section = -1;
  CHECK_THROWS_AS(CollisionChecker(dcmSCdcr(), emptyWorld(), bad), ParameterError);
  const CollisionChecker c(dcmSCdcr(), emptyWorld());
  auto s = c.makeScratch();
  CHECK_THROWS_AS(c.inCollision(Eigen::VectorXd::Zero(3), s), ModelError);
  CHECK_THROWS_AS(c.withinMargin(Eigen::VectorXd::Zero(3), s, 2.0), ModelError);
  const Eigen::VectorXd q = dcmSCdcr().straightConfiguration();
  CHECK_THROWS_AS(c.withinMargin(q, s, kInfinity), ParameterError);
  CHECK_THROWS_AS(c.withinMargin(q, s, std::nan("")), ParameterError);
}
