#pragma once
// Collision-free motions of a continuum robot with OMPL's geometric planners: to a
// configuration, to a task-space target (goal states sampled by an arcik IK solver), and
// through a sequence of targets (one trajectory).
//
// A MotionPlanner owns its OMPL SpaceInformation (state space from the robot's bounds, the
// collision validity checker, the geometry-derived motion validator), set up once. plan*() are
// const and may run concurrently: each call builds its own problem definition and planner.
// Reproducibility: arcik's IK goal samples are seeded from the options; OMPL's planners draw
// from OMPL's process-wide RNG (ompl::RNG::setSeed, which takes effect once per process, before
// any planner exists): plan_scene sets it from the scene's seed.

#include <Eigen/Core>
#include <atomic>
#include <memory>
#include <ompl/base/SpaceInformation.h>
#include <string>
#include <vector>

#include "arcik/collision/collision_world.hpp"
#include "arcik/ik/solver.hpp"
#include "arcik/planning/ik_goal.hpp"

namespace arcik {

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct PlannerOptions {
  std::string planner = "rrtconnect";  // any name of plannerNames() (planner_factory.hpp)
  // Per planning query, goal sampling included; > 0. Above kMaxTimeLimitS (about 31.7 years)
  // means no limit: such values are planned with kMaxTimeLimitS (OMPL's clock overflows past).
  double time_limit_s = 5.0;
  static constexpr double kMaxTimeLimitS = 1e9;
  // Stop at the first exact solution (then simplify it). Off: asymptotically optimal planners
  // (rrtstar, bitstar, prm, ...) use the whole time limit to improve their path.
  bool stop_at_first_solution = true;
  bool simplify = true;                // OMPL's PathSimplifier (shortcutting, smoothing)
  double waypoint_spacing_rad = 0.05;  // the returned path is interpolated to at most this step
  // Tube motion (mm) allowed between two collision checks of a motion, and the clearance every
  // state must keep, so checked motions are collision-free in between (validity_checker.hpp).
  double motion_tolerance_mm = 0.5;
  IkGoalOptions goal;                  // task-space goals: tolerance, sample caps, IK budget, seed
  bool lazy_goal = false;              // sample goals in a background thread (LazyIkGoal)
  // Stop request (any thread, or a signal handler): when *stop becomes true, planning, goal
  // sampling, simplification and the IK solves of planThrough end promptly; what is unfinished
  // reports PlanStatus::Interrupted. Not owned; must outlive the planner. nullptr = never.
  const std::atomic<bool>* stop = nullptr;

  void validate() const;
};

enum class PlanStatus {
  Exact,         // a collision-free path ending in the goal region
  Approximate,   // the planner's best path does not reach the goal (see goal_error_mm)
  Timeout,       // nothing found within the time limit
  InvalidStart,  // the start collides or is out of bounds: nothing was planned
  InvalidGoal,   // no valid goal configuration could be found (IK failed or all samples collide)
  Failure,       // anything else OMPL reports
  Interrupted,   // PlannerOptions::stop was set before a path was found
};
const char* toString(PlanStatus status);

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct PlanResult {
  PlanStatus status = PlanStatus::Failure;
  std::vector<Eigen::VectorXd> waypoints;  // joint space, start first
  std::vector<Eigen::Vector3d> tip_path;   // tip position of each waypoint
  double min_clearance_mm = kInfinity;     // re-checked along every segment at the motion step
  double length_rad = 0.0;                 // joint-space length
  double tip_length_mm = 0.0;              // length of the tip polyline
  double goal_error_mm = kInfinity;        // tip error of the last waypoint (task-space goals)
  double planning_time_s = 0.0;
  std::string planner;
  std::string message;
  bool interrupted = false;                // PlannerOptions::stop was set during the query
  bool solved() const { return status == PlanStatus::Exact; }
};

// Choosing among IK solutions along a trajectory (the paper's "additional constraints").
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct ChainOptions {
  // Prefer the collision-free IK solution closest to the previous configuration: warm start
  // from it, add a ClosenessTerm of this weight (mm^2/rad^2), and keep the closest of
  // `candidates` valid solutions. false: independent random IK per target (the paper's
  // experiment 2), for comparison.
  bool closest_to_previous = true;
  double closeness_weight = 1e-3;
  int candidates = 4;
  bool penalize_collisions = true;     // add the collision penalty to every IK solve
  SolveOptions solve;                  // IK budget; seeds derive from solve.seed and the target index

  void validate() const;
};

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct Trajectory {
  bool success = false;                       // every target reached and every segment valid
  std::vector<Eigen::VectorXd> targets_theta; // the chosen IK configuration of each target
  std::vector<Eigen::Vector3d> targets;
  std::vector<double> target_errors_mm;
  std::vector<PlanResult> segments;           // start -> target 0 -> target 1 -> ...
  std::vector<Eigen::VectorXd> waypoints;     // the whole motion, time-ordered
  std::vector<Eigen::Vector3d> tip_path;
  std::vector<double> joint_jumps_rad;        // |theta_k - theta_{k-1}| between consecutive targets
  double min_clearance_mm = kInfinity;
  double ik_time_ms = 0.0, planning_time_s = 0.0;
  std::string message;
  bool interrupted = false;                   // PlannerOptions::stop ended it early
};

// Thread safety: immutable after construction; plan*() may run concurrently, except with
// projection planners (kpiece1, bkpiece1, lbkpiece1, sbl, stride, pdst): docs/thread_safety.md.
class MotionPlanner {
 public:
  // Throws ParameterError for invalid options or a null checker.
  explicit MotionPlanner(std::shared_ptr<const CollisionChecker> checker, PlannerOptions options = {});

  const ompl::base::SpaceInformationPtr& spaceInformation() const { return si_; }
  const CollisionChecker& checker() const { return *checker_; }
  const PlannerOptions& options() const { return options_; }
  double motionStepRad() const { return step_; }
  bool stopRequested() const;              // options().stop is set and true
  double timeLimitS() const;               // options().time_limit_s, at most kMaxTimeLimitS

  // Whether q is valid for planning (in bounds, clearance > motion tolerance).
  bool isValid(const Eigen::VectorXd& q) const;
  // Whether the straight joint-space motion a -> b is valid at the motion step.
  bool checkMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;
  // Minimum signed clearance along the polyline, densely re-checked at the motion step.
  double pathClearance(const std::vector<Eigen::VectorXd>& waypoints) const;

  PlanResult planToConfiguration(const Eigen::VectorXd& start, const Eigen::VectorXd& goal) const;
  // Goal region: tip within options().goal.tolerance_mm of target, sampled with `ik` on
  // `problem` (whose target is `target`; pass a problem with the collision penalty to sample
  // collision-free goals efficiently).
  PlanResult planToTarget(const Eigen::VectorXd& start, const IkProblem& problem, std::shared_ptr<const Solver> ik) const;
  // Any user goal (an OMPL goal built on spaceInformation()).
  PlanResult plan(const Eigen::VectorXd& start, const ompl::base::GoalPtr& goal,
                  const Eigen::Vector3d* target = nullptr) const;

  // Through a sequence of targets: IK per target (ChainOptions), then each consecutive pair
  // joined by the straight motion when it is valid, by a planned motion otherwise.
  Trajectory planThrough(const Eigen::VectorXd& start, const std::vector<Eigen::Vector3d>& targets,
                         std::shared_ptr<const Solver> ik, const ChainOptions& chain = {}) const;

 private:
  PlanResult finishPath(PlanResult r, std::vector<Eigen::VectorXd> waypoints, const Eigen::Vector3d* target) const;

  std::shared_ptr<const CollisionChecker> checker_;
  PlannerOptions options_;
  ompl::base::SpaceInformationPtr si_;
  double step_ = 0.0;
};

}  // namespace arcik
