#include "arcik/ik/problem.hpp"

#include "arcik/errors.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"

namespace arcik {

namespace {

// A term's residuals through its scratch when it has one (terms with buffers), directly otherwise.
void evaluateTerm(const ResidualTerm& term, TermScratch* scratch, const Eigen::VectorXd& q, const Eigen::Vector3d& tip,
                  Eigen::Ref<Eigen::VectorXd> out) {
  if (scratch)
    scratch->residuals(q, tip, out);
  else
    term.residuals(q, tip, out);
}

}  // namespace

IkProblem::IkProblem(std::shared_ptr<const Robot> robot, const Eigen::Vector3d& target)
    : robot_(std::move(robot)), target_(target) {
  if (!robot_) throw ParameterError("robot", "must not be null");
  checkTarget(target_);
}

IkProblem::IkProblem(Robot robot, const Eigen::Vector3d& target)
    : IkProblem(std::make_shared<const Robot>(std::move(robot)), target) {}

IkProblem IkProblem::withTarget(const Eigen::Vector3d& target) const {
  IkProblem p(*this);
  checkTarget(target);
  p.target_ = target;
  return p;
}

void IkProblem::setTarget(const Eigen::Vector3d& target) {
  checkTarget(target);
  target_ = target;
}

void IkProblem::addTerm(std::shared_ptr<const ResidualTerm> term) {
  if (!term) throw ParameterError("term", "must not be null");
  if (term->size() < 0) throw ParameterError("term", term->name() + " reports a negative size");
  num_residuals_ += term->size();
  terms_.push_back(std::move(term));
}

IkProblem::Workspace IkProblem::makeWorkspace() const {
  Workspace ws;
  for (const auto& t : terms_) ws.scratch.push_back(t->makeScratch());
  ws.residuals.setZero(num_residuals_);
  ws.column.setZero(robot_->numVariables());
  return ws;
}

double IkProblem::objective(const Eigen::VectorXd& q, Workspace& ws, double* position_error_sq) const {
  const Eigen::Vector3d tip = tipPosition(*robot_, q);
  const double e2 = positionErrorSq(target_, tip);
  if (position_error_sq) *position_error_sq = e2;
  // The same sum as Search::accept's (position part + termsObjective), so evaluating a point
  // directly or ahead gives the same bits for any number of terms.
  return terms_.empty() ? 0.5 * e2 : 0.5 * e2 + termsObjective(q, tip, ws);
}

void IkProblem::positionObjectives(const Eigen::Ref<const Eigen::MatrixXd>& q, Workspace& ws,
                                   Eigen::Ref<Eigen::VectorXd> f, Eigen::Ref<Eigen::VectorXd> position_error_sq) const {
  const Eigen::Index n = q.cols();
  if (f.size() != n || position_error_sq.size() != n)
    throw ParameterError("f", "needs one entry per configuration (" + std::to_string(n) + ")");
  if (ws.tips.cols() < n) ws.tips.resize(3, n);
  if (ws.column.size() != q.rows()) ws.column.resize(q.rows());
  auto tips = ws.tips.leftCols(n);
  // The batched FK works in blocks of 4 SIMD vectors whose cost is mostly latency: a short last
  // vector costs about as much as a full one. So a short tail is cheaper with tipPosition,
  // column by column: with 4 lanes a tail of at most 3 past a multiple of 16 (GA's 16 + 2
  // children), with 8 lanes (AVX-512) a tail of 1 past a multiple of 8; the 2-lane (SSE2) build
  // uses the 4-lane rule (the measurements: docs/performance.md).
  const bool lanes8 = batchedFkLanes() == 8;
  const Eigen::Index rest = n % (lanes8 ? 8 : 16);
  const Eigen::Index tail = rest <= (lanes8 ? 1 : 3) ? rest : 0;
  if (n > tail) tipPositions(*robot_, q.leftCols(n - tail), tips.leftCols(n - tail));
  for (Eigen::Index i = n - tail; i < n; ++i) {
    ws.column = q.col(i);
    tips.col(i) = tipPosition(*robot_, ws.column);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const double e2 = positionErrorSq(target_, tips.col(i));
    position_error_sq[i] = e2;
    f[i] = 0.5 * e2;
  }
}

double IkProblem::termsObjective(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Workspace& ws) const {
  double f = 0.0;
  int offset = 3;
  for (std::size_t t = 0; t < terms_.size(); ++t) {
    const int m = terms_[t]->size();
    auto r = ws.residuals.segment(offset, m);
    evaluateTerm(*terms_[t], ws.scratch[t].get(), q, tip, r);
    f += 0.5 * r.squaredNorm();
    offset += m;
  }
  return f;
}

void IkProblem::objectives(const Eigen::Ref<const Eigen::MatrixXd>& q, Workspace& ws, Eigen::Ref<Eigen::VectorXd> f,
                           Eigen::Ref<Eigen::VectorXd> position_error_sq) const {
  positionObjectives(q, ws, f, position_error_sq);
  if (terms_.empty()) return;
  for (Eigen::Index i = 0; i < q.cols(); ++i) {
    ws.column = q.col(i);
    const Eigen::Vector3d tip = ws.tips.col(i);
    f[i] += termsObjective(ws.column, tip, ws);
  }
}

void IkProblem::objectives(const Eigen::Ref<const Eigen::MatrixXd>& q, Workspace& ws, Eigen::Ref<Eigen::VectorXd> f) const {
  if (ws.error_sq.size() < q.cols()) ws.error_sq.resize(q.cols());
  objectives(q, ws, f, ws.error_sq.head(q.cols()));
}

Eigen::Vector3d IkProblem::residuals(const Eigen::VectorXd& q, Workspace& ws) const {
  const Eigen::Vector3d tip = tipPosition(*robot_, q);
  ws.residuals.head<3>() = positionResidual(target_, tip);
  int offset = 3;
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    const int m = terms_[i]->size();
    evaluateTerm(*terms_[i], ws.scratch[i].get(), q, tip, ws.residuals.segment(offset, m));
    offset += m;
  }
  return tip;
}

Evaluation IkProblem::evaluate(const Eigen::VectorXd& q, Workspace& ws) const {
  robot_->checkConfiguration(q);
  Evaluation e;
  e.tip = residuals(q, ws);
  e.error_mm = ws.residuals.head<3>().norm();
  e.objective = 0.5 * ws.residuals.head<3>().squaredNorm();
  int offset = 3;
  for (const auto& t : terms_) {
    const auto r = ws.residuals.segment(offset, t->size());
    const double v = 0.5 * r.squaredNorm();
    e.term_values.push_back(v);
    e.objective += v;
    e.terms_satisfied = e.terms_satisfied && t->satisfied(r);
    offset += t->size();
  }
  return e;
}

}  // namespace arcik
