#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "arcik/errors.hpp"
#include "arcik/kinematics/capsule_chain.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "collision/collision_test_util.hpp"

using namespace arcik;
using namespace arcik::testing;

namespace {

double pointSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Largest (distance to the nearest capsule axis - that capsule's radius) over dense points of
// the true tube: discs of radius r perpendicular to the backbone at backbonePose. <= 0 means
// every sampled tube point is inside the union of capsules. `radius_offset` shrinks the capsules.
double worstExcess(const Robot& robot, const Eigen::VectorXd& q, const std::vector<Capsule>& caps, double radius_offset = 0) {
  double worst = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < robot.numSections(); ++k) {
    const double r = robot.section(k).radius;
    for (int i = 0; i <= 240; ++i) {
      const Eigen::Isometry3d x = backbonePose(robot, q, k, i / 240.0);
      const int rings = r > 0 ? 24 : 1;
      for (int j = 0; j < rings; ++j) {
        const double a = 2 * kPi * j / rings;
        const Eigen::Vector3d p = x * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0);
        double best = std::numeric_limits<double>::infinity();
        for (const Capsule& c : caps) best = std::min(best, pointSegment(p, c.a, c.b) - (c.radius - radius_offset));
        worst = std::max(worst, best);
      }
    }
  }
  return worst;
}

Robot wideRobot(double radius) {
  // A free bending plane and bends beyond pi in one capsule (n = 1): the sagitta bound must
  // hold for sub-arcs longer than a half circle too.
  std::vector<Section> s(3);
  s[0].length = 40;
  s[0].phi = 0.3;
  s[1].length = 120;
  s[1].phi_free = true;
  s[1].theta_min = -6.0;
  s[1].theta_max = 6.0;
  s[2].length = 65;
  s[2].phi = -2.0;
  s[2].theta_min = -3.0;
  s[2].theta_max = 3.0;
  for (auto& x : s) x.radius = radius;
  return Robot(s, "wide");
}

}  // namespace

TEST_CASE("arc sagitta is exact, finite and continuous at theta = 0", "[collision]") {
  CHECK(arcSagitta(10.0, 0.0) == 0.0);
  for (double a : {1e-8, 1e-4, 1e-2, 0.5, 2.0, 3.0}) {
    const double rho = 10.0 / a, direct = rho * 2 * std::pow(std::sin(a / 4), 2);  // rho (1 - cos(a/2))
    CHECK(arcSagitta(10.0, a) == Approx(direct).epsilon(1e-12));
    CHECK(arcSagitta(10.0, -a) == arcSagitta(10.0, a));
  }
  CHECK(arcSagitta(10.0, 1e-9) == Approx(10.0 * 1e-9 / 8).epsilon(1e-6));  // l delta / 8 for small delta
  CHECK(std::isfinite(arcSagitta(10.0, 20.0)));
  CHECK(arcSagitta(10.0, 20.0) == Approx(2 * 10.0 / (2 * kPi)));  // capped at a diameter
}

TEST_CASE("capsule chain follows the backbone and reuses its buffer", "[collision]") {
  const Robot robot = dcmSCdcr(5.0);
  Rng rng(3);
  std::vector<Capsule> caps;
  caps.reserve(64);
  const Capsule* data = caps.data();
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = randomConfig(robot, rng);
    for (int n : {1, 4, 8, 16}) {
      capsuleChain(robot, q, n, caps);
      REQUIRE(static_cast<int>(caps.size()) == numCapsules(robot, n));
      CHECK(caps.data() == data);  // no reallocation
      const Matrix3X pts = backbonePoints(robot, q, n);
      for (int i = 0; i < static_cast<int>(caps.size()); ++i) {
        const Capsule& c = caps[static_cast<std::size_t>(i)];
        CHECK((c.a - pts.col(i)).norm() < 1e-10);
        CHECK((c.b - pts.col(i + 1)).norm() < 1e-10);
        CHECK(c.section == i / n);
        const double th = q[c.section] / n;
        CHECK(c.radius == Approx(5.0 + arcSagitta(90.0 / n, th)).epsilon(1e-14));
      }
    }
  }
  CHECK_THROWS_AS(capsuleChain(robot, Eigen::VectorXd::Zero(4), 0), ParameterError);
  CHECK_THROWS_AS(capsuleChain(robot, Eigen::VectorXd::Zero(3), 8), ModelError);
  // Straight: segments along z, no inflation.
  capsuleChain(robot, Eigen::VectorXd::Zero(4), 8, caps);
  for (const Capsule& c : caps) CHECK(c.radius == 5.0);
}

TEST_CASE("capsule chain contains the true tube (conservative)", "[collision]") {
  Rng rng(5);
  for (double radius : {0.0, 2.0, 8.0}) {
    for (const Robot& robot : {dcmSCdcr(radius), wideRobot(radius)}) {
      std::vector<Eigen::VectorXd> qs;
      qs.push_back(Eigen::VectorXd::Zero(robot.numVariables()));
      qs.push_back(robot.lowerBounds());
      qs.push_back(robot.upperBounds());
      for (int t = 0; t < 4; ++t) qs.push_back(randomConfig(robot, rng));
      for (int n : {1, 2, 4, 8, 16}) {
        for (const auto& q : qs) {
          INFO(robot.name() << " radius " << radius << " n " << n << " q " << q.transpose());
          const std::vector<Capsule> caps = capsuleChain(robot, q, n);
          CHECK(worstExcess(robot, q, caps) <= 1e-9);
        }
        // Without the inflation some tube point of a bent robot falls outside: the test can fail.
        const Eigen::VectorXd q = robot.upperBounds();
        const double h = maxCapsuleInflation(robot, n);
        if (h > 1e-3) CHECK(worstExcess(robot, q, capsuleChain(robot, q, n), h) > 0.5 * h);
      }
    }
  }
}

// The trade-off behind capsules_per_section = 8 (docs/collision.md). Run with
// ./build/tests/arcik_tests "[.bench][capsules]" -s
TEST_CASE("capsule count trade-off", "[.bench][capsules]") {
  const Robot robot = dcmSCdcr(5.0);
  Rng rng(1);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 2000; ++i) qs.push_back(randomConfig(robot, rng));
  std::printf("n  max_inflation_mm  volume_over_approx_at_bounds  chain_ns\n");
  for (int n : {2, 4, 8, 16, 32}) {
    std::vector<Capsule> caps;
    caps.reserve(256);
    const auto t0 = std::chrono::steady_clock::now();
    double sink = 0;
    for (int rep = 0; rep < 20; ++rep)
      for (const auto& q : qs) {
        capsuleChain(robot, q, n, caps);
        sink += caps.back().b.x();
      }
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / (20.0 * qs.size());
    // Volume ratio of an inflated to the true tube (capsule caps ignored): ((r + h) / r)^2.
    const double h = maxCapsuleInflation(robot, n), ratio = std::pow((5.0 + h) / 5.0, 2);
    std::printf("%-2d %16.4f %29.3f %9.1f  (%g)\n", n, h, ratio, ns, sink > 0 ? 0.0 : 1.0);
  }
}
