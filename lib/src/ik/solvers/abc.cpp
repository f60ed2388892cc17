#include "arcik/ik/solvers/abc.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/ik/search.hpp"
#include "arcik/ik/solver_params.hpp"

namespace arcik {

namespace {

// Karaboga's fitness (his reference code): 1 / (1 + f) for f >= 0, 1 + |f| otherwise. +infinity
// (budget spent) gives 0, so such a source is never chosen by an onlooker.
double abcFitness(double f) { return f >= 0.0 ? 1.0 / (1.0 + f) : 1.0 + std::abs(f); }

}  // namespace

void AbcParams::validate() const { abcParameters().validate(*this); }

AbcSolver::AbcSolver(AbcParams params) : params_(params) { params_.validate(); }

void AbcSolver::search(detail::Search& s) const {
  const int d = s.dim();
  // Half the colony are employed bees, one per food source. A move needs a partner source
  // k != i, so a colony of 2 or 3 still gets two sources.
  const int sn = std::max(2, s.populationSize() / 2);
  const long long limit = params_.limit > 0 ? params_.limit : static_cast<long long>(sn) * d;
  auto& rng = s.rng();
  Eigen::MatrixXd x;
  Eigen::VectorXd fx;
  s.initPopulation(x, fx, sn);
  Eigen::VectorXi trials = Eigen::VectorXi::Zero(sn);
  Eigen::VectorXd v(d), cumulative(sn);

  // One bee's visit to source i (Karaboga's code): v = x_i except v_j = x_ij + phi (x_ij - x_kj),
  // clamped onto the bounds, kept when better. Sources are updated in place, so later bees of
  // the same phase see earlier improvements, as in the reference code. Comparing f rather than
  // fit = 1 / (1 + f) orders the same way but keeps improving where 1 / (1 + f) rounds to 1.
  struct Move {
    int source, j, partner;
    double phi;
  };
  std::vector<Move> moves(static_cast<std::size_t>(sn));
  Eigen::MatrixXd cand(d, sn);
  auto draw = [&](int i) {
    int j, k;
    rng.indexPair(d, sn - 1, j, k);
    if (k >= i) ++k;  // uniform over the other sources
    return Move{i, j, k, rng.uniform(-1.0, 1.0)};
  };
  // The random draws of a phase do not depend on the outcomes of its visits, so they are made
  // first; the visits then run in order. A visit reads x(., source) and x(j, partner) and, when
  // its candidate is kept, writes x(j, source). All candidates of a phase are built from the
  // sources as they are before it and their FK computed ahead in one batch
  // (Search::evaluateAhead); a visit whose inputs a kept candidate of the phase has changed
  // since is rebuilt from the current sources and evaluated on its own (Search::evaluate). The
  // result is the sequential visits' bit for bit (the batched FK gives tipPosition's bits);
  // only the FK's cost changes.
  // The phase in which each (source, dim) and each source last changed: a stamp instead of flags
  // cleared every phase (their two memset calls a phase were about 1 % of ABC's time). Unsigned,
  // so the count wraps; a wrapped stamp can only make a visit look stale, and a stale visit is
  // rebuilt from the current sources, which is always right.
  std::vector<std::uint32_t> changed(static_cast<std::size_t>(sn) * static_cast<std::size_t>(d), ~0u);
  std::vector<std::uint32_t> source_changed(static_cast<std::size_t>(sn), ~0u);
  std::uint32_t phase = 0;
  const double* lo = s.lower().data();
  const double* hi = s.upper().data();
  // The loops below work on raw pointers held in locals: through the lambdas' captures every
  // store into a source (a double) could alias them, and they were reloaded at each visit.
  double* const xs = x.data();
  double* const fs = fx.data();
  int* const tr = trials.data();
  double* const cs = cand.data();
  double* const vs = v.data();
  std::uint32_t* const ch = changed.data();
  std::uint32_t* const sch = source_changed.data();
  const Move* const ms = moves.data();
  auto build = [=](const Move& m, double* c) __attribute__((always_inline)) {
    const double* xi = xs + static_cast<std::ptrdiff_t>(m.source) * d;
    for (int q = 0; q < d; ++q) c[q] = xi[q];  // d is small: no call to memmove
    c[m.j] = std::clamp(xi[m.j] + m.phi * (xi[m.j] - xs[static_cast<std::ptrdiff_t>(m.partner) * d + m.j]), lo[m.j], hi[m.j]);
  };
  auto visitAll = [&](int count) {
    for (int t = 0; t < count; ++t) build(ms[t], cs + static_cast<std::ptrdiff_t>(t) * d);
    s.evaluateAhead(cand.leftCols(count));
    const std::uint32_t now = ++phase;
    for (int t = 0; t < count; ++t) {
      const Move m = ms[t];
      const int i = m.source;
      double* c = cs + static_cast<std::ptrdiff_t>(t) * d;
      const bool stale = sch[i] == now || ch[static_cast<std::ptrdiff_t>(m.partner) * d + m.j] == now;
      double f;
      if (stale) {
        build(m, vs);
        c[m.j] = vs[m.j];
        f = s.evaluate(v);
      } else {
        f = s.accept(c, t);
      }
      if (f < fs[i]) {
        xs[static_cast<std::ptrdiff_t>(i) * d + m.j] = c[m.j];  // the candidate is the current source but in dimension j
        fs[i] = f;
        tr[i] = 0;
        sch[i] = now;
        ch[static_cast<std::ptrdiff_t>(i) * d + m.j] = now;
      } else {
        ++tr[i];
      }
    }
  };

  while (s.nextIteration()) {
    // Employed bees: one per source.
    for (int i = 0; i < sn; ++i) moves[static_cast<std::size_t>(i)] = draw(i);
    visitAll(sn);

    // Onlookers: as many as sources, each picks one by roulette, p_i = fit_i / sum fit
    // (Karaboga & Basturk 2007); the probabilities are fixed after the employed phase, as in
    // Karaboga's code.
    double total = 0.0;
    for (int i = 0; i < sn; ++i) {
      total += abcFitness(fx[i]);
      cumulative[i] = total;
    }
    for (int t = 0; t < sn; ++t) {
      int i = 0;
      if (total > 0.0) {
        // The first i with cumulative[i] > r (or the last): cumulative is nondecreasing, so
        // that is the number of earlier entries <= r, counted without a branch per entry.
        const double r = rng.uniform() * total;
        for (int k = 0; k < sn - 1; ++k) i += cumulative[k] <= r ? 1 : 0;
      } else {
        i = rng.index(sn);  // only when every source is +inf (budget spent before any evaluation)
      }
      moves[static_cast<std::size_t>(t)] = draw(i);
    }
    visitAll(sn);

    // Scout: the most-tried source is abandoned once its trials reach `limit` (Karaboga's code
    // tests trial >= limit) and replaced by a uniform random one.
    Eigen::Index worn;
    if (trials.maxCoeff(&worn) >= limit) {
      s.randomPoint(v);
      x.col(worn) = v;
      fx[worn] = s.evaluate(v);
      trials[worn] = 0;
    }
  }
}

}  // namespace arcik
