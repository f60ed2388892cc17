#pragma once
// Closeness to a seed configuration as a least-squares term: r = sqrt(w) (q - q_seed), so the
// objective gains w/2 ||q - q_seed||^2. Among the infinitely many IK solutions of a redundant
// robot (paper section 3.5: "additional constraints ... to choose a suitable solution"), it
// prefers the one nearest the seed: the previous configuration of a trajectory, say.
// A soft objective: always satisfied.
// Thread safety: immutable after construction; const members may be called from any number of threads.

#include "arcik/cost/residual_term.hpp"

namespace arcik {

class ClosenessTerm : public ResidualTerm {
 public:
  // weight in mm^2 / rad^2, > 0: how many square millimetres of position error one square
  // radian of distance from the seed is worth. Throws ParameterError for a bad weight or seed.
  ClosenessTerm(Eigen::VectorXd seed, double weight);

  std::string name() const override { return "closeness"; }
  int size() const override { return static_cast<int>(seed_.size()); }
  void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Eigen::Ref<Eigen::VectorXd> out) const override;

  const Eigen::VectorXd& seed() const { return seed_; }
  double weight() const { return weight_; }

 private:
  Eigen::VectorXd seed_;
  double weight_, sqrt_weight_;
};

}  // namespace arcik
