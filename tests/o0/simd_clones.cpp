// The SIMD clones built at -O0, as in a Debug build (ctest: simd_clones_at_O0). At -O0 GCC
// inlines only always_inline functions; any other helper of a clone stays out of line, compiled
// for the baseline, and passing a 32- or 64-byte vector across that boundary breaks the ABI (a
// lambda of the batched FK that returned its lanes crashed every -O0 build). Built from the
// library's own sources with -O0; exits non-zero on any difference.
#include <cstdio>
#include <vector>

#include "arcik/ik/rng.hpp"
#include "arcik/ik/solvers/ga.hpp"
#include "ik/kernels/ga_breed.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "kinematics/fk_internal.hpp"
#include "arcik/model/presets.hpp"

using namespace arcik;

namespace {

int failures = 0;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "simd_clones: FAILED: %s\n", what);
    ++failures;
  }
}

// A robot that takes every path: quarter-turn, oblique and free planes; thetas beyond pi.
Robot variedRobot() {
  std::vector<Section> s(4);
  for (int k = 0; k < 4; ++k) {
    s[static_cast<std::size_t>(k)].length = 30.0 + 20.0 * k;
    s[static_cast<std::size_t>(k)].theta_min = -6.0;
    s[static_cast<std::size_t>(k)].theta_max = 6.0;
  }
  s[1].phi = 0.7;
  s[2].phi_free = true;
  s[3].phi = 1.5707963267948966;
  return Robot(s, "varied");
}

void checkFk(const Robot& robot, Rng& rng) {
  const int n = 45;
  Eigen::MatrixXd q(robot.numVariables(), n);
  for (int i = 0; i < q.size(); ++i) q.data()[i] = rng.uniform(-6.0, 6.0);
  if (robot.phiIndex(2) >= 0) q(robot.phiIndex(2), 7) = 3.3e7;  // beyond the reduced sin/cos
  for (int lanes : {2, 4, 8}) {
    if (lanes > batchedFkLanes()) continue;
    Matrix3X tips(3, n);
    detail::tipPositionsLanes(robot, q, tips, lanes);
    int same = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd qi = q.col(i);
      same += tips.col(i) == tipPosition(robot, qi) ? 1 : 0;
    }
    std::printf("simd_clones: %s, FK at %d lanes: %d of %d tips equal tipPosition\n", robot.name().c_str(), lanes, same,
                n);
    check(same == n, "batched FK at some width differs from tipPosition");
  }
}

void checkGa(Rng& rng) {
  const int d = 4, pairs = 9;
  const Eigen::VectorXd lb = Eigen::VectorXd::Constant(d, -1.5), ub = Eigen::VectorXd::Constant(d, 1.5);
  auto draws = [&](double lo, double hi) {
    Eigen::MatrixXd m(d, pairs);
    for (int i = 0; i < m.size(); ++i) m.data()[i] = rng.uniform(lo, hi);
    return m;
  };
  const Eigen::MatrixXd p1 = draws(-1.5, 1.5), p2 = draws(-1.5, 1.5), u = draws(0, 1), v1 = draws(0, 1), v2 = draws(0, 1);
  Eigen::MatrixXd crossed = draws(0, 1), coin = draws(0, 1);
  for (int i = 0; i < crossed.size(); ++i) {
    crossed.data()[i] = crossed.data()[i] < 0.7 ? 1.0 : 0.0;
    coin.data()[i] = coin.data()[i] < 0.5 ? 1.0 : 0.0;
  }
  const GaParams params;
  Eigen::MatrixXd c1[3], c2[3];
  const int widths[3] = {1, 2, 4};
  int tried = 0;
  for (int w = 0; w < 3; ++w) {
    if (widths[w] > detail::gaWidestLanes()) break;
    detail::gaBreed(params, lb, ub, p1, p2, u, crossed, coin, v1, v2, c1[w], c2[w], widths[w]);
    tried = w + 1;
  }
  for (int w = 1; w < tried; ++w) check(c1[w] == c1[0] && c2[w] == c2[0], "GA breeding at some width differs");
  Eigen::MatrixXd r1, r2;  // the kernel's plain loop
  detail::gaBreed(params, lb, ub, p1, p2, u, crossed, coin, v1, v2, r1, r2, 0);
  check(r1 == c1[0] && r2 == c2[0], "GA breeding differs from its plain loop");
  check(c1[0].allFinite() && c2[0].allFinite(), "GA children not finite");
  std::printf("simd_clones: GA breeding at %d widths compared\n", tried);
}

}  // namespace

int main() {
  Rng rng(2024);
  checkFk(dcmSCdcr(), rng);
  checkFk(variedRobot(), rng);
  checkGa(rng);
  return failures == 0 ? 0 : 1;
}
