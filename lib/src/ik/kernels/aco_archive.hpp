#pragma once
// ACO_R's solution archive (internal: not installed). Socha & Dorigo 2008, Sec. 3: k solutions
// s_1..s_k sorted by objective (rank 1 the best), and each iteration's m ants, of which the best
// k of all k + m are kept. What exists only for speed is here: the ants are built in the
// archive's spare columns (no copy), the update ranks only the m ants and merges them into the
// sorted k without branches, and each guide's standard deviations are computed once per archive
// state, only for the guides in use. keepBestReference() and spreadReference() are the plain
// forms (a stable sort of all k + m; the sum over the archive) that the test "ACO_R archive
// kernel equals its plain form bit for bit" holds them to.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace arcik::detail {

// Thread safety: not thread-safe; one object per solve call (scratch state).
class AcoArchive {
 public:
  // d variables, k solutions, m ants (k >= 2, m >= 1).
  AcoArchive(int d, int k, int m)
      : d_(d), k_(k), m_(m), x_(d, k + m), sorted_(d, k + m), f_(k + m), fsorted_(k + m),
        order_(static_cast<std::size_t>(k + m)), ant_f_(static_cast<std::size_t>(m)), sigma_(d, k), stamp_(static_cast<std::size_t>(k), -1) {}

  // The initial archive: the k columns of x with objectives f, sorted.
  void initialise(const Eigen::MatrixXd& x, const Eigen::VectorXd& f) {
    x_.leftCols(k_) = x;
    f_.head(k_) = f;
    for (int i = 0; i < k_; ++i)
      if (std::isnan(f_[i])) f_[i] = std::numeric_limits<double>::infinity();
    std::iota(order_.begin(), order_.begin() + k_, 0);
    std::sort(order_.begin(), order_.begin() + k_, [this](int a, int b) { return before(a, b); });
    for (int r = 0; r < k_; ++r) keep(r, order_[static_cast<std::size_t>(r)]);
    x_.leftCols(k_) = sorted_.leftCols(k_);
    f_.head(k_) = fsorted_.head(k_);
    ++state_;
  }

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
  // Columns 0..k-1 are in rank order already, so only the m ants are ranked (by counting: the
  // order is strict and total, so the ranks are a permutation) and the two runs merged. Every
  // comparison is a count or a select, not a branch: the objectives are random, and the
  // branches of an insertion sort and a merge go either way about half the time. The ranked
  // ants' objectives are laid out in order, so each merge step loads them directly.
  // Inline, into the solver's loop.
  void keepBest() {
    const int k = k_, m = m_, n = k_ + m_;
    double* const f = f_.data();
    for (int i = k; i < n; ++i)
      if (std::isnan(f[i])) f[i] = std::numeric_limits<double>::infinity();
    // Ant i's rank: the ants ahead of it in position with an objective <= its own and those
    // behind it with a smaller one (no NaN: sanitised above).
    int* const ant = order_.data();
    double* const fant = ant_f_.data();
    for (int i = k; i < n; ++i) {
      const double fi = f[i];
      int rank = 0;
      for (int j = k; j < i; ++j) rank += f[j] <= fi;
      for (int j = i + 1; j < n; ++j) rank += f[j] < fi;
      ant[rank] = i;
      fant[rank] = fi;
    }
    int old = 0, fresh = 0;
    for (int r = 0; r < k; ++r) {
      // Both candidates read within range; the select picks the one the merge takes. A solution
      // is ahead of every ant in position, so it goes first on equal objectives.
      const double f_old = f[std::min(old, k - 1)], f_new = fant[std::min(fresh, m - 1)];
      const bool take_old = (fresh == m) | ((old < k) & (f_old <= f_new));
      const int from = take_old ? old : ant[std::min(fresh, m - 1)];
      sorted_.col(r) = x_.col(from);
      fsorted_[r] = take_old ? f_old : f_new;
      old += take_old;
      fresh += !take_old;
    }
    // The ranked k become the archive; the rest of the swapped-in columns are the next ants'.
    x_.swap(sorted_);
    f_.swap(fsorted_);
    ++state_;
  }
  void keepBestReference();

  // sigma_l^i = xi sum_e |s_e^i - s_l^i| / (k - 1) for every variable i of guide l (rank 0 = best):
  // the standard deviations of guide l's Gaussians. Computed at the first call after each update.
  // (For one xi per archive: the cache is kept by guide, not by xi.)
  const double* spread(int l, double xi) {
    double* sigma = sigma_.data() + static_cast<std::ptrdiff_t>(l) * d_;
    if (stamp_[static_cast<std::size_t>(l)] != state_) {
      stamp_[static_cast<std::size_t>(l)] = state_;
      spreadReference(l, xi, sigma);
    }
    return sigma;
  }
  void spreadReference(int l, double xi, double* sigma) const {
    for (int i = 0; i < d_; ++i) {
      const double mu = x_(i, l);
      double sum = 0.0;
      for (int e = 0; e < k_; ++e) sum += std::abs(x_(i, e) - mu);
      sigma[i] = xi * sum / (k_ - 1);
    }
  }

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
  std::vector<double> ant_f_;  // the ranked ants' objectives
  Eigen::MatrixXd sigma_;         // d x k: the spreads of the guides computed in this state
  std::vector<long long> stamp_;  // per guide: the state its spreads were computed in
  long long state_ = 0;           // counts the archive's updates
};

}  // namespace arcik::detail
