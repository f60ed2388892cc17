#pragma once
// One local projected Levenberg-Marquardt run (internal), shared by the lm and pso_lm solvers.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <vector>

#include "arcik/ik/search_context.hpp"
#include "arcik/ik/solvers/levenberg_marquardt.hpp"
#include "ik/kernels/small_normal_equations.hpp"

namespace arcik {

namespace detail {

// One local LM run at a time, reusing its buffers (no allocation per step).
// Thread safety: not thread-safe; one object per solve call (scratch state).
class LevenbergMarquardt {
 public:
  LevenbergMarquardt(SearchContext& s, const LmParams& params);
  // Refines q (within bounds) in place; returns its objective (+inf if the budget ran out first).
  // With stop_at_tolerance, stops once the search has converged.
  double run(Eigen::VectorXd& q);

 private:
  // The step of the damped system by conjugate gradients into step_; false when a stop
  // condition ended it.
  bool solveCg(double lambda);
  // True at a stationary point by MINPACK's gradient test (LmParams::gradient_tolerance).
  bool stationary(double cost) const;

  SearchContext& s_;
  const LmParams& p_;
  bool small_;  // few variables: kernels::SmallNormalEquations
  bool dense_;  // normal equations formed and factorised by Eigen (up to medium size)
  Eigen::VectorXd r_, r_trial_, g_, step_, q_trial_;
  Eigen::VectorXd rc_, rc_trial_;  // the compact residuals matching jac_ (residualsAndJacobian)
  Eigen::MatrixXd jac_, jac_trial_, h_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  kernels::SmallNormalEquations small_eq_;
  Eigen::VectorXd res_, dir_, jd_, ad_;  // conjugate gradients
  std::vector<char> frozen_;
  // The objective at the start of the last kHistory iterations of a run (a ring: the stall
  // test looks back stall_iterations <= kMaxStallIterations, the gradient test two).
  static constexpr int kHistory = 2 * kMaxStallIterations;  // a power of two (iterations are >= 0)
  static constexpr int kGradientTestFrom = 8;  // the first iteration the gradient test may end
  std::array<double, kHistory> history_{};
  bool compact_;  // a pose goal: the compact Jacobian and rc_ (SearchContext::residualsAndJacobian)
  // The damping's diagonal D in (J^T J + lambda D): 1 for angles, 1 / l^2 for the length of a
  // section of home length l, so that extending by one section length is damped like bending by
  // one radian (both move the tip by about l). Without length variables D = I (Levenberg).
  Eigen::VectorXd damping_;
  // Free bending planes spanning a whole turn: steps wrap around instead of stopping at a bound.
  const std::vector<char>& periodic_;  // Robot::periodicVariables()
};

}  // namespace detail
}  // namespace arcik
