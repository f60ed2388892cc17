#include "arcik/planning/motion_planner.hpp"

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

#include "arcik/collision/collision_penalty.hpp"
#include "arcik/errors.hpp"
#include "arcik/limits.hpp"
#include "arcik/ik/closeness_term.hpp"
#include "arcik/ik/collision_aware.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/planning/planner_factory.hpp"
#include "arcik/planning/state_space.hpp"
#include "arcik/planning/validity_checker.hpp"
#include "arcik/seed.hpp"

namespace arcik {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

// Why a start configuration cannot be planned from, or "" when it can.
std::string startProblem(const MotionPlanner& mp, const Eigen::VectorXd& q) {
  const Robot& robot = mp.checker().robot();
  if (q.size() != robot.numVariables() || !q.allFinite())
    return "start must have " + std::to_string(robot.numVariables()) + " finite entries";
  const auto names = robot.variableNames();
  for (int i = 0; i < q.size(); ++i)
    if (q[i] < robot.lowerBounds()[i] || q[i] > robot.upperBounds()[i])
      return "start is out of bounds: " + names[static_cast<std::size_t>(i)] +
             fmt(" = %.6g not in [%.6g, %.6g]", q[i], robot.lowerBounds()[i], robot.upperBounds()[i]);
  if (!mp.isValid(q)) {
    auto scratch = mp.checker().makeScratch();
    const ClosestPair c = mp.checker().closestPair(q, scratch);
    std::string what = c.self() ? "itself (capsules " + std::to_string(c.capsule) + " and " +
                                      std::to_string(c.other_capsule) + ")"
                                : mp.checker().world().obstacles()[static_cast<std::size_t>(c.obstacle)].name;
    return "start collides with " + what + fmt(" (clearance %.4g mm, needs > %.4g mm)", c.distance,
                                               mp.options().motion_tolerance_mm);
  }
  return "";
}

}  // namespace

void PlannerOptions::validate() const {
  require(std::isfinite(time_limit_s) && time_limit_s > 0.0, "PlannerOptions::time_limit_s", "must be > 0");
  // Bounded below so that the step counts (distance / spacing) stay within int (arcik/limits.hpp).
  require(std::isfinite(waypoint_spacing_rad) && waypoint_spacing_rad >= kMinWaypointSpacingRad &&
              waypoint_spacing_rad <= kMaxWaypointSpacingRad,
          "PlannerOptions::waypoint_spacing_rad", "must be in [1e-6, 1e3] rad");
  require(std::isfinite(motion_tolerance_mm) && motion_tolerance_mm >= kMinMotionToleranceMm &&
              motion_tolerance_mm <= kMaxMillimetres,
          "PlannerOptions::motion_tolerance_mm", "must be in [1e-6, 1e9] mm");
  goal.validate();
  bool known = false;
  std::string key;
  for (unsigned char c : planner)
    if (c != '_' && c != '-') key += static_cast<char>(std::tolower(c));
  std::string all;
  for (const auto& n : plannerNames()) {
    known = known || n == key;
    all += (all.empty() ? "" : ", ") + n;
  }
  require(known, "PlannerOptions::planner", "unknown planner '" + planner + "'; known planners: " + all);
}

void ChainOptions::validate() const {
  require(std::isfinite(closeness_weight) && closeness_weight > 0.0 && closeness_weight <= kMaxWeight,
          "ChainOptions::closeness_weight", "must be in (0, 1e12]");
  require(candidates >= 1, "ChainOptions::candidates", "must be >= 1");
}

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Exact: return "exact";
    case PlanStatus::Approximate: return "approximate";
    case PlanStatus::Timeout: return "timeout";
    case PlanStatus::InvalidStart: return "invalid_start";
    case PlanStatus::InvalidGoal: return "invalid_goal";
    case PlanStatus::Failure: return "failure";
    case PlanStatus::Interrupted: return "interrupted";
  }
  return "unknown";
}

MotionPlanner::MotionPlanner(std::shared_ptr<const CollisionChecker> checker, PlannerOptions options)
    : checker_(std::move(checker)), options_(std::move(options)) {
  if (!checker_) throw ParameterError("checker", "must not be null");
  options_.validate();
  // Goal sampling solves IK: a stop request ends those solves too.
  if (!options_.goal.solve.stop) options_.goal.solve.stop = options_.stop;
  si_ = std::make_shared<ob::SpaceInformation>(makeStateSpace(checker_->robot()));
  si_->setStateValidityChecker(
      std::make_shared<CollisionValidityChecker>(si_, checker_, options_.motion_tolerance_mm));
  step_ = motionStep(checker_->robot(), options_.motion_tolerance_mm);
  si_->setMotionValidator(std::make_shared<TubeMotionValidator>(si_, step_, options_.stop));
  // OMPL's own interpolation checks (e.g. in the path simplifier) use this fraction.
  si_->setStateValidityCheckingResolution(std::min(0.5, step_ / si_->getMaximumExtent()));
  si_->setup();
}

double MotionPlanner::timeLimitS() const { return std::min(options_.time_limit_s, PlannerOptions::kMaxTimeLimitS); }

bool MotionPlanner::stopRequested() const { return arcik::stopRequested(options_.stop); }

bool MotionPlanner::isValid(const Eigen::VectorXd& q) const {
  return static_cast<const CollisionValidityChecker&>(*si_->getStateValidityChecker()).isValid(q);
}

bool MotionPlanner::checkMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  ob::ScopedState<> sa(si_), sb(si_);
  toState(a, sa.get());
  toState(b, sb.get());
  return isValid(a) && si_->checkMotion(sa.get(), sb.get());
}

double MotionPlanner::pathClearance(const std::vector<Eigen::VectorXd>& waypoints) const {
  auto scratch = checker_->makeScratch();
  double c = kInfinity;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    c = std::min(c, checker_->clearance(waypoints[i], scratch));
    if (i + 1 == waypoints.size()) break;
    const Eigen::VectorXd& a = waypoints[i];
    const Eigen::VectorXd& b = waypoints[i + 1];
    const int n = static_cast<int>(std::ceil((b - a).norm() / step_));
    for (int j = 1; j < n; ++j) c = std::min(c, checker_->clearance(a + (b - a) * (double(j) / n), scratch));
  }
  return c;
}

PlanResult MotionPlanner::finishPath(PlanResult r, std::vector<Eigen::VectorXd> waypoints,
                                     const Eigen::Vector3d* target) const {
  const Robot& robot = checker_->robot();
  r.waypoints = std::move(waypoints);
  r.tip_path.clear();
  r.length_rad = r.tip_length_mm = 0.0;
  for (std::size_t i = 0; i < r.waypoints.size(); ++i) {
    r.tip_path.push_back(tipPosition(robot, r.waypoints[i]));
    if (i > 0) {
      r.length_rad += (r.waypoints[i] - r.waypoints[i - 1]).norm();
      r.tip_length_mm += (r.tip_path[i] - r.tip_path[i - 1]).norm();
    }
  }
  r.min_clearance_mm = pathClearance(r.waypoints);
  if (target && !r.tip_path.empty()) r.goal_error_mm = (r.tip_path.back() - *target).norm();
  return r;
}

PlanResult MotionPlanner::plan(const Eigen::VectorXd& start, const ob::GoalPtr& goal,
                               const Eigen::Vector3d* target) const {
  const auto t0 = Clock::now();
  PlanResult r;
  r.planner = options_.planner;
  if (const std::string why = startProblem(*this, start); !why.empty()) {
    r.status = PlanStatus::InvalidStart;
    r.message = why;
    return r;
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si_);
  ob::ScopedState<> s(si_);
  toState(start, s.get());
  pdef->addStartState(s);
  pdef->setGoal(goal);
  if (options_.stop_at_first_solution) {
    // Asymptotically optimal planners (RRT*, BIT*, ...) hand their path over only when they stop,
    // so the exact-solution condition below never fires for them; they stop by themselves once the
    // objective is satisfied, which any path is under an infinite cost threshold. Without this,
    // RRT* used its whole time limit on every query.
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si_);
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    pdef->setOptimizationObjective(objective);
  }
  ob::PlannerPtr planner = makePlanner(options_.planner, si_);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const double limit_s = timeLimitS();
  if (auto* region = dynamic_cast<IkGoalRegion*>(goal.get()))
    region->setDeadline(t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit_s)));
  ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(limit_s);
  // OMPL evaluates a function condition on every check; a relaxed atomic load is cheap.
  const ob::PlannerTerminationCondition stop_ptc([this] { return stopRequested(); });
  if (options_.stop) ptc = ob::plannerOrTerminationCondition(ptc, stop_ptc);
  if (options_.stop_at_first_solution)
    ptc = ob::plannerOrTerminationCondition(ptc, ob::exactSolnPlannerTerminationCondition(pdef));
  const ob::PlannerStatus status = stopRequested() ? ob::PlannerStatus(ob::PlannerStatus::TIMEOUT) : planner->solve(ptc);
  const auto st = ob::PlannerStatus::StatusType(status);
  r.interrupted = stopRequested();
  if (st == ob::PlannerStatus::EXACT_SOLUTION || st == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
    if (options_.simplify && !stopRequested()) {
      og::PathSimplifier simplifier(si_, goal);
      ob::PlannerTerminationCondition simplify_ptc =
          ob::timedPlannerTerminationCondition(std::max(0.05, 0.25 * limit_s));
      if (options_.stop) simplify_ptc = ob::plannerOrTerminationCondition(simplify_ptc, stop_ptc);
      // atLeastOnce = false: a stop request must not wait for a full simplification pass.
      simplifier.simplify(path, simplify_ptc, !options_.stop);
    }
    // Interpolate every segment to at most waypoint_spacing_rad (OMPL's interpolate(count)
    // spreads a total count over the segments, which does not bound the step).
    std::vector<Eigen::VectorXd> wp;
    const int dim = static_cast<int>(start.size());
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      const Eigen::VectorXd q = toConfiguration(path.getState(static_cast<unsigned int>(i)), dim);
      if (!wp.empty()) {
        const Eigen::VectorXd p = wp.back();
        const int n = static_cast<int>(std::ceil((q - p).norm() / options_.waypoint_spacing_rad));
        for (int j = 1; j < n; ++j) wp.push_back(p + (q - p) * (double(j) / n));
      }
      wp.push_back(q);
    }
    r = finishPath(r, std::move(wp), target);
    // Defensive: a path that ends outside the goal region is never called exact.
    const bool exact = st == ob::PlannerStatus::EXACT_SOLUTION &&
                       (!target || r.goal_error_mm <= options_.goal.tolerance_mm * (1 + 1e-9));
    r.status = exact ? PlanStatus::Exact : PlanStatus::Approximate;
    r.message = exact ? (r.interrupted ? "path found (interrupted: the best path so far)" : "path found")
                      : "approximate path: the goal was not reached";
    if (!exact && target) r.message += fmt(" (tip %.4g mm from the target)", r.goal_error_mm);
    if (!exact && r.interrupted) {
      r.status = PlanStatus::Interrupted;
      r.message = "interrupted; the best path so far does not reach the goal" +
                  (target ? fmt(" (tip %.4g mm from the target)", r.goal_error_mm) : std::string());
    }
  } else if (r.interrupted) {
    r.status = PlanStatus::Interrupted;
    r.message = "interrupted before a path was found";
  } else if (st == ob::PlannerStatus::TIMEOUT) {
    r.status = PlanStatus::Timeout;
    r.message = fmt("no path within the time limit of %.3g s", options_.time_limit_s);
  } else if (st == ob::PlannerStatus::INVALID_GOAL) {
    r.status = PlanStatus::InvalidGoal;
    r.message = "no valid goal configuration";
  } else if (st == ob::PlannerStatus::INVALID_START) {
    r.status = PlanStatus::InvalidStart;
    r.message = "OMPL rejected the start state";
  } else {
    r.status = PlanStatus::Failure;
    r.message = std::string("OMPL: ") + status.asString();
  }
  r.planning_time_s = secondsSince(t0);
  return r;
}

PlanResult MotionPlanner::planToConfiguration(const Eigen::VectorXd& start, const Eigen::VectorXd& goal) const {
  const Robot& robot = checker_->robot();
  robot.checkConfiguration(goal, "goal configuration");
  if (!isValid(goal)) {
    PlanResult r;
    r.planner = options_.planner;
    r.status = PlanStatus::InvalidGoal;
    r.message = robot.withinBounds(goal) ? "the goal configuration collides" : "the goal configuration is out of bounds";
    return r;
  }
  auto g = std::make_shared<ob::GoalState>(si_);
  ob::ScopedState<> s(si_);
  toState(goal, s.get());
  g->setState(s);
  g->setThreshold(1e-9);
  PlanResult r = plan(start, g);
  if (r.status == PlanStatus::Exact && !r.waypoints.empty()) r.waypoints.back() = goal;
  return r;
}

PlanResult MotionPlanner::planToTarget(const Eigen::VectorXd& start, const IkProblem& problem,
                                       std::shared_ptr<const Solver> ik) const {
  ob::GoalPtr goal;
  if (options_.lazy_goal)
    goal = std::make_shared<LazyIkGoal>(si_, ik, problem, options_.goal);
  else
    goal = std::make_shared<IkGoalRegion>(si_, ik, problem, options_.goal);
  PlanResult r = plan(start, goal, &problem.target());
  if (auto* lazy = dynamic_cast<LazyIkGoal*>(goal.get())) lazy->stopSampling();
  if (!r.interrupted &&
      (r.status == PlanStatus::InvalidGoal || (r.status == PlanStatus::Timeout && !goal->as<ob::GoalSampleableRegion>()->canSample()))) {
    // Say why: one more collision-aware solve gives the best residual and clearance.
    SolveOptions o = options_.goal.solve;
    o.seed = options_.goal.seed;
    o.tolerance_mm = options_.goal.tolerance_mm;
    o.time_limit_ms = 1e3 * std::max(0.05, 0.1 * timeLimitS());  // a diagnosis, not another search
    const CollisionAwareResult best = solveCollisionAware(*ik, problem, checker_, o, true);
    r.status = PlanStatus::InvalidGoal;
    r.goal_error_mm = best.ik.error_mm;
    r.message = fmt("no collision-free IK solution within %.4g mm of the target after %.0f attempts", options_.goal.tolerance_mm,
                    options_.goal.max_attempts) +
                fmt(" (best: residual %.4g mm, clearance %.4g mm)", best.ik.error_mm, best.clearance_mm);
  }
  return r;
}

Trajectory MotionPlanner::planThrough(const Eigen::VectorXd& start, const std::vector<Eigen::Vector3d>& targets,
                                      std::shared_ptr<const Solver> ik, const ChainOptions& chain) const {
  chain.validate();
  if (!ik) throw ParameterError("ik", "must not be null");
  const Robot& robot = checker_->robot();
  Trajectory tr;
  tr.targets = targets;
  if (const std::string why = startProblem(*this, start); !why.empty()) {
    tr.message = why;
    return tr;
  }
  auto penalty = std::make_shared<CollisionPenalty>(checker_);
  Eigen::VectorXd prev = start;
  tr.waypoints.push_back(start);
  tr.tip_path.push_back(tipPosition(robot, start));
  for (std::size_t k = 0; k < targets.size(); ++k) {
    if (stopRequested()) {
      tr.interrupted = true;
      tr.message = "interrupted before target " + std::to_string(k);
      return tr;
    }
    // IK: candidates, keep the valid one closest to the previous configuration.
    const auto t_ik = Clock::now();
    std::optional<Eigen::VectorXd> chosen;
    double best_residual = kInfinity;
    for (int c = 0; c < chain.candidates; ++c) {
      IkProblem problem(robot, targets[k]);
      if (chain.penalize_collisions) problem.addTerm(penalty);
      SolveOptions o = chain.solve;
      if (!o.stop) o.stop = options_.stop;
      o.seed = deriveSeed(chain.solve.seed, static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(c));
      o.tolerance_mm = options_.goal.tolerance_mm;
      if (chain.closest_to_previous) {
        problem.addTerm(std::make_shared<ClosenessTerm>(prev, chain.closeness_weight));
        o.initial_guess = prev;
      }
      const SolveResult res = ik->solve(problem, o);
      best_residual = std::min(best_residual, res.error_mm);
      if (!res.converged() || !isValid(res.theta)) continue;
      if (!chosen || (res.theta - prev).norm() < (*chosen - prev).norm()) chosen = res.theta;
      if (!chain.closest_to_previous) break;  // independent IK: the first valid solution
    }
    tr.ik_time_ms += 1e3 * secondsSince(t_ik);
    if (!chosen && stopRequested()) {
      tr.interrupted = true;
      tr.message = "interrupted while solving IK for target " + std::to_string(k);
      return tr;
    }
    if (!chosen) {
      tr.message = "target " + std::to_string(k) +
                   fmt(": no collision-free IK solution within %.4g mm (best residual %.4g mm)",
                       options_.goal.tolerance_mm, best_residual);
      return tr;
    }
    // Motion: straight when valid, planned around obstacles otherwise.
    PlanResult seg;
    if (checkMotion(prev, *chosen)) {
      seg.planner = "straight";
      seg.status = PlanStatus::Exact;
      seg.message = "straight joint-space motion";
      const int n = std::max(1, static_cast<int>(std::ceil((*chosen - prev).norm() / options_.waypoint_spacing_rad)));
      std::vector<Eigen::VectorXd> wp;
      for (int j = 0; j <= n; ++j) wp.push_back(prev + (*chosen - prev) * (double(j) / n));
      seg = finishPath(seg, std::move(wp), &targets[k]);
    } else {
      seg = planToConfiguration(prev, *chosen);
    }
    tr.planning_time_s += seg.planning_time_s;
    tr.segments.push_back(seg);
    if (!seg.solved()) {
      tr.interrupted = seg.interrupted;
      tr.message = "segment to target " + std::to_string(k) + ": " + toString(seg.status) + ": " + seg.message;
      return tr;
    }
    tr.min_clearance_mm = std::min(tr.min_clearance_mm, seg.min_clearance_mm);
    for (std::size_t j = 1; j < seg.waypoints.size(); ++j) {
      tr.waypoints.push_back(seg.waypoints[j]);
      tr.tip_path.push_back(seg.tip_path[j]);
    }
    tr.joint_jumps_rad.push_back((*chosen - prev).norm());
    tr.targets_theta.push_back(*chosen);
    tr.target_errors_mm.push_back((tipPosition(robot, *chosen) - targets[k]).norm());
    prev = *chosen;
  }
  tr.success = true;
  tr.message = "every target reached";
  return tr;
}

}  // namespace arcik
