#pragma once
// The position residual of the reach problem (paper Eq. 16): r_p(q) = x_d - x(q), the first
// three residuals of every IkProblem; its part of the objective is 1/2 ||x_d - x(q)||^2.
// IkProblem evaluates it itself (for batches, from one batched FK call), with these functions.
// Thread safety: reentrant (pure functions).

#include <Eigen/Core>

namespace arcik {

// Targets are within +-kMaxTargetMm: beyond it the squared residuals could overflow, and a
// target 1000 km away is a unit mistake, not a goal.
constexpr double kMaxTargetMm = 1e9;

// Throws ParameterError("target", ...) for a non-finite target or one beyond +-kMaxTargetMm.
void checkTarget(const Eigen::Vector3d& target);

inline Eigen::Vector3d positionResidual(const Eigen::Vector3d& target, const Eigen::Vector3d& tip) {
  return target - tip;
}
// ||x_d - x(q)||^2.
inline double positionErrorSq(const Eigen::Vector3d& target, const Eigen::Vector3d& tip) {
  return (target - tip).squaredNorm();
}

}  // namespace arcik
