#include "arcik/cost/collision_penalty.hpp"

#include <algorithm>
#include <cmath>

#include "arcik/errors.hpp"

namespace arcik {

CollisionPenalty::CollisionPenalty(std::shared_ptr<const CollisionChecker> checker) : checker_(std::move(checker)) {
  if (!checker_) throw ParameterError("checker", "must not be null");
  const CollisionOptions& o = checker_->options();
  require(o.penalty_weight > 0.0, "CollisionOptions::penalty_weight", "must be > 0 for a collision penalty");
  sqrt_weight_ = std::sqrt(o.penalty_weight);
  margin_ = o.safety_margin;
}

CollisionPenalty::Scratch::Scratch(const CollisionPenalty& penalty)
    : checker_(penalty.checker_),
      sqrt_weight_(penalty.sqrt_weight_),
      margin_(penalty.margin_),
      query_(checker_->makeScratch()) {
  clearance_.reserve(static_cast<std::size_t>(checker_->numCapsules()));
}

void CollisionPenalty::Scratch::residuals(const Eigen::VectorXd& q, const Eigen::Vector3d& /*tip*/,
                                          Eigen::Ref<Eigen::VectorXd> out) {
  // Clearances at or above the margin give 0 whatever their value: let the query stop there.
  checker_->capsuleClearances(q, query_, margin_, clearance_);
  for (int i = 0; i < out.size(); ++i)
    out[i] = sqrt_weight_ * std::max(0.0, margin_ - clearance_[static_cast<std::size_t>(i)]);
}

void CollisionPenalty::residuals(const Eigen::VectorXd& q, const Eigen::Vector3d& tip,
                                 Eigen::Ref<Eigen::VectorXd> out) const {
  Scratch(*this).residuals(q, tip, out);
}

bool CollisionPenalty::satisfied(const Eigen::Ref<const Eigen::VectorXd>& residuals) const {
  if (margin_ > 0.0) return (residuals.array() < sqrt_weight_ * margin_).all();
  return (residuals.array() == 0.0).all();
}

}  // namespace arcik
