#pragma once
// The collision penalty as a least-squares term (cost/residual_term.hpp): one residual per
// capsule,
//   r_i = sqrt(w) max(0, m - d_i),
// with d_i the capsule's signed clearance (obstacles and self pairs), m = safety_margin and
// w = penalty_weight from the checker's CollisionOptions. The penalty 1/2 sum r_i^2 =
// w/2 sum max(0, m - d_i)^2 is zero at clearance >= m, C1 at the margin, and keeps growing
// through penetration (d_i < 0).
//
// satisfied(): no capsule penetrates, i.e. every d_i > 0 (r_i < sqrt(w) m). Being inside the
// margin is penalised but allowed: a goal near an obstacle can still be reached. With m = 0 the
// residuals cannot tell touching from free, and satisfied() means every r_i == 0 (d_i >= 0).
//
// The one term of cost/ that needs the collision layer (FCL): part of arcik's collision component.

#include <memory>
#include <vector>

#include "arcik/collision/collision_world.hpp"
#include "arcik/cost/residual_term.hpp"

namespace arcik {

// Thread safety: immutable after construction; const members may be called from any number of threads.
class CollisionPenalty : public ResidualTerm {
 public:
  // Throws ParameterError when the checker is null or its penalty_weight is not > 0.
  explicit CollisionPenalty(std::shared_ptr<const CollisionChecker> checker);

  // The per-thread buffers of the penalty: the checker's query scratch and the clearances.
  // It shares the checker, so it may outlive the penalty.
  // Thread safety: not thread-safe; one object per thread (scratch state).
  class Scratch final : public TermScratch {
   public:
    explicit Scratch(const CollisionPenalty& penalty);
    void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Eigen::Ref<Eigen::VectorXd> out) override;

   private:
    std::shared_ptr<const CollisionChecker> checker_;
    double sqrt_weight_, margin_;
    CollisionChecker::Scratch query_;
    std::vector<double> clearance_;
  };

  std::string name() const override { return "collision"; }
  int size() const override { return checker_->numCapsules(); }
  std::unique_ptr<TermScratch> makeScratch() const override { return std::make_unique<Scratch>(*this); }
  void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Eigen::Ref<Eigen::VectorXd> out) const override;
  bool satisfied(const Eigen::Ref<const Eigen::VectorXd>& residuals) const override;

  const CollisionChecker& checker() const { return *checker_; }
  const std::shared_ptr<const CollisionChecker>& checkerPtr() const { return checker_; }

 private:
  std::shared_ptr<const CollisionChecker> checker_;
  double sqrt_weight_, margin_;
};

}  // namespace arcik
