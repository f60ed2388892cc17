#pragma once
// The pose IK sections' shared pieces: the two robots, the seeded target sets, the goal's
// least-squares form for the peers (the objective arcik's IkProblem minimises, with its analytic
// Jacobian from tipJacobian), the success test and per-method timing records.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "arcik/collision/collision_world.hpp"
#include "arcik/cost/tip_goal.hpp"
#include "arcik/ik/params.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/robot.hpp"
#include "harness.hpp"
#include "peer_runners.hpp"

namespace arcik::bench {

// Success in both pose sections: within these of the goal (a 5-DoF goal: the angle between the
// tip axis and the goal direction; 6-DoF: the rotation angle of R_goal^T R_tip).
constexpr double kPoseToleranceMm = 1e-6;
constexpr double kPoseToleranceRad = 1e-6;

// The DCM-S-CDCR (4 sections of 90 mm, theta in [-2 pi/3, 2 pi/3]) with every bending plane
// free in [-pi, pi]: 8 variables, 6-DoF goals.
std::shared_ptr<const Robot> freePhiDcmSCdcr();
// A CIDGIKc-like robot: 3 extensible sections of 150..550 mm (home 350), free planes in
// [-pi, pi], theta in [-pi/2, pi/2]: 9 variables, 5-DoF goals. `radius` is the tube's (collision).
std::shared_ptr<const Robot> cidgikcLikeRobot(double radius = 0.0);

// The weight of the angle residual, mm/rad, in the peers' objective: the robot's totalLength(),
// the default of TipGoal::angle_weight = 0 (IkProblem::angleWeight). The one place it is set.
double poseAngleWeight(const Robot& robot);

// n goals of `type` (direction or pose) at the tip frames of uniform random configurations
// within the bounds, from Rng(seed).
std::vector<TipGoal> randomPoseGoals(const Robot& robot, GoalType type, int n, std::uint64_t seed);

// Whether q meets the goal within kPoseToleranceMm and kPoseToleranceRad, by the tip frame's FK
// (every method's result is judged by this one test).
bool meetsGoal(const Robot& robot, const TipGoal& goal, const Eigen::VectorXd& q);

// The goal as a bounded least-squares problem for the peers: r = [x_d - x(q); r_a(q)],
// r_a = w (d - z_tip) (direction) or w (R_goal - R_tip) / sqrt(2) column by column (pose), so
// 1/2 ||r||^2 = 1/2 ||x_d - x||^2 + 1/2 w^2 ||orientation residual||^2 with |r_a| = 2 w sin(a/2).
// Jacobian from tipJacobian: dx/dq = J_v, d z/dq = -[z]x J_w. setGoal switches the goal between
// solves (same type).
class GoalLsq {
 public:
  GoalLsq(std::shared_ptr<const Robot> robot, GoalType type);
  const LsqProblem& problem() const { return problem_; }
  void setGoal(const TipGoal& goal) { goal_ = goal; }
  const Robot& robot() const { return *robot_; }

 private:
  void evaluate(const double* x, double* r, double* jacobian);
  bool converged(const double* r) const;

  std::shared_ptr<const Robot> robot_;
  TipGoal goal_;
  double w_ = 1.0;
  LsqProblem problem_;
  Eigen::VectorXd q_;
  Matrix6X j6_;
};

// Throws std::logic_error unless lsq's Jacobian at a random configuration matches central
// differences of its residuals (to 1e-5 of the largest entry): the peers' gradient is right.
void checkGoalJacobian(GoalLsq& lsq, const TipGoal& goal, std::uint64_t seed);

// One method's per-query record.
struct MethodRuns {
  std::string name;
  std::vector<double> times_ns, work;  // per query: wall time, and starts (peers) or evaluations (arcik)
  int successes = 0;
};

// A method solves query i of a target set and says whether it met the goal (meetsGoal);
// `work` receives its starts or evaluations.
using PoseMethod = std::function<bool(std::size_t i, double& work)>;

// Every query by every method, interleaved (query i: method 0, 1, ...), so slow phases of the
// machine hit all methods alike; each call timed on its own.
std::vector<MethodRuns> runInterleaved(const std::vector<std::pair<std::string, PoseMethod>>& methods,
                                       std::size_t queries);

// The table of one target set (success, median, p99, max, median work, ratios to `reference`'s
// median and p99) and its JSON record.
std::string poseTable(const std::vector<MethodRuns>& runs, std::size_t reference, const char* work_label);
nlohmann::json poseRecord(const std::vector<MethodRuns>& runs);

// arcik's side (pose_arcik.cpp): `solver` (makeSolver
// name) with stop_at_tolerance, tolerances kPoseToleranceMm / kPoseToleranceRad, seeds
// batchSeed(seed, i), on the goals.
PoseMethod arcikPoseMethod(const std::string& solver, std::shared_ptr<const Robot> robot,
                           const std::vector<TipGoal>& goals, std::uint64_t seed, const ParamMap& params = {});
// solveCollisionAware with pso_lm and the penalty, the same options, among `obstacles`
// (spheres); success = Success (collision-free and converged) and meetsGoal.
PoseMethod arcikCollisionAwareMethod(std::shared_ptr<const Robot> robot, std::shared_ptr<const CollisionChecker> checker,
                                     const std::vector<TipGoal>& goals, std::uint64_t seed);

}  // namespace arcik::bench
