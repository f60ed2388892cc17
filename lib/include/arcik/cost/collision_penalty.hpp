#pragma once
// The collision penalty as a least-squares term (cost/residual_term.hpp): one residual per
// capsule,
//   r_i = sqrt(w) max(0, m - d_i),
// with d_i the capsule's signed clearance (obstacles and self pairs), m = safety_margin and
// w = penalty_weight from the checker's CollisionOptions. The penalty 1/2 sum r_i^2 =
// w/2 sum max(0, m - d_i)^2 is zero at clearance >= m, C1 at the margin, and keeps growing
// through penetration (d_i < 0).
//
// Its Jacobian is analytic in the clearances (Scratch::residualsAndJacobian): where capsule i
// is within the margin, dr_i/dq = -sqrt(w) dd_i/dq with dd_i = n . dp - dR at the pair's
// closest axis point p and normal n (CapsuleContact), so one clearance query serves all the
// columns; dp/dq and dR/dq come from central differences of the capsule chain alone (smooth
// and cheap: no clearance query per column). A variable moves its own section's capsules and
// every later one rigidly with that section's end frame, so a column recomputes one section.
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
    bool residualsAndJacobian(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Eigen::Ref<Eigen::VectorXd> out,
                              Eigen::Ref<Eigen::MatrixXd> jac) override;

   private:
    std::shared_ptr<const CollisionChecker> checker_;
    double sqrt_weight_, margin_;
    CollisionChecker::Scratch query_;
    std::vector<double> clearance_;
    std::vector<CapsuleContact> contacts_;
    std::vector<Capsule> section_, plus_, minus_;  // one section's capsules at q, q + h e_j, q - h e_j
    std::vector<Eigen::Matrix3d> base_r_;           // the section frames at q (residualsAndJacobian)
    std::vector<Eigen::Vector3d> base_p_;
    std::vector<int> variable_section_;             // the section of each variable
    std::vector<int> active_;                       // the capsules within the margin
    Eigen::VectorXd qh_;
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
