#pragma once
// The machinery every population-based solver shares, so a solver file holds only its
// algorithm: bounds, random initialisation, evaluation with budget accounting, best tracking,
// stop checks, history and progress. One Search lives for one solve call (never shared).

#include <Eigen/Core>
#include <chrono>
#include <limits>

#include "arcik/ik/problem.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/ik/solver.hpp"

namespace arcik::detail {

// Thread safety: not thread-safe; one object per solve call (scratch state).
class Search {
 public:
  Search(const IkProblem& problem, const SolveOptions& options);

  const IkProblem& problem() const { return problem_; }
  const SolveOptions& options() const { return options_; }
  int dim() const { return static_cast<int>(lower_.size()); }
  int populationSize() const { return options_.population; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& range() const { return range_; }
  Rng& rng() { return rng_; }

  // f(q) for q within the bounds; counts the evaluation and tracks the best. Once the
  // evaluation cap or a stop condition is reached it returns +infinity without evaluating,
  // so algorithms need no budget checks of their own: they stop at the next nextIteration().
  double evaluate(const Eigen::VectorXd& q);
  // f of every column of x (each within the bounds) into f, with the tips in one batched FK
  // call (IkProblem::objectives): the same accounting as evaluate() on the columns in order.
  // Columns past the evaluation cap, or every column once a stop condition holds, get +infinity
  // and are not evaluated. The tips are computed in chunks of at most 64 columns; the stop flag
  // is read before every chunk, the clock when the chunk holds a poll point (see budgetLeft),
  // and with extra terms both are polled between the columns as in evaluate(). The
  // best is tracked column by column. A batch is
  // evaluated whole even when one of its columns converges (stop_at_tolerance then stops at the
  // next nextIteration()). No allocation once a batch of this size has been seen.
  void evaluateBatch(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::VectorXd> f);

  // Evaluation ahead, for algorithms whose later candidates may depend on earlier outcomes
  // (BA's best, ABC's sources): the tips and position errors of every column of x (each within
  // the bounds) with one batched FK call, WITHOUT counting them or tracking the best. The
  // algorithm then calls accept(q, column) for each column it really evaluates, in order: that
  // evaluates the extra terms, when there are any, counts it and tracks the best exactly as
  // evaluate(q) would (the same budget and clock checks), and returns f, or +infinity once the
  // budget is spent. Columns never accepted (candidates the algorithm rebuilt after an outcome
  // changed them) cost one FK and leave no other trace, so the algorithm stays sequential in
  // everything but the cost of its FK. No allocation once a batch of this size has been seen.
  void evaluateAhead(const Eigen::Ref<const Eigen::MatrixXd>& x);
  // Inline: called once per evaluation by BA, ABC and PSO (a call and the full checks were
  // about a tenth of PSO's time); the rare paths are out of line.
  double accept(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Index column) { return accept(q.data(), column); }
  // The same with q as dim() contiguous values (no Ref to build in the caller's loop).
  double accept(const double* q, Eigen::Index column) {
    if (!budgetLeft()) return std::numeric_limits<double>::infinity();
    if (!problem_.terms().empty()) return acceptWithTerms(Eigen::Map<const Eigen::VectorXd>(q, dim()), column);
    ++evaluations_;
    const double f = ahead_f_[column];
    if (f < best_objective_) noteBest(Eigen::Map<const Eigen::VectorXd>(q, dim()), f, ahead_error_sq_[column]);
    return f;
  }

  // Uniform random point within the bounds.
  void randomPoint(Eigen::Ref<Eigen::VectorXd> out);
  // Fills `population` (dim x n) with uniform random points, the initial guess (clamped) as
  // column 0 when given, and `fitness` with their objectives.
  void initPopulation(Eigen::MatrixXd& population, Eigen::VectorXd& fitness, int n);
  void clamp(Eigen::Ref<Eigen::VectorXd> q) const { q = q.cwiseMax(lower_).cwiseMin(upper_); }

  // Ends the previous iteration (history, callback) and says whether another may start.
  // Call once before the first iteration (after initialisation) and then as the loop
  // condition: `while (s.nextIteration()) { ... }`.
  bool nextIteration();
  int iteration() const { return iteration_; }
  bool stopped() const { return stop_ != Stop::None; }

  const Eigen::VectorXd& best() const { return best_; }
  double bestObjective() const { return best_objective_; }
  double elapsedMs() const;

  // The stacked residual vector r(q) (position x_d - x(q) first, then the terms) and its
  // Jacobian dr/dq: analytic for the position, forward differences for the terms. Counts one
  // evaluation for r(q) (the analytic position Jacobian comes with it) and one per difference
  // column when there are terms (1 + dim() in all), and tracks the best like evaluate(). Returns
  // false once the budget is spent or a stop condition holds, before r(q) (touching nothing) or
  // between the columns (the Jacobian is then incomplete; r(q) was counted and tracked).
  // `r` and `jac` are resized only when their shape differs.
  bool residualsAndJacobian(const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd& jac);

  // Reads the stop flag and the clock now, for long computations between evaluations (LM's
  // linear algebra on large robots). Returns whether the search may go on.
  bool keepGoing();

  // Whether the best so far is within tolerance_mm and satisfies every term.
  bool converged();

  SolveResult finish(const std::string& solver_name);

 private:
  enum class Stop { None, Evaluations, Time, Cancelled, Requested, Converged };
  bool stopRequested() const { return arcik::stopRequested(options_.stop); }
  // Whether another evaluation may be made. The common case (no stop yet, before the next
  // check: the evaluation cap or the next poll of the stop flag and the clock) inline; the rest
  // in budgetCheck(). Polls are spaced by the work measured between them: every
  // kMaxPollInterval evaluations when they are cheap, down to every evaluation when one takes
  // longer than kPollNs, so a poll comes at least every kPollNs of work or every evaluation.
  bool budgetLeft() {
    if (stop_ == Stop::None && evaluations_ < next_check_) return true;
    return budgetCheck();
  }
  bool budgetCheck();
  // Reads the stop flag and the clock (sets stop_), and schedules the next poll from the time
  // per evaluation since the clock was last read. Returns stop_ == Stop::None.
  bool poll();
  void scheduleCheck();
  static constexpr long long kMaxPollInterval = 16;
  static constexpr double kPollNs = 250e3;
  static constexpr int kUntimedPolls = 8;
  double acceptWithTerms(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Index column);
  void noteCandidate(const Eigen::Ref<const Eigen::VectorXd>& q, double f, double position_error_sq) {
    if (f < best_objective_) noteBest(q, f, position_error_sq);
  }
  void noteBest(const Eigen::Ref<const Eigen::VectorXd>& q, double f, double position_error_sq);
  bool checkConverged();

  const IkProblem& problem_;
  const SolveOptions& options_;
  IkProblem::Workspace ws_;
  Rng rng_;
  Eigen::VectorXd lower_, upper_, range_;
  Eigen::VectorXd best_;
  double best_objective_ = std::numeric_limits<double>::infinity();
  double best_error_sq_ = std::numeric_limits<double>::infinity();
  int best_converged_ = -1;  // -1 unknown, 0 no, 1 yes: convergence of the current best
  Matrix3X jpos_;
  Eigen::VectorXd qh_;
  Eigen::VectorXd batch_error_sq_;
  Eigen::VectorXd ahead_f_, ahead_error_sq_, ahead_q_;
  Matrix3X ahead_tips_;
  long long evaluations_ = 0;
  long long next_poll_ = 0;      // evaluation count at which the flag and the clock are read next
  long long next_check_ = 0;     // min(next_poll_, the cap): budgetLeft's fast path ends there
  long long poll_interval_ = 1;  // evaluations between polls (1..kMaxPollInterval)
  long long last_poll_evaluations_ = 0;  // at the last poll that read the clock
  int untimed_polls_ = 0;                 // polls since the clock was read
  int iteration_ = -1;
  bool open_ = false;  // an iteration was started and not yet closed by nextIteration()
  Stop stop_ = Stop::None;
  std::vector<double> history_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_poll_;
};

}  // namespace arcik::detail
