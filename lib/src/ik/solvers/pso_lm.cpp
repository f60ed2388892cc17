#include "arcik/ik/solvers/pso_lm.hpp"

#include "arcik/errors.hpp"
#include "arcik/ik/search_context.hpp"
#include "arcik/ik/solver_params.hpp"
#include "ik/solvers/lm_run.hpp"
#include "ik/solvers/param_solver.hpp"
#include "ik/solvers/pso_swarm.hpp"
#include "ik/solvers/restarts.hpp"

namespace arcik {

void PsoLmParams::validate() const { psoLmParameters().validate(*this); }

std::string solverName(const PsoLmParams&) { return "pso_lm"; }

void solverSearch(SearchContext& s, const PsoLmParams& params) {
  detail::Swarm swarm(s, params.pso);
  detail::LevenbergMarquardt lm(s, params.lm);
  detail::Restarts restarts(s, params);
  Eigen::VectorXd q = swarm.globalBest();
  double f = lm.run(q);
  if (!s.converged()) restarts.addMinimum(q);
  swarm.inject(q, f);
  double polished = swarm.globalBestObjective();
  int since_polish = 0;
  // Until the budget is spent, or with stop_at_tolerance until converged (the search then stops
  // by itself; the check spares it the iteration's bookkeeping).
  const bool stop_at_tolerance = s.options().stop_at_tolerance;
  while (!(stop_at_tolerance && s.converged()) && s.nextIteration()) {
    swarm.step();
    if (++since_polish < params.polish_every) continue;
    since_polish = 0;
    // A swarm best that has not improved since the last polish is a local minimum LM already
    // found: restart elsewhere (the swarm has usually collapsed by then, so its other particles
    // sit in the same basin).
    if (swarm.globalBestObjective() < polished)
      q = swarm.globalBest();
    else
      restarts.start(q);
    f = lm.run(q);
    if (!s.converged()) restarts.addMinimum(q);
    swarm.inject(q, f);
    polished = swarm.globalBestObjective();
  }
}

template class ParamSolver<PsoLmParams>;

}  // namespace arcik
