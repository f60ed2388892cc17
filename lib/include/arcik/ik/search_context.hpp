#pragma once
// The search context: everything a population-based solver shares, so that a solver (arcik's own
// or a third party's) holds only its algorithm. One SearchContext lives for one solve call.
//
// A solver derives from Solver and implements search(SearchContext& s) (docs/solvers.md,
// "Writing your own solver"):
//
//   void search(SearchContext& s) const override {
//     Eigen::MatrixXd x;  Eigen::VectorXd f;
//     s.initPopulation(x, f, s.populationSize());       // random points within the bounds
//     while (s.nextIteration()) {                       // the loop condition: the stop policy
//       ... build candidates within [s.lower(), s.upper()] (s.clamp, s.rng()) ...
//       s.evaluateBatch(candidates, fc);                // or s.evaluate(q), one at a time
//       ... selection ...
//     }
//   }
//
// The stop policy (one for every solver): the search ends when the iterations are used up, the
// evaluation cap (SolveOptions::max_evaluations) is reached, the time limit passes, the callback
// returns false, SolveOptions::stop is set, or (with stop_at_tolerance) the best converges.
// Evaluations past any of these return +infinity without evaluating, so a solver needs no budget
// checks of its own: it leaves at the next nextIteration(). The stop flag and the clock are
// polled between evaluations, at least every 0.25 ms of work or every evaluation, whichever is
// longer; keepGoing() polls at once (for long computations between evaluations).
//
// The context keeps the best configuration seen by any evaluation; Solver::solve packs it into
// the SolveResult (finish()), so a solver returns nothing.

#include <Eigen/Core>
#include <chrono>
#include <limits>
#include <string>
#include <vector>

#include "arcik/ik/problem.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/ik/solver.hpp"

namespace arcik {

namespace kernels {
class EvaluationWindow;  // the speculative evaluation of the built-in solvers (internal)
}

// Thread safety: not thread-safe; one object per solve call (scratch state).
class SearchContext {
 public:
  SearchContext(const IkProblem& problem, const SolveOptions& options);
  SearchContext(const SearchContext&) = delete;
  SearchContext& operator=(const SearchContext&) = delete;

  const IkProblem& problem() const { return problem_; }
  const SolveOptions& options() const { return options_; }
  // The number of variables D and the box [lower, upper] (paper Eq. 18); range = upper - lower.
  int dim() const { return static_cast<int>(lower_.size()); }
  int populationSize() const { return options_.population; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& range() const { return range_; }
  // The solve's random source, seeded from SolveOptions::seed: every random choice of a solver
  // must come from it, so the same seed gives the same result.
  Rng& rng() { return rng_; }

  // f(q) for q within the bounds; counts the evaluation and tracks the best. Once the
  // evaluation cap or a stop condition is reached it returns +infinity without evaluating.
  double evaluate(const Eigen::VectorXd& q);
  // f of every column of x (each within the bounds) into f, with the tips in one batched FK
  // call (IkProblem::objectives): the same accounting as evaluate() on the columns in order.
  // Columns past the evaluation cap, or every column once a stop condition holds, get +infinity
  // and are not evaluated. The tips are computed in chunks of at most 64 columns; the stop flag
  // is read before every chunk, the clock when the chunk holds a poll point, and with extra
  // terms both are polled between the columns as in evaluate(). The best is tracked column by
  // column. A batch is evaluated whole even when one of its columns converges
  // (stop_at_tolerance then stops at the next nextIteration()). No allocation once a batch of
  // this size has been seen.
  void evaluateBatch(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::VectorXd> f);

  // Uniform random point within the bounds.
  void randomPoint(Eigen::Ref<Eigen::VectorXd> out);
  // Fills `population` (dim x n) with uniform random points, the initial guess (clamped) as
  // column 0 when given, and `fitness` with their objectives (evaluateBatch).
  void initPopulation(Eigen::MatrixXd& population, Eigen::VectorXd& fitness, int n);
  // Projects q onto the bounds, component by component.
  void clamp(Eigen::Ref<Eigen::VectorXd> q) const { q = q.cwiseMax(lower_).cwiseMin(upper_); }

  // Ends the previous iteration (history, callback) and says whether another may start: the
  // stop policy above. Call once before the first iteration (after initialisation) and then as
  // the loop condition: `while (s.nextIteration()) { ... }`.
  bool nextIteration();
  int iteration() const { return iteration_; }
  bool stopped() const { return stop_ != Stop::None; }

  // The best configuration any evaluation has seen, and its objective.
  const Eigen::VectorXd& best() const { return best_; }
  double bestObjective() const { return best_objective_; }
  double elapsedMs() const;

  // The stacked residual vector r(q) (position x_d - x(q) first, then the angle residual of a
  // direction or pose goal, then the terms) and its Jacobian dr/dq: analytic for the position
  // and the angle (tipJacobian: d(R e_i)/dq_j = w_j x R e_i) and for the terms that have one
  // (TermScratch::residualsAndJacobian: the collision penalty; up to kMaxAnalyticTermVariables
  // variables, since that one call cannot poll), forward differences for the other terms. Counts 1 + dim() evaluations for r(q) with its analytic Jacobian (what r(q)
  // and a forward-difference Jacobian cost), plus one per difference column when a term has
  // no analytic Jacobian (1 + 2 dim() in all), and tracks the best like evaluate(). Returns false once the budget is spent, a stop
  // condition holds or the evaluation cap cannot pay for 1 + dim() more, before r(q) (touching
  // nothing), or between the columns (the Jacobian is then incomplete; r(q) was counted and tracked).
  // `r` and `jac` are resized only when their shape differs.
  // With `compact` (for Gauss-Newton methods, which need only J^T J and J^T r), a pose goal's
  // nine rotation rows are replaced by three: `jac` becomes Jc with the rows w Omega (Omega's
  // columns the tip's angular velocities w_j) and *compact the matching rc, so that
  // Jc^T Jc = J^T J and Jc^T rc = J^T r exactly in exact arithmetic (sum_i (w_j x c)(w_k x c)
  // over the frame's columns c is 2 w_j . w_k); `r` stays the full r(q). Other goals: Jc = J,
  // rc = r. The same counts.
  bool residualsAndJacobian(const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd& jac,
                            Eigen::VectorXd* compact = nullptr);

  // Reads the stop flag and the clock now, for long computations between evaluations (LM's
  // linear algebra on large robots). Returns whether the search may go on.
  bool keepGoing();

  // Whether the best so far is within tolerance_mm (and angle_tolerance_rad for direction and
  // pose goals) and satisfies every term.
  bool converged();

  // The result of the search so far (Solver::solve calls it after search()).
  SolveResult finish(const std::string& solver_name);

 private:
  friend class kernels::EvaluationWindow;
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
  static constexpr double kFreshTouch = 1 << 18;  // Jacobian entries first touched between polls
  // Up to this many variables the terms' analytic Jacobians are used (residualsAndJacobian).
  static constexpr int kMaxAnalyticTermVariables = 64;
  // Counts one evaluation of q (dim() values) with objective f and tracks the best.
  void record(const double* q, double f, double position_error_sq) {
    ++evaluations_;
    if (f < best_objective_) noteBest(Eigen::Map<const Eigen::VectorXd>(q, dim()), f, position_error_sq);
  }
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
  Matrix6X jtip_;
  Eigen::VectorXd qh_;
  Eigen::VectorXd term_step_;  // the terms' residuals at a difference step
  Eigen::VectorXd batch_error_sq_;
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

}  // namespace arcik
