#pragma once
// The IK problem: reach a tip goal (cost/tip_goal.hpp: a position, paper Eq. 16, optionally with
// the tip's direction or its full rotation) within the robot's bounds (Eq. 18), optionally with
// extra least-squares terms (cost/: collision penalty, closeness to a seed, ...).
//
// Everything is a residual:
//   f(q) = 1/2 ||x_d - x(q)||^2 + 1/2 ||r_a(q)||^2 + sum_t 1/2 ||r_t(q)||^2,
// so metaheuristics minimise f and local methods (Levenberg-Marquardt) work on the stacked
// residual vector [x_d - x(q); r_a(q); r_1(q); ...]. The angle residual r_a (docs/model.md,
// "Goals") is empty for a position goal, w (d - z_tip) for a direction goal and
// w (R_goal - R_tip) / sqrt(2), column by column, for a pose goal: |r_a| = 2 w sin(a / 2) with
// a the angle error, w = angleWeight() mm/rad, smooth everywhere (also at a = 0 and a = pi).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "arcik/cost/position_term.hpp"
#include "arcik/cost/residual_term.hpp"
#include "arcik/cost/tip_goal.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/robot.hpp"

namespace arcik {

// Everything about one candidate, for results and reports.
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct Evaluation {
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  Eigen::Matrix3d tip_rotation = Eigen::Matrix3d::Identity();  // the tip frame's rotation (world)
  double error_mm = 0.0;             // ||x_d - x(q)||
  double angle_error_rad = 0.0;      // angleError(goal, tip_rotation); 0 for a position goal
  double objective = 0.0;            // f(q)
  std::vector<double> term_values;   // 1/2 ||r_t||^2 per term, in IkProblem::terms() order
  bool terms_satisfied = true;
};

// Thread safety: immutable while shared; const members may be called from any number of threads
// (setTarget, setGoal and addTerm need the object to themselves).
class IkProblem {
 public:
  // Throws ModelError / ParameterError for a non-finite target or one beyond +-1e9 mm (or a
  // null robot), and for a goal that TipGoal::validate refuses (naming its field). The robot is
  // shared: problems, checkers and planners built from the same shared_ptr belong to the same
  // robot (solveCollisionAware and MotionPlanner check it by identity); the Robot-value
  // constructors make a robot of their own. A Vector3d target is TipGoal::atPosition(target).
  // A robot with tendon limits (Robot::hasTendonLimits) gets a TendonLimitTerm as its first
  // term, so every solver's converged results respect the limits.
  IkProblem(std::shared_ptr<const Robot> robot, const Eigen::Vector3d& target);
  IkProblem(Robot robot, const Eigen::Vector3d& target);
  IkProblem(std::shared_ptr<const Robot> robot, const TipGoal& goal);
  IkProblem(Robot robot, const TipGoal& goal);

  const Robot& robot() const { return *robot_; }
  const std::shared_ptr<const Robot>& robotPtr() const { return robot_; }
  const TipGoal& goal() const { return goal_; }
  // The goal's position.
  const Eigen::Vector3d& target() const { return goal_.position; }
  // The same problem (the same shared robot, the same terms) for another target position; the
  // goal keeps its type, direction or rotation, and weight.
  IkProblem withTarget(const Eigen::Vector3d& target) const;
  // Moves this problem's target position in place (as withTarget). Throws ParameterError as the
  // constructor.
  void setTarget(const Eigen::Vector3d& target);
  // The same problem (the same shared robot, the same terms) for another goal of any type.
  IkProblem withGoal(const TipGoal& goal) const;
  // Sets this problem's goal in place. Throws ParameterError as the constructor. Workspaces made
  // before for a goal of another type are resized by the calls that use them.
  void setGoal(const TipGoal& goal);
  // The weight w of the angle residual, mm/rad: goal().angle_weight, or when that is 0 the
  // robot's totalLength() (docs/model.md, "Goals"). Used only by direction and pose goals.
  double angleWeight() const { return angle_weight_; }

  void addTerm(std::shared_ptr<const ResidualTerm> term);
  const std::vector<std::shared_ptr<const ResidualTerm>>& terms() const { return terms_; }
  // The goal's residuals: 3 (position), 6 (direction: 3 + 3) or 12 (pose: 3 + 9); the terms'
  // residuals follow them in the stacked vector.
  int goalResiduals() const { return goal_residuals_; }
  // goalResiduals() + the sizes of all terms.
  int numResiduals() const { return num_residuals_; }
  // The angle error of configuration q, rad (angleError(goal(), R_tip(q))); 0 for a position goal.
  double angleError(const Eigen::VectorXd& q) const;

  // Per-thread buffers: create one per thread and pass it to every evaluation.
  // Thread safety: not thread-safe; one object per thread (scratch state).
  struct Workspace {
    std::vector<std::unique_ptr<TermScratch>> scratch;
    Eigen::VectorXd residuals;
    Matrix3X tips;             // batch tip positions; grows to the largest batch, never shrinks
    Eigen::VectorXd column;    // one configuration of a batch, for the terms
    Eigen::VectorXd error_sq;  // ||x_d - x(q)||^2 per column when the caller does not ask
    std::vector<char> analytic;  // per term: whether residualsWithTermJacobians gave its rows
  };
  Workspace makeWorkspace() const;

  // f(q). `position_error_sq` receives ||x_d - x(q)||^2 when given. No allocation.
  double objective(const Eigen::VectorXd& q, Workspace& ws, double* position_error_sq = nullptr) const;
  // f of every column of q (numVariables() rows) into f, and ||x_d - x(q)||^2 into
  // position_error_sq: for a position goal the tips in one batched FK call (tipPositions), for
  // direction and pose goals the tip frames column by column; the terms, when present, column by
  // column. f (and position_error_sq) must have q.cols() entries. No allocation once ws has
  // served a batch at least this large.
  void objectives(const Eigen::Ref<const Eigen::MatrixXd>& q, Workspace& ws, Eigen::Ref<Eigen::VectorXd> f,
                  Eigen::Ref<Eigen::VectorXd> position_error_sq) const;
  void objectives(const Eigen::Ref<const Eigen::MatrixXd>& q, Workspace& ws, Eigen::Ref<Eigen::VectorXd> f) const;
  // The goal part of objectives() alone: the tips of the columns of q into ws.tips (its first
  // q.cols() columns), 1/2 ||x_d - x(q)||^2 + 1/2 ||r_a(q)||^2 into f and ||x_d - x(q)||^2 into
  // position_error_sq; no term is evaluated. No allocation once ws has served this batch size.
  void positionObjectives(const Eigen::Ref<const Eigen::MatrixXd>& q, Workspace& ws, Eigen::Ref<Eigen::VectorXd> f,
                          Eigen::Ref<Eigen::VectorXd> position_error_sq) const;
  // sum_t 1/2 ||r_t(q)||^2 for q whose tip is known (0 without terms); the residuals go to
  // ws.residuals as in residuals().
  double termsObjective(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Workspace& ws) const;
  // The stacked residual vector r(q) (position, angle, terms) into ws.residuals; returns the tip.
  Eigen::Vector3d residuals(const Eigen::VectorXd& q, Workspace& ws) const;
  // residuals() from q's tip frame when the caller has it already (e.g. from tipJacobian): the
  // same values as residuals(q, ws) for tip_frame = tipPose(robot(), q). A position goal reads
  // the translation alone: the same values for a translation equal to tipPosition(robot(), q).
  void residualsAt(const Eigen::VectorXd& q, const Eigen::Isometry3d& tip_frame, Workspace& ws) const;
  // residualsAt(q, tip_frame, ws), with the rows of every term that has an analytic Jacobian
  // (TermScratch::residualsAndJacobian) written to term_jac (numResiduals() - goalResiduals()
  // rows, the terms in order; one column per variable); ws.analytic[t] says which terms did.
  // The other terms' rows are not touched. Returns whether every term did.
  bool residualsWithTermJacobians(const Eigen::VectorXd& q, const Eigen::Isometry3d& tip_frame, Workspace& ws,
                                  Eigen::Ref<Eigen::MatrixXd> term_jac) const;
  // The residuals of term t alone at q (tip: q's tip position) into out (terms()[t]->size()).
  void termResiduals(std::size_t t, const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Workspace& ws,
                     Eigen::Ref<Eigen::VectorXd> out) const;
  Evaluation evaluate(const Eigen::VectorXd& q, Workspace& ws) const;

 private:
  // 1/2 ||x_d - x||^2 + 1/2 ||r_a||^2 of a direction or pose goal at q, from the tip frame;
  // the tip position into `tip`, ||x_d - x||^2 into `e2`.
  double angleGoalObjective(const Eigen::VectorXd& q, Eigen::Vector3d& tip, double& e2) const;
  // The angle residual r_a (goalResiduals() - 3 entries) of the tip rotation `r` into `out`.
  void angleResidual(const Eigen::Matrix3d& r, double* out) const;
  void resolveGoal();  // validates goal_ and sets angle_weight_, goal_residuals_, num_residuals_

  // residuals() that also returns the tip frame's rotation, computed once with the residuals.
  Eigen::Vector3d residualsAndRotation(const Eigen::VectorXd& q, Workspace& ws, Eigen::Matrix3d& rotation) const;
  // The goal's residuals (position, angle) into ws.residuals, sized to numResiduals().
  void goalResidualsAt(const Eigen::Vector3d& tip, const Eigen::Matrix3d& rotation, Workspace& ws) const;
  // residuals() from the tip position and (angle goals only) the tip rotation.
  void residualsAt(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, const Eigen::Matrix3d& rotation,
                   Workspace& ws) const;

  std::shared_ptr<const Robot> robot_;
  TipGoal goal_;
  std::vector<std::shared_ptr<const ResidualTerm>> terms_;
  double angle_weight_ = 0.0;
  int goal_residuals_ = 3;
  int num_residuals_ = 3;
};

}  // namespace arcik
