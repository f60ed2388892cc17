#pragma once
// Speculative evaluation of sequential visits (internal): the one place where ABC, BA and PSO
// compute their FK ahead of the outcomes that decide it.
//
// Their loops are sequential: visit t builds a candidate from the current state (BA's and PSO's
// global best, ABC's food sources), evaluates it, and may change that state for the visits after
// it. Every random draw of a phase is made before its visits (none depends on an outcome), so
// the candidates of a window of visits can be built at once with the state as it is, and their
// tips computed in one batched FK call (IkProblem::positionObjectives). A visit then accepts its
// column (counted, budget-checked and best-tracked exactly as SearchContext::evaluate would),
// unless an earlier visit of the window changed what its candidate is built from: the candidate
// is then stale and is rebuilt from the current state. The batched FK gives the scalar FK's bits
// (tests/kinematics), so the result is the plain loop's (visitSequentially) bit for bit; only the
// cost of the FK changes.
//
// Staleness is told by stamps: stamp() is a new value for every window; an algorithm stamps each
// piece of state it changes with it, and a candidate is stale when one of its inputs carries the
// current stamp. Unsigned, so the count wraps; a wrapped stamp can only make a candidate look
// stale, and a stale candidate is rebuilt from the current state, which is always right.

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <limits>

#include "arcik/ik/search_context.hpp"

namespace arcik::kernels {

// Thread safety: not thread-safe; one object per solve call (scratch state).
class EvaluationWindow {
 public:
  enum class Rebuild {
    each,  // a stale candidate is rebuilt and evaluated alone; the window is the whole phase
           // (ABC: staleness is per source and dimension, and rare)
    rest,  // the window ends at the first stale candidate and the rest are rebuilt as the next
           // window; windows halve after a stale one and double while none goes stale, within
           // [1, capacity] (BA, PSO: one shared best, whose improvements come in runs)
  };
  EvaluationWindow(SearchContext& s, int capacity, Rebuild rebuild);

  // The stamp of the current window (see above).
  std::uint32_t stamp() const { return stamp_; }

  // The sequential loop
  //   for t in [0, n): build(t) writes candidate t into cand.col(t); f = evaluate it; visit(t, f)
  // with the FK computed ahead. stale(t) says whether candidate t, built at the window's start,
  // may differ from what build(t) would give now. cand has at least n columns.
  // Always inlined: the algorithm's lambdas then work on its locals.
  template <class Build, class Stale, class Visit>
  inline __attribute__((always_inline)) void run(Eigen::MatrixXd& cand, int n, Build&& build, Stale&& stale,
                                                 Visit&& visit) {
    if (rebuild_ == Rebuild::each)
      runWith<Rebuild::each>(cand, n, build, stale, visit);
    else
      runWith<Rebuild::rest>(cand, n, build, stale, visit);
  }

  // The two steps of run(), for other schedules. evaluateAhead: the tips and position errors of
  // every column of x (each within the bounds) in one batched FK call, WITHOUT counting them or
  // tracking the best. accept(q, column): evaluates the extra terms of that column, when there
  // are any, counts it and tracks the best exactly as SearchContext::evaluate(q) would (the same
  // budget and clock checks), and returns f, or +infinity once the budget is spent. Columns never
  // accepted cost one FK and leave no other trace. No allocation once a batch of this size has
  // been seen.
  void evaluateAhead(const Eigen::Ref<const Eigen::MatrixXd>& x);
  double accept(const double* q, Eigen::Index column) {
    if (!s_.budgetLeft()) return std::numeric_limits<double>::infinity();
    if (terms_) return acceptWithTerms(q, column);
    const double f = ahead_f_[column];
    s_.record(q, f, ahead_error_sq_[column]);
    return f;
  }
  double accept(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Index column) { return accept(q.data(), column); }

 private:
  template <Rebuild R, class Build, class Stale, class Visit>
  inline __attribute__((always_inline)) void runWith(Eigen::MatrixXd& cand, int n, Build& build, Stale& stale,
                                                     Visit& visit) {
    for (int first = 0; first < n;) {
      const int m = std::min(window_, n - first);
      for (int t = first; t < first + m; ++t) build(t);
      evaluateAhead(cand.middleCols(first, m));
      ++stamp_;
      double* const c0 = cand.data();
      const Eigen::Index rows = cand.rows();
      int t = first;
      bool broke = false;
      for (; t < first + m; ++t) {
        double f;
        if (!stale(t)) {
          f = accept(c0 + t * rows, t - first);
        } else if (R == Rebuild::rest) {
          broke = true;
          break;
        } else {
          build(t);
          single_ = cand.col(t);
          f = s_.evaluate(single_);
        }
        visit(t, f);
      }
      if (R == Rebuild::rest) window_ = broke ? std::max(1, window_ / 2) : std::min(capacity_, 2 * window_);
      first = t;
    }
  }
  double acceptWithTerms(const double* q, Eigen::Index column);

  SearchContext& s_;
  const bool terms_;
  const Rebuild rebuild_;
  const int capacity_;
  int window_;
  std::uint32_t stamp_ = 0;
  Eigen::VectorXd ahead_f_, ahead_error_sq_, ahead_q_, single_;
  Matrix3X ahead_tips_;
};

// The plain reference of EvaluationWindow::run: the same visits one at a time, each candidate
// built and evaluated (SearchContext::evaluate) just before its visit. `q` is scratch.
template <class Build, class Visit>
void visitSequentially(SearchContext& s, Eigen::MatrixXd& cand, int n, Eigen::VectorXd& q, Build&& build,
                       Visit&& visit) {
  for (int t = 0; t < n; ++t) {
    build(t);
    q = cand.col(t);
    visit(t, s.evaluate(q));
  }
}

}  // namespace arcik::kernels
