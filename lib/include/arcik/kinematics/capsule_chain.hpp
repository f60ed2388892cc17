#pragma once
// The robot's tube as a chain of capsules, the shape collision checking works on.
//
// Each section's arc is split into `capsules_per_section` equal sub-arcs; capsule j of a
// section is the segment between the backbone points at the ends of sub-arc j, with radius
//   R = r + rho (1 - cos(delta / 2)),   rho = l_sub / delta,
// the section's tube radius r inflated by the sagitta of the sub-arc (angle delta = theta / n,
// length l_sub = l / n). Every point of the sub-arc lies within the sagitta of its chord, so
// every point of the true tube (discs of radius r perpendicular to the backbone) lies inside
// the union of capsules: the chain is conservative (docs/collision.md).

#include <Eigen/Core>
#include <vector>

#include "arcik/model/robot.hpp"

namespace arcik {

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // segment ends on the backbone, base side first
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;                          // tube radius + sagitta inflation, mm
  int section = 0;                              // the section it samples
};

// Sagitta of a circular arc of length `length` and bending angle `angle`:
// rho (1 - cos(angle / 2)) with rho = length / |angle|; exact and 0 at angle = 0. For
// |angle| > 2 pi the whole circle is within a diameter of the chord, so it is capped there.
double arcSagitta(double length, double angle);

// Thread safety: reentrant; the functions below read the Robot and write only `out` (one per thread).
// numSections() * capsules_per_section.
int numCapsules(const Robot& robot, int capsules_per_section);

// Fills `out` (resized to numCapsules) with the chain at q, base first. Computed incrementally
// along the backbone (one sub-arc transform per section); `out` does not allocate when its
// capacity suffices, so a reused vector makes this allocation-free.
// Throws ParameterError for capsules_per_section < 1, ModelError for a wrong-sized q.
void capsuleChain(const Robot& robot, const Eigen::VectorXd& q, int capsules_per_section,
                  std::vector<Capsule>& out);
std::vector<Capsule> capsuleChain(const Robot& robot, const Eigen::VectorXd& q, int capsules_per_section = 8);

// Largest capsule radius minus tube radius over the robot's theta bounds for a given count:
// the worst inflation (the sagitta grows with |theta|), for choosing capsules_per_section.
double maxCapsuleInflation(const Robot& robot, int capsules_per_section);

}  // namespace arcik
