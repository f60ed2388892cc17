#include "arcik/kinematics/capsule_chain.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "arcik/errors.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "kinematics/fk_internal.hpp"
#include "arc_rotation.hpp"

namespace arcik {

double arcSagitta(double length, double angle) {
  const double a = std::min(std::abs(angle), 2.0 * kPi);
  // rho (1 - cos(a/2)) = (length / 2) (1 - cos t) / t with t = a / 2: the FK's g(t), exact at 0.
  return 0.5 * length * detail::arcShape(0.5 * a).g;
}

int numCapsules(const Robot& robot, int capsules_per_section) {
  return robot.numSections() * capsules_per_section;
}

namespace {

// Sub-arc of length l, angle theta in the plane (cp, sp) = (cos phi, sin phi): the FK's
// closed form (forward_kinematics.hpp), with the plane's cos/sin given. Within a section the
// sub-arcs chain with the tangent-continuous rotation (the backbone is the same arc in either
// convention); the section's end frame takes the robot's (RotationConvention).
inline void arcStep(double l, double theta, double cp, double sp, RotationConvention rotation, Eigen::Matrix3d& r,
                    Eigen::Vector3d& p) {
  const detail::ArcShape a = detail::arcShape(theta);
  r = detail::arcRotation(a.c, a.s, cp, sp, rotation);
  p << l * a.g * cp, l * a.g * sp, l * a.h;
}

}  // namespace

void detail::sectionCapsules(const Robot& robot, const Eigen::VectorXd& q, int k, int n, Eigen::Matrix3d& r,
                             Eigen::Vector3d& p, Capsule* out) {
  const double l = robot.length(q, k), th = robot.theta(q, k);
  double cp = robot.cosPhi(k), sp = robot.sinPhi(k);
  if (const int i = robot.phiIndex(k); i >= 0) {
    cp = std::cos(q[i]);
    sp = std::sin(q[i]);
  }
  const double radius = robot.section(k).radius + arcSagitta(l / n, th / n);
  // One sub-arc transform, chained: O(n) per section, no trigonometry per point.
  Eigen::Matrix3d r_sub, r_full;
  Eigen::Vector3d p_sub, p_full;
  arcStep(l / n, th / n, cp, sp, RotationConvention::webster_jones, r_sub, p_sub);
  Eigen::Matrix3d ri = r;
  Eigen::Vector3d pi = p;
  for (int j = 0; j < n; ++j) {
    Capsule& cap = out[j];
    cap.a = pi;
    if (j + 1 < n) {
      pi += ri * p_sub;
      ri = ri * r_sub;
    } else {
      // The section end exactly (no drift carried into the next section).
      arcStep(l, th, cp, sp, robot.rotation(), r_full, p_full);
      pi = p + r * p_full;
      ri = r * r_full;
    }
    cap.b = pi;
    cap.radius = radius;
    cap.section = k;
  }
  r = ri;
  p = pi;
}

void capsuleChain(const Robot& robot, const Eigen::VectorXd& q, int capsules_per_section,
                  std::vector<Capsule>& out) {
  if (capsules_per_section < 1)
    throw ParameterError("capsules_per_section", "must be >= 1 (got " + std::to_string(capsules_per_section) + ")");
  if (q.size() != robot.numVariables()) robot.checkConfiguration(q);
  const int n = capsules_per_section, ns = robot.numSections();
  out.resize(static_cast<std::size_t>(ns * n));
  Eigen::Matrix3d r = robot.base().linear();  // section base frame, in the world
  Eigen::Vector3d p = robot.base().translation();
  for (int k = 0; k < ns; ++k) detail::sectionCapsules(robot, q, k, n, r, p, out.data() + static_cast<std::size_t>(k) * n);
}

std::vector<Capsule> capsuleChain(const Robot& robot, const Eigen::VectorXd& q, int capsules_per_section) {
  std::vector<Capsule> out;
  capsuleChain(robot, q, capsules_per_section, out);
  return out;
}

double maxCapsuleInflation(const Robot& robot, int capsules_per_section) {
  if (capsules_per_section < 1)
    throw ParameterError("capsules_per_section", "must be >= 1 (got " + std::to_string(capsules_per_section) + ")");
  double worst = 0.0;
  for (const Section& s : robot.sections()) {
    const double th = std::max(std::abs(s.theta_min), std::abs(s.theta_max));
    worst = std::max(worst, arcSagitta(s.longest() / capsules_per_section, th / capsules_per_section));
  }
  return worst;
}

}  // namespace arcik
