#pragma once
// Particle swarm optimisation: Kennedy & Eberhart 1995 (paper Eq. 9-10) with the inertia weight
// of Shi & Eberhart 1998 and a velocity clamp. Asynchronous updates by default (the global best
// moves as soon as a particle improves it, as in pagmo's pso with the gbest topology), with the
// FK of the swarm computed ahead in batches; `synchronous` gives the batch-per-iteration form.

#include <Eigen/Core>
#include <vector>

#include "arcik/ik/solver.hpp"

namespace arcik {

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct PsoParams {
  double inertia = 0.7298;      // omega; Clerc & Kennedy 2002 constriction equivalent
  double cognitive = 1.49618;   // c1, pull towards the particle's own best (Clerc & Kennedy 2002)
  double social = 1.49618;      // c2, pull towards the swarm's best
  double max_velocity = 0.2;    // |v_j| <= max_velocity * (ub_j - lb_j) (Eberhart & Shi 2000)
  // false: asynchronous, the global best is updated after each particle (Kennedy & Eberhart
  // 1995's loop, pagmo's gbest); true: every particle moves with the previous iteration's bests
  // (smaller errors with the asynchronous form at the same budget, issue 5).
  bool synchronous = false;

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
// step() is one iteration (population evaluations), asynchronous or synchronous as the params say.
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
  void stepSynchronous();
  void stepAsynchronous();
  // The next velocities and positions (Eq. 9-10) of particles first..first+m-1 with the
  // current global best, into vnext_ and xnext_; reads only their own state, their draws and
  // the global best.
  void move(int first, int m);

  Search& s_;
  const PsoParams& p_;
  Eigen::MatrixXd x_, v_, pbest_;
  Eigen::MatrixXd xnext_, vnext_;
  // One iteration's c1 r1 and c2 r2 (Eq. 9), one per particle and dimension, column-major.
  std::vector<double> pulls_, social_pulls_;
  Eigen::VectorXd fx_, fpbest_, gbest_, vmax_;
  double fgbest_;
  int window_;  // particles evaluated ahead at once (asynchronous form)
};

}  // namespace detail
}  // namespace arcik
