#include "arcik/ik/solvers/pso_lm.hpp"

#include "arcik/errors.hpp"
#include "arcik/ik/search.hpp"
#include "ik/solvers/pso_swarm.hpp"

namespace arcik {

void PsoLmParams::validate() const {
  pso.validate();
  lm.validate();
  require(polish_every >= 1, "PsoLmParams::polish_every", "must be >= 1");
}

PsoLmSolver::PsoLmSolver(PsoLmParams params) : params_(params) { params_.validate(); }

void PsoLmSolver::search(detail::Search& s) const {
  detail::Swarm swarm(s, params_.pso);
  detail::LevenbergMarquardt lm(s, params_.lm);
  Eigen::VectorXd q = swarm.globalBest();
  swarm.inject(q, lm.run(q));
  double polished = swarm.globalBestObjective();
  int since_polish = 0;
  while (!s.converged() && s.nextIteration()) {
    swarm.step();
    if (++since_polish < params_.polish_every) continue;
    since_polish = 0;
    // A swarm best that has not improved since the last polish is a local minimum LM already
    // found: restart from a uniform random point (the swarm has usually collapsed by then, so
    // its other particles sit in the same basin).
    if (swarm.globalBestObjective() < polished)
      q = swarm.globalBest();
    else
      s.randomPoint(q);
    swarm.inject(q, lm.run(q));
    polished = swarm.globalBestObjective();
  }
}

}  // namespace arcik
