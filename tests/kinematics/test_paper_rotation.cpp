// RotationConvention::paper: the literal R_k = rot(u_k, theta), u = (sin phi, cos phi, 0), of
// Djedili et al. Eq. 13-14, with the position of Eq. 13 unchanged (docs/model.md).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "arcik/errors.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/kinematics/capsule_chain.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "kinematics/fk_internal.hpp"
#include "arcik/model/presets.hpp"
#include "kinematics/fk_test_util.hpp"
#include "support/oracles.hpp"

using namespace arcik;
using fktest::fkWidths;
using fktest::randomConfig;

namespace {

constexpr RotationConvention kPaper = RotationConvention::paper;

Robot withRotation(const Robot& r, RotationConvention c) { return Robot(r.sections(), r.name(), c); }

Robot paperDcm() { return withRotation(dcmSCdcr(), kPaper); }

// Unequal lengths, an oblique fixed plane, a free plane, all four quarter turns.
Robot paperMixed() {
  std::vector<Section> s(6);
  const double phis[] = {0.3, 0.0, kPi / 2, kPi, 1.5 * kPi, -2.0};
  for (int k = 0; k < 6; ++k) {
    s[static_cast<std::size_t>(k)].length = 25.0 + 15.0 * k;
    s[static_cast<std::size_t>(k)].phi = phis[k];
    s[static_cast<std::size_t>(k)].theta_min = -3.0;
    s[static_cast<std::size_t>(k)].theta_max = 3.0;
  }
  s[1].phi_free = true;
  s[1].phi = 0.0;
  return Robot(s, "paper_mixed", kPaper);
}

// The paper's Eq. 12-14 written out with Eigen's angle-axis: shares no code with the FK.
Eigen::Isometry3d literalPaperChain(const Robot& robot, const Eigen::VectorXd& q) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  for (int k = 0; k < robot.numSections(); ++k) {
    const double l = robot.section(k).length, t = robot.theta(q, k), phi = robot.phi(q, k);
    const double rho_v = t == 0.0 ? 0.0 : l * 2.0 * std::pow(std::sin(t / 2), 2) / t;  // l (1 - cos t) / t
    const double rho_s = t == 0.0 ? l : l * std::sin(t) / t;
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = Eigen::AngleAxisd(t, Eigen::Vector3d(std::sin(phi), std::cos(phi), 0.0)).toRotationMatrix();
    step.translation() = Eigen::Vector3d(rho_v * std::cos(phi), rho_v * std::sin(phi), rho_s);
    x = x * step;
  }
  return x;
}

}  // namespace

TEST_CASE("paper rotation: closed forms for phi = 0 and phi = pi/2", "[fk][paper]") {
  for (double theta : {kPi / 2, -kPi / 3, 0.7, 1e-4, 0.0}) {
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, theta);
    const double rad_v = theta == 0.0 ? 0.0 : 90.0 * 2.0 * std::pow(std::sin(theta / 2), 2) / theta;
    const double rad_s = theta == 0.0 ? 90.0 : 90.0 * std::sin(theta) / theta;
    Section s;
    s.length = 90.0;
    // phi = 0: rot(y, theta), the same as the tangent-continuous form.
    const Robot y0({s}, "y0", kPaper), y0_wj({s}, "y0");
    CHECK((tipPosition(y0, q) - Eigen::Vector3d(rad_v, 0, rad_s)).norm() < 1e-12);
    CHECK(tipPose(y0, q).linear().isApprox(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix(), 1e-14));
    CHECK(tipPosition(y0, q) == tipPosition(y0_wj, q));
    CHECK(tipPose(y0, q).matrix() == tipPose(y0_wj, q).matrix());
    // phi = pi/2: rot(x, +theta) (the tangent-continuous form is rot(x, -theta)); the same position.
    s.phi = kPi / 2;
    const Robot x1({s}, "x1", kPaper), x1_wj({s}, "x1");
    CHECK((tipPosition(x1, q) - Eigen::Vector3d(0, rad_v, rad_s)).norm() < 1e-12);
    CHECK(tipPosition(x1, q) == tipPosition(x1_wj, q));
    CHECK(tipPose(x1, q).linear().isApprox(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitX()).toRotationMatrix(), 1e-14));
    CHECK(tipPose(x1_wj, q).linear().isApprox(Eigen::AngleAxisd(-theta, Eigen::Vector3d::UnitX()).toRotationMatrix(), 1e-14));
    // Oblique planes: rot(u, theta) with u = (sin phi, cos phi, 0).
    for (double phi : {0.4, -2.0, 3.0}) {
      s.phi = phi;
      const Robot r({s}, "oblique", kPaper);
      const Eigen::Vector3d u(std::sin(phi), std::cos(phi), 0.0);
      CHECK(tipPose(r, q).linear().isApprox(Eigen::AngleAxisd(theta, u).toRotationMatrix(), 1e-14));
    }
  }
}

TEST_CASE("paper rotation: the DCM-S-CDCR's second module turns its frame about +x", "[fk][paper]") {
  const Robot r = paperDcm();
  CHECK(r.rotation() == kPaper);
  const double rad = 90.0 / (kPi / 2);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  q[1] = kPi / 2;
  // Module 2's end is where it is in the tangent-continuous model (Eq. 13 unchanged), but its
  // frame is rot(x, +pi/2): the last two modules go straight along -y instead of +y.
  const std::vector<Eigen::Isometry3d> f = sectionFrames(r, q);
  CHECK((f[2].translation() - Eigen::Vector3d(0, rad, 90 + rad)).norm() < 1e-11);
  CHECK(f[2].linear().isApprox(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix(), 1e-14));
  CHECK((tipPosition(r, q) - Eigen::Vector3d(0, rad - 180, 90 + rad)).norm() < 1e-11);
  CHECK(tipPose(r, q).translation().isApprox(tipPosition(r, q), 1e-14));
}

TEST_CASE("paper rotation: every FK path agrees with the literal Eq. 12-14", "[fk][paper]") {
  Rng rng(21);
  for (const Robot& r : {paperDcm(), paperMixed()}) {
    for (int trial = 0; trial < 40; ++trial) {
      Eigen::VectorXd q = randomConfig(r, rng);
      if (trial == 0) q.setZero();
      const Eigen::Isometry3d ref = literalPaperChain(r, q);
      CHECK((tipPosition(r, q) - ref.translation()).norm() < 1e-10);
      const Eigen::Isometry3d pose = tipPose(r, q);
      CHECK((pose.translation() - ref.translation()).norm() < 1e-10);
      CHECK((pose.linear() - ref.linear()).norm() < 1e-13);
      // Frames, backbone and capsules end each section at the same point.
      const std::vector<Eigen::Isometry3d> frames = sectionFrames(r, q);
      const Matrix3X pts = backbonePoints(r, q, 4);
      const std::vector<Capsule> caps = capsuleChain(r, q, 3);
      for (int k = 0; k < r.numSections(); ++k) {
        const Eigen::Vector3d end = frames[static_cast<std::size_t>(k + 1)].translation();
        CHECK((pts.col(4 * (k + 1)) - end).norm() < 1e-10);
        CHECK((caps[static_cast<std::size_t>(3 * k + 2)].b - end).norm() < 1e-10);
        CHECK((backbonePose(r, q, k, 1.0).matrix() - frames[static_cast<std::size_t>(k + 1)].matrix()).norm() < 1e-10);
        // Within a section the backbone is the arc of Eq. 13 from the section's base frame.
        const Eigen::Vector3d mid = frames[static_cast<std::size_t>(k)] *
                                    arcTransform(r.section(k).length, r.theta(q, k), r.phi(q, k), 0.5).translation();
        CHECK((pts.col(4 * k + 2) - mid).norm() < 1e-10);
        CHECK((caps[static_cast<std::size_t>(3 * k)].a - frames[static_cast<std::size_t>(k)].translation()).norm() < 1e-10);
      }
      double before = 0.0;
      for (int k = 0; k < r.numSections(); ++k) before += r.section(k).length;
      CHECK((backbonePoint(r, q, before) - ref.translation()).norm() < 1e-10);
    }
  }
}

TEST_CASE("paper rotation: analytic Jacobian matches finite differences", "[fk][paper]") {
  Rng rng(23);
  for (const Robot& r : {paperDcm(), paperMixed()}) fktest::checkJacobianAgainstFiniteDifferences(r, rng, 30);
}

TEST_CASE("paper rotation: batched FK equals the scalar FK bit for bit at every width", "[fk][paper][batch]") {
  Rng rng(25);
  for (const Robot& r : {paperDcm(), paperMixed()}) {
    Eigen::MatrixXd q(r.numVariables(), 77);
    for (int i = 0; i < q.cols(); ++i) q.col(i) = randomConfig(r, rng);
    q.col(0).setZero();
    q(0, 1) = 5.0;  // beyond pi: the general shape path
    Matrix3X tips(3, q.cols());
    tipPositions(r, q, tips);
    for (int i = 0; i < q.cols(); ++i) CHECK(tips.col(i) == tipPosition(r, q.col(i)));
    for (int lanes : fkWidths()) {
      INFO(lanes << " lanes");
      Matrix3X at(3, q.cols());
      detail::tipPositionsLanes(r, q, at, lanes);
      CHECK(at == tips);
    }
    // And the convention matters: the tangent-continuous robot gives other tips.
    const Robot wj = withRotation(r, RotationConvention::webster_jones);
    CHECK((tipPositions(wj, q) - tips).norm() > 1.0);
  }
}

TEST_CASE("paper rotation: the frame leaves the backbone's tangent for phi = pi/2 (a kink)", "[fk][paper]") {
  // One module in the plane phi = pi/2, then a straight one: the arc's tangent at the joint is
  // (0, sin theta, cos theta); the paper's frame z axis is rot(x, theta) e_z = (0, -sin theta, cos theta).
  std::vector<Section> s(2);
  s[0].phi = kPi / 2;
  const double theta = 0.8;
  Eigen::VectorXd q(2);
  q << theta, 0.0;
  const double l = s[0].length, ds = 1e-6;
  for (RotationConvention c : {RotationConvention::webster_jones, kPaper}) {
    const Robot r(s, "kink", c);
    const Eigen::Vector3d tangent_before =
        (backbonePoint(r, q, l) - backbonePoint(r, q, l - ds)).normalized();  // the arc's tangent
    const Eigen::Vector3d tangent_after = (backbonePoint(r, q, l + ds) - backbonePoint(r, q, l)).normalized();
    const Eigen::Vector3d z = sectionFrames(r, q)[1].linear().col(2);
    CHECK((tangent_before - Eigen::Vector3d(0, std::sin(theta), std::cos(theta))).norm() < 1e-5);
    CHECK((tangent_after - z).norm() < 1e-6);  // the next module starts along the frame's z
    if (c == kPaper) {
      CHECK((z - Eigen::Vector3d(0, -std::sin(theta), std::cos(theta))).norm() < 1e-14);
      const double kink = std::acos(std::clamp(tangent_before.dot(z), -1.0, 1.0));
      CHECK(std::abs(kink - 2.0 * theta) < 1e-5);  // the backbone turns by 2 theta at the joint
    } else {
      CHECK((tangent_before - z).norm() < 1e-5);  // tangent-continuous
    }
  }
  // For phi = 0 the two conventions coincide: no kink.
  s[0].phi = 0.0;
  const Robot flat(s, "flat", kPaper);
  const Eigen::Vector3d t0 = (backbonePoint(flat, q, l) - backbonePoint(flat, q, l - ds)).normalized();
  CHECK((t0 - sectionFrames(flat, q)[1].linear().col(2)).norm() < 1e-5);
}

TEST_CASE("rotation convention names", "[fk][paper][model]") {
  CHECK(std::string(rotationConventionName(kPaper)) == "paper");
  CHECK(std::string(rotationConventionName(RotationConvention::webster_jones)) == "webster_jones");
  for (const std::string& n : rotationConventionNames()) CHECK(rotationConventionName(rotationConventionFromName(n)) == n);
  CHECK_THROWS_AS(rotationConventionFromName("Paper"), ModelError);
  CHECK(dcmSCdcr().rotation() == RotationConvention::webster_jones);
}
