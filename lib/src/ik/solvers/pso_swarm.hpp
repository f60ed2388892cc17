#pragma once
// The PSO swarm (internal), so the hybrid pso_lm reuses it: the constructor initialises
// (population evaluations), step() is one iteration (population evaluations), asynchronous or
// synchronous as the params say.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "arcik/ik/search_context.hpp"
#include "arcik/ik/solvers/pso.hpp"
#include "ik/kernels/evaluation_window.hpp"

namespace arcik::detail {

// Thread safety: not thread-safe; one object per solve call (scratch state).
class Swarm {
 public:
  Swarm(SearchContext& s, const PsoParams& params);
  void step();
  // Hands a point found elsewhere (a local polish) to the swarm: it becomes the personal best
  // and position of the particle with the worst personal best.
  void inject(const Eigen::VectorXd& q, double f);
  int size() const { return static_cast<int>(fpbest_.size()); }
  const Eigen::VectorXd& globalBest() const { return gbest_; }
  double globalBestObjective() const { return fgbest_; }
  Eigen::VectorXd personalBest(int i) const { return pbest_.col(i); }

 private:
  // The personal and global bests after particle i reached xnext_(i) with objective f; returns
  // whether the global best moved.
  bool update(int i, double f);

  SearchContext& s_;
  const PsoParams& p_;
  Eigen::MatrixXd x_, v_, pbest_;
  Eigen::MatrixXd xnext_, vnext_;
  // One iteration's c1 r1 and c2 r2 (Eq. 9), one per particle and dimension, column-major.
  std::vector<double> pulls_, social_pulls_;
  Eigen::VectorXd fx_, fpbest_, gbest_, vmax_;
  double fgbest_;
  kernels::EvaluationWindow window_;  // the asynchronous form's look-ahead
  std::uint32_t gbest_moved_ = ~0u;   // the window stamp of the global best's last move
};

}  // namespace arcik::detail
