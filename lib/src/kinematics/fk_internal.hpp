#pragma once
// Internals of the forward kinematics shared with the capsule chain and the tests.

#include <Eigen/Core>

#include "arcik/kinematics/capsule_chain.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"

namespace arcik {
namespace detail {

// tipPositions at a given SIMD width no wider than batchedFkLanes(), for tests: every width gives
// the same tips bit for bit. Throws ParameterError for another width.
void tipPositionsLanes(const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Matrix3X> tips,
                       int lanes);

// g = (1 - cos t)/t and h = sin t / t, and their derivatives, exact at t = 0.
struct ArcShape {
  double g, h, dg, dh, c, s;
};
ArcShape arcShape(double theta);

// The capsules of section k of the chain, capsuleChain's bit for bit, from the section's base
// frame (r, p: its rotation and position in the world) into out[0 .. n): n capsules per
// section. r and p become the section's end frame. q must have numVariables() entries.
void sectionCapsules(const Robot& robot, const Eigen::VectorXd& q, int k, int n, Eigen::Matrix3d& r, Eigen::Vector3d& p,
                     Capsule* out);

}  // namespace detail
}  // namespace arcik
