// The README's first example, linked against arcik::core only: a reach target solved by the
// PSO+LM hybrid to 1e-6 mm.
#include <cstdio>

#include "arcik/ik/problem.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/model/presets.hpp"

int main() {
  const arcik::IkProblem problem(arcik::dcmSCdcr(), Eigen::Vector3d(60, 60, 270));  // mm
  arcik::SolveOptions options;
  options.tolerance_mm = 1e-6;
  const arcik::SolveResult r = arcik::makeSolver("pso_lm")->solve(problem, options);
  std::printf("pso_lm: error %.3g mm, %ld evaluations\n", r.error_mm, static_cast<long>(r.evaluations));
  return r.error_mm <= 1e-6 ? 0 : 1;
}
