#pragma once
// How the robot is turned into capsules and how obstacles are penalised.

namespace arcik {

// The most capsules a CollisionChecker accepts (sections x capsules_per_section): per-thread
// buffers and query time grow with it (docs/collision.md).
constexpr int kMaxCapsules = 200000;

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct CollisionOptions {
  int capsules_per_section = 8;  // capsules sampling each section's arc (docs/collision.md: why 8)
  bool self_collision = true;    // check non-adjacent capsules of the robot against each other
                                 // (exclusion rule: collision_world.hpp, docs/collision.md)
  double safety_margin = 2.0;    // mm: the penalty is zero when every clearance is >= this
  double penalty_weight = 1000.0;  // w in w/2 sum max(0, margin - d_i)^2; dimensionless: both it and
                                   // the position error 1/2 |e|^2 are in mm^2 (docs/collision.md)

  void validate() const;  // throws ParameterError naming the field
};

}  // namespace arcik
