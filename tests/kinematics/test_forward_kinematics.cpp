#include <catch2/catch.hpp>
#include <cmath>

#include "arcik/errors.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "kinematics/fk_internal.hpp"
#include "arcik/model/presets.hpp"
#include "arcik/ik/rng.hpp"
#include "kinematics/fk_test_util.hpp"
#include "support/oracles.hpp"

using namespace arcik;
using fktest::randomConfig;
using Catch::Matchers::WithinAbs;

namespace {

Robot mixedRobot() {
  // Unequal lengths, a free bending plane and an oblique fixed one.
  std::vector<Section> s(3);
  s[0].length = 40;
  s[0].phi = 0.3;
  s[1].length = 120;
  s[1].phi_free = true;
  s[2].length = 65;
  s[2].phi = -2.0;
  s[2].theta_min = -3.0;
  s[2].theta_max = 3.0;
  return Robot(s, "mixed");
}

}  // namespace

TEST_CASE("straight robot tip is (0, 0, 360)", "[fk]") {
  const Robot r = dcmSCdcr();
  const Eigen::Vector3d tip = tipPosition(r, Eigen::VectorXd::Zero(4));
  CHECK(tip.isApprox(Eigen::Vector3d(0, 0, 360), 1e-15));
  CHECK(tipPose(r, Eigen::VectorXd::Zero(4)).linear().isIdentity(1e-15));
}

TEST_CASE("single bent section matches the circular-arc closed form", "[fk]") {
  for (double phi : {0.0, kPi / 2, 1.1, -2.5}) {
    for (double theta : {kPi / 2, -kPi / 2, 0.3, 2.0, -1e-4, 1e-2}) {
      Section s;
      s.length = 90;
      s.phi = phi;
      s.theta_min = -3;
      s.theta_max = 3;
      const Robot r({s});
      const double rad = 90.0 / theta;
      const double v = 2 * std::pow(std::sin(theta / 2), 2);  // 1 - cos without cancellation
      const Eigen::Vector3d expected(rad * v * std::cos(phi), rad * v * std::sin(phi), rad * std::sin(theta));
      const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, theta);
      CHECK((tipPosition(r, q) - expected).norm() < 1e-11);
      // Tangent at the tip: rotated from z by theta within the bending plane.
      const Eigen::Vector3d tangent(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      CHECK((tipPose(r, q).linear().col(2) - tangent).norm() < 1e-14);
    }
  }
}

TEST_CASE("quarter circles of the DCM-S-CDCR", "[fk]") {
  const Robot r = dcmSCdcr();
  const double rad = 90.0 / (kPi / 2);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  q[0] = kPi / 2;  // module 1 bends about y0 towards +x; the rest then lie along +x
  CHECK((tipPosition(r, q) - Eigen::Vector3d(rad + 270, 0, rad)).norm() < 1e-11);
  q.setZero();
  q[1] = kPi / 2;  // module 2 bends in the y-z plane (phi = pi/2), a rotation about x by -theta
  CHECK((tipPosition(r, q) - Eigen::Vector3d(0, rad + 180, 90 + rad)).norm() < 1e-11);
  CHECK(tipPose(r, q).linear().isApprox(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix(), 1e-14));
  // Two coplanar quarter circles of equal curvature form one half circle of length 180.
  q.setZero();
  q[0] = kPi / 2;
  q[2] = kPi / 2;
  std::vector<Section> same = r.sections();
  same[1].phi = 0.0;
  const Robot coplanar(same);
  Eigen::VectorXd q2 = Eigen::VectorXd::Zero(4);
  q2[0] = kPi / 2;
  q2[1] = kPi / 2;
  CHECK((tipPosition(coplanar, q2) - Eigen::Vector3d(2 * rad, 0, -180)).norm() < 1e-11);
}

TEST_CASE("FK agrees with an integration of the backbone ODE", "[fk]") {
  Rng rng(7);
  for (const Robot& r : {dcmSCdcr(), mixedRobot()}) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q = randomConfig(r, rng);
      if (trial == 0) q.setZero();
      if (trial == 1) q = r.upperBounds();
      if (trial == 2) q = r.lowerBounds();
      if (trial == 3) q = Eigen::VectorXd::Constant(q.size(), 1e-7);
      const Eigen::Isometry3d exact = tipPose(r, q), ode = testing::integrateBackbone(r, q, 400);
      CHECK((exact.translation() - ode.translation()).norm() < 1e-7);
      CHECK((exact.linear() - ode.linear()).norm() < 1e-9);
      CHECK((tipPosition(r, q) - exact.translation()).norm() < 1e-11);
    }
  }
}

TEST_CASE("frames are rotations and the backbone is tangent-continuous", "[fk]") {
  Rng rng(11);
  const Robot r = mixedRobot();
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = randomConfig(r, rng);
    const auto frames = sectionFrames(r, q);
    REQUIRE(frames.size() == 4);
    double s0 = 0;
    for (int k = 0; k < r.numSections(); ++k) {
      const Eigen::Matrix3d R = frames[k + 1].linear();
      CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-13);
      CHECK(R.determinant() == Approx(1.0).margin(1e-13));
      // Section k ends where section k+1 begins, with the same frame.
      const Eigen::Isometry3d end = backbonePose(r, q, k, 1.0);
      CHECK((end.matrix() - frames[k + 1].matrix()).norm() < 1e-11);
      if (k + 1 < r.numSections())
        CHECK((backbonePose(r, q, k + 1, 0.0).matrix() - end.matrix()).norm() < 1e-11);
      // The frame's z axis is the derivative of the backbone point in arc length (one-sided at the
      // junction, from both sides: equal tangents mean no kink).
      const double sj = s0 + r.section(k).length, h = 1e-5;
      const Eigen::Vector3d before = (backbonePoint(r, q, sj) - backbonePoint(r, q, sj - h)) / h;
      CHECK((before - end.linear().col(2)).norm() < 1e-4);
      if (k + 1 < r.numSections()) {
        const Eigen::Vector3d after = (backbonePoint(r, q, sj + h) - backbonePoint(r, q, sj)) / h;
        CHECK((after - end.linear().col(2)).norm() < 1e-4);
      }
      s0 = sj;
    }
  }
}

TEST_CASE("backbone arc length equals the robot length", "[fk]") {
  Rng rng(3);
  const Robot r = dcmSCdcr();
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = randomConfig(r, rng);
    const Matrix3X pts = backbonePoints(r, q, 2000);
    REQUIRE(pts.cols() == 4 * 2000 + 1);
    double len = 0;
    for (int i = 1; i < pts.cols(); ++i) len += (pts.col(i) - pts.col(i - 1)).norm();
    CHECK_THAT(len, WithinAbs(360.0, 1e-3));
    CHECK((pts.col(pts.cols() - 1) - tipPosition(r, q)).norm() < 1e-11);
    CHECK(pts.col(0).norm() == 0.0);
  }
}

TEST_CASE("theta = 0 and tiny theta are exact and smooth", "[fk]") {
  // Across the series threshold (1e-3) the shape functions are continuous to rounding.
  for (double t : {1e-3 * (1 - 1e-12), 1e-3 * (1 + 1e-12)}) {
    const auto a = detail::arcShape(t), b = detail::arcShape(1e-3);
    CHECK(std::abs(a.g - b.g) < 1e-15);
    CHECK(std::abs(a.h - b.h) < 1e-15);
    CHECK(std::abs(a.dg - b.dg) < 1e-12);
    CHECK(std::abs(a.dh - b.dh) < 1e-12);
  }
  const auto z = detail::arcShape(0.0);
  CHECK(z.g == 0.0);
  CHECK(z.h == 1.0);
  CHECK(z.dg == 0.5);
  CHECK(z.dh == 0.0);
  const Robot r = dcmSCdcr();
  for (double t : {0.0, 1e-300, 1e-12, -1e-9, 1e-6, 1e-4}) {
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(4, t);
    const Eigen::Vector3d p = tipPosition(r, q);
    REQUIRE(p.allFinite());
    // First order: every module adds 90 * t/2 of lateral offset per earlier bend; bounded by 360 t * 4.
    CHECK((p - Eigen::Vector3d(0, 0, 360)).norm() <= 1440 * std::abs(t) + 1e-12);
    CHECK(positionJacobian(r, q).allFinite());
  }
  // Huge finite input: no NaN.
  CHECK(tipPosition(r, Eigen::VectorXd::Constant(4, 1e12)).allFinite());
}

TEST_CASE("analytic Jacobian matches finite differences", "[fk]") {
  Rng rng(5);
  for (const Robot& r : {dcmSCdcr(), mixedRobot()}) fktest::checkJacobianAgainstFiniteDifferences(r, rng, 30);
}

TEST_CASE("invalid robots and configurations throw ModelError", "[fk][model]") {
  Section s;
  auto bad = [](Section x) { return Robot({x}); };
  CHECK_THROWS_AS(Robot({}), ModelError);
  s.length = 0;
  CHECK_THROWS_AS(bad(s), ModelError);
  s.length = -5;
  CHECK_THROWS_AS(bad(s), ModelError);
  s.length = std::nan("");
  CHECK_THROWS_AS(bad(s), ModelError);
  s = Section{};
  s.theta_min = 1;
  s.theta_max = -1;
  CHECK_THROWS_AS(bad(s), ModelError);
  s = Section{};
  s.theta_max = INFINITY;
  CHECK_THROWS_AS(bad(s), ModelError);
  s = Section{};
  s.radius = -1;
  CHECK_THROWS_AS(bad(s), ModelError);
  s = Section{};
  s.phi_free = true;
  s.phi_min = 2;
  s.phi_max = 1;
  CHECK_THROWS_AS(bad(s), ModelError);
  CHECK_THROWS_WITH(bad(Section{0.0}), Catch::StartsWith("sections[0].length: must be > 0 mm"));
  const Robot r = dcmSCdcr();
  CHECK_THROWS_AS(tipPosition(r, Eigen::VectorXd::Zero(3)), ModelError);
  CHECK_THROWS_AS(presetRobot("nope"), ModelError);
  CHECK(r.variableNames() == std::vector<std::string>{"theta1", "theta2", "theta3", "theta4"});
  CHECK(mixedRobot().numVariables() == 4);
  CHECK(mixedRobot().phiIndex(1) == 2);
}
