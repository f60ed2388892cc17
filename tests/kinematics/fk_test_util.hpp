#pragma once
// Helpers shared by the kinematics tests.

#include <catch2/catch.hpp>
#include <vector>

#include "arcik/ik/rng.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "support/oracles.hpp"

namespace arcik::fktest {

// A configuration uniform within the robot's bounds.
inline Eigen::VectorXd randomConfig(const Robot& robot, Rng& rng) {
  Eigen::VectorXd q(robot.numVariables());
  for (int i = 0; i < q.size(); ++i) q[i] = rng.uniform(robot.lowerBounds()[i], robot.upperBounds()[i]);
  return q;
}

// Every SIMD width of the batched FK this CPU has (2, and 4 with AVX2, 8 with AVX-512F).
inline std::vector<int> fkWidths() {
  std::vector<int> widths;
  for (int lanes : {2, 4, 8})
    if (lanes <= batchedFkLanes()) widths.push_back(lanes);
  return widths;
}

// positionJacobian against central differences of tipPosition on `trials` random
// configurations (the first all zero, the second near the series switch), and its tip output.
inline void checkJacobianAgainstFiniteDifferences(const Robot& r, Rng& rng, int trials) {
  for (int trial = 0; trial < trials; ++trial) {
    Eigen::VectorXd q = randomConfig(r, rng);
    if (trial == 0) q.setZero();
    if (trial == 1) q.setConstant(2e-4);
    const Eigen::MatrixXd fd = testing::finiteDifferences([&](const Eigen::VectorXd& x) { return tipPosition(r, x); }, q);
    Matrix3X j;
    Eigen::Vector3d tip;
    positionJacobian(r, q, j, &tip);
    CHECK((j - fd).norm() < 1e-6 * (1.0 + fd.norm()));
    CHECK((tip - tipPosition(r, q)).norm() < 1e-12);
  }
}

}  // namespace arcik::fktest
