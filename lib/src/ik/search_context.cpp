#include "arcik/ik/search_context.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "arcik/errors.hpp"

namespace arcik {

SearchContext::SearchContext(const IkProblem& problem, const SolveOptions& options)
    : problem_(problem),
      options_(options),
      ws_(problem.makeWorkspace()),
      rng_(options.seed),
      lower_(problem.robot().lowerBounds()),
      upper_(problem.robot().upperBounds()),
      range_(upper_ - lower_),
      best_(problem.robot().straightConfiguration()),
      start_(std::chrono::steady_clock::now()),
      last_poll_(start_) {
  // Reserved up to a cap: iterations may be huge when a time limit or evaluation cap is what
  // ends the search (INT_MAX would reserve 17 GB); past the cap the history grows per iteration.
  history_.reserve(std::min<std::size_t>(static_cast<std::size_t>(options.iterations) + 1, std::size_t{1} << 16));
  batch_error_sq_.resize(options.population);
}

double SearchContext::elapsedMs() const {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
}

bool SearchContext::budgetCheck() {
  if (stop_ != Stop::None) return false;
  if (options_.max_evaluations > 0 && evaluations_ >= options_.max_evaluations) {
    stop_ = Stop::Evaluations;
    return false;
  }
  if (evaluations_ >= next_poll_) return poll();
  scheduleCheck();
  return true;
}

bool SearchContext::poll() {
  if (stopRequested()) stop_ = Stop::Requested;
  // The clock: with a time limit at every poll; without, while polls are closer than
  // kMaxPollInterval and every kUntimedPolls-th poll otherwise (to see evaluations get slower).
  const bool timed = options_.time_limit_ms > 0.0 || poll_interval_ < kMaxPollInterval || ++untimed_polls_ >= kUntimedPolls;
  if (timed) {
    untimed_polls_ = 0;
    const auto now = std::chrono::steady_clock::now();
    if (stop_ == Stop::None && options_.time_limit_ms > 0.0 &&
        std::chrono::duration<double, std::milli>(now - start_).count() >= options_.time_limit_ms)
      stop_ = Stop::Time;
    // The next poll after as many evaluations as took kPollNs at the rate since the last one.
    const long long done = evaluations_ - last_poll_evaluations_;
    if (done > 0) {
      const double ns = std::chrono::duration<double, std::nano>(now - last_poll_).count();
      const double fit = ns > 0.0 ? kPollNs * static_cast<double>(done) / ns : double(kMaxPollInterval);
      poll_interval_ = fit >= double(kMaxPollInterval) ? kMaxPollInterval : std::max(1LL, static_cast<long long>(fit));
    }
    last_poll_ = now;
    last_poll_evaluations_ = evaluations_;
  }
  next_poll_ = evaluations_ + poll_interval_;
  scheduleCheck();
  return stop_ == Stop::None;
}

void SearchContext::scheduleCheck() {
  next_check_ = next_poll_;
  if (options_.max_evaluations > 0) next_check_ = std::min(next_check_, options_.max_evaluations);
}

bool SearchContext::keepGoing() { return stop_ == Stop::None && poll(); }

double SearchContext::evaluate(const Eigen::VectorXd& q) {
  if (!budgetLeft()) return std::numeric_limits<double>::infinity();
  double e2;
  const double f = problem_.objective(q, ws_, &e2);
  ++evaluations_;
  noteCandidate(q, f, e2);
  return f;
}

void SearchContext::evaluateBatch(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::VectorXd> f) {
  const Eigen::Index n = x.cols();
  if (f.size() != n) throw ParameterError("f", "needs one entry per column of the batch");
  f.setConstant(std::numeric_limits<double>::infinity());
  if (batch_error_sq_.size() < n) batch_error_sq_.resize(n);
  constexpr Eigen::Index kChunk = 64;
  const bool terms = !problem_.terms().empty();
  for (Eigen::Index first = 0; first < n;) {
    if (stop_ != Stop::None) return;
    if (stopRequested()) {
      stop_ = Stop::Requested;
      return;
    }
    Eigen::Index m = std::min(n - first, kChunk);
    if (options_.max_evaluations > 0) {
      const long long left = options_.max_evaluations - evaluations_;
      if (left <= 0) {
        stop_ = Stop::Evaluations;
        return;
      }
      if (left < m) m = static_cast<Eigen::Index>(left);
    }
    // The flag and the clock as in evaluate(): when this chunk holds the next poll point.
    if (next_poll_ < evaluations_ + m && !poll()) return;
    auto fm = f.segment(first, m);
    auto e2 = batch_error_sq_.segment(first, m);
    if (!terms) {
      problem_.objectives(x.middleCols(first, m), ws_, fm, e2);
      evaluations_ += m;
    } else {
      // IkProblem::objectives() split up, the same sums: the tips of the chunk at once, then
      // the terms column by column, each counted and polled for as in evaluate().
      problem_.positionObjectives(x.middleCols(first, m), ws_, fm, e2);
      Eigen::Index done = 0;
      for (; done < m && budgetLeft(); ++done) {
        ws_.column = x.col(first + done);
        const Eigen::Vector3d tip = ws_.tips.col(done);
        fm[done] += problem_.termsObjective(ws_.column, tip, ws_);
        ++evaluations_;
      }
      if (done < m) fm.tail(m - done).setConstant(std::numeric_limits<double>::infinity());
      m = done;
    }
    // Noting the columns in turn leaves the first one of smallest f as the best: note only it.
    Eigen::Index b = -1;
    double fb = best_objective_;
    for (Eigen::Index i = 0; i < m; ++i)
      if (f[first + i] < fb) fb = f[first + (b = i)];
    if (b >= 0) noteCandidate(x.col(first + b), fb, e2[b]);
    first += m;
  }
}

bool SearchContext::residualsAndJacobian(const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd& jac,
                                         Eigen::VectorXd* compact) {
  if (!budgetLeft()) return false;
  const int m = problem_.numResiduals(), n = dim();
  // r(q) with its analytic position Jacobian costs what r(q) and a forward-difference Jacobian
  // would: 1 + n evaluations. A cap that cannot pay for them all ends the search here.
  if (options_.max_evaluations > 0 && evaluations_ + 1 + n > options_.max_evaluations) {
    stop_ = Stop::Evaluations;
    return false;
  }
  const int g = problem_.goalResiduals();
  const GoalType type = problem_.goal().type;
  const double w = problem_.angleWeight();
  // The compact rows of a pose goal: 3 + 3 instead of 3 + 9.
  const bool reduce = compact && type == GoalType::pose;
  const int g_rows = reduce ? 6 : g, m_rows = m - g + g_rows;
  if (r.size() != m) r.resize(m);
  if (jac.rows() != m_rows || jac.cols() != n) {
    jac.resize(m_rows, n);
    // A term's analytic Jacobian writes its rows at once: a fresh matrix of a long robot (tens
    // of MB) is first touched here, page by page, between polls.
    if (m > g && n <= kMaxAnalyticTermVariables && static_cast<double>(m_rows) * n > kFreshTouch) {
      for (int j = 0; j < n; ++j) {
        if (j % 16 == 0 && !keepGoing()) return false;
        jac.col(j).setZero();
      }
    }
  }
  // Column j of the goal's rows: -d(tip)/dq_j, then the angle residual's -w d(z_tip)/dq_j
  // (direction) or -w / sqrt(2) d(R_tip e_i)/dq_j, i = 0..2 (pose), with d(R e_i)/dq_j = w_j x R e_i.
  Eigen::Isometry3d frame;  // the tip frame of an angle goal, from tipJacobian
  auto goalColumn = [&](int j) {
    if (g == 3) {
      jac.col(j).head<3>() = -jpos_.col(j);
      return;
    }
    jac.col(j).head<3>() = -jtip_.col(j).head<3>();
    const Eigen::Vector3d omega = jtip_.col(j).tail<3>();
    if (type == GoalType::direction) {
      jac.col(j).segment<3>(3) = -w * omega.cross(frame.linear().col(2));
    } else if (reduce) {
      jac.col(j).segment<3>(3) = w * omega;
    } else {
      const double s = w * std::sqrt(0.5);
      for (int i = 0; i < 3; ++i) jac.col(j).segment<3>(3 + 3 * i) = -s * omega.cross(frame.linear().col(i));
    }
  };
  if (g == 3) {
    frame.setIdentity();  // a position goal's residuals read the tip alone (tipPosition's)
    Eigen::Vector3d tip;
    positionJacobian(problem_.robot(), q, jpos_, &tip);
    frame.translation() = tip;
  } else {
    tipJacobian(problem_.robot(), q, jtip_, &frame);
  }
  // The residuals from the tip the Jacobian returned (tipPosition's, or tipPose's frame), with
  // the rows of the terms that have an analytic Jacobian.
  bool differences = false;
  if (m == g) {
    problem_.residualsAt(q, frame, ws_);
  } else if (n > kMaxAnalyticTermVariables) {
    // A term's Jacobian is one call, which cannot poll: on long robots its cost (up to every
    // capsule times every variable) would delay a stop. Differences, polled column by column.
    problem_.residualsAt(q, frame, ws_);
    ws_.analytic.assign(problem_.terms().size(), 0);
    differences = true;
  } else {
    differences = !problem_.residualsWithTermJacobians(q, frame, ws_, jac.bottomRows(m - g));
  }
  // Without differences to take, the goal's rows now; with them, column by column below: a
  // fresh m x n matrix of a long robot is first touched there, page by page, between polls.
  if (m == 3) {
    jac = -jpos_;
  } else if (!differences) {
    for (int j = 0; j < n; ++j) goalColumn(j);
  }
  r = ws_.residuals;
  evaluations_ += 1 + n;
  bool complete = true;
  if (differences) {
    // The other terms: forward differences, one step per variable, taken towards the interior
    // so every probe stays within the bounds. Each is an evaluation.
    const auto& terms = problem_.terms();
    if (term_step_.size() != m - g) term_step_.resize(m - g);
    qh_ = q;
    for (int j = 0; j < n; ++j) {
      if (!budgetLeft()) {
        complete = false;
        break;
      }
      const double h = 1e-7 * std::max(1.0, range_[j]);
      const double step = q[j] + h <= upper_[j] ? h : -h;
      qh_[j] = q[j] + step;
      const Eigen::Vector3d tip = tipPosition(problem_.robot(), qh_);
      ++evaluations_;
      goalColumn(j);
      int offset = 0;
      for (std::size_t t = 0; t < terms.size(); ++t) {
        const int size = terms[t]->size();
        if (!ws_.analytic[t]) {
          auto out = term_step_.segment(offset, size);
          problem_.termResiduals(t, qh_, tip, ws_, out);
          jac.col(j).segment(g_rows + offset, size) = (out - r.segment(g + offset, size)) / step;
        }
        offset += size;
      }
      qh_[j] = q[j];
    }
  }
  if (compact) {
    if (reduce) {
      // J^T r over the rotation rows is -s w_j . sum_i (c_i x r_i), s = w / sqrt(2): the row
      // w w_j^T takes rc = -sum_i c_i x r_i / sqrt(2).
      Eigen::VectorXd& rc = *compact;
      if (rc.size() != m_rows) rc.resize(m_rows);
      rc.head<3>() = r.head<3>();
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      for (int i = 0; i < 3; ++i) v += frame.linear().col(i).cross(r.segment<3>(3 + 3 * i));
      rc.segment<3>(3) = -std::sqrt(0.5) * v;
      rc.tail(m - g) = r.tail(m - g);
    } else {
      *compact = r;
    }
  }
  noteCandidate(q, 0.5 * r.squaredNorm(), r.head<3>().squaredNorm());
  return complete;
}

bool SearchContext::converged() {
  if (best_converged_ < 0) best_converged_ = checkConverged() ? 1 : 0;
  return best_converged_ == 1;
}

void SearchContext::noteBest(const Eigen::Ref<const Eigen::VectorXd>& q, double f, double e2) {
  best_objective_ = f;
  best_error_sq_ = e2;
  best_ = q;
  best_converged_ = -1;
  if (options_.stop_at_tolerance && converged()) stop_ = Stop::Converged;
}

bool SearchContext::checkConverged() {
  const double tol = options_.tolerance_mm;
  if (!(best_error_sq_ <= tol * tol)) return false;
  if (problem_.goal().hasAngle() && !(problem_.angleError(best_) <= options_.angle_tolerance_rad)) return false;
  if (problem_.terms().empty()) return true;
  // The terms' residuals at the best, without building an Evaluation (no allocation).
  problem_.residuals(best_, ws_);
  int offset = problem_.goalResiduals();
  for (const auto& t : problem_.terms()) {
    if (!t->satisfied(ws_.residuals.segment(offset, t->size()))) return false;
    offset += t->size();
  }
  return true;
}

void SearchContext::randomPoint(Eigen::Ref<Eigen::VectorXd> out) {
  for (int j = 0; j < dim(); ++j) out[j] = lower_[j] + range_[j] * rng_.uniform();
}

void SearchContext::initPopulation(Eigen::MatrixXd& population, Eigen::VectorXd& fitness, int n) {
  population.resize(dim(), n);
  fitness.resize(n);
  for (int i = 0; i < n; ++i) {
    if (i == 0 && options_.initial_guess)
      population.col(i) = options_.initial_guess->cwiseMax(lower_).cwiseMin(upper_);
    else
      randomPoint(population.col(i));
  }
  evaluateBatch(population, fitness);
}

bool SearchContext::nextIteration() {
  ++iteration_;
  history_.push_back(best_objective_);
  open_ = false;
  if (options_.callback && stop_ == Stop::None) {
    IterationInfo info;
    info.iteration = iteration_;
    info.evaluations = evaluations_;
    info.best_objective = best_objective_;
    info.best_error_mm = std::sqrt(best_error_sq_);
    info.elapsed_ms = elapsedMs();
    if (!options_.callback(info)) stop_ = Stop::Cancelled;
  }
  if (stop_ == Stop::None && stopRequested()) stop_ = Stop::Requested;
  if (stop_ == Stop::None && options_.time_limit_ms > 0.0 && elapsedMs() >= options_.time_limit_ms)
    stop_ = Stop::Time;
  if (stop_ == Stop::None && options_.max_evaluations > 0 && evaluations_ >= options_.max_evaluations)
    stop_ = Stop::Evaluations;
  open_ = stop_ == Stop::None && iteration_ < options_.iterations;
  return open_;
}

SolveResult SearchContext::finish(const std::string& solver_name) {
  SolveResult r;
  r.solver = solver_name;
  r.q = best_;
  const Evaluation e = problem_.evaluate(best_, ws_);
  r.tip = e.tip;
  r.tip_rotation = e.tip_rotation;
  r.goal_type = problem_.goal().type;
  r.error_mm = e.error_mm;
  r.angle_error_rad = e.angle_error_rad;
  r.objective = e.objective;
  r.term_values = e.term_values;
  if (iteration_ < 0) {
    // Finished during initialisation (a local method converged at once): history[0] is that.
    iteration_ = 0;
    history_.push_back(best_objective_);
  } else if (open_) {
    // The solver left during an iteration (converged, or out of budget): close it.
    ++iteration_;
    history_.push_back(best_objective_);
  }
  r.iterations = std::max(0, iteration_);
  r.evaluations = evaluations_;
  r.history = std::move(history_);
  const bool angle_ok = e.angle_error_rad <= options_.angle_tolerance_rad;
  const bool ok = e.error_mm <= options_.tolerance_mm && angle_ok && e.terms_satisfied;
  if (ok) {
    r.status = SolveStatus::Converged;
    r.message = "within tolerance";
  } else if (stop_ == Stop::Cancelled) {
    r.status = SolveStatus::Cancelled;
    r.message = "cancelled by the callback";
  } else if (stop_ == Stop::Requested) {
    r.status = SolveStatus::Cancelled;
    r.message = "stopped on request (SolveOptions::stop)";
  } else if (stop_ == Stop::Time) {
    r.status = SolveStatus::TimeLimit;
    r.message = "time limit reached";
  } else {
    r.status = SolveStatus::BudgetExhausted;
    r.message = stop_ == Stop::Evaluations ? "evaluation cap reached" : "iterations used up";
  }
  if (!ok && e.error_mm > options_.tolerance_mm) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "; best residual %.6g mm > tolerance %.6g mm", e.error_mm, options_.tolerance_mm);
    r.message += buf;
  } else if (!ok && !angle_ok) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "; best angle error %.6g rad > tolerance %.6g rad", e.angle_error_rad,
                  options_.angle_tolerance_rad);
    r.message += buf;
  } else if (!ok) {
    r.message += "; a constraint term is not satisfied";
  }
  r.time_ms = elapsedMs();
  return r;
}

}  // namespace arcik
