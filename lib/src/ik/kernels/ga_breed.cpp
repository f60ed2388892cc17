#include "ik/kernels/ga_breed.hpp"

#include <algorithm>
#include <cmath>

#include "arcik/errors.hpp"
#include "ik/kernels/fast_math.hpp"

// The 4-lane kernels are always inlined into the AVX2 clone (see fast_math.hpp), so GCC's note
// on the ABI of 32-byte vectors in a baseline build does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace arcik::detail {

EtaPower::EtaPower(double eta)
    : e_(eta + 1.0), inv_(1.0 / (eta + 1.0)), n_(e_ == std::floor(e_) ? static_cast<int>(e_) : 0) {}

// EtaPower's powers on scalars or lanes D.
struct EtaPowerOps {
  template <class D>
  ARCIK_INLINE static D power(const EtaPower& p, D x) {
    if (p.n_ == 0) return lanewise(x, [e = p.e_](double v) { return std::pow(v, e); });
    D r = D{} + 1.0, b = x;
    for (int k = p.n_;;) {
      if (k & 1) r *= b;
      if ((k >>= 1) == 0) return r;
      b *= b;
    }
  }
  template <class D>
  ARCIK_INLINE static D root(const EtaPower& p, D x) {
    switch (p.n_) {
      case 1: return x;
      case 2: return sqrtOf(x);
      case 3: return lanewise(x, [](double v) { return std::cbrt(v); });
      case 4: return sqrtOf(sqrtOf(x));
      default:
        if (p.e_ >= 5.0) return smallRootKernel(x, p.inv_);
        return lanewise(x, [q = p.inv_](double v) { return std::pow(v, q); });
    }
  }
  template <class D>
  ARCIK_INLINE static D sqrtOf(D x) { return lanewise(x, [](double v) { return std::sqrt(v); }); }
};

namespace {

// SBX's spread factor for one child. Deb's code: beta = 1 + 2 (y1 - lb) / dy,
// alpha = 2 - beta^-(eta + 1), betaq = (u alpha)^(1 / (eta + 1)) when u <= 1 / alpha, else
// (1 / (2 - u alpha))^(1 / (eta + 1)). The same values with two divisions per child instead of
// four (beta^-1 = dy / (dy + 2 (y1 - lb)); u <= 1 / alpha as u alpha <= 1 since alpha >= 1), the
// case as a select: equal to Deb's expressions to rounding.
template <class D>
ARCIK_INLINE D sbxSpread(D inv_beta, D u, const EtaPower& eta) {
  const D alpha = 2.0 - EtaPowerOps::power(eta, inv_beta);
  const D ua = u * alpha;
  return EtaPowerOps::root(eta, blend(ua <= 1.0, ua, 1.0 / (2.0 - ua)));
}

// SBX on one variable of parents ya, yb: children lo <= hi around y1 = min, y2 = max, whose
// spread distribution is cut at the bounds, so both lie in [lb, ub] (clamped against rounding).
template <class D>
ARCIK_INLINE void sbxLanes(D ya, D yb, D lb, D ub, D u, const EtaPower& eta, D& lo, D& hi) {
  const D y1 = minOf(ya, yb), y2 = maxOf(ya, yb);
  const D dy = y2 - y1;
  const D b1 = sbxSpread(dy / (dy + 2.0 * (y1 - lb)), u, eta);
  const D b2 = sbxSpread(dy / (dy + 2.0 * (ub - y2)), u, eta);
  lo = clampOf(0.5 * ((y1 + y2) - b1 * dy), lb, ub);
  hi = clampOf(0.5 * ((y1 + y2) + b2 * dy), lb, ub);
}

// Polynomial mutation of one variable, bounded (Deb's NSGA-II code):
//   u < 0.5:  dq = (2u + (1 - 2u) (1 - (y - lb) / range)^(eta + 1))^(1 / (eta + 1)) - 1
//   else:     dq = 1 - (2(1 - u) + 2(u - 0.5) (1 - (ub - y) / range)^(eta + 1))^(1 / (eta + 1))
// Both cases have the same shape: one computation on selected operands, with 1 / range given.
template <class D>
ARCIK_INLINE D mutationLanes(D y, D lb, D ub, D inv_range, D u, const EtaPower& eta) {
  const auto low = u < 0.5;
  // At 0 for y on the far bound; not below it: with FMA contraction the product with 1 / range
  // is not rounded first, 1 - it can come out -1e-17, and a fractional power of that is NaN.
  const D xy = maxOf(1.0 - blend(low, y - lb, ub - y) * inv_range, D{});
  const D a = blend(low, 2.0 * u, 2.0 * (1.0 - u));
  const D b = blend(low, 1.0 - 2.0 * u, 2.0 * (u - 0.5));
  const D r = EtaPowerOps::root(eta, a + b * EtaPowerOps::power(eta, xy));
  return clampOf(y + blend(low, r - 1.0, 1.0 - r) * (ub - lb), lb, ub);
}

}  // namespace

// The kernel: crossover on lanes of variables, pair by pair, listing the children's variables
// drawn for mutation; then the listed mutations packed on lanes (about half of the variables are
// drawn at p_m = 0.5, and the mutation's log and exp are most of the breeding's cost).
struct GaLanes {
  template <class D>
  static constexpr int kLanes = static_cast<int>(sizeof(D) / sizeof(double));

  template <class D>
  ARCIK_INLINE static void cross(GaBreeding& g, int k, int j, int& todo) {
    const std::ptrdiff_t at = g.at(k) + j;
    const double* lbp = g.lb_.data();
    const double* ubp = g.ub_.data();
    const double* p1 = g.parent1_[static_cast<std::size_t>(k)];
    const double* p2 = g.parent2_[static_cast<std::size_t>(k)];
    double* c1 = g.child1_[static_cast<std::size_t>(k)];
    double* c2 = g.child2_[static_cast<std::size_t>(k)];
    const D ya = loadLanes<D>(p1 + j), yb = loadLanes<D>(p2 + j);
    const D lb = loadLanes<D>(lbp + j), ub = loadLanes<D>(ubp + j);
    D lo, hi;
    sbxLanes(ya, yb, lb, ub, loadLanes<D>(g.sbx_u_.data() + at), g.eta_c_, lo, hi);
    const auto crossed = (loadLanes<D>(g.crossed_.data() + at) != 0.0) & (absolute(ya - yb) > 1e-14);
    const auto flip = loadLanes<D>(g.coin_.data() + at) != 0.0;
    storeLanes(c1 + j, blend(crossed, blend(flip, hi, lo), ya));
    storeLanes(c2 + j, blend(crossed, blend(flip, lo, hi), yb));
    // Branchless: every variable is written to the list, the count advances for those drawn.
    GaBreeding::Mutation* list = g.todo_.data();
    for (int l = 0; l < kLanes<D>; ++l) {
      const int jl = j + l;
      const bool free = lbp[jl] < ubp[jl];
      list[todo] = {c1 + jl, g.v1_[at + l], jl};
      todo += (g.v1_[at + l] < g.pm_) & free;
      list[todo] = {c2 + jl, g.v2_[at + l], jl};
      todo += (g.v2_[at + l] < g.pm_) & free;
    }
  }

  template <class D>
  ARCIK_INLINE static void mutate(GaBreeding& g, int first, double inv_pm) {
    constexpr int n = kLanes<D>;
    double y[n], lb[n], ub[n], ir[n], u[n], r[n];
    for (int l = 0; l < n; ++l) {
      const GaBreeding::Mutation& m = g.todo_[static_cast<std::size_t>(first + l)];
      y[l] = *m.value;
      lb[l] = g.lb_[m.j];
      ub[l] = g.ub_[m.j];
      ir[l] = g.inv_range_[m.j];
      u[l] = m.v * inv_pm;
    }
    storeLanes(r, mutationLanes(loadLanes<D>(y), loadLanes<D>(lb), loadLanes<D>(ub), loadLanes<D>(ir),
                                loadLanes<D>(u), g.eta_m_));
    for (int l = 0; l < n; ++l) *g.todo_[static_cast<std::size_t>(first + l)].value = r[l];
  }

  // Lanes of D, the rest one at a time: the same IEEE operations either way (no FMA contraction
  // in the portable build), so every lane width gives the same children bit for bit.
  template <class D>
  ARCIK_INLINE static void all(GaBreeding& g) {
    constexpr int n = kLanes<D>;
    const double inv_pm = 1.0 / g.pm_;
    int todo = 0;
    for (int k = 0; k < g.pairs_; ++k) {
      int j = 0;
      for (; j + n <= g.d_; j += n) cross<D>(g, k, j, todo);
      for (; j < g.d_; ++j) cross<double>(g, k, j, todo);
    }
    int first = 0;
    for (; first + n <= todo; first += n) mutate<D>(g, first, inv_pm);
    for (; first < todo; ++first) mutate<double>(g, first, inv_pm);
  }
};

namespace {
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX__)
// The portable build carries an AVX2 clone, chosen at run time as the batched FK's is.
__attribute__((target("avx2"))) void breedAvx2(GaBreeding& g) { GaLanes::all<Double4>(g); }
#define ARCIK_GA_AVX2_CLONE 1
#endif
}  // namespace

GaBreeding::GaBreeding(const GaParams& params, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub, int pairs)
    : d_(static_cast<int>(lb.size())),
      pairs_(pairs),
      pm_(params.mutation_probability > 0.0 ? params.mutation_probability : 1.0 / static_cast<double>(lb.size())),
      lb_(lb),
      ub_(ub),
      inv_range_((ub - lb).cwiseInverse()),
      eta_c_(params.eta_c),
      eta_m_(params.eta_m),
      sbx_u_(static_cast<std::size_t>(pairs) * static_cast<std::size_t>(d_)),
      crossed_(sbx_u_.size()),
      coin_(sbx_u_.size()),
      v1_(sbx_u_.size()),
      v2_(sbx_u_.size()),
      parent1_(static_cast<std::size_t>(pairs)),
      parent2_(static_cast<std::size_t>(pairs)),
      child1_(static_cast<std::size_t>(pairs)),
      child2_(static_cast<std::size_t>(pairs)),
      todo_(2 * sbx_u_.size()) {}

void GaBreeding::breed(int lanes) {
  switch (lanes) {
    case 1: GaLanes::all<double>(*this); return;
    case 2: GaLanes::all<Double2>(*this); return;
    case 4:
#if defined(__AVX__)
      GaLanes::all<Double4>(*this);
      return;
#elif defined(ARCIK_GA_AVX2_CLONE)
      if (__builtin_cpu_supports("avx2")) {
        breedAvx2(*this);
        return;
      }
#endif
      throw ParameterError("lanes", "4 lanes need an x86-64 CPU with AVX2 (see detail::gaWidestLanes)");
    default: throw ParameterError("lanes", "must be 1, 2 or 4");
  }
}

void GaBreeding::breedReference() {
  const double inv_pm = 1.0 / pm_;
  for (int k = 0; k < pairs_; ++k) {
    const std::size_t ks = static_cast<std::size_t>(k);
    for (int j = 0; j < d_; ++j) {
      const std::ptrdiff_t at = this->at(k) + j;
      const double ya = parent1_[ks][j], yb = parent2_[ks][j];
      double c1 = ya, c2 = yb;
      // SBX (Deb & Agrawal 1995), skipped for equal genes; the children swapped by the coin.
      if (crossed_[at] != 0.0 && std::abs(ya - yb) > 1e-14) {
        double lo, hi;
        sbxLanes(std::min(ya, yb), std::max(ya, yb), lb_[j], ub_[j], sbx_u_[at], eta_c_, lo, hi);
        c1 = coin_[at] != 0.0 ? hi : lo;
        c2 = coin_[at] != 0.0 ? lo : hi;
      }
      // Polynomial mutation (Deb & Goyal 1996) of each child's variable drawn below p_m.
      if (lb_[j] < ub_[j]) {
        if (v1_[at] < pm_) c1 = mutationLanes(c1, lb_[j], ub_[j], inv_range_[j], v1_[at] * inv_pm, eta_m_);
        if (v2_[at] < pm_) c2 = mutationLanes(c2, lb_[j], ub_[j], inv_range_[j], v2_[at] * inv_pm, eta_m_);
      }
      child1_[ks][j] = c1;
      child2_[ks][j] = c2;
    }
  }
}

int gaWidestLanes() {
#if defined(__AVX__)
  return 4;
#elif defined(ARCIK_GA_AVX2_CLONE)
  static const int lanes = __builtin_cpu_supports("avx2") ? 4 : 2;
  return lanes;
#else
  return 2;
#endif
}

void gaBreed(const GaParams& params, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
             const Eigen::MatrixXd& parents1, const Eigen::MatrixXd& parents2, const Eigen::MatrixXd& sbx_u,
             const Eigen::MatrixXd& crossed, const Eigen::MatrixXd& coin, const Eigen::MatrixXd& v1,
             const Eigen::MatrixXd& v2, Eigen::MatrixXd& children1, Eigen::MatrixXd& children2, int lanes) {
  params.validate();
  const int d = static_cast<int>(lb.size()), pairs = static_cast<int>(parents1.cols());
  if (ub.size() != d) throw ParameterError("gaBreed", "lb and ub must have the same size");
  for (const Eigen::MatrixXd* m : {&parents1, &parents2, &sbx_u, &crossed, &coin, &v1, &v2})
    if (m->rows() != d || m->cols() != pairs) throw ParameterError("gaBreed", "every matrix must be dim x pairs");
  if (lanes != 0 && lanes != 1 && lanes != 2 && lanes != 4) throw ParameterError("lanes", "must be 0, 1, 2 or 4");
  GaBreeding g(params, lb, ub, pairs);
  children1.resize(d, pairs);
  children2.resize(d, pairs);
  for (int k = 0; k < pairs; ++k) {
    g.parent1(k) = parents1.col(k).data();
    g.parent2(k) = parents2.col(k).data();
    g.child1(k) = children1.col(k).data();
    g.child2(k) = children2.col(k).data();
    std::copy_n(sbx_u.col(k).data(), d, g.sbxU(k));
    std::copy_n(crossed.col(k).data(), d, g.crossed(k));
    std::copy_n(coin.col(k).data(), d, g.coin(k));
    std::copy_n(v1.col(k).data(), d, g.v1(k));
    std::copy_n(v2.col(k).data(), d, g.v2(k));
  }
  if (lanes == 0)
    g.breedReference();
  else
    g.breed(lanes);
}

void sbxVariable(double y1, double y2, double lb, double ub, double eta_c, double u, double& c1, double& c2) {
  sbxLanes(y1, y2, lb, ub, u, EtaPower(eta_c), c1, c2);
}

double polynomialMutation(double y, double lb, double ub, double eta_m, double u) {
  return mutationLanes(y, lb, ub, 1.0 / (ub - lb), u, EtaPower(eta_m));
}

}  // namespace arcik::detail
