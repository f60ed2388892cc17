#include "ik/kernels/aco_archive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace arcik::detail {

AcoArchive::AcoArchive(int d, int k, int m)
    : d_(d), k_(k), m_(m), x_(d, k + m), sorted_(d, k + m), f_(k + m), fsorted_(k + m),
      order_(static_cast<std::size_t>(k + m)), sigma_(d, k), stamp_(static_cast<std::size_t>(k), -1) {}

void AcoArchive::sanitize(int from, int to) {
  for (int i = from; i < to; ++i)
    if (std::isnan(f_[i])) f_[i] = std::numeric_limits<double>::infinity();
}

void AcoArchive::initialise(const Eigen::MatrixXd& x, const Eigen::VectorXd& f) {
  x_.leftCols(k_) = x;
  f_.head(k_) = f;
  sanitize(0, k_);
  std::iota(order_.begin(), order_.begin() + k_, 0);
  std::sort(order_.begin(), order_.begin() + k_, [this](int a, int b) { return before(a, b); });
  for (int r = 0; r < k_; ++r) keep(r, order_[static_cast<std::size_t>(r)]);
  x_.leftCols(k_) = sorted_.leftCols(k_);
  f_.head(k_) = fsorted_.head(k_);
  ++state_;
}

// Columns 0..k-1 are in rank order already, so only the m ants are ranked (by counting: the
// order is strict and total, so the counts are a permutation) and the two runs merged. Every
// comparison is a count or a select, not a branch: the objectives are random, and the branches
// of an insertion sort and a merge go either way about half the time.
void AcoArchive::keepBest() {
  const int k = k_, n = k_ + m_;
  sanitize(k, n);
  for (int i = k; i < n; ++i) {
    int rank = 0;
    for (int j = k; j < n; ++j) rank += before(j, i);
    order_[static_cast<std::size_t>(k + rank)] = i;
  }
  int old = 0, fresh = k;
  for (int r = 0; r < k; ++r) {
    // Both candidates read within range; the select picks the one the merge takes.
    const int new_ant = order_[static_cast<std::size_t>(std::min(fresh, n - 1))];
    const bool take_old = (fresh == n) | ((old < k) & before(std::min(old, k - 1), new_ant));
    keep(r, take_old ? old : new_ant);
    old += take_old;
    fresh += !take_old;
  }
  // The ranked k become the archive; the rest of the swapped-in columns are the next ants'.
  x_.swap(sorted_);
  f_.swap(fsorted_);
  ++state_;
}

void AcoArchive::keepBestReference() {
  const int n = k_ + m_;
  sanitize(k_, n);
  std::iota(order_.begin(), order_.end(), 0);
  std::stable_sort(order_.begin(), order_.end(), [this](int a, int b) { return f_[a] < f_[b]; });
  for (int r = 0; r < k_; ++r) keep(r, order_[static_cast<std::size_t>(r)]);
  x_.swap(sorted_);
  f_.swap(fsorted_);
  ++state_;
}

const double* AcoArchive::spread(int l, double xi) {
  double* sigma = sigma_.data() + static_cast<std::ptrdiff_t>(l) * d_;
  if (stamp_[static_cast<std::size_t>(l)] != state_) {
    stamp_[static_cast<std::size_t>(l)] = state_;
    spreadReference(l, xi, sigma);
  }
  return sigma;
}

void AcoArchive::spreadReference(int l, double xi, double* sigma) const {
  for (int i = 0; i < d_; ++i) {
    const double mu = x_(i, l);
    double sum = 0.0;
    for (int e = 0; e < k_; ++e) sum += std::abs(x_(i, e) - mu);
    sigma[i] = xi * sum / (k_ - 1);
  }
}

}  // namespace arcik::detail
