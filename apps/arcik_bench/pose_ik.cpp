// (7) Goals of 3, 5 and 6 DoF: 10,000 random reachable position goals (the DCM-S-CDCR, 4
// variables), 6-DoF goals (the DCM-S-CDCR with free bending planes, 8 variables) and 5-DoF goals
// (a CIDGIKc-like robot: 3 extensible sections, 9 variables), success within 1e-6 mm and 1e-6
// rad; arcik's solvers pso_lm and lm beside
// NLopt's LD_LBFGS and Ceres' trust region, both multi-start, on the same goals in the same run.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "arcik/ik/batch.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/model/presets.hpp"
#include "pose_ik.hpp"
#include "sections.hpp"

namespace arcik::bench {

std::shared_ptr<const Robot> freePhiDcmSCdcr() {
  std::vector<Section> sections = dcmSCdcr().sections();
  for (auto& s : sections) {
    s.phi_free = true;
    s.phi = 0.0;  // unused once the plane is a variable (validateSection)
  }
  return std::make_shared<const Robot>(sections, "dcm_s_cdcr_free_phi");
}

std::shared_ptr<const Robot> cidgikcLikeRobot(double radius) {
  Section s;
  s.length = 350.0;
  s.length_free = true;
  s.length_min = 150.0;
  s.length_max = 550.0;
  s.phi_free = true;
  s.phi = 0.0;
  s.theta_min = -kPi / 2;
  s.theta_max = kPi / 2;
  s.radius = radius;
  return std::make_shared<const Robot>(std::vector<Section>(3, s), "cidgikc_like");
}

double poseAngleWeight(const Robot& robot) { return robot.totalLength(); }

std::vector<TipGoal> randomPoseGoals(const Robot& robot, GoalType type, int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<TipGoal> goals;
  goals.reserve(static_cast<std::size_t>(n));
  Eigen::VectorXd q(robot.numVariables());
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < q.size(); ++j) q[j] = rng.uniform(robot.lowerBounds()[j], robot.upperBounds()[j]);
    const Eigen::Isometry3d tip = tipPose(robot, q);
    goals.push_back(type == GoalType::pose        ? TipGoal::atPose(tip)
                    : type == GoalType::direction ? TipGoal::withDirection(tip.translation(), tip.linear().col(2))
                                                  : TipGoal::atPosition(tip.translation()));
  }
  return goals;
}

bool meetsGoal(const Robot& robot, const TipGoal& goal, const Eigen::VectorXd& q) {
  const Eigen::Isometry3d tip = tipPose(robot, q);
  return (goal.position - tip.translation()).norm() <= kPoseToleranceMm &&
         angleError(goal, tip.linear()) <= kPoseToleranceRad;
}

GoalLsq::GoalLsq(std::shared_ptr<const Robot> robot, GoalType type)
    : robot_(std::move(robot)), w_(poseAngleWeight(*robot_)), q_(robot_->numVariables()) {
  goal_.type = type;
  problem_.variables = robot_->numVariables();
  problem_.residuals = type == GoalType::pose ? 12 : type == GoalType::direction ? 6 : 3;
  problem_.lower.assign(robot_->lowerBounds().data(), robot_->lowerBounds().data() + problem_.variables);
  problem_.upper.assign(robot_->upperBounds().data(), robot_->upperBounds().data() + problem_.variables);
  problem_.evaluate = [this](const double* x, double* r, double* jacobian) { evaluate(x, r, jacobian); };
  problem_.converged = [this](const double* r) { return converged(r); };
}

void GoalLsq::evaluate(const double* x, double* r, double* jacobian) {
  const int n = problem_.variables;
  for (int j = 0; j < n; ++j) q_[j] = x[j];
  Eigen::Isometry3d tip;
  if (jacobian)
    tipJacobian(*robot_, q_, j6_, &tip);
  else
    tip = tipPose(*robot_, q_);
  const Eigen::Matrix3d& rot = tip.linear();
  Eigen::Map<Eigen::Vector3d> position_residual(r);
  position_residual = goal_.position - tip.translation();
  // Columns c of the goal and tip rotations in the angle residual: the z axis (direction) or all
  // three (pose), each scaled by k; d(rot_c)/dq_j = J_w,j x rot_c.
  const int first = goal_.type == GoalType::pose ? 0 : 2;
  const double k = goal_.type == GoalType::pose ? w_ / std::sqrt(2.0) : w_;
  for (int c = first, row = 3; c < 3 && goal_.type != GoalType::position; ++c, row += 3) {
    const Eigen::Vector3d g = goal_.type == GoalType::pose ? Eigen::Vector3d(goal_.rotation.col(c)) : goal_.direction;
    Eigen::Map<Eigen::Vector3d> angle_residual(r + row);
    angle_residual = k * (g - rot.col(c));
  }
  if (!jacobian) return;
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac(jacobian, problem_.residuals, n);
  jac.topRows<3>() = -j6_.topRows<3>();
  for (int c = first, row = 3; c < 3 && goal_.type != GoalType::position; ++c, row += 3)
    for (int j = 0; j < n; ++j)
      jac.block<3, 1>(row, j) = k * rot.col(c).cross(j6_.block<3, 1>(3, j));
}

bool GoalLsq::converged(const double* r) const {
  if (Eigen::Map<const Eigen::Vector3d>(r).norm() > kPoseToleranceMm) return false;
  // |r_a| = 2 w sin(a/2), a the angle error.
  const double chord = Eigen::Map<const Eigen::VectorXd>(r + 3, problem_.residuals - 3).norm() / w_;
  return 2.0 * std::asin(std::min(1.0, 0.5 * chord)) <= kPoseToleranceRad;
}

void checkGoalJacobian(GoalLsq& lsq, const TipGoal& goal, std::uint64_t seed) {
  lsq.setGoal(goal);
  const LsqProblem& p = lsq.problem();
  const auto n = static_cast<std::size_t>(p.variables), m = static_cast<std::size_t>(p.residuals);
  Rng rng(seed);
  std::vector<double> x(n), r(m), jacobian(m * n), rp(m), rm(m);
  for (std::size_t j = 0; j < n; ++j) x[j] = rng.uniform(p.lower[j], p.upper[j]);
  p.evaluate(x.data(), r.data(), jacobian.data());
  double worst = 0.0, scale = 1.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j])), xj = x[j];
    x[j] = xj + h;
    p.evaluate(x.data(), rp.data(), nullptr);
    x[j] = xj - h;
    p.evaluate(x.data(), rm.data(), nullptr);
    x[j] = xj;
    for (std::size_t i = 0; i < m; ++i) {
      worst = std::max(worst, std::abs((rp[i] - rm[i]) / (2 * h) - jacobian[i * n + j]));
      scale = std::max(scale, std::abs(jacobian[i * n + j]));
    }
  }
  if (worst > 1e-5 * scale)
    throw std::logic_error("arcik_bench: the peers' goal Jacobian differs from central differences by " +
                           fmt("%.3g", worst));
}

std::vector<MethodRuns> runInterleaved(const std::vector<std::pair<std::string, PoseMethod>>& methods,
                                       std::size_t queries) {
  std::vector<MethodRuns> runs(methods.size());
  for (std::size_t m = 0; m < methods.size(); ++m) runs[m].name = methods[m].first;
  // The order is a new random permutation for every query (seeded: the same order in every
  // run): the method run right after another's has its code and data warm in the caches, the
  // one after a peer's has not. A rotation would share the first place alike but keep each
  // method's predecessor (in one run the first-listed arcik method, always after Ceres, took
  // 3-7 % longer at the median than the same code listed after arcik lm).
  std::vector<std::size_t> order(methods.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  Rng shuffle(0x5eed);
  for (std::size_t i = 0; i < queries; ++i) {
    for (std::size_t k = order.size(); k > 1; --k)
      std::swap(order[k - 1], order[static_cast<std::size_t>(shuffle.index(static_cast<int>(k)))]);
    for (std::size_t k = 0; k < methods.size(); ++k) {
      const std::size_t m = order[k];
      double work = 0.0;
      const double t0 = nowNs();
      const bool ok = methods[m].second(i, work);
      runs[m].times_ns.push_back(nowNs() - t0);
      runs[m].work.push_back(work);
      runs[m].successes += ok ? 1 : 0;
    }
  }
  return runs;
}

std::string poseTable(const std::vector<MethodRuns>& runs, std::size_t reference, const char* work_label) {
  const MethodRuns& ref = runs.at(reference);
  Table t({"method", "within 1e-6 mm and 1e-6 rad", "median", "p99", "max", work_label,
           "median / " + ref.name, "p99 / " + ref.name});
  for (const auto& r : runs) {
    const double n = static_cast<double>(r.times_ns.size());
    t.row({r.name, fmt("%.2f %%", 100.0 * r.successes / n), duration(median(r.times_ns)),
           duration(percentile(r.times_ns, 99)), duration(percentile(r.times_ns, 100)), fmt("%.0f", median(r.work)),
           fmt("%.3f", median(r.times_ns) / median(ref.times_ns)),
           fmt("%.3f", percentile(r.times_ns, 99) / percentile(ref.times_ns, 99))});
  }
  return t.markdown();
}

namespace {
// The k-quantiles (i + 1/2) / k, i = 0..k-1, and the maximum last (k + 1 values): enough for a
// distribution figure (scripts/plot_tails.py) without every sample.
std::vector<double> quantiles(std::vector<double> v, int k) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  if (v.empty()) return out;
  for (int i = 0; i < k; ++i) {
    const auto at = static_cast<std::size_t>((i + 0.5) / k * static_cast<double>(v.size()));
    out.push_back(v[std::min(at, v.size() - 1)]);
  }
  out.push_back(v.back());
  return out;
}
}  // namespace

nlohmann::json poseRecord(const std::vector<MethodRuns>& runs) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : runs)
    out.push_back({{"method", r.name},
                   {"queries", r.times_ns.size()},
                   {"success_rate", static_cast<double>(r.successes) / static_cast<double>(r.times_ns.size())},
                   {"median_time_ns", median(r.times_ns)},
                   {"p99_time_ns", percentile(r.times_ns, 99)},
                   {"max_time_ns", percentile(r.times_ns, 100)},
                   {"median_work", median(r.work)},
                   {"quantiles_ns", quantiles(r.times_ns, 1000)}});
  return out;
}

namespace {

// The peers' multi-start budget: starts per query, and per start NLopt's evaluations or Ceres'
// iterations.
constexpr int kMaxStarts = 20;
constexpr int kNloptEvaluations = 300;
constexpr int kCeresIterations = 100;

// Starts uniform within the bounds from Rng(seed) until a local run meets the goal (meetsGoal,
// judged apart from the runner's own stop test) or kMaxStarts were tried; work = starts used.
template <class Local>
PoseMethod multiStart(std::shared_ptr<GoalLsq> lsq, std::shared_ptr<Local> local, const std::vector<TipGoal>* goals,
                      std::uint64_t seed) {
  return [lsq, local, goals, seed, x = std::vector<double>(), q = Eigen::VectorXd()](std::size_t i,
                                                                                   double& work) mutable {
    const TipGoal& goal = (*goals)[i];
    lsq->setGoal(goal);
    const LsqProblem& p = lsq->problem();
    x.resize(static_cast<std::size_t>(p.variables));
    q.resize(p.variables);
    Rng rng(batchSeed(seed, i));
    for (int start = 1; start <= kMaxStarts; ++start) {
      for (std::size_t j = 0; j < x.size(); ++j) x[j] = rng.uniform(p.lower[j], p.upper[j]);
      local->run(x);
      for (int j = 0; j < p.variables; ++j) q[j] = x[static_cast<std::size_t>(j)];
      if (meetsGoal(lsq->robot(), goal, q)) {
        work = start;
        return true;
      }
    }
    work = kMaxStarts;
    return false;
  };
}

struct PoseSet {
  const char* title;
  const char* robot_text;
  std::shared_ptr<const Robot> robot;
  GoalType type;
  std::uint64_t seed;
  const char* record_key;
  const char* target_name;
};

void runPoseSet(Context& ctx, const PoseSet& set) {
  const int n = ctx.smoke ? 50 : 10000;
  const auto goals = randomPoseGoals(*set.robot, set.type, n, set.seed);
  {
    GoalLsq lsq(set.robot, set.type);
    checkGoalJacobian(lsq, goals.front(), set.seed + 1);
  }
  std::vector<std::pair<std::string, PoseMethod>> methods;
  methods.emplace_back("arcik pso_lm", arcikPoseMethod("pso_lm", set.robot, goals, ctx.seed));
  methods.emplace_back("arcik lm", arcikPoseMethod("lm", set.robot, goals, ctx.seed));
  // pso_lm as it was before its restarts polished the best of a sample (docs/solvers.md,
  // "Restarts"): every restart from one uniform point.
  methods.emplace_back("arcik pso_lm, uniform restarts",
                       arcikPoseMethod("pso_lm", set.robot, goals, ctx.seed, {{"restart_samples", 1}}));
  // Both peers draw the same starts (seeds batchSeed(seed + 1, i)).
  std::size_t reference = 0;
#ifdef ARCIK_BENCH_HAVE_NLOPT
  {
    auto lsq = std::make_shared<GoalLsq>(set.robot, set.type);
    auto local = std::make_shared<NloptLbfgs>(lsq->problem(), LocalSettings{kNloptEvaluations});
    reference = methods.size();
    methods.emplace_back("NLopt LD_LBFGS", multiStart(lsq, local, &goals, ctx.seed + 1));
  }
#endif
#ifdef ARCIK_BENCH_HAVE_CERES
  {
    auto lsq = std::make_shared<GoalLsq>(set.robot, set.type);
    auto local = std::make_shared<CeresTrustRegion>(lsq->problem(), LocalSettings{kCeresIterations});
    methods.emplace_back("Ceres LM", multiStart(lsq, local, &goals, ctx.seed + 1));
  }
#endif
  emit(std::string("### ") + set.title + "\n\n" + set.robot_text + " " + std::to_string(n) +
       " goals: the tip frames of uniform random configurations within the bounds (seed " + std::to_string(set.seed) +
       "); angle weight w = " + fmt("%.0f", poseAngleWeight(*set.robot)) + " mm/rad (the robot's totalLength()).\n\n");
  const auto runs = runInterleaved(methods, goals.size());
  emit(poseTable(runs, reference, "median evaluations (arcik) / starts (peers)") + "\n");
  ctx.record[set.record_key] = poseRecord(runs);
  const MethodRuns& a = runs.front();
  const double rate = static_cast<double>(a.successes) / n, tm = median(a.times_ns), t99 = percentile(a.times_ns, 99);
  const std::string what = std::string(set.target_name) + ", pso_lm: ";
  ctx.target(what + ">= 99.9% within 1e-6 mm and 1e-6 rad", fmt("%.2f %%", 100.0 * rate), rate >= 0.999);
  ctx.target(what + "median <= 20 us", duration(tm), tm <= 20e3);
  ctx.target(what + "p99 <= 200 us", duration(t99), t99 <= 200e3);
  const double t_max = percentile(a.times_ns, 100);
  ctx.target(what + "max <= 1 ms", duration(t_max), t_max <= 1e6);
  if (reference != 0) {
    const MethodRuns& nl = runs[reference];
    const double m_ratio = median(nl.times_ns) / tm, p_ratio = percentile(nl.times_ns, 99) / t99;
    ctx.target(what + "faster than NLopt LD_LBFGS multi-start at median and p99",
               fmt("%.1fx", m_ratio) + " (median), " + fmt("%.1fx", p_ratio) + " (p99)", m_ratio > 1.0 && p_ratio > 1.0);
    ctx.target(what + "median <= 0.33x and p99 <= 0.5x NLopt LD_LBFGS's",
               fmt("%.3f", 1.0 / m_ratio) + " (median), " + fmt("%.3f", 1.0 / p_ratio) + " (p99)",
               1.0 / m_ratio <= 0.33 && 1.0 / p_ratio <= 0.5);
  }
}

}  // namespace

void runPoseIk(Context& ctx) {
  emit("## 7. Goals of 3, 5 and 6 DoF (position, direction, pose)\n\n");
  std::string versions;
#ifdef ARCIK_BENCH_HAVE_NLOPT
  versions += "NLopt " + nloptVersion() + "; ";
#endif
#ifdef ARCIK_BENCH_HAVE_CERES
  versions += "Ceres " + ceresVersion() + "; ";
#endif
  emit("Success: within 1e-6 mm and 1e-6 rad of the goal, checked by the tip frame's FK for every method. "
       "Every method minimises 1/2 |x_d - x|^2 + 1/2 |r_a|^2 with r_a = w (d - z_tip) (5-DoF) or "
       "w (R_goal - R_tip) / sqrt(2) (6-DoF), |r_a| = 2 w sin(a/2). "
       "arcik: stop_at_tolerance, default options otherwise, seeds batchSeed(seed, i). "
       "Peers (analytic Jacobian from arcik::tipJacobian, stopped at the first point within both tolerances): "
       "starts uniform within the bounds until one succeeds, at most " + std::to_string(kMaxStarts) +
       " per goal; NLopt LD_LBFGS (bounded L-BFGS) at most " + std::to_string(kNloptEvaluations) +
       " evaluations per start, Ceres Levenberg-Marquardt (dense QR, bounds as parameter bounds) at most " +
       std::to_string(kCeresIterations) + " iterations per start. Methods interleaved goal by goal; each "
       "query timed on its own, failures included (their whole budget). " + versions +
       "ratios are time / the reference method's time in this run.\n\n");
  runPoseSet(ctx, {"Position goals, DCM-S-CDCR",
                   "The DCM-S-CDCR (the paper's robot: 4 sections of 90 mm, planes 0, pi/2, 0, pi/2, theta in "
                   "[-2 pi/3, 2 pi/3], 4 variables); the goal is the tip position.",
                   std::make_shared<const Robot>(dcmSCdcr()), GoalType::position, batchSeed(ctx.seed, 3), "pose_position",
                   "position goals"});
  runPoseSet(ctx, {"6-DoF goals, DCM-S-CDCR with free bending planes",
                   "The DCM-S-CDCR's 4 sections of 90 mm, theta in [-2 pi/3, 2 pi/3], every phi free in [-pi, pi] "
                   "(8 variables).",
                   freePhiDcmSCdcr(), GoalType::pose, batchSeed(ctx.seed, 6), "pose_6dof", "6-DoF goals"});
  runPoseSet(ctx, {"5-DoF goals, CIDGIKc-like extensible robot",
                   "3 extensible sections of 150..550 mm, theta in [-pi/2, pi/2], phi free in [-pi, pi] "
                   "(9 variables); the goal is the tip position and the tip's z axis.",
                   cidgikcLikeRobot(), GoalType::direction, batchSeed(ctx.seed, 5), "pose_5dof", "5-DoF goals"});
}

}  // namespace arcik::bench
