#include "ik/kernels/evaluation_window.hpp"

namespace arcik::kernels {

EvaluationWindow::EvaluationWindow(SearchContext& s, int capacity, Rebuild rebuild)
    : s_(s),
      terms_(!s.problem().terms().empty()),
      rebuild_(rebuild),
      capacity_(std::max(1, capacity)),
      window_(std::max(1, capacity)) {}

void EvaluationWindow::evaluateAhead(const Eigen::Ref<const Eigen::MatrixXd>& x) {
  const Eigen::Index n = x.cols();
  if (ahead_f_.size() < n) {
    ahead_f_.resize(n);
    ahead_error_sq_.resize(n);
    ahead_tips_.resize(3, n);
  }
  if (s_.stopped()) return;  // accept() returns +infinity without reading anything
  s_.problem_.positionObjectives(x, s_.ws_, ahead_f_.head(n), ahead_error_sq_.head(n));
  // Kept apart: the terms evaluated by accept() may share the workspace's tips.
  if (terms_) ahead_tips_.leftCols(n) = s_.ws_.tips.leftCols(n);
}

double EvaluationWindow::acceptWithTerms(const double* q, Eigen::Index column) {
  ahead_q_ = Eigen::Map<const Eigen::VectorXd>(q, s_.dim());  // allocates once, on the first term
  const double f = ahead_f_[column] + s_.problem_.termsObjective(ahead_q_, ahead_tips_.col(column), s_.ws_);
  s_.record(q, f, ahead_error_sq_[column]);
  return f;
}

}  // namespace arcik::kernels
