#pragma once
// OMPL's view of arcik's collision model: a state validity checker backed by the capsule chain
// and the collision world (obstacles and self-collision), and a motion validator whose
// resolution comes from the robot's geometry.
//
// Motion resolution. A backbone point at arc length s moves by at most (s - s_k) per radian of
// the bending angle (or plane) of the section k it lies beyond, s_k that section's start, and a
// point of the tube's disc additionally by its radius r per radian of rotation. So one radian of
// joint motion (Euclidean norm) moves any tube point by at most
//   lip = || (L_i + r_max)_i ||_2,   L_i = arc length from variable i's section start to the tip.
// Checking states every 2 delta / lip radians along a straight joint-space motion bounds how far
// the tube can move between a checked state and any unchecked one by delta. States are valid
// only with clearance > margin; with margin >= delta the whole motion is collision-free (the
// capsule chain being conservative), not only the sampled states.
//
// Thread safety: both classes may be called from several planner threads at once; per-thread
// collision buffers come from an internal pool.

#include <atomic>
#include <memory>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <vector>

#include "arcik/collision/collision_world.hpp"

namespace arcik {

// lip above, in mm of tube motion per radian of joint motion.
double tubeLipschitz(const Robot& robot);
// Longest joint-space step (rad) that moves no tube point more than `delta_mm` (= 2 delta / lip).
double motionStep(const Robot& robot, double delta_mm);

// Thread safety: thread-safe (per-call scratch from a mutex-guarded pool).
class CollisionValidityChecker : public ompl::base::StateValidityChecker {
 public:
  // Valid: within the bounds, within the tendon displacement limits (withinTendonLimits) and
  // minimum signed clearance > margin_mm (obstacles and, when the checker's options enable it,
  // self-collision).
  CollisionValidityChecker(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const CollisionChecker> checker,
                           double margin_mm = 0.0);

  ~CollisionValidityChecker() override;

  bool isValid(const ompl::base::State* state) const override;
  // Minimum signed clearance in mm (negative: penetration); 1e9 when there is nothing to hit,
  // so OMPL's clearance objectives stay finite.
  double clearance(const ompl::base::State* state) const override;

  double margin() const { return margin_; }
  const CollisionChecker& checker() const;
  // The same checks on an Eigen configuration.
  bool isValid(const Eigen::VectorXd& q) const;
  double clearance(const Eigen::VectorXd& q) const;

 private:
  double margin_;
  double above_margin_;  // the next double above margin_: isValid asks withinMargin there
  int dim_;
  class ScratchPool;  // collision scratch buffers handed out to whichever thread asks
  std::unique_ptr<ScratchPool> pool_;
};

// Checks straight joint-space motions at a fixed step (motionStep), bisection order as OMPL's
// DiscreteMotionValidator, without its unsynchronised counters (so it is safe across threads).
// A motion holds ceil(distance / step) states, millions for a long robot: when the stop flag
// `stop` (not owned; nullptr = never) is set, a check ends at the next state and calls the
// motion invalid (it was not checked).
// Thread safety: thread-safe (no counters; per-call states from the space information).
class TubeMotionValidator : public ompl::base::MotionValidator {
 public:
  TubeMotionValidator(const ompl::base::SpaceInformationPtr& si, double step_rad,
                      const std::atomic<bool>* stop = nullptr);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;
  double step() const { return step_; }

 private:
  double step_;
  const std::atomic<bool>* stop_;
};

}  // namespace arcik
