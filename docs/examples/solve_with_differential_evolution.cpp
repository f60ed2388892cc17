// The example solver of differential_evolution.hpp on the paper's robot and target
// (Djedili et al., section 4): exits 0 when it converges within 0.5 mm.
#include <cstdio>

#include "arcik/ik/problem.hpp"
#include "arcik/model/presets.hpp"
#include "differential_evolution.hpp"

int main() {
  const arcik::IkProblem problem(arcik::dcmSCdcr(), Eigen::Vector3d(60, 60, 270));
  arcik::SolveOptions options;
  options.iterations = 300;
  options.tolerance_mm = 0.5;
  const arcik::SolveResult r = example::DifferentialEvolution().solve(problem, options);
  std::printf("%s\n", r.report().c_str());
  return r.converged() ? 0 : 1;
}
