#include "arcik/ik/solvers/levenberg_marquardt.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "arcik/errors.hpp"
#include "arcik/ik/search_context.hpp"
#include "arcik/ik/solver_params.hpp"
#include "arcik/model/robot.hpp"
#include "ik/kernels/small_normal_equations.hpp"
#include "ik/solvers/lm_run.hpp"
#include "ik/solvers/param_solver.hpp"

namespace arcik {

void LmParams::validate() const { lmParameters().validate(*this); }

std::string solverName(const LmParams&) { return "lm"; }

void solverSearch(SearchContext& s, const LmParams& params) {
  detail::LevenbergMarquardt lm(s, params);
  Eigen::VectorXd q(s.dim());
  if (s.options().initial_guess)
    q = s.options().initial_guess->cwiseMax(s.lower()).cwiseMin(s.upper());
  else
    s.randomPoint(q);
  s.evaluate(q);
  bool first = true;
  // Without stop_at_tolerance every iteration spends its restart, as the population-based
  // solvers spend theirs; with it the search stops once converged.
  const bool stop_at_tolerance = s.options().stop_at_tolerance;
  while (!(stop_at_tolerance && s.converged()) && s.nextIteration()) {
    if (!first) s.randomPoint(q);
    first = false;
    lm.run(q);
  }
}

template class ParamSolver<LmParams>;

namespace detail {

namespace {
// Up to this cost of the dense normal equations (m n^2 for J^T J, n^3 for the factorisation)
// they are formed and factorised; beyond, conjugate gradients (run()).
constexpr double kDenseWork = 4e6;
bool denseSolve(const SearchContext& s) {
  const double m = s.problem().numResiduals(), n = s.dim();
  return (m + n) * n * n <= kDenseWork;
}
}  // namespace

LevenbergMarquardt::LevenbergMarquardt(SearchContext& s, const LmParams& params)
    : s_(s), p_(params), small_(s.dim() <= kernels::kMaxSmall), dense_(denseSolve(s)), g_(s.dim()), step_(s.dim()), q_trial_(s.dim()),
      h_(dense_ ? s.dim() : 0, dense_ ? s.dim() : 0), ldlt_(dense_ ? s.dim() : 0),
      frozen_(static_cast<std::size_t>(s.dim())),
      compact_(s.problem().goal().type == GoalType::pose), damping_(Eigen::VectorXd::Ones(s.dim())),
      periodic_(s.problem().robot().periodicVariables()) {
  const Robot& robot = s.problem().robot();
  for (int k = 0; k < robot.numSections(); ++k) {
    const Section& section = robot.sections()[static_cast<std::size_t>(k)];
    if (section.length_free) damping_[robot.lengthIndex(k)] = 1.0 / (section.length * section.length);
  }
}

bool LevenbergMarquardt::stationary(double cost) const {
  // The scaled gradient test of MINPACK's lmder (More, Garbow & Hillstrom 1980): the cosine of
  // the angle between r and each free column J_j, |J_j^T r| / (|J_j| |r|), with J_j^T r = g_j.
  // Squared: g_j^2 <= gtol^2 |J_j|^2 |r|^2, no square root.
  const double bound = p_.gradient_tolerance * p_.gradient_tolerance * 2.0 * cost;
  for (int j = 0; j < s_.dim(); ++j) {
    if (frozen_[j]) continue;
    const double column2 = small_ ? small_eq_.diagonal(j) : jac_.col(j).squaredNorm();
    if (g_[j] * g_[j] > bound * column2) return false;
  }
  return true;
}

bool LevenbergMarquardt::solveCg(double lambda) {
  // Hestenes & Stiefel 1952 on (J^T J + lambda I) d = -g over the free variables, J^T J never
  // formed (each product costs 4 m n instead of m n^2 once). Stopped early, every iterate from
  // d = 0 still lowers the model (Steihaug 1983). The flag and the clock between iterations.
  const int n = s_.dim();
  step_.setZero();
  res_ = -g_;
  dir_ = res_;
  double rr = res_.squaredNorm();
  const double rr_end = 1e-20 * rr;
  for (int k = 0; k < n && rr > rr_end; ++k) {
    if (!s_.keepGoing()) return false;
    jd_.noalias() = jac_ * dir_;
    ad_.noalias() = jac_.transpose() * jd_;
    ad_ += lambda * damping_.cwiseProduct(dir_);
    for (int j = 0; j < n; ++j)
      if (frozen_[j]) ad_[j] = 0.0;
    const double curvature = dir_.dot(ad_);
    if (!(curvature > 0.0)) break;
    const double alpha = rr / curvature;
    step_ += alpha * dir_;
    res_ -= alpha * ad_;
    const double rr_next = res_.squaredNorm();
    dir_ = res_ + (rr_next / rr) * dir_;
    rr = rr_next;
  }
  return true;
}

double LevenbergMarquardt::run(Eigen::VectorXd& q) {
  const int n = s_.dim();
  const auto& lo = s_.lower();
  const auto& hi = s_.upper();
  if (!s_.residualsAndJacobian(q, r_, jac_, compact_ ? &rc_ : nullptr)) return std::numeric_limits<double>::infinity();
  double cost = 0.5 * r_.squaredNorm();
  double lambda = -1.0;
  const bool stop_at_tolerance = s_.options().stop_at_tolerance;
  const int stall = p_.stall_iterations;
  for (int it = 0; it < p_.max_iterations && !(stop_at_tolerance && s_.converged()); ++it) {
    history_[it % kHistory] = cost;
    // A run that has stopped making progress is not worth its remaining iterations.
    if (stall > 0 && it >= 2 * stall && cost > (1.0 - p_.stall_decrease) * history_[(it - stall) % kHistory]) break;
    // Gauss-Newton model: minimise |r + J d|^2 + lambda d^T D d.
    // For pose goals jac_ and rc_ are the compact pair (SearchContext): the same J^T J and J^T r.
    const Eigen::VectorXd& rc = compact_ ? rc_ : r_;
    if (small_)
      small_eq_.form(jac_, rc, g_);
    else
      g_.noalias() = jac_.transpose() * rc;
    // Variables on a bound whose descent direction points outwards are frozen for this step.
    for (int j = 0; j < n; ++j)
      frozen_[j] = !periodic_[j] && ((q[j] <= lo[j] && g_[j] > 0.0) || (q[j] >= hi[j] && g_[j] < 0.0));
    // Not in a run's first iterations: a start near a saddle (the straight robot below an
    // off-axis goal) has its residual nearly orthogonal to the columns before it escapes.
    if (p_.gradient_tolerance > 0.0 && it >= kGradientTestFrom && cost > 0.5 * history_[(it - 2) % kHistory] &&
        stationary(cost))
      break;
    if (small_) {
      if (lambda < 0.0) lambda = p_.initial_damping * std::max(small_eq_.maxDiagonal(), 1e-12);
      if (!small_eq_.solve(lambda, damping_, frozen_, g_, step_)) {
        lambda *= 4.0;  // not numerically positive definite: more damping, as after a failed step
        if (lambda > p_.max_damping) break;
        continue;
      }
    } else if (dense_) {
      h_.noalias() = jac_.transpose() * jac_;
      if (lambda < 0.0) lambda = p_.initial_damping * std::max(h_.diagonal().maxCoeff(), 1e-12);
      h_.diagonal() += lambda * damping_;
      for (int j = 0; j < n; ++j) {
        if (frozen_[j]) {
          h_.row(j).setZero();
          h_.col(j).setZero();
          h_(j, j) = 1.0;
          g_[j] = 0.0;
        }
      }
      ldlt_.compute(h_);
      step_ = ldlt_.solve(-g_);
    } else {
      if (lambda < 0.0) lambda = p_.initial_damping * std::max(jac_.colwise().squaredNorm().maxCoeff(), 1e-12);
      for (int j = 0; j < n; ++j)
        if (frozen_[j]) g_[j] = 0.0;
      if (!solveCg(lambda)) break;
    }
    // The step projected onto the box, wrapped on periodic planes; its length is what it moves.
    double moved = 0.0;
    for (int j = 0; j < n; ++j) {
      double x = q[j] + step_[j];
      if (periodic_[j]) {
        const double span = hi[j] - lo[j];
        if (x < lo[j] || x >= hi[j]) x -= span * std::floor((x - lo[j]) / span);
        moved += step_[j] * step_[j];
      } else {
        x = std::min(std::max(x, lo[j]), hi[j]);
        moved += (x - q[j]) * (x - q[j]);
      }
      q_trial_[j] = x;
    }
    if (std::sqrt(moved) <= p_.min_step || !q_trial_.allFinite()) break;
    if (!s_.residualsAndJacobian(q_trial_, r_trial_, jac_trial_, compact_ ? &rc_trial_ : nullptr)) break;
    const double trial_cost = 0.5 * r_trial_.squaredNorm();
    if (trial_cost < cost) {
      q.swap(q_trial_);
      r_.swap(r_trial_);
      rc_.swap(rc_trial_);
      jac_.swap(jac_trial_);
      cost = trial_cost;
      lambda = std::max(lambda / 3.0, 1e-15);
    } else {
      lambda *= 4.0;
      if (lambda > p_.max_damping) break;
    }
  }
  return cost;
}

}  // namespace detail
}  // namespace arcik
