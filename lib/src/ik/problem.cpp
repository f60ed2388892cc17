#include "arcik/ik/problem.hpp"

#include <cmath>

#include "arcik/cost/tendon_limit_term.hpp"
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
    : IkProblem(std::move(robot), TipGoal::atPosition(target)) {}

IkProblem::IkProblem(Robot robot, const Eigen::Vector3d& target)
    : IkProblem(std::make_shared<const Robot>(std::move(robot)), TipGoal::atPosition(target)) {}

IkProblem::IkProblem(std::shared_ptr<const Robot> robot, const TipGoal& goal) : robot_(std::move(robot)), goal_(goal) {
  if (!robot_) throw ParameterError("robot", "must not be null");
  resolveGoal();
  // Tendon limits are the robot's: every problem on it respects them (cost/tendon_limit_term.hpp).
  if (robot_->hasTendonLimits()) addTerm(std::make_shared<TendonLimitTerm>(robot_));
}

IkProblem::IkProblem(Robot robot, const TipGoal& goal)
    : IkProblem(std::make_shared<const Robot>(std::move(robot)), goal) {}

void IkProblem::resolveGoal() {
  goal_.validate();
  angle_weight_ = goal_.angle_weight > 0.0 ? goal_.angle_weight : robot_->totalLength();
  const int old = goal_residuals_;
  goal_residuals_ = goal_.type == GoalType::direction ? 6 : goal_.type == GoalType::pose ? 12 : 3;
  num_residuals_ += goal_residuals_ - old;
}

IkProblem IkProblem::withTarget(const Eigen::Vector3d& target) const {
  IkProblem p(*this);
  p.setTarget(target);
  return p;
}

void IkProblem::setTarget(const Eigen::Vector3d& target) {
  checkTarget(target);
  goal_.position = target;
}

IkProblem IkProblem::withGoal(const TipGoal& goal) const {
  IkProblem p(*this);
  p.setGoal(goal);
  return p;
}

void IkProblem::setGoal(const TipGoal& goal) {
  goal.validate();
  goal_ = goal;
  resolveGoal();
}

double IkProblem::angleError(const Eigen::VectorXd& q) const {
  if (!goal_.hasAngle()) return 0.0;
  return arcik::angleError(goal_, tipPose(*robot_, q).linear());
}

void IkProblem::angleResidual(const Eigen::Matrix3d& r, double* out) const {
  const double w = angle_weight_;
  if (goal_.type == GoalType::direction) {
    Eigen::Map<Eigen::Vector3d> d(out);
    d = w * (goal_.direction - r.col(2));
    return;
  }
  // ||R_goal - R_tip||_F^2 = 8 sin^2(a / 2): the 1 / sqrt(2) makes |r_a| = 2 w sin(a / 2), as
  // for a direction goal.
  const double s = w * std::sqrt(0.5);
  for (int i = 0; i < 3; ++i) {
    Eigen::Map<Eigen::Vector3d> c(out + 3 * i);
    c = s * (goal_.rotation.col(i) - r.col(i));
  }
}

double IkProblem::angleGoalObjective(const Eigen::VectorXd& q, Eigen::Vector3d& tip, double& e2) const {
  const Eigen::Isometry3d x = tipPose(*robot_, q);
  tip = x.translation();
  e2 = positionErrorSq(goal_.position, tip);
  Eigen::Matrix<double, 9, 1> ra;
  angleResidual(x.linear(), ra.data());
  const int m = goal_residuals_ - 3;
  return 0.5 * e2 + 0.5 * ra.head(m).squaredNorm();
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
  if (goal_.hasAngle()) {
    Eigen::Vector3d tip;
    double e2;
    const double f = angleGoalObjective(q, tip, e2);
    if (position_error_sq) *position_error_sq = e2;
    return terms_.empty() ? f : f + termsObjective(q, tip, ws);
  }
  const Eigen::Vector3d tip = tipPosition(*robot_, q);
  const double e2 = positionErrorSq(goal_.position, tip);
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
  if (goal_.hasAngle()) {
    // The tip frames one by one (the batched FK gives positions only).
    for (Eigen::Index i = 0; i < n; ++i) {
      ws.column = q.col(i);
      Eigen::Vector3d tip;
      f[i] = angleGoalObjective(ws.column, tip, position_error_sq[i]);
      tips.col(i) = tip;
    }
    return;
  }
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
    const double e2 = positionErrorSq(goal_.position, tips.col(i));
    position_error_sq[i] = e2;
    f[i] = 0.5 * e2;
  }
}

double IkProblem::termsObjective(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Workspace& ws) const {
  double f = 0.0;
  int offset = goal_residuals_;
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
  Eigen::Matrix3d rotation;
  return residualsAndRotation(q, ws, rotation);
}

Eigen::Vector3d IkProblem::residualsAndRotation(const Eigen::VectorXd& q, Workspace& ws,
                                                Eigen::Matrix3d& rotation) const {
  Eigen::Vector3d tip;
  if (goal_.hasAngle()) {
    const Eigen::Isometry3d x = tipPose(*robot_, q);
    tip = x.translation();
    rotation = x.linear();
  } else {
    tip = tipPosition(*robot_, q);
  }
  residualsAt(q, tip, rotation, ws);
  return tip;
}

void IkProblem::residualsAt(const Eigen::VectorXd& q, const Eigen::Isometry3d& tip_frame, Workspace& ws) const {
  residualsAt(q, tip_frame.translation(), tip_frame.linear(), ws);
}

void IkProblem::goalResidualsAt(const Eigen::Vector3d& tip, const Eigen::Matrix3d& rotation, Workspace& ws) const {
  if (ws.residuals.size() != num_residuals_) ws.residuals.setZero(num_residuals_);
  if (goal_.hasAngle()) angleResidual(rotation, ws.residuals.data() + 3);
  ws.residuals.head<3>() = positionResidual(goal_.position, tip);
}

void IkProblem::residualsAt(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, const Eigen::Matrix3d& rotation,
                            Workspace& ws) const {
  goalResidualsAt(tip, rotation, ws);
  int offset = goal_residuals_;
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    const int m = terms_[i]->size();
    evaluateTerm(*terms_[i], ws.scratch[i].get(), q, tip, ws.residuals.segment(offset, m));
    offset += m;
  }
}

bool IkProblem::residualsWithTermJacobians(const Eigen::VectorXd& q, const Eigen::Isometry3d& tip_frame, Workspace& ws,
                                           Eigen::Ref<Eigen::MatrixXd> term_jac) const {
  const Eigen::Vector3d tip = tip_frame.translation();
  goalResidualsAt(tip, tip_frame.linear(), ws);
  ws.analytic.assign(terms_.size(), 0);
  bool all = true;
  int offset = goal_residuals_;
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    const int m = terms_[i]->size();
    auto out = ws.residuals.segment(offset, m);
    TermScratch* scratch = ws.scratch[i].get();
    if (scratch && scratch->residualsAndJacobian(q, tip, out, term_jac.middleRows(offset - goal_residuals_, m))) {
      ws.analytic[i] = 1;
    } else {
      evaluateTerm(*terms_[i], scratch, q, tip, out);
      all = false;
    }
    offset += m;
  }
  return all;
}

void IkProblem::termResiduals(std::size_t t, const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Workspace& ws,
                              Eigen::Ref<Eigen::VectorXd> out) const {
  evaluateTerm(*terms_[t], ws.scratch[t].get(), q, tip, out);
}

Evaluation IkProblem::evaluate(const Eigen::VectorXd& q, Workspace& ws) const {
  robot_->checkConfiguration(q);
  Evaluation e;
  e.tip = residualsAndRotation(q, ws, e.tip_rotation);
  // A position goal's residuals need no frame: the rotation for the result alone.
  if (!goal_.hasAngle()) e.tip_rotation = tipPose(*robot_, q).linear();
  e.error_mm = ws.residuals.head<3>().norm();
  e.angle_error_rad = goal_.hasAngle() ? arcik::angleError(goal_, e.tip_rotation) : 0.0;
  e.objective = goal_.hasAngle() ? 0.5 * ws.residuals.head(goal_residuals_).squaredNorm()
                                 : 0.5 * ws.residuals.head<3>().squaredNorm();
  int offset = goal_residuals_;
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
