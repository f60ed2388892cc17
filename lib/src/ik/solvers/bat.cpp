#include "arcik/ik/solvers/bat.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/ik/search.hpp"
#include "arcik/ik/solver_params.hpp"
#include "arcik/kinematics/fast_math.hpp"

namespace arcik {

void BatParams::validate() const { batParameters().validate(*this); }

BatSolver::BatSolver(BatParams params) : params_(params) { params_.validate(); }

namespace {

// Bat i's candidate and velocity in dimensions j.. (D = double or detail::Double2): as Yang's
// loop, with selects for the random cases. On SSE2 lanes the selects are mask operations in the
// vector registers; as scalar bit blends they moved every value to the integer registers and
// back (about a tenth of BA's time).
template <class D>
ARCIK_INLINE void flyLanes(int j, double f, double step, bool walk, const double* xi, const double* vi,
                           const double* ei, const double* best, const double* lo, const double* hi,
                           const double* range, double* ci, double* vn) {
  using detail::blend;
  using detail::loadLanes;
  const D xj = loadLanes<D>(xi + j), bj = loadLanes<D>(best + j), loj = loadLanes<D>(lo + j), hij = loadLanes<D>(hi + j);
  const D vj = loadLanes<D>(vi + j) + (xj - bj) * f;
  const D c = xj + vj;
  // Absorbing walls (as PsoSolver): a flight leaving the box drops that velocity component.
  // Yang's simplebounds keeps it; with f >= 0 the term (x_i - x*) f pushes away from x*, so a
  // kept velocity grows until every flight lands on the same corner of the box.
  detail::storeLanes(vn + j, blend((c < loj) | (c > hij), D{}, vj));
  const D walked = bj + loadLanes<D>(ei + j) * step * loadLanes<D>(range + j);
  // Yang's simplebounds: every candidate, flown or walked, is clamped into the box.
  const D chosen = blend((D{} + static_cast<double>(walk)) != 0.0, walked, c);
  detail::storeLanes(ci + j, detail::minOf(detail::maxOf(chosen, loj), hij));
}

}  // namespace

void BatSolver::search(detail::Search& s) const {
  const int n = s.populationSize(), d = s.dim();
  auto& rng = s.rng();
  const double* lo = s.lower().data();
  const double* hi = s.upper().data();
  const double* range = s.range().data();
  Eigen::MatrixXd x;
  Eigen::VectorXd fx;
  s.initPopulation(x, fx, n);
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(d, n);  // Yang's code starts at rest
  Eigen::VectorXd loud = Eigen::VectorXd::Constant(n, params_.loudness);
  Eigen::VectorXd pulse = Eigen::VectorXd::Constant(n, params_.pulse_rate);
  Eigen::Index b;
  fx.minCoeff(&b);
  Eigen::VectorXd best = x.col(b);
  double fbest = fx[b];

  // Yang's loop is sequential: bat i flies relative to x*, which the bats before it may have
  // moved. Its random draws do not depend on the outcomes (whether bat i walks depends only on
  // its own pulse rate, updated after its draws), so an iteration's draws are made first, in
  // Yang's order; then the candidates of the next `window` bats are built with the current x*
  // and evaluated ahead in one batch (Search::evaluateAhead), and accepted in order until one of
  // them improves x*: the later ones are then rebuilt with the new x*. The result is the
  // sequential algorithm's (up to the FK's rounding); only the FK's cost changes. The window
  // grows while x* holds and shrinks when it moves (improvements come in runs).
  Eigen::VectorXd freq(n), accept_u(n);
  // eps is read for every bat (a select drops it for those that fly), so it starts defined.
  Eigen::MatrixXd eps = Eigen::MatrixXd::Zero(d, n), cand(d, n), vnew(d, n);
  std::vector<char> walks(static_cast<std::size_t>(n));
  int window = n;

  while (s.nextIteration()) {
    const double t = s.iteration();
    // <A>, the mean loudness at this time step (Yang 2010, Eq. 5).
    const double step = loud.mean() * params_.walk_scale;
    const double pulse_now = params_.pulse_rate * (1.0 - std::exp(-params_.gamma * t));
    for (int i = 0; i < n; ++i) {
      freq[i] = params_.f_min + (params_.f_max - params_.f_min) * rng.uniform();
      walks[static_cast<std::size_t>(i)] = rng.uniform() > pulse[i];
      if (walks[static_cast<std::size_t>(i)])
        for (int j = 0; j < d; ++j) eps(j, i) = rng.uniform(-1.0, 1.0);
      accept_u[i] = rng.uniform();
    }
    // Bat i's candidate (and velocity) with the current x*. Selects, not branches: whether a bat
    // walks and whether a flight leaves the box are random, so branches on them were
    // mispredicted often (issue 5); both arms are computed, the values are the branches' ones.
    auto build = [&](int i) {
      const bool walk = walks[static_cast<std::size_t>(i)] != 0;
      const double f = freq[i];
      const double* xi = x.data() + static_cast<std::ptrdiff_t>(i) * d;
      const double* vi = v.data() + static_cast<std::ptrdiff_t>(i) * d;
      const double* ei = eps.data() + static_cast<std::ptrdiff_t>(i) * d;
      double* ci = cand.data() + static_cast<std::ptrdiff_t>(i) * d;
      double* vn = vnew.data() + static_cast<std::ptrdiff_t>(i) * d;
      int j = 0;
      for (; j + 2 <= d; j += 2) flyLanes<detail::Double2>(j, f, step, walk, xi, vi, ei, best.data(), lo, hi, range, ci, vn);
      if (j < d) flyLanes<double>(j, f, step, walk, xi, vi, ei, best.data(), lo, hi, range, ci, vn);
    };
    for (int first = 0; first < n;) {
      const int m = std::min(window, n - first);
      for (int i = first; i < first + m; ++i) build(i);
      s.evaluateAhead(cand.middleCols(first, m));
      int i = first;
      bool moved = false;
      while (i < first + m && !moved) {
        const double f = s.accept(cand.col(i), i - first);
        v.col(i) = vnew.col(i);
        // Kept or not by selects (random outcome, as above).
        const bool keep = (accept_u[i] < loud[i]) & (f < fx[i]);
        for (int j = 0; j < d; ++j) x(j, i) = detail::select(keep, cand(j, i), x(j, i));
        fx[i] = detail::select(keep, f, fx[i]);
        loud[i] = detail::select(keep, loud[i] * params_.alpha, loud[i]);
        pulse[i] = detail::select(keep, pulse_now, pulse[i]);
        if (f < fbest) {
          fbest = f;
          best = cand.col(i);
          moved = true;
        }
        ++i;
      }
      window = moved ? std::max(1, window / 2) : std::min(n, 2 * window);
      first = i;
    }
  }
}

}  // namespace arcik
