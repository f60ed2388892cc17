#include "arcik/kinematics/forward_kinematics.hpp"
#include "kinematics/fk_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "arcik/errors.hpp"
#include "arcik/limits.hpp"
#include "ik/kernels/fast_math.hpp"
#include "arc_rotation.hpp"

// The 4- and 8-lane kernels and every helper that takes or returns their vectors are always
// inlined into the AVX2 and AVX-512 clones (see fast_math.hpp), so GCC's note on the ABI of 32-
// and 64-byte vectors in a baseline build does not apply. A helper that is not (a plain lambda)
// would be called across that ABI boundary at -O0 and break: tests/o0 builds this file at -O0.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace arcik {
namespace detail {

namespace {
constexpr double kTaylorMax = 1e-3;  // |t| below which the shape functions use their series

// dg/dt and dh/dt from t, sin t, cos t, g and h (g = (1 - cos t) / t, h = sin t / t).
inline void arcDerivatives(double t, double s, double c, double g, double h, double& dg, double& dh) {
  if (std::abs(t) < kTaylorMax) {
    // Taylor series; the first omitted terms are below 1e-19 at |t| = 1e-3.
    const double t2 = t * t;
    dg = 0.5 - t2 / 8.0 * (1.0 - t2 / 18.0);
    dh = -t / 3.0 * (1.0 - t2 / 10.0);
  } else {
    dg = (s - g) / t;
    dh = (c - h) / t;
  }
}
}  // namespace

ArcShape arcShape(double theta) {
  ArcShape a;
  const double t = theta, t2 = theta * theta;
  sinCos(t, a.s, a.c);
  if (std::abs(t) < kTaylorMax) {
    a.g = t * (0.5 - t2 / 24.0);
    a.h = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0);
  } else {
    // 1 - cos t without cancellation for small t: sin^2 t / (1 + cos t).
    const double v = a.c > 0.0 ? a.s * a.s / (1.0 + a.c) : 1.0 - a.c;
    a.g = v / t;
    a.h = a.s / t;
  }
  arcDerivatives(t, a.s, a.c, a.g, a.h, a.dg, a.dh);
  return a;
}

}  // namespace detail

namespace {

using detail::arcRotation;
constexpr RotationConvention kPaper = RotationConvention::paper;

struct SectionState {
  double theta, cp, sp, length;
};

inline SectionState sectionState(const Robot& robot, const Eigen::VectorXd& q, int k) {
  SectionState st{q[robot.thetaIndex(k)], robot.cosPhi(k), robot.sinPhi(k), robot.length(q, k)};
  if (const int i = robot.phiIndex(k); i >= 0) detail::sinCos(q[i], st.sp, st.cp);
  return st;
}

void checkQ(const Robot& robot, const Eigen::VectorXd& q) {
  if (q.size() != robot.numVariables()) robot.checkConfiguration(q);
}

// World position of a point p in the robot's base frame.
inline Eigen::Vector3d toWorld(const Robot& robot, const Eigen::Vector3d& p) {
  return robot.hasBase() ? Eigen::Vector3d(robot.base() * p) : p;
}

}  // namespace

Eigen::Isometry3d arcTransform(double length, double theta, double phi, double t, RotationConvention rotation) {
  const detail::ArcShape a = detail::arcShape(theta * t);
  const double cp = std::cos(phi), sp = std::sin(phi), l = length * t;
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = arcRotation(a.c, a.s, cp, sp, rotation);
  x.translation() = Eigen::Vector3d(l * a.g * cp, l * a.g * sp, l * a.h);
  return x;
}

namespace {

// The shape values l g and l h, g = (1 - cos t)/t and h = sin t / t, of one section of length l,
// with a single division: for cos t > 0, 1 - cos t = sin^2 t / (1 + cos t) (no cancellation
// for small t) and both share the denominator (1 + cos t) t; otherwise the plain forms over t.
// Taylor series below 1e-3 rad (first omitted terms < 1e-19), exact at t = 0. D = double,
// detail::Double2, Double4 or Double8; the choices are blends, not branches. The general path,
// for |t| > pi (arcQuarter below covers the rest).
template <class D>
ARCIK_INLINE void arcValuesGeneral(D l, D t, D c, D s, D& lg, D& lh) {
  using detail::blend;
  const D t2 = t * t;
  const auto small = detail::absolute(t) < 1e-3;
  const auto pos = c > 0.0;
  const D one = D{} + 1.0;
  const D onepc = blend(pos, c + 1.0, one);
  const D inv = l / (blend(small, one, t) * onepc);
  const D g_series = t * (0.5 - t2 * (1.0 / 24.0)), h_series = 1.0 - t2 * (1.0 / 6.0) * (1.0 - t2 * (1.0 / 20.0));
  const D g_ratio = blend(pos, s * s, 1.0 - c) * inv, h_ratio = s * onepc * inv;
  lg = blend(small, l * g_series, g_ratio);
  lh = blend(small, l * h_series, h_ratio);
}

// Beyond the quarter-angle range: sin/cos (libm beyond the reduced range) and the form above.
// Scalar, so the single and the batched FK take the same path lane by lane.
inline void arcFar(double l, double t, double& c, double& s, double& lg, double& lh) {
  detail::sinCos(t, s, c);
  arcValuesGeneral(l, t, c, s, lg, lh);
}

// Up to this |t| arcQuarter is accurate (its quarter angle stays within Cephes' [-pi/4, pi/4]).
constexpr double kQuarterMax = kPi;

// cos t, sin t, l g and l h for |t| <= kQuarterMax from the quarter angle r = t/4, without
// division, range reduction or series switch: with sinc r = sin r / r and cos r from Cephes'
// polynomials (fast_math.hpp), sin(t/2)/(t/2) = sinc r cos r = a and cos(t/2) = 1 - 2 sin^2 r,
// so h = sin t / t = a cos(t/2), g = (1 - cos t)/t = 2 sin^2(t/2)/t = (t/2) a^2, sin t = t h and
// cos t = 1 - t g. Smooth and exact at t = 0 (g = 0, h = 1). D = double, Double2, Double4 or Double8.
template <class D>
ARCIK_INLINE void arcQuarter(D l, D t, D& c, D& s, D& lg, D& lh) {
  const D r = 0.25 * t, z = r * r;
  const D sinc = 1.0 + z * detail::sinTail(z);
  const D cr = 1.0 - 0.5 * z + z * z * detail::cosTail(z);
  const D sr = r * sinc;
  const D a = sinc * cr;
  const D h = a * (1.0 - 2.0 * (sr * sr));
  const D g = (0.5 * t) * (a * a);
  s = t * h;
  c = 1.0 - t * g;
  lg = l * g;
  lh = l * h;
}

// arcQuarter on every lane, arcFar on the (rare) lanes beyond its range.
ARCIK_INLINE void arcValues(double l, double t, double& c, double& s, double& lg, double& lh) {
  if (std::abs(t) <= kQuarterMax)
    arcQuarter(l, t, c, s, lg, lh);
  else
    arcFar(l, t, c, s, lg, lh);
}

template <class D>
ARCIK_INLINE bool anyLane(D m) {
  bool any = false;
  for (std::size_t i = 0; i < sizeof(D) / sizeof(double); ++i) any |= m[i] != 0;
  return any;
}

template <class D>
ARCIK_INLINE void arcFarLanes(D l, D t, D& c, D& s, D& lg, D& lh) {
  for (std::size_t i = 0; i < sizeof(D) / sizeof(double); ++i)
    if (!(std::abs(t[i]) <= kQuarterMax)) {
      double ci, si, lgi, lhi;
      arcFar(l[i], t[i], ci, si, lgi, lhi);
      c[i] = ci, s[i] = si, lg[i] = lgi, lh[i] = lhi;
    }
}

// One step of the tip recursion, from the tip towards the base (Horner form of Eq. 12):
// v <- p_k + R_k v with R_k = Rz(phi) Ry(theta) Rz(-phi) and p_k = Rz(phi) (l g, 0, l h), i.e.
// v <- Rz(phi) ((l g, 0, l h) + Ry(theta) Rz(-phi) v): matrix-vector work only, no 3x3 products.
// Planes at quarter turns (Robot::quarterTurns) permute coordinates instead: the same IEEE
// operations as the general form with cos/sin phi in {0, +-1}, minus the trivial ones.
// Paper = true: the paper's R_k = rot(u, theta) = Rz(-phi) Ry(theta) Rz(phi) (Eq. 13-14,
// RotationConvention::paper), p_k unchanged: v <- p_k + Rz(-phi) Ry(theta) Rz(phi) v. At
// phi = 0 and pi it is the form above; at pi/2 and 3 pi/2 the rotation's sin theta changes sign.
template <bool Paper, class D>
ARCIK_INLINE void tipStep(int turns, D lg, D lh, D c, D s, D cp, D sp, D& vx, D& vy, D& vz) {
  switch (turns) {
    case 0: {
      const D ux = lg + (c * vx + s * vz);
      vz = lh + (c * vz - s * vx);
      vx = ux;
      return;
    }
    case 1: {
      if constexpr (Paper) {
        const D uy = lg + (c * vy - s * vz);
        vz = lh + (c * vz + s * vy);
        vy = uy;
      } else {
        const D uy = lg + (c * vy + s * vz);
        vz = lh + (c * vz - s * vy);
        vy = uy;
      }
      return;
    }
    case 2: {
      const D ux = lg + (s * vz - c * vx);
      vz = lh + (c * vz + s * vx);
      vx = -ux;
      return;
    }
    case 3: {
      if constexpr (Paper) {
        const D uy = lg - (c * vy + s * vz);
        vz = lh + (c * vz - s * vy);
        vy = -uy;
      } else {
        const D uy = lg + (s * vz - c * vy);
        vz = lh + (c * vz + s * vy);
        vy = -uy;
      }
      return;
    }
    default: {
      if constexpr (Paper) {
        const D wx = cp * vx - sp * vy, wy = sp * vx + cp * vy;  // Rz(phi) v
        const D ux = c * wx + s * vz, uz = c * vz - s * wx;      // Ry(theta)
        vx = cp * (lg + ux) + sp * wy;                            // p_k + Rz(-phi) u
        vy = sp * (lg - ux) + cp * wy;
        vz = lh + uz;
      } else {
        const D wx = cp * vx + sp * vy, wy = cp * vy - sp * vx;
        const D ux = lg + (c * wx + s * vz), uz = lh + (c * vz - s * wx);
        vx = cp * ux - sp * wy;
        vy = sp * ux + cp * wy;
        vz = uz;
      }
    }
  }
}

inline void planeOf(const Robot& robot, const Eigen::VectorXd& q, int k, double& cp, double& sp) {
  if (const int i = robot.phiIndex(k); i >= 0)
    detail::sinCos(q[i], sp, cp);
  else
    cp = robot.cosPhi(k), sp = robot.sinPhi(k);
}

}  // namespace

namespace {

// Section k's length: Ext = false (no extensible section, the common case) reads the fixed
// length without looking for a variable.
template <bool Ext>
ARCIK_INLINE double lengthOf(const Robot& robot, const Eigen::VectorXd& q, int k) {
  return Ext ? robot.length(q, k) : robot.section(k).length;
}

template <bool Paper, bool Ext>
ARCIK_INLINE Eigen::Vector3d tipPositionIn(const Robot& robot, const Eigen::VectorXd& q) {
  double vx = 0.0, vy = 0.0, vz = 0.0;
  int k = robot.numSections() - 1;
  // Two sections at a time in one SSE2 vector: their shape values are independent, so the pair
  // costs about one section's latency; the recursion itself stays scalar.
  using SimdDouble = detail::Double2;
  for (; k >= 1; k -= 2) {
    const SimdDouble th{q[robot.thetaIndex(k)], q[robot.thetaIndex(k - 1)]};
    const SimdDouble len{lengthOf<Ext>(robot, q, k), lengthOf<Ext>(robot, q, k - 1)};
    SimdDouble c, sn, lg, lh;
    arcQuarter(len, th, c, sn, lg, lh);
    if (anyLane(!(detail::absolute(th) <= kQuarterMax))) arcFarLanes(len, th, c, sn, lg, lh);
    double cp = 0.0, sp = 0.0;
    if (robot.quarterTurns(k) < 0) planeOf(robot, q, k, cp, sp);
    tipStep<Paper>(robot.quarterTurns(k), lg[0], lh[0], c[0], sn[0], cp, sp, vx, vy, vz);
    if (robot.quarterTurns(k - 1) < 0) planeOf(robot, q, k - 1, cp, sp);
    tipStep<Paper>(robot.quarterTurns(k - 1), lg[1], lh[1], c[1], sn[1], cp, sp, vx, vy, vz);
  }
  for (; k >= 0; --k) {
    double c, sn, lg, lh, cp = 0.0, sp = 0.0;
    arcValues(lengthOf<Ext>(robot, q, k), q[robot.thetaIndex(k)], c, sn, lg, lh);
    if (robot.quarterTurns(k) < 0) planeOf(robot, q, k, cp, sp);
    tipStep<Paper>(robot.quarterTurns(k), lg, lh, c, sn, cp, sp, vx, vy, vz);
  }
  return toWorld(robot, Eigen::Vector3d(vx, vy, vz));
}

// The paper's convention out of line, so the default path compiles as one function as before.
__attribute__((noinline)) Eigen::Vector3d tipPositionPaper(const Robot& robot, const Eigen::VectorXd& q) {
  return robot.hasExtensibleSections() ? tipPositionIn<true, true>(robot, q) : tipPositionIn<true, false>(robot, q);
}

// Extensible robots out of line too.
__attribute__((noinline)) Eigen::Vector3d tipPositionExtensible(const Robot& robot, const Eigen::VectorXd& q) {
  return tipPositionIn<false, true>(robot, q);
}

}  // namespace

Eigen::Vector3d tipPosition(const Robot& robot, const Eigen::VectorXd& q) {
  checkQ(robot, q);
  if (robot.rotation() == kPaper) return tipPositionPaper(robot, q);
  if (robot.hasExtensibleSections()) return tipPositionExtensible(robot, q);
  return tipPositionIn<false, false>(robot, q);
}

namespace {

// Configurations per block of the batched FK: 4 SIMD vectors per quantity (in registers or L1).
constexpr int kVectors = 4;
// Robots with up to this many variables have a block's configurations copied into structure-
// of-arrays form once (contiguous vector loads); larger ones are gathered lane by lane.
constexpr int kMaxStaged = 16;

// The same recursion as tipPosition on a block of configurations, kLanes at a time in SIMD
// vectors of type D (structure of arrays; lanes past `count` compute the straight robot and are
// dropped). Each vector runs the whole recursion in registers; the sections' shape values are
// independent of each other, so out-of-order execution overlaps them.
template <class D, bool Paper>
ARCIK_INLINE void tipBlock(const Robot& robot, const double* q, Eigen::Index stride, int count, double* out,
                           Eigen::Index out_stride) {
  constexpr int kLanes = static_cast<int>(sizeof(D) / sizeof(double));
  constexpr int kBlock = kVectors * kLanes;
  const int nv = (count + kLanes - 1) / kLanes;  // vectors in use: a short tail wastes < kLanes lanes
  const int nvar = robot.numVariables(), ns = robot.numSections();
  const bool staged = nvar <= kMaxStaged;
  // stage[j kBlock + lane] = variable j of the block's lane-th configuration (zeros past count).
  alignas(64) double stage[kMaxStaged * kBlock];
  // Whether some argument needs the general path (|theta| > kQuarterMax, huge phi): then every
  // lane is checked; otherwise (always within the solvers' bounds) no lane is.
  bool rare = !staged;
  if (staged) {
    // Lanes past `count` in the last vector compute the straight robot; later ones are never read.
    // One vector store per variable, not a call to memset (std::fill became one).
    if (count < nv * kLanes)
      for (int j = 0; j < nvar; ++j) detail::storeLanes(stage + j * kBlock + (nv - 1) * kLanes, D{});
    // The range checks are made on the scalars as they are copied: loading the staged vectors
    // back for them would wait for the scalar stores (a vector load is not forwarded from
    // several stores; docs/performance.md).
    double limit[kMaxStaged];
    for (int k = 0; k < ns; ++k) {
      limit[robot.thetaIndex(k)] = kQuarterMax;
      if (robot.phiIndex(k) >= 0) limit[robot.phiIndex(k)] = detail::kSinCosReducedMax;
      if (robot.lengthIndex(k) >= 0) limit[robot.lengthIndex(k)] = kMaxMillimetres;
    }
    for (int lane = 0; lane < count; ++lane)
      for (int j = 0; j < nvar; ++j) {
        const double x = q[lane * stride + j];
        stage[j * kBlock + lane] = x;
        rare |= !(std::abs(x) <= limit[j]);
      }
  }
  // Variable j of the v-th vector's lanes.
  auto variable = [&](int j, int v) __attribute__((always_inline)) {
    D x = {};
    if (staged) {
      x = detail::loadLanes<D>(stage + j * kBlock + v * kLanes);
    } else {
      for (int i = 0; i < kLanes && v * kLanes + i < count; ++i) x[i] = q[(v * kLanes + i) * stride + j];
    }
    return x;
  };
  alignas(64) double res[3 * kBlock];
  for (int v = 0; v < nv; ++v) {
    D vx = {}, vy = {}, vz = {};
    for (int k = ns - 1; k >= 0; --k) {
      const int pi = robot.phiIndex(k), li = robot.lengthIndex(k);
      const D len = li >= 0 ? variable(li, v) : D{} + robot.section(k).length;
      const D th = variable(robot.thetaIndex(k), v);
      D c, sn, lg, lh, cp, sp;
      arcQuarter(len, th, c, sn, lg, lh);
      if (rare) arcFarLanes(len, th, c, sn, lg, lh);
      if (pi >= 0) {
        // sin/cos of a free plane: the reduced kernel, then libm for the rare arguments
        // outside its range (never within the solvers' bounds).
        const D ph = variable(pi, v);
        detail::sinCosKernel(ph, sp, cp);
        if (rare)
          for (int i = 0; i < kLanes; ++i)
            if (!(std::abs(ph[i]) <= detail::kSinCosReducedMax)) {
              sp[i] = std::sin(ph[i]);
              cp[i] = std::cos(ph[i]);
            }
      } else {
        cp = D{} + robot.cosPhi(k), sp = D{} + robot.sinPhi(k);
      }
      tipStep<Paper>(robot.quarterTurns(k), lg, lh, c, sn, cp, sp, vx, vy, vz);
    }
    detail::storeLanes(res + v * kLanes, vx);
    detail::storeLanes(res + kBlock + v * kLanes, vy);
    detail::storeLanes(res + 2 * kBlock + v * kLanes, vz);
  }
  if (robot.hasBase()) {
    const Eigen::Matrix3d& r = robot.base().linear();
    const Eigen::Vector3d& t = robot.base().translation();
    for (int lane = 0; lane < count; ++lane) {
      const Eigen::Vector3d p(res[lane], res[kBlock + lane], res[2 * kBlock + lane]);
      Eigen::Map<Eigen::Vector3d>(out + lane * out_stride) = r * p + t;
    }
    return;
  }
  for (int lane = 0; lane < count; ++lane) {
    out[lane * out_stride] = res[lane];
    out[lane * out_stride + 1] = res[kBlock + lane];
    out[lane * out_stride + 2] = res[2 * kBlock + lane];
  }
}

template <class D, bool Paper>
ARCIK_INLINE void tipBlocksIn(const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Matrix3X>& tips) {
  constexpr int kBlock = kVectors * static_cast<int>(sizeof(D) / sizeof(double));
  const Eigen::Index n = q.cols();
  for (Eigen::Index first = 0; first < n; first += kBlock) {
    const int count = static_cast<int>(std::min<Eigen::Index>(kBlock, n - first));
    tipBlock<D, Paper>(robot, q.data() + first * q.outerStride(), q.outerStride(), count,
                       tips.data() + first * tips.outerStride(), tips.outerStride());
  }
}

template <class D>
ARCIK_INLINE void tipBlocks(const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Matrix3X>& tips) {
  if (robot.rotation() == kPaper)
    tipBlocksIn<D, true>(robot, q, tips);
  else
    tipBlocksIn<D, false>(robot, q, tips);
}

// The widths the batched FK can run at on this CPU: 2 lanes (SSE2, the x86-64 baseline) always;
// 4 (AVX2) and 8 (AVX-512F) through clones of the kernel chosen at run time (or throughout in a
// build for such a CPU, ARCIK_NATIVE). Every width does the same IEEE operations lane by lane
// (no FMA: this file is compiled with -ffp-contract=off), so all give the scalar FK's bits.
// ARCIK_FK_LANES4 / ARCIK_FK_LANES8: the 4- / 8-lane kernel is built in.
// The clone of tipBlocks at LANES lanes of vector type TYPE, its attributes ATTR (the target ISA
// of a clone chosen at run time; none in a build for that ISA), and the run-time check for ISA.
// On x86-64 with GCC or Clang both wider kernels are built: as plain functions in a build for
// that ISA, as target clones otherwise (ARCIK_FK_TARGET*); haveLanes asks the CPU at run time.
#if defined(__GNUC__) && defined(__x86_64__)
#define ARCIK_FK_LANES8 1
#define ARCIK_FK_LANES4 1
#if defined(__AVX512F__)
#define ARCIK_FK_TARGET8
#else
#define ARCIK_FK_TARGET8 __attribute__((target("avx512f")))
#endif
#if defined(__AVX__)
#define ARCIK_FK_TARGET4
#else
#define ARCIK_FK_TARGET4 __attribute__((target("avx2")))
#endif
ARCIK_FK_TARGET8 void tipBlocks8(const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Matrix3X>& tips) {
  tipBlocks<detail::Double8>(robot, q, tips);
}
ARCIK_FK_TARGET4 void tipBlocks4(const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Matrix3X>& tips) {
  tipBlocks<detail::Double4>(robot, q, tips);
}
bool haveLanes(int lanes) {
#if defined(__AVX__)
  static const bool has4 = true;
#else
  static const bool has4 = __builtin_cpu_supports("avx2");
#endif
  static const bool has8 = __builtin_cpu_supports("avx512f");
  return lanes == 8 ? has8 : lanes == 4 ? has4 : true;
}
#undef ARCIK_FK_TARGET8
#undef ARCIK_FK_TARGET4
#endif

void tipBlocksAt(int lanes, const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Matrix3X>& tips) {
  switch (lanes) {
#if defined(ARCIK_FK_LANES8)
    case 8: tipBlocks8(robot, q, tips); return;
#endif
#if defined(ARCIK_FK_LANES4)
    case 4: tipBlocks4(robot, q, tips); return;
#endif
    case 2: tipBlocks<detail::Double2>(robot, q, tips); return;
    default: throw ParameterError("lanes", std::to_string(lanes) + " lanes are not built into this library");
  }
}

void tipBlocksBest(const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Matrix3X>& tips) {
  tipBlocksAt(batchedFkLanes(), robot, q, tips);
}

}  // namespace

void tipPositions(const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Matrix3X> tips) {
  if (q.rows() != robot.numVariables())
    throw ModelError("configurations: " + std::to_string(q.rows()) + " rows for a robot with " +
                     std::to_string(robot.numVariables()) + " variables");
  if (tips.cols() != q.cols())
    throw ParameterError("tips", "has " + std::to_string(tips.cols()) + " columns for " + std::to_string(q.cols()) +
                                     " configurations");
  tipBlocksBest(robot, q, tips);
}

Matrix3X tipPositions(const Robot& robot, const Eigen::MatrixXd& q) {
  Matrix3X tips(3, q.cols());
  tipPositions(robot, q, tips);
  return tips;
}

int batchedFkLanes() {
#if defined(ARCIK_FK_LANES8)
  if (haveLanes(8)) return 8;
  if (haveLanes(4)) return 4;
#endif
  return 2;
}

namespace detail {

void tipPositionsLanes(const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Matrix3X> tips,
                       int lanes) {
  if (lanes != 2 && lanes != 4 && lanes != 8) throw ParameterError("lanes", "must be 2, 4 or 8");
  if (lanes > batchedFkLanes())
    throw ParameterError("lanes", std::to_string(lanes) + " lanes need a CPU with " + (lanes == 8 ? "AVX-512F" : "AVX2") +
                                      " (see batchedFkLanes)");
  if (q.rows() != robot.numVariables() || tips.cols() != q.cols()) {
    tipPositions(robot, q, tips);  // its errors
    return;
  }
  tipBlocksAt(lanes, robot, q, tips);
}

}  // namespace detail

namespace {

// Section k's end frame in its base frame.
Eigen::Isometry3d sectionTransform(const Robot& robot, const Eigen::VectorXd& q, int k, double t = 1.0) {
  return arcTransform(robot.length(q, k), robot.theta(q, k), robot.phi(q, k), t, robot.rotation());
}

}  // namespace

std::vector<Eigen::Isometry3d> sectionFrames(const Robot& robot, const Eigen::VectorXd& q) {
  checkQ(robot, q);
  std::vector<Eigen::Isometry3d> frames;
  frames.reserve(static_cast<std::size_t>(robot.numSections() + 1));
  Eigen::Isometry3d x = robot.base();
  frames.push_back(x);
  for (int k = 0; k < robot.numSections(); ++k) {
    x = x * sectionTransform(robot, q, k);
    frames.push_back(x);
  }
  return frames;
}

Eigen::Isometry3d tipPose(const Robot& robot, const Eigen::VectorXd& q) {
  // The frames chained as in the Jacobians (tipJacobian): the robot's cached planes, 3 x 3
  // products, no allocation (the hot path of direction and pose goals).
  checkQ(robot, q);
  Eigen::Matrix3d r = robot.base().linear();
  Eigen::Vector3d o = robot.base().translation();
  // The shape values from arcValues, as tipPosition's (no division, no libm call in range).
  for (int k = 0; k < robot.numSections(); ++k) {
    const SectionState st = sectionState(robot, q, k);
    double c, sn, lg, lh;
    arcValues(st.length, st.theta, c, sn, lg, lh);
    o += r * Eigen::Vector3d(lg * st.cp, lg * st.sp, lh);
    r = r * arcRotation(c, sn, st.cp, st.sp, robot.rotation());
  }
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = r;
  x.translation() = o;
  return x;
}

Eigen::Isometry3d backbonePose(const Robot& robot, const Eigen::VectorXd& q, int section, double t) {
  checkQ(robot, q);
  if (section < 0 || section >= robot.numSections())
    throw ParameterError("section", "index " + std::to_string(section) + " outside [0, " +
                                        std::to_string(robot.numSections() - 1) + "]");
  Eigen::Isometry3d x = robot.base();
  for (int k = 0; k < section; ++k) x = x * sectionTransform(robot, q, k);
  return x * sectionTransform(robot, q, section, std::clamp(t, 0.0, 1.0));
}

Eigen::Vector3d backbonePoint(const Robot& robot, const Eigen::VectorXd& q, double s) {
  checkQ(robot, q);
  s = std::clamp(s, 0.0, robot.totalLength(q));
  Eigen::Isometry3d x = robot.base();
  for (int k = 0; k < robot.numSections(); ++k) {
    const double l = robot.length(q, k);
    if (s <= l || k + 1 == robot.numSections()) return (x * sectionTransform(robot, q, k, std::min(1.0, s / l))).translation();
    x = x * sectionTransform(robot, q, k);
    s -= l;
  }
  return x.translation();  // unreachable: the loop returns in its last section
}

Matrix3X backbonePoints(const Robot& robot, const Eigen::VectorXd& q, int samples_per_section) {
  checkQ(robot, q);
  if (samples_per_section < 1)
    throw ParameterError("samples_per_section", "must be >= 1 (got " + std::to_string(samples_per_section) + ")");
  const int n = robot.numSections();
  Matrix3X pts(3, n * samples_per_section + 1);
  Eigen::Isometry3d x = robot.base();
  pts.col(0) = x.translation();
  int col = 1;
  for (int k = 0; k < n; ++k) {
    for (int i = 1; i <= samples_per_section; ++i)
      pts.col(col++) = (x * sectionTransform(robot, q, k, static_cast<double>(i) / samples_per_section)).translation();
    x = x * sectionTransform(robot, q, k);
  }
  return pts;
}

namespace {

// One section's step of the Jacobians' pass from the base (positionJacobianColumns, tipJacobian):
// its end frame from the frame (r, o) at its start, with the shape values of arcValues (no libm
// call in range) and the tip's velocity parts that do not depend on the lever arm.
struct JacobianStep {
  SectionState st;
  double l, c, sn, lg, lh, g, h, dg, dh;
  Eigen::Matrix3d r_next;
  Eigen::Vector3d o_next, axis;

  ARCIK_INLINE JacobianStep(const Robot& robot, const Eigen::VectorXd& q, int k, const Eigen::Matrix3d& r,
                            const Eigen::Vector3d& o, bool paper)
      : st(sectionState(robot, q, k)), l(st.length) {
    arcValues(l, st.theta, c, sn, lg, lh);
    g = lg / l;
    h = lh / l;
    detail::arcDerivatives(st.theta, sn, c, g, h, dg, dh);
    r_next = r * arcRotation(c, sn, st.cp, st.sp, robot.rotation());
    o_next = o + r * Eigen::Vector3d(lg * st.cp, lg * st.sp, lh);
    axis = r * Eigen::Vector3d(paper ? st.sp : -st.sp, st.cp, 0.0);
  }
  // R_{j-1} dp_j/dtheta, R_{j-1} dp_j/dphi, R_{j-1} p_j / l (the length's column), and the
  // plane's angular velocity w = s (z_{j-1} - z_j).
  ARCIK_INLINE Eigen::Vector3d dTheta(const Eigen::Matrix3d& r) const { return r * Eigen::Vector3d(l * dg * st.cp, l * dg * st.sp, l * dh); }
  ARCIK_INLINE Eigen::Vector3d dPhi(const Eigen::Matrix3d& r) const { return r * Eigen::Vector3d(-lg * st.sp, lg * st.cp, 0.0); }
  ARCIK_INLINE Eigen::Vector3d dLength(const Eigen::Matrix3d& r) const { return r * Eigen::Vector3d(g * st.cp, g * st.sp, h); }
  ARCIK_INLINE Eigen::Vector3d planeRate(const Eigen::Matrix3d& r, bool paper) const {
    return paper ? Eigen::Vector3d(r_next.col(2) - r.col(2)) : Eigen::Vector3d(r.col(2) - r_next.col(2));
  }
};

// The position Jacobian's columns (the tip's linear velocity, world frame, per unit rate of each
// variable), section by section from the base, with the lever arms to a known tip:
//   theta_j: v = R_{j-1} dp_j/dtheta + w x (tip - o_j), w = R_{j-1} a_j with a_j the axis of R_j,
//     Rz(phi) e_y = (-sin phi, cos phi, 0), or the paper's u = (sin phi, cos phi, 0);
//   phi_j:   v = R_{j-1} dp_j/dphi + w x (tip - o_j), w = s (z_{j-1} - z_j), from
//     d/dphi Rz(s phi) Ry Rz(-s phi) = s ([e_z] R_j - R_j [e_z]): s = 1, or -1 for the paper's;
//   l_j:     v = R_{j-1} p_j / l_j (the arc scales with its length), w = 0 (R_j is independent of l_j).
void positionJacobianColumns(const Robot& robot, const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Matrix3X& lin) {
  const bool paper = robot.rotation() == kPaper;
  Eigen::Matrix3d r = robot.base().linear();
  Eigen::Vector3d o = robot.base().translation();
  for (int k = 0; k < robot.numSections(); ++k) {
    const JacobianStep a(robot, q, k, r, o, paper);
    const Eigen::Vector3d arm = tip - a.o_next;
    lin.col(robot.thetaIndex(k)) = a.dTheta(r) + a.axis.cross(arm);
    if (const int i = robot.phiIndex(k); i >= 0) lin.col(i) = a.dPhi(r) + a.planeRate(r, paper).cross(arm);
    if (const int i = robot.lengthIndex(k); i >= 0) lin.col(i) = a.dLength(r);
    r = a.r_next;
    o = a.o_next;
  }
}

}  // namespace

void positionJacobian(const Robot& robot, const Eigen::VectorXd& q, Matrix3X& jacobian, Eigen::Vector3d* tip_out) {
  checkQ(robot, q);
  if (jacobian.cols() != robot.numVariables()) jacobian.resize(3, robot.numVariables());
  const Eigen::Vector3d tip = tipPosition(robot, q);
  positionJacobianColumns(robot, q, tip, jacobian);
  if (tip_out) *tip_out = tip;
}

void tipJacobian(const Robot& robot, const Eigen::VectorXd& q, Matrix6X& jacobian, Eigen::Isometry3d* tip_out) {
  // One pass from the base: the frames chained as tipPose's (the same values, the same
  // products, so the returned frame is tipPose's), the columns of positionJacobianColumns with the
  // lever arm split, w x (tip - o_j) = w x tip - w x o_j, the w x tip part added at the end.
  checkQ(robot, q);
  if (jacobian.cols() != robot.numVariables()) jacobian.resize(6, robot.numVariables());
  const bool paper = robot.rotation() == kPaper;
  Eigen::Matrix3d r = robot.base().linear();
  Eigen::Vector3d o = robot.base().translation();
  for (int k = 0; k < robot.numSections(); ++k) {
    const JacobianStep a(robot, q, k, r, o, paper);
    const int ti = robot.thetaIndex(k);
    jacobian.col(ti).head<3>() = a.dTheta(r) - a.axis.cross(a.o_next);
    jacobian.col(ti).tail<3>() = a.axis;
    if (const int i = robot.phiIndex(k); i >= 0) {
      const Eigen::Vector3d dz = a.planeRate(r, paper);
      jacobian.col(i).head<3>() = a.dPhi(r) - dz.cross(a.o_next);
      jacobian.col(i).tail<3>() = dz;
    }
    if (const int i = robot.lengthIndex(k); i >= 0) {
      jacobian.col(i).head<3>() = a.dLength(r);  // p_k / l
      jacobian.col(i).tail<3>().setZero();
    }
    r = a.r_next;
    o = a.o_next;
  }
  for (int j = 0; j < jacobian.cols(); ++j)
    jacobian.col(j).head<3>() += Eigen::Vector3d(jacobian.col(j).tail<3>()).cross(o);
  if (tip_out) {
    tip_out->setIdentity();
    tip_out->linear() = r;
    tip_out->translation() = o;
  }
}

Matrix6X tipJacobian(const Robot& robot, const Eigen::VectorXd& q) {
  Matrix6X j;
  tipJacobian(robot, q, j);
  return j;
}

Matrix3X positionJacobian(const Robot& robot, const Eigen::VectorXd& q) {
  Matrix3X j;
  positionJacobian(robot, q, j);
  return j;
}

}  // namespace arcik
