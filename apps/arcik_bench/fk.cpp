// (1) Tip FK: arcik's fast path and its batched form against a plain chain of Eigen::Matrix4d
// products (the straightforward implementation of paper Eq. 12-14).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "arcik/ik/rng.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "sections.hpp"

namespace arcik::bench {

namespace {

// The plain transcription of paper Eq. 12-14: H = prod_k H_k, H_k = [R_k x_k; 0 1] with
// x_k = (1/kappa) ((1 - cos t) cos phi, (1 - cos t) sin phi, sin t) and R_k = rot(u_k, t), the
// rotation about the bending axis u_k = (-sin phi, cos phi, 0) (= Rz(phi) Ry(t) Rz(-phi)), each
// built with Eigen and libm and multiplied as 4x4 matrices.
Eigen::Vector3d chainTip(const Robot& robot, const double* q) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int k = 0; k < robot.numSections(); ++k) {
    const double th = q[robot.thetaIndex(k)], ph = robot.section(k).phi, l = robot.section(k).length;
    Eigen::Matrix4d h = Eigen::Matrix4d::Identity();
    h.topLeftCorner<3, 3>() = Eigen::AngleAxisd(th, Eigen::Vector3d(-std::sin(ph), std::cos(ph), 0.0)).toRotationMatrix();
    if (th != 0.0) {
      const double r = l / th;  // 1 / kappa
      h.topRightCorner<3, 1>() = r * Eigen::Vector3d((1.0 - std::cos(th)) * std::cos(ph), (1.0 - std::cos(th)) * std::sin(ph), std::sin(th));
    } else {
      h(2, 3) = l;
    }
    t = t * h;
  }
  return t.topRightCorner<3, 1>();
}

// The same chain with each H_k written out entry by entry (closed form of R_k, sin/cos once):
// a hand-tuned 4x4 implementation, for reference.
Eigen::Vector3d tunedChainTip(const Robot& robot, const double* q) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int k = 0; k < robot.numSections(); ++k) {
    const double th = q[robot.thetaIndex(k)], cp = robot.cosPhi(k), sp = robot.sinPhi(k), l = robot.section(k).length;
    const double c = std::cos(th), s = std::sin(th), v = 1.0 - c;
    const double g = th == 0.0 ? 0.0 : l * v / th, h = th == 0.0 ? l : l * s / th;
    Eigen::Matrix4d a;
    a << 1.0 - v * cp * cp, -v * cp * sp, s * cp, g * cp,
        -v * cp * sp, 1.0 - v * sp * sp, s * sp, g * sp,
        -s * cp, -s * sp, c, h,
        0.0, 0.0, 0.0, 1.0;
    t = t * a;
  }
  return t.topRightCorner<3, 1>();
}

}  // namespace

void runForwardKinematics(Context& ctx) {
  const Robot robot = dcmSCdcr();
  const int n = 1000;
  Rng rng(ctx.seed);
  Eigen::MatrixXd q(robot.numVariables(), n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < q.rows(); ++j) q(j, i) = rng.uniform(robot.lowerBounds()[j], robot.upperBounds()[j]);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < n; ++i) qs.emplace_back(q.col(i));
  Matrix3X tips(3, n);

  // Each case runs `calls` tip computations over the same 1000 configurations.
  auto chain = [&](int calls) {
    double sum = 0.0;
    for (int i = 0; i < calls; ++i) sum += chainTip(robot, q.col(i % n).data()).z();
    return sum;
  };
  auto tuned = [&](int calls) {
    double sum = 0.0;
    for (int i = 0; i < calls; ++i) sum += tunedChainTip(robot, q.col(i % n).data()).z();
    return sum;
  };
  auto fast = [&](int calls) {
    double sum = 0.0;
    for (int i = 0; i < calls; ++i) sum += tipPosition(robot, qs[static_cast<std::size_t>(i % n)]).z();
    return sum;
  };
  auto batched = [&](int batch) {
    return [&, batch](int calls) {
      double sum = 0.0;
      for (int done = 0; done < calls; done += batch) {
        const int first = done % (n - batch + 1);
        tipPositions(robot, q.middleCols(first, batch), tips.leftCols(batch));
        sum += tips(2, batch - 1);
      }
      return sum;
    };
  };
  const int samples = ctx.smoke ? 3 : 41, calls = ctx.smoke ? 2000 : 100000;
  const auto m = interleavedMedians({chain, fast, batched(20), batched(1000), tuned}, samples, calls);
  ctx.fk_batched_ns = m[2];

  // Agreement, so the speed is not bought with accuracy.
  double worst = 0.0;
  const Matrix3X all = tipPositions(robot, q);
  for (int i = 0; i < n; ++i)
    worst = std::max({worst, (chainTip(robot, q.col(i).data()) - all.col(i)).norm(),
                      (tunedChainTip(robot, q.col(i).data()) - all.col(i)).norm()});

  emit("## 1. Tip forward kinematics (DCM-S-CDCR, 4 sections)\n\n");
  emit("Median over " + std::to_string(samples) + " interleaved samples of " + std::to_string(calls) +
       " tips each; 1000 uniform random configurations within the bounds. Max distance of the batched tips "
       "from the 4x4 chain: " + fmt("%.2g", worst) + " mm.\n\n");
  Table t({"FK", "time per tip", "speed-up vs 4x4 chain"});
  t.row({"Eigen::Matrix4d chain of Eq. 12-14, AngleAxis and libm (baseline)", duration(m[0]), "1.00x"});
  t.row({"Eigen::Matrix4d chain, entries written out (hand-tuned 4x4)", duration(m[4]), fmt("%.2fx", m[0] / m[4])});
  t.row({"tipPosition (fast path)", duration(m[1]), fmt("%.2fx", m[0] / m[1])});
  t.row({"tipPositions, batch of 20 (a population)", duration(m[2]), fmt("%.2fx", m[0] / m[2])});
  t.row({"tipPositions, batch of 1000", duration(m[3]), fmt("%.2fx", m[0] / m[3])});
  emit(t.markdown() + "\n");
  const char* labels[] = {"4x4 chain (baseline)", "tipPosition", "tipPositions, 20", "tipPositions, 1000",
                          "hand-tuned 4x4"};
  for (int i : {0, 4, 1, 2, 3}) ctx.record["fk"].push_back({{"name", labels[i]}, {"ns_per_tip", m[i]}});
  ctx.target("tip FK >= 4x faster than the 4x4 chain", fmt("%.2fx", m[0] / m[1]), m[0] / m[1] >= 4.0);
  ctx.target("batched FK >= 10x faster per configuration (batch of 20 / of 1000)",
             fmt("%.2fx", m[0] / m[2]) + " / " + fmt("%.2fx", m[0] / m[3]), m[0] / m[2] >= 10.0);
}

}  // namespace arcik::bench
