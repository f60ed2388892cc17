#pragma once
// Particle swarm optimisation: Kennedy & Eberhart 1995 (paper Eq. 9-10) with the inertia weight
// of Shi & Eberhart 1998 and a velocity clamp. Synchronous updates (the global best changes
// between iterations, not within one), so a whole swarm is evaluated in one batched FK call.

#include <Eigen/Core>

#include "arcik/ik/solver.hpp"

namespace arcik {

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct PsoParams {
  double inertia = 0.7298;      // omega; Clerc & Kennedy 2002 constriction equivalent
  double cognitive = 1.49618;   // c1, pull towards the particle's own best (Clerc & Kennedy 2002)
  double social = 1.49618;      // c2, pull towards the swarm's best
  double max_velocity = 0.2;    // |v_j| <= max_velocity * (ub_j - lb_j) (Eberhart & Shi 2000)

  void validate() const;
};

// Thread safety: immutable after construction; const members may be called from any number of threads.
class PsoSolver final : public Solver {
 public:
  explicit PsoSolver(PsoParams params = {});
  std::string name() const override { return "pso"; }
  const PsoParams& params() const { return params_; }

 protected:
  void search(detail::Search& s) const override;

 private:
  PsoParams params_;
};

namespace detail {

// The swarm itself, so hybrids reuse it: the constructor initialises (population evaluations),
// step() is one iteration (population evaluations). Synchronous: all particles move with the
// bests of the previous iteration, then the swarm is evaluated as one batch.
// Thread safety: not thread-safe; one object per solve call (scratch state).
class Swarm {
 public:
  Swarm(Search& s, const PsoParams& params);
  void step();
  // Hands a point found elsewhere (a local polish) to the swarm: it becomes the personal best
  // and position of the particle with the worst personal best.
  void inject(const Eigen::VectorXd& q, double f);
  int size() const { return static_cast<int>(fpbest_.size()); }
  const Eigen::VectorXd& globalBest() const { return gbest_; }
  double globalBestObjective() const { return fgbest_; }
  Eigen::VectorXd personalBest(int i) const { return pbest_.col(i); }

 private:
  Search& s_;
  const PsoParams& p_;
  Eigen::MatrixXd x_, v_, pbest_;
  Eigen::VectorXd fx_, fpbest_, gbest_, vmax_;
  double fgbest_;
};

}  // namespace detail
}  // namespace arcik
