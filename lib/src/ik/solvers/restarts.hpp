#pragma once
// The restarts of the hybrid pso_lm (internal, so that the tests hold them to their rule).

#include <Eigen/Core>
#include <algorithm>

#include "arcik/ik/search_context.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"

namespace arcik::detail {

// The restart after a polish that found nothing better than a local minimum, after multi-level
// single linkage (Rinnooy Kan & Timmer 1987, "Stochastic global optimization methods, part
// II"): a local search starts from the best point of a uniform sample that is not within a
// critical distance of a local minimum found before (distances in units of each variable's
// range). Failed local runs mostly end at a bound (a constrained minimum, not the goal); the
// best points of a sample start more of them in a solution's basin (docs/solvers.md, "Restarts").
// Thread safety: not thread-safe; one object per solve call (scratch state).
class Restarts {
 public:
  Restarts(SearchContext& s, const PsoLmParams& p) : s_(s), p_(p) {}

  // A local minimum that a polish ended at without converging (the latest kMaxMinima are kept).
  void addMinimum(const Eigen::VectorXd& q) {
    if (p_.restart_exclusion <= 0.0 || p_.restart_samples == 1) return;
    if (minima_.cols() == 0) minima_.resize(s_.dim(), kMaxMinima);  // once per solve, at its first failed polish
    minima_.col(added_ % kMaxMinima) = q;
    ++added_;
  }

  // The start of the next polish into q.
  void start(Eigen::VectorXd& q) {
    // Every other restart is a uniform point: on pose goals the best of a sample can keep
    // leading into one deceptive basin, which uniform starts escape.
    if (p_.restart_samples == 1 || ++count_ % 2 == 0) return s_.randomPoint(q);
    if (sample_.cols() == 0) {  // at the first restart: most solves have none
      sample_.resize(s_.dim(), p_.restart_samples);
      f_.resize(p_.restart_samples);
    }
    for (int i = 0; i < sample_.cols(); ++i) s_.randomPoint(sample_.col(i));
    s_.evaluateBatch(sample_, f_);
    int best = -1, best_any = 0;
    for (int i = 0; i < sample_.cols(); ++i) {
      if (f_[i] < f_[best_any]) best_any = i;
      if ((best < 0 || f_[i] < f_[best]) && !nearMinimum(sample_.col(i))) best = i;
    }
    q = sample_.col(best >= 0 ? best : best_any);
  }

 private:
  static constexpr int kMaxMinima = 64;
  bool nearMinimum(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const double r2 = p_.restart_exclusion * p_.restart_exclusion;
    for (int k = 0; k < std::min(added_, kMaxMinima); ++k)
      if (((x - minima_.col(k)).array() / s_.range().array()).square().sum() < r2) return true;
    return false;
  }

  SearchContext& s_;
  const PsoLmParams& p_;
  Eigen::MatrixXd sample_;
  Eigen::VectorXd f_;
  Eigen::MatrixXd minima_;  // a ring of the minima found, columns [0, min(added_, kMaxMinima))
  int added_ = 0;
  int count_ = 0;           // restarts so far
};


}  // namespace arcik::detail
