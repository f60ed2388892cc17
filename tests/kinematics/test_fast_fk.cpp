// The fast sin/cos against libm, and the batched FK against the single-configuration FK and an
// independent chain of 4x4 transforms built with libm.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/ik/rng.hpp"
#include "ik/kernels/fast_math.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "kinematics/fk_internal.hpp"
#include "arcik/model/presets.hpp"
#include "kinematics/fk_test_util.hpp"

using namespace arcik;
using fktest::fkWidths;

// The 4-lane kernels are checked here in a baseline build, where GCC notes that passing 32-byte
// vectors changes the ABI; they never cross a call boundary (always inlined).
#pragma GCC diagnostic ignored "-Wpsabi"

namespace {

// Distance in units of the spacing of doubles at max(|reference|, 2^-1022...): ulps of the reference.
double ulps(double value, double reference) {
  if (value == reference) return 0.0;
  const double a = std::abs(reference);
  const double spacing = std::nextafter(a, std::numeric_limits<double>::infinity()) - a;
  return std::abs(value - reference) / spacing;
}

// Tip position from Eigen::Matrix4d products with libm's sin/cos (paper Eq. 13-14, Webster &
// Jones' R = Rz(phi) Ry(theta) Rz(-phi)); shares no code with arcik's FK.
Eigen::Vector3d chainTip(const Robot& robot, const Eigen::VectorXd& q) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int k = 0; k < robot.numSections(); ++k) {
    const double th = robot.theta(q, k), ph = robot.phi(q, k), l = robot.section(k).length;
    Eigen::Matrix4d rz = Eigen::Matrix4d::Identity(), ry = Eigen::Matrix4d::Identity(), rzi, tr;
    rz.topLeftCorner<3, 3>() = Eigen::AngleAxisd(ph, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    ry.topLeftCorner<3, 3>() = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()).toRotationMatrix();
    rzi = rz.transpose();
    tr = Eigen::Matrix4d::Identity();
    // In the bending plane: ((1 - cos t)/t, 0, sin t / t) l, with 1 - cos t = 2 sin^2(t/2) (no
    // cancellation for small t); straight when t = 0.
    tr(0, 3) = th == 0.0 ? 0.0 : l * 2.0 * std::pow(std::sin(0.5 * th), 2) / th;
    tr(2, 3) = th == 0.0 ? l : l * std::sin(th) / th;
    t = t * rz * tr * ry * rzi;
  }
  return t.topRightCorner<3, 1>();
}

Robot mixedRobot() {
  // Unequal lengths, two free bending planes and an oblique fixed one.
  std::vector<Section> s(4);
  s[0].length = 40;
  s[0].phi = 0.3;
  s[1].length = 120;
  s[1].phi_free = true;
  s[2].length = 65;
  s[2].phi = -2.0;
  s[2].theta_min = -3.0;
  s[2].theta_max = 3.0;
  s[3].length = 10;
  s[3].phi_free = true;
  return Robot(s, "mixed");
}

// Random configurations within the bounds; some thetas exactly 0, some near the series switch.
Eigen::MatrixXd sampleConfigurations(const Robot& robot, int n, Rng& rng) {
  Eigen::MatrixXd q(robot.numVariables(), n);
  const double special[] = {0.0, -0.0, 1e-300, 1e-9, 9.999999e-4, 1e-3, 1.0000001e-3, -1e-3, 0.5e-3};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < q.rows(); ++j) q(j, i) = rng.uniform(robot.lowerBounds()[j], robot.upperBounds()[j]);
    if (i % 3 == 0)
      for (int k = 0; k < robot.numSections(); ++k)
        if (rng.uniform() < 0.5) q(robot.thetaIndex(k), i) = special[rng.index(9)];
  }
  return q;
}

// tipPositions at `lanes` lanes (0: the default width).
Matrix3X tipsAt(const Robot& robot, const Eigen::MatrixXd& q, int lanes) {
  Matrix3X tips(3, q.cols());
  if (lanes == 0)
    tipPositions(robot, q, tips);
  else
    detail::tipPositionsLanes(robot, q, tips, lanes);
  return tips;
}

}  // namespace

TEST_CASE("fast sin/cos agrees with libm to a few ulp", "[fk][math]") {
  double worst_abs = 0.0, worst_ulp = 0.0;
  auto check = [&](double x) {
    double s, c;
    detail::sinCos(x, s, c);
    const double es = std::abs(s - std::sin(x)), ec = std::abs(c - std::cos(x));
    worst_abs = std::max({worst_abs, es, ec});
  };
  for (double x = -200.0; x <= 200.0; x += 1.0 / 1024 + 1e-7) check(x);   // the solvers' range, densely
  for (double x = -1e5; x <= 1e5; x += 0.37) check(x);                      // up to the fallback
  CHECK(worst_abs <= 4.5e-16);  // 2 ulp of 1
  // Relative accuracy where the values are small: the reduced interval, around 0 and the zeros.
  for (double x = -0.8; x <= 0.8; x += 1.0 / 8192 + 1e-9) {
    double s, c;
    detail::sinCos(x, s, c);
    worst_ulp = std::max({worst_ulp, ulps(s, std::sin(x)), ulps(c, std::cos(x))});
  }
  CHECK(worst_ulp <= 2.0);
  for (int k = -64; k <= 64; ++k) {
    // Multiples of pi/4 and their neighbours: quadrant boundaries of the reduction.
    const double x0 = k * (kPi / 4);
    for (double x : {std::nextafter(x0, -1e9), x0, std::nextafter(x0, 1e9)}) {
      double s, c;
      detail::sinCos(x, s, c);
      CHECK(std::abs(s - std::sin(x)) <= 4.5e-16);
      CHECK(std::abs(c - std::cos(x)) <= 4.5e-16);
    }
  }
}

TEST_CASE("fast log, exp and small roots agree with libm, on scalars and lanes alike", "[fk][math]") {
  Rng rng(7);
  double worst_log = 0.0, worst_exp = 0.0, worst_root = 0.0, worst_root_near_one = 0.0;
  bool lanes_equal = true;
  for (int i = 0; i < 200000; ++i) {
    // x over the whole positive range, subnormals included, and densely in [0, 1].
    const double x = i % 2 ? std::exp(-745.0 * rng.uniform()) * (1.0 + rng.uniform()) : rng.uniform();
    if (x > 0.0 && x != 1.0) worst_log = std::max(worst_log, ulps(detail::logKernel(x), std::log(x)));
    const double y = -708.0 + 1417.0 * rng.uniform();
    worst_exp = std::max(worst_exp, ulps(detail::expKernel(y), std::exp(y)));
    const double p = i % 3 == 0 ? 0.2 : 1.0 / 201;
    const double r = detail::smallRootKernel(x, p);
    // e^(p log x): log's rounding is amplified by |p log x| (up to 149 here), so the bound is relative.
    worst_root = std::max(worst_root, std::abs(r - std::pow(x, p)) / std::pow(x, p));
    if (x >= 0x1p-52 && p < 0.1) worst_root_near_one = std::max(worst_root_near_one, ulps(r, std::pow(x, p)));
    const detail::Double4 xv = {x, 0.5 * x, x * x, 1.0 - x};
    const detail::Double4 rv = detail::smallRootKernel(xv, p);
    const detail::Double2 rv2 = detail::smallRootKernel(detail::Double2{x, 1.0 - x}, p);
    for (int l = 0; l < 4; ++l) lanes_equal = lanes_equal && rv[l] == detail::smallRootKernel(xv[l], p);
    lanes_equal = lanes_equal && rv2[0] == r && rv2[1] == detail::smallRootKernel(1.0 - x, p);
  }
  CHECK(worst_log <= 1.0);
  CHECK(worst_exp <= 1.0);
  CHECK(worst_root <= 1e-13);
  CHECK(worst_root_near_one <= 4.0);  // the GA's mutation roots: x >= 2^-52, so |p log x| < 0.2
#if !defined(__FMA__)
  CHECK(lanes_equal);  // without FMA contraction scalars and lanes do the same IEEE operations
#else
  (void)lanes_equal;
#endif
  // Exact points and the ends of the domain.
  CHECK(detail::logKernel(1.0) == 0.0);
  CHECK(detail::expKernel(0.0) == 1.0);
  CHECK(detail::smallRootKernel(0.0, 0.2) == 0.0);
  CHECK(detail::smallRootKernel(1.0, 1.0 / 201) == 1.0);
  CHECK(ulps(detail::smallRootKernel(4.9e-324, 0.2), std::pow(4.9e-324, 0.2)) <= 64.0);
  CHECK(ulps(detail::logKernel(2.2250738585072014e-308), std::log(2.2250738585072014e-308)) <= 1.0);
}

TEST_CASE("fast sin/cos special values", "[fk][math]") {
  double s, c;
  detail::sinCos(0.0, s, c);
  CHECK(s == 0.0);
  CHECK(!std::signbit(s));
  CHECK(c == 1.0);
  detail::sinCos(-0.0, s, c);
  CHECK(s == 0.0);  // the sign of a zero is not kept (it never matters to the kinematics)
  CHECK(c == 1.0);
  for (double x : {1e-300, -1e-300, 4.9e-324, 1e-12, -3e-9}) {
    detail::sinCos(x, s, c);
    CHECK(s == x);  // sin x = x below 2^-26
    CHECK(c == 1.0);
  }
  // Beyond the reduced range: libm's values exactly.
  for (double x : {1.0000001e5, -3e5, 1e10, 1e300, -1e300}) {
    detail::sinCos(x, s, c);
    CHECK(s == std::sin(x));
    CHECK(c == std::cos(x));
  }
  // Just inside it: still close.
  for (double x : {1e5, -1e5, 99999.9}) {
    detail::sinCos(x, s, c);
    CHECK(std::abs(s - std::sin(x)) <= 4.5e-16);
    CHECK(std::abs(c - std::cos(x)) <= 4.5e-16);
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (double x : {inf, -inf, std::numeric_limits<double>::quiet_NaN()}) {
    detail::sinCos(x, s, c);
    CHECK(std::isnan(s));
    CHECK(std::isnan(c));
  }
}

TEST_CASE("batched FK equals single FK to 1e-12", "[fk][batch]") {
  Rng rng(77);
  // Every SIMD width this CPU has, then the default one.
  std::vector<int> widths = fkWidths();
  widths.push_back(0);
  for (const Robot& robot : {dcmSCdcr(), mixedRobot()})
  for (int lanes : widths) {
    DYNAMIC_SECTION(robot.name() << ", " << lanes << " lanes (0: tipPositions)") {
      for (int n : {1, 2, 7, 8, 9, 17, 20, 33, 333}) {
        const Eigen::MatrixXd q = sampleConfigurations(robot, n, rng);
        Matrix3X tips(3, n);
        if (lanes == 0)
          tipPositions(robot, q, tips);
        else
          detail::tipPositionsLanes(robot, q, tips, lanes);
        const Matrix3X again = tipPositions(robot, q);
        double worst = 0.0, worst_chain = 0.0;
        int identical = 0;
        for (int i = 0; i < n; ++i) {
          const Eigen::VectorXd qi = q.col(i);
          const Eigen::Vector3d single = tipPosition(robot, qi);
          worst = std::max(worst, (tips.col(i) - single).cwiseAbs().maxCoeff());
          identical += tips.col(i) == single ? 1 : 0;
          worst_chain = std::max(worst_chain, (tips.col(i) - chainTip(robot, qi)).norm());
          CHECK(again.col(i) == tips.col(i));
        }
        CHECK(worst <= 1e-12);
        CHECK(worst_chain <= 1e-10);  // an independent oracle: libm and 4x4 products
        // The scalar path and every width do the same IEEE operations (forward_kinematics.cpp
        // is compiled without FMA contraction in every build).
        CHECK(identical == n);
      }
    }
  }
}

TEST_CASE("batched FK at a width this CPU lacks, or no width, is refused", "[fk][batch]") {
  const Robot robot = dcmSCdcr();
  const Eigen::MatrixXd q = Eigen::MatrixXd::Zero(4, 3);
  Matrix3X tips(3, 3);
  CHECK_THROWS_AS(detail::tipPositionsLanes(robot, q, tips, 3), ParameterError);
  if (batchedFkLanes() < 8) CHECK_THROWS_AS(detail::tipPositionsLanes(robot, q, tips, 8), ParameterError);
  CHECK_THROWS_AS(detail::tipPositionsLanes(robot, Eigen::MatrixXd::Zero(3, 3), tips, 2), ModelError);
}

TEST_CASE("batched FK at theta = 0 is exact and takes any column layout", "[fk][batch]") {
  const Robot robot = dcmSCdcr();
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(4, 30);
  const Matrix3X straight = tipPositions(robot, big);
  for (int i = 0; i < 30; ++i) CHECK(straight.col(i) == Eigen::Vector3d(0, 0, 360));
  // A block of a larger matrix (outer stride) in and out.
  Rng rng(5);
  big = sampleConfigurations(robot, 30, rng);
  Matrix3X out = Matrix3X::Zero(3, 40);
  tipPositions(robot, big.middleCols(3, 11), out.middleCols(20, 11));
  for (int i = 0; i < 11; ++i) {
    const Eigen::VectorXd qi = big.col(3 + i);
    CHECK((out.col(20 + i) - tipPosition(robot, qi)).norm() <= 1e-12);
  }
  CHECK(out.leftCols(20).isZero(0.0));
  CHECK(out.rightCols(9).isZero(0.0));
  // Free bending planes with huge angles go through libm; still equal to the single FK.
  const Robot mixed = mixedRobot();
  Eigen::MatrixXd qm = sampleConfigurations(mixed, 9, rng);
  qm(mixed.phiIndex(1), 4) = 3.3e7;
  qm(mixed.phiIndex(3), 8) = -1e12;
  for (int lanes : fkWidths()) {
    INFO(lanes << " lanes");
    const Matrix3X tm = tipsAt(mixed, qm, lanes);
    for (int i = 0; i < 9; ++i) {
      const Eigen::VectorXd qi = qm.col(i);
      CHECK(tm.col(i) == tipPosition(mixed, qi));  // the same operations, libm on the same lanes
      CHECK((tm.col(i) - chainTip(mixed, qi)).norm() <= 1e-9);
    }
  }
}

TEST_CASE("batched FK rejects mismatched shapes", "[fk][batch]") {
  const Robot robot = dcmSCdcr();
  Matrix3X tips(3, 5);
  CHECK_THROWS_AS(tipPositions(robot, Eigen::MatrixXd::Zero(3, 5), tips), ModelError);
  CHECK_THROWS_AS(tipPositions(robot, Eigen::MatrixXd::Zero(4, 6), tips), ParameterError);
  Matrix3X none(3, 0);
  CHECK_NOTHROW(tipPositions(robot, Eigen::MatrixXd::Zero(4, 0), none));
}

TEST_CASE("shape values within a few ulp of libm on both paths", "[fk][math]") {
  // One section of length 1 in the plane phi = 0: the tip is (g, 0, h). |t| <= pi takes the
  // quarter-angle polynomials, beyond that the reduced sin/cos and the general form.
  std::vector<Section> s(1);
  s[0].length = 1.0;
  s[0].theta_min = -2.0 * kPi;  // the robot's bounds (one turn); the FK is evaluated beyond them
  s[0].theta_max = 2.0 * kPi;
  const Robot one(s, "one");
  double worst = 0.0;
  const int n = 200001;
  Eigen::MatrixXd q(1, n);
  for (int i = 0; i < n; ++i) q(0, i) = -7.0 + 14.0 * i / (n - 1);
  const Matrix3X tips = tipPositions(one, q);
  for (int i = 0; i < n; ++i) {
    const double t = q(0, i);
    const double g = t == 0.0 ? 0.0 : 2.0 * std::pow(std::sin(0.5 * t), 2) / t, h = t == 0.0 ? 1.0 : std::sin(t) / t;
    const Eigen::Vector3d p = tipPosition(one, q.col(i));
    worst = std::max({worst, std::abs(p.x() - g), std::abs(p.z() - h), std::abs(p.y())});
    CHECK(tips.col(i) == p);  // the same IEEE operations on every path (see above)
  }
  CHECK(worst <= 1e-15);
  for (int lanes : fkWidths()) {
    INFO(lanes << " lanes");
    CHECK(tipsAt(one, q, lanes) == tips);  // so every width equals tipPosition too
  }
}

TEST_CASE("bending planes at quarter turns and thetas beyond pi", "[fk][batch]") {
  // Fixed planes at 0, pi/2, pi, 3 pi/2 (and 2 pi, pi/2 as 1.5707963267948966 + 2e-16): cos/sin
  // are snapped to 0 and +-1 and the FK permutes coordinates; an oblique plane does not snap.
  std::vector<Section> s(6);
  const double phis[] = {kPi, 1.5 * kPi, 2.0 * kPi, kPi / 2 + 2e-16, -kPi / 2, 0.4};
  const int turns[] = {2, 3, 0, 1, 3, -1};
  for (int k = 0; k < 6; ++k) {
    s[static_cast<std::size_t>(k)].length = 30.0 + 10.0 * k;
    s[static_cast<std::size_t>(k)].phi = phis[k];
    s[static_cast<std::size_t>(k)].theta_min = -2.0 * kPi;
    s[static_cast<std::size_t>(k)].theta_max = 2.0 * kPi;
  }
  s[1].phi_free = true;  // a free plane is never a quarter turn (its fixed phi must then stay 0)
  s[1].phi = 0.0;
  const Robot robot(s, "quarters");
  for (int k = 0; k < 6; ++k) {
    const int expected = k == 1 ? -1 : turns[k];
    CHECK(robot.quarterTurns(k) == expected);
    if (expected >= 0) {
      CHECK((robot.cosPhi(k) == 0.0 || std::abs(robot.cosPhi(k)) == 1.0));
      CHECK((robot.sinPhi(k) == 0.0 || std::abs(robot.sinPhi(k)) == 1.0));
    }
  }
  CHECK(robot.cosPhi(5) == std::cos(0.4));
  Rng rng(11);
  const Eigen::MatrixXd q = sampleConfigurations(robot, 101, rng);  // about half the thetas beyond pi
  for (int lanes : fkWidths()) {
    INFO(lanes << " lanes");
    const Matrix3X tips = tipsAt(robot, q, lanes);
    double worst_chain = 0.0;
    int identical = 0;
    for (int i = 0; i < q.cols(); ++i) {
      const Eigen::VectorXd qi = q.col(i);
      identical += tips.col(i) == tipPosition(robot, qi) ? 1 : 0;
      worst_chain = std::max(worst_chain, (tips.col(i) - chainTip(robot, qi)).norm());
    }
    CHECK(identical == q.cols());  // the general path too, lane by lane
    CHECK(worst_chain <= 1e-10);
  }
}
