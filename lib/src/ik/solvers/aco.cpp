#include "arcik/ik/solvers/aco.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/ik/search.hpp"
#include "arcik/ik/solver_params.hpp"

namespace arcik {

void AcoParams::validate() const { acoParameters().validate(*this); }

AcoSolver::AcoSolver(AcoParams params) : params_(params) { params_.validate(); }

void AcoSolver::search(detail::Search& s) const {
  const int d = s.dim(), m = s.populationSize();
  const int k = params_.archive_size > 0 ? params_.archive_size : m;
  auto& rng = s.rng();

  // The archive holds k solutions and room for the m new ones; columns 0..k-1 are kept sorted.
  Eigen::MatrixXd archive(d, k + m), sorted(d, k + m);
  Eigen::VectorXd fa(k + m), fsorted(k + m);
  {
    Eigen::MatrixXd x;
    Eigen::VectorXd fx;
    s.initPopulation(x, fx, k);
    archive.leftCols(k) = x;
    fa.head(k) = fx;
  }
  std::vector<int> order(static_cast<std::size_t>(k + m));
  // Ranks by objective, ties by position (the order a stable sort of all k + m gives), keeping
  // the best k. Columns 0..k-1 are already in that order after the first call, so each
  // iteration sorts only its m new ants (insertion sort: m is small) and merges the two runs.
  auto sanitize = [&](int from, int to) {
    for (int i = from; i < to; ++i)  // a NaN objective (from a faulty term) would break the ordering
      if (std::isnan(fa[i])) fa[i] = std::numeric_limits<double>::infinity();
  };
  // Objectives are random, so every comparison below is a select or a count, not a branch (the
  // branches of an insertion sort and a merge were mispredicted about half the time, issue 5).
  auto before = [&](int a, int b) { return (fa[a] < fa[b]) | ((fa[a] == fa[b]) & (a < b)); };
  // Ranks of the ants from..to-1 among themselves by counting (a strict total order, so the
  // ranks are a permutation): order[from + rank] = ant.
  auto rankSort = [&](int from, int to) {
    for (int i = from; i < to; ++i) {
      int rank = 0;
      for (int j = from; j < to; ++j) rank += before(j, i);
      order[static_cast<std::size_t>(from + rank)] = i;
    }
  };
  auto keep = [&](int r, int from) {
    sorted.col(r) = archive.col(from);
    fsorted[r] = fa[from];
  };
  {
    sanitize(0, k);
    std::iota(order.begin(), order.begin() + k, 0);
    std::sort(order.begin(), order.begin() + k, before);
    for (int r = 0; r < k; ++r) keep(r, order[static_cast<std::size_t>(r)]);
    archive.leftCols(k) = sorted.leftCols(k);
    fa.head(k) = fsorted.head(k);
  }
  auto rankNew = [&]() {
    sanitize(k, k + m);
    rankSort(k, k + m);
    int old = 0, fresh = k;  // the sorted archive and the sorted ants, merged
    for (int r = 0; r < k; ++r) {
      // Both candidates read within range; the select picks the one the merge takes.
      const int new_ant = order[static_cast<std::size_t>(std::min(fresh, k + m - 1))];
      const bool take_old = (fresh == k + m) | ((old < k) & before(std::min(old, k - 1), new_ant));
      keep(r, take_old ? old : new_ant);
      old += take_old;
      fresh += !take_old;
    }
    // The ranked k become the archive; the rest of the swapped-in columns are the next ants'.
    archive.swap(sorted);
    fa.swap(fsorted);
  };

  // The weights depend only on the rank, so the selection probabilities are fixed.
  // The constant 1/(q k sqrt(2 pi)) cancels in the normalisation; cumulative sums for roulette.
  Eigen::VectorXd cumulative(k);
  double total = 0.0;
  for (int l = 0; l < k; ++l) {
    const double qk = params_.q * k;
    total += std::exp(-static_cast<double>(l) * l / (2.0 * qk * qk));
    cumulative[l] = total;
  }

  // sigma of guide l in dimension i depends only on the archive: computed once per iteration
  // for each guide in use (with the default q nearly every ant follows the best).
  Eigen::MatrixXd sigma(d, k);
  std::vector<int> sigma_iteration(static_cast<std::size_t>(k), -1);
  const double* lo = s.lower().data();
  const double* hi = s.upper().data();
  while (s.nextIteration()) {
    for (int a = 0; a < m; ++a) {
      double* const ant = archive.data() + static_cast<std::ptrdiff_t>(k + a) * d;
      const double r = rng.uniform() * total;
      int l = 0;
      while (l < k - 1 && cumulative[l] <= r) ++l;
      if (sigma_iteration[static_cast<std::size_t>(l)] != s.iteration()) {
        sigma_iteration[static_cast<std::size_t>(l)] = s.iteration();
        for (int i = 0; i < d; ++i) {
          const double mu = archive(i, l);
          double spread = 0.0;  // mean distance to the guide, times xi: the sigma of Socha & Dorigo
          for (int e = 0; e < k; ++e) spread += std::abs(archive(i, e) - mu);
          sigma(i, l) = params_.xi * spread / (k - 1);
        }
      }
      for (int i = 0; i < d; ++i) {
        const double mu = archive(i, l), sd = sigma(i, l);
        // Truncated Gaussian: draw again until inside the bounds. mu is inside and sigma is at
        // most xi times the range, so each draw lands inside with probability >= ~0.3 (for
        // xi = 0.85); after 64 misses (only for a huge xi) the last draw is clamped.
        double y = mu;
        if (sd > 0.0) {
          for (int attempt = 0; attempt < 64; ++attempt) {
            y = mu + sd * rng.normal();
            if (y >= lo[i] && y <= hi[i]) break;
          }
          y = std::clamp(y, lo[i], hi[i]);
        }
        ant[i] = y;  // straight into the archive's spare column: copying a column was a memcpy call
      }
    }
    // Sampling reads only the archive, so the ants of an iteration are evaluated as one batch.
    s.evaluateBatch(archive.middleCols(k, m), fa.segment(k, m));
    rankNew();  // keep the best k
  }
}

}  // namespace arcik
