#include "ik/kernels/aco_archive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace arcik::detail {

void AcoArchive::sanitize(int from, int to) {
  for (int i = from; i < to; ++i)
    if (std::isnan(f_[i])) f_[i] = std::numeric_limits<double>::infinity();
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

}  // namespace arcik::detail
