#pragma once
// The IK problem: reach a tip position (paper Eq. 16) within the robot's bounds (Eq. 18),
// optionally with extra least-squares terms (cost/: collision penalty, closeness to a seed, ...).
//
// Everything is a residual: f(q) = 1/2 ||x_d - x(q)||^2 + sum_t 1/2 ||r_t(q)||^2, so metaheuristics
// minimise f and local methods (Levenberg-Marquardt) work on the stacked residual vector.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "arcik/cost/position_term.hpp"
#include "arcik/cost/residual_term.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/robot.hpp"

namespace arcik {

// Everything about one candidate, for results and reports.
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct Evaluation {
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  double error_mm = 0.0;             // ||x_d - x(q)||
  double objective = 0.0;            // f(q)
  std::vector<double> term_values;   // 1/2 ||r_t||^2 per term, in IkProblem::terms() order
  bool terms_satisfied = true;
};

// Thread safety: immutable while shared; const members may be called from any number of threads
// (setTarget and addTerm need the object to themselves).
class IkProblem {
 public:
  // Throws ModelError / ParameterError for a non-finite target or one beyond +-1e9 mm (or a
  // null robot). The robot is shared: problems, checkers and planners built from the same
  // shared_ptr belong to the same robot (solveCollisionAware and MotionPlanner check it by
  // identity); the Robot-value constructor makes a robot of its own.
  IkProblem(std::shared_ptr<const Robot> robot, const Eigen::Vector3d& target);
  IkProblem(Robot robot, const Eigen::Vector3d& target);

  const Robot& robot() const { return *robot_; }
  const std::shared_ptr<const Robot>& robotPtr() const { return robot_; }
  const Eigen::Vector3d& target() const { return target_; }
  // The same problem (the same shared robot, the same terms) for another target.
  IkProblem withTarget(const Eigen::Vector3d& target) const;
  // Retargets this problem in place. Throws ParameterError as the constructor.
  void setTarget(const Eigen::Vector3d& target);

  void addTerm(std::shared_ptr<const ResidualTerm> term);
  const std::vector<std::shared_ptr<const ResidualTerm>>& terms() const { return terms_; }
  // 3 + the sizes of all terms.
  int numResiduals() const { return num_residuals_; }

  // Per-thread buffers: create one per thread and pass it to every evaluation.
  // Thread safety: not thread-safe; one object per thread (scratch state).
  struct Workspace {
    std::vector<std::unique_ptr<TermScratch>> scratch;
    Eigen::VectorXd residuals;
    Matrix3X tips;             // batch tip positions; grows to the largest batch, never shrinks
    Eigen::VectorXd column;    // one configuration of a batch, for the terms
    Eigen::VectorXd error_sq;  // ||x_d - x(q)||^2 per column when the caller does not ask
  };
  Workspace makeWorkspace() const;

  // f(q). `position_error_sq` receives ||x_d - x(q)||^2 when given. No allocation.
  double objective(const Eigen::VectorXd& q, Workspace& ws, double* position_error_sq = nullptr) const;
  // f of every column of q (numVariables() rows) into f, and ||x_d - x(q)||^2 into
  // position_error_sq: the tips in one batched FK call (tipPositions), the terms, when present,
  // column by column. f (and position_error_sq) must have q.cols() entries. No allocation once
  // ws has served a batch at least this large.
  void objectives(const Eigen::Ref<const Eigen::MatrixXd>& q, Workspace& ws, Eigen::Ref<Eigen::VectorXd> f,
                  Eigen::Ref<Eigen::VectorXd> position_error_sq) const;
  void objectives(const Eigen::Ref<const Eigen::MatrixXd>& q, Workspace& ws, Eigen::Ref<Eigen::VectorXd> f) const;
  // The position part of objectives() alone: the tips of the columns of q into ws.tips (its
  // first q.cols() columns), 1/2 ||x_d - x(q)||^2 into f and ||x_d - x(q)||^2 into
  // position_error_sq; no term is evaluated. No allocation once ws has served this batch size.
  void positionObjectives(const Eigen::Ref<const Eigen::MatrixXd>& q, Workspace& ws, Eigen::Ref<Eigen::VectorXd> f,
                          Eigen::Ref<Eigen::VectorXd> position_error_sq) const;
  // sum_t 1/2 ||r_t(q)||^2 for q whose tip is known (0 without terms); the residuals go to
  // ws.residuals as in residuals().
  double termsObjective(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Workspace& ws) const;
  // The stacked residual vector r(q) (position first) into ws.residuals; returns the tip.
  Eigen::Vector3d residuals(const Eigen::VectorXd& q, Workspace& ws) const;
  Evaluation evaluate(const Eigen::VectorXd& q, Workspace& ws) const;

 private:
  std::shared_ptr<const Robot> robot_;
  Eigen::Vector3d target_;
  std::vector<std::shared_ptr<const ResidualTerm>> terms_;
  int num_residuals_ = 3;
};

}  // namespace arcik
