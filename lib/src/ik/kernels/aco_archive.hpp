#pragma once
// ACO_R's solution archive (internal: not installed). Socha & Dorigo 2008, Sec. 3: k solutions
// s_1..s_k sorted by objective (rank 1 the best), and each iteration's m ants, of which the best
// k of all k + m are kept. What exists only for speed is here: the ants are built in the
// archive's spare columns (no copy), the update sorts only the m ants and merges them into the
// sorted k without branches, and each guide's standard deviations are computed once per archive
// state, only for the guides in use. keepBestReference() and spreadReference() are the plain
// forms (a stable sort of all k + m; the sum over the archive) that the test "ACO_R archive
// kernel equals its plain form bit for bit" holds them to.

#include <Eigen/Core>
#include <vector>

namespace arcik::detail {

// Thread safety: not thread-safe; one object per solve call (scratch state).
class AcoArchive {
 public:
  // d variables, k solutions, m ants (k >= 2, m >= 1).
  AcoArchive(int d, int k, int m);

  // The initial archive: the k columns of x with objectives f, sorted.
  void initialise(const Eigen::MatrixXd& x, const Eigen::VectorXd& f);

  int size() const { return k_; }
  int ants() const { return m_; }
  // Solution of rank l (0 = best): d values, and its objective.
  const double* solution(int l) const { return x_.data() + static_cast<std::ptrdiff_t>(l) * d_; }
  double objective(int l) const { return f_[l]; }
  // Ant a's d values, written by the caller; then all ants (d x m) and their objectives, for
  // one batched evaluation.
  double* ant(int a) { return x_.data() + static_cast<std::ptrdiff_t>(k_ + a) * d_; }
  Eigen::Block<Eigen::MatrixXd, Eigen::Dynamic, Eigen::Dynamic, true> antColumns() { return x_.middleCols(k_, m_); }
  Eigen::VectorBlock<Eigen::VectorXd> antObjectives() { return f_.segment(k_, m_); }

  // Archive update: the best k of the k solutions and the m ants, ranked by objective, ties by
  // position (the solutions before the ants, each in their order: a stable sort). A NaN
  // objective (from a faulty term) ranks as +infinity.
  void keepBest();
  void keepBestReference();

  // sigma_l^i = xi sum_e |s_e^i - s_l^i| / (k - 1) for every variable i of guide l (rank 0 = best):
  // the standard deviations of guide l's Gaussians. Computed at the first call after each update.
  const double* spread(int l, double xi);
  void spreadReference(int l, double xi, double* sigma) const;

 private:
  bool before(int a, int b) const { return (f_[a] < f_[b]) | ((f_[a] == f_[b]) & (a < b)); }
  void sanitize(int from, int to);
  void keep(int r, int from) {
    sorted_.col(r) = x_.col(from);
    fsorted_[r] = f_[from];
  }

  int d_, k_, m_;
  Eigen::MatrixXd x_, sorted_;  // d x (k + m): columns 0..k-1 the sorted archive, then the ants
  Eigen::VectorXd f_, fsorted_;
  std::vector<int> order_;
  Eigen::MatrixXd sigma_;         // d x k: the spreads of the guides computed in this state
  std::vector<long long> stamp_;  // per guide: the state its spreads were computed in
  long long state_ = 0;           // counts the archive's updates
};

}  // namespace arcik::detail
