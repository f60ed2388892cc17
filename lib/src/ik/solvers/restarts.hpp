#pragma once
// The restarts of the hybrid pso_lm (internal, so that the tests hold them to their rule).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "arcik/ik/search_context.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"
#include "arcik/model/robot.hpp"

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
  // Pose goals and problems with terms restart from uniform points: on pose goals the best
  // points of a sample lead into the same deceptive basins of the rotation residual again and
  // again, and with a collision penalty each sample point costs a clearance query (docs/solvers.md).
  Restarts(SearchContext& s, const PsoLmParams& p)
      : s_(s), p_(p),
        sampled_(p.restart_samples > 1 && s.problem().goal().type != GoalType::pose && s.problem().terms().empty()) {}

  // A local minimum that a polish of a solve not yet converged ended at (the latest kMaxMinima
  // are kept).
  void addMinimum(const Eigen::VectorXd& q) {
    if (p_.restart_exclusion <= 0.0 || !sampled_) return;
    if (minima_.cols() == 0) minima_.resize(s_.dim(), kMaxMinima);  // once per solve, at its first failed polish
    minima_.col(added_ % kMaxMinima) = q;
    ++added_;
  }

  // The start of the next polish into q. Once the solve has converged (a fixed budget goes on
  // polishing), a uniform point: the sample would look for a basin already found.
  void start(Eigen::VectorXd& q) {
    if (!sampled_ || s_.converged()) return s_.randomPoint(q);
    if (sample_.cols() == 0) {  // at the first restart: most solves have none
      sample_.resize(s_.dim(), p_.restart_samples);
      f_.resize(p_.restart_samples);
    }
    for (int i = 0; i < sample_.cols(); ++i) s_.randomPoint(sample_.col(i));
    s_.evaluateBatch(sample_, f_);
    // NaN (a term's) counts as +inf; points past a budget are +inf already.
    for (int i = 0; i < sample_.cols(); ++i)
      if (std::isnan(f_[i])) f_[i] = std::numeric_limits<double>::infinity();
    int best = -1, best_any = 0;
    for (int i = 0; i < sample_.cols(); ++i) {
      if (f_[i] < f_[best_any]) best_any = i;
      if ((best < 0 || f_[i] < f_[best]) && !nearMinimum(sample_.col(i))) best = i;
    }
    q = sample_.col(best >= 0 ? best : best_any);
  }

  // Whether x lies within restart_exclusion of a recorded minimum: the distance in units of
  // each variable's range, on a full-turn bending plane the shorter way round.
  bool nearMinimum(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const double r2 = p_.restart_exclusion * p_.restart_exclusion;
    const Eigen::VectorXd& range = s_.range();
    const std::vector<char>& periodic = s_.problem().robot().periodicVariables();
    for (int k = 0; k < std::min(added_, kMaxMinima); ++k) {
      double d2 = 0.0;
      for (int j = 0; j < x.size(); ++j) {
        double d = std::abs(x[j] - minima_(j, k)) / range[j];
        if (periodic[static_cast<std::size_t>(j)]) d = std::min(d, 1.0 - d);
        d2 += d * d;
      }
      if (d2 < r2) return true;
    }
    return false;
  }

 private:
  static constexpr int kMaxMinima = 64;

  SearchContext& s_;
  const PsoLmParams& p_;
  const bool sampled_;  // restarts from the best of a sample (else from a uniform point)
  Eigen::MatrixXd sample_;
  Eigen::VectorXd f_;
  Eigen::MatrixXd minima_;  // a ring of the minima found, columns [0, min(added_, kMaxMinima))
  int added_ = 0;
};

}  // namespace arcik::detail
