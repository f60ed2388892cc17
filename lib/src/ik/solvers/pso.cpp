#include "arcik/ik/solvers/pso.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "arcik/errors.hpp"
#include "arcik/ik/search.hpp"
#include "arcik/ik/solver_params.hpp"
#include "arcik/kinematics/fast_math.hpp"

namespace arcik {

void PsoParams::validate() const { psoParameters().validate(*this); }

PsoSolver::PsoSolver(PsoParams params) : params_(params) { params_.validate(); }

void PsoSolver::search(detail::Search& s) const {
  detail::Swarm swarm(s, params_);
  while (s.nextIteration()) swarm.step();
}

namespace detail {

Swarm::Swarm(Search& s, const PsoParams& params) : s_(s), p_(params) {
  const int n = s.populationSize(), d = s.dim();
  auto& rng = s.rng();
  s.initPopulation(x_, fx_, n);
  vmax_ = p_.max_velocity * s.range();
  v_.resize(d, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) v_(j, i) = rng.uniform(-vmax_[j], vmax_[j]);
  pbest_ = x_;
  fpbest_ = fx_;
  Eigen::Index g;
  fgbest_ = fpbest_.minCoeff(&g);
  gbest_ = pbest_.col(g);
  window_ = n;
}

void Swarm::step() {
  // The draws do not depend on any outcome: one iteration's are made first, in the order of
  // the particle loop (particle by particle, dimension by dimension), as the factors c1 r1 and
  // c2 r2 of Eq. 9 (r1, r2 per dimension as in Kennedy & Eberhart, 32 bits each).
  auto& rng = s_.rng();
  if (pulls_.empty()) {
    // Here, not in the constructor: the hybrid's solves mostly converge before a first step.
    xnext_.resize(x_.rows(), x_.cols());
    vnext_.resize(x_.rows(), x_.cols());
    pulls_.resize(static_cast<std::size_t>(x_.size()));
    social_pulls_.resize(pulls_.size());
  }
  const double c1 = p_.cognitive, c2 = p_.social;
  for (std::size_t k = 0; k < pulls_.size(); ++k) {
    double r1, r2;
    Rng::pairOf(rng.next(), r1, r2);
    pulls_[k] = c1 * r1;
    social_pulls_[k] = c2 * r2;
  }
  if (p_.synchronous)
    stepSynchronous();
  else
    stepAsynchronous();
}

namespace {

// Eq. 9-10 for the dimensions j..j+lanes-1 of one particle (D = double or Double2).
template <class D>
ARCIK_INLINE void moveLanes(int j, double w, const double* x, const double* v, const double* pb, const double* g,
                            const double* a, const double* b, const double* vmax, const double* lo, const double* hi,
                            double* xn, double* vn) {
  const D xj = loadLanes<D>(x + j), vm = loadLanes<D>(vmax + j);
  D vj = w * loadLanes<D>(v + j) + loadLanes<D>(a + j) * (loadLanes<D>(pb + j) - xj) +
         loadLanes<D>(b + j) * (loadLanes<D>(g + j) - xj);
  vj = minOf(maxOf(vj, D{} - vm), vm);
  const D free = xj + vj;  // Eq. 10
  // Absorbing walls: stop at the bound and drop the velocity (blends, not branches: which
  // particles touch a wall is random, so branches would be mispredicted).
  const D clamped = minOf(maxOf(free, loadLanes<D>(lo + j)), loadLanes<D>(hi + j));
  storeLanes(vn + j, blend(clamped == free, vj, D{}));
  storeLanes(xn + j, clamped);
}

}  // namespace

void Swarm::move(int first, int m) {
  // Raw pointers, local coefficients and pairs of dimensions at once (SSE2): through Eigen the
  // compiler reloads every coefficient for each dimension (possible aliasing) and does not
  // vectorise; this loop was a quarter of a solve.
  const int d = s_.dim();
  const double w = p_.inertia;
  const double* lo = s_.lower().data();
  const double* hi = s_.upper().data();
  const double* vmax = vmax_.data();
  const double* g = gbest_.data();
  for (int i = first; i < first + m; ++i) {
    const std::ptrdiff_t c = static_cast<std::ptrdiff_t>(i) * d;
    const double *x = x_.data() + c, *v = v_.data() + c, *pb = pbest_.data() + c;
    const double *a = pulls_.data() + c, *b = social_pulls_.data() + c;
    double *xn = xnext_.data() + c, *vn = vnext_.data() + c;
    int j = 0;
    for (; j + 2 <= d; j += 2) moveLanes<Double2>(j, w, x, v, pb, g, a, b, vmax, lo, hi, xn, vn);
    if (j < d) moveLanes<double>(j, w, x, v, pb, g, a, b, vmax, lo, hi, xn, vn);
  }
}

void Swarm::stepSynchronous() {
  // Every particle moves with the bests of the previous iteration, then the whole swarm is
  // evaluated in one batch.
  move(0, size());
  x_.swap(xnext_);
  v_.swap(vnext_);
  s_.evaluateBatch(x_, fx_);
  for (int i = 0; i < size(); ++i) {
    const double f = fx_[i];
    if (f < fpbest_[i]) {
      fpbest_[i] = f;
      pbest_.col(i) = x_.col(i);
      if (f < fgbest_) {
        fgbest_ = f;
        gbest_ = x_.col(i);
      }
    }
  }
}

void Swarm::stepAsynchronous() {
  // Kennedy & Eberhart's loop (and pagmo's pso with gbest): particle i moves with the global
  // best as the particles before it left it, is evaluated, and may move it. A particle's move
  // reads only its own state and the global best, so the moves of the next `window_`
  // particles are made with the current global best, their FK computed ahead in one batch
  // (Search::evaluateAhead) and accepted in order until one improves the global best: the
  // later moves are then stale and are made again (same draws) from the new best. Accepting
  // counts and tracks exactly as evaluate() would, so the result is the sequential loop's; only
  // the FK's cost changes. The window halves when the best moved inside it (improvements come
  // in runs, early on) and doubles while it holds.
  const int n = size();
  for (int first = 0; first < n;) {
    const int m = std::min(window_, n - first);
    move(first, m);
    s_.evaluateAhead(xnext_.middleCols(first, m));
    int i = first;
    bool stale = false;
    while (i < first + m && !stale) {
      const double f = s_.accept(xnext_.col(i), i - first);
      fx_[i] = f;
      if (f < fpbest_[i]) {
        fpbest_[i] = f;
        pbest_.col(i) = xnext_.col(i);
        if (f < fgbest_) {
          fgbest_ = f;
          gbest_ = xnext_.col(i);
          stale = i + 1 < first + m;  // later moves of this batch used the old best
        }
      }
      ++i;
    }
    window_ = stale ? std::max(1, window_ / 2) : std::min(n, 2 * window_);
    first = i;
  }
  // Particle i's state is read only by its own moves: the accepted moves are the new state.
  x_.swap(xnext_);
  v_.swap(vnext_);
}

void Swarm::inject(const Eigen::VectorXd& q, double f) {
  Eigen::Index worst;
  fpbest_.maxCoeff(&worst);
  if (!(f < fpbest_[worst])) return;
  fpbest_[worst] = f;
  pbest_.col(worst) = q;
  x_.col(worst) = q;
  v_.col(worst).setZero();
  if (f < fgbest_) {
    fgbest_ = f;
    gbest_ = q;
  }
}

}  // namespace detail
}  // namespace arcik
