#pragma once
// Solvers by name, for scene files and command lines.
// Thread safety: reentrant; every call returns a new solver.

#include <memory>
#include <string>
#include <vector>

#include "arcik/ik/solver.hpp"

namespace arcik {

// A solver with default parameters (case-insensitive): the paper's five "abc", "aco", "ba",
// "ga", "pso", and "lm" (multi-start Levenberg-Marquardt) and "pso_lm" (the hybrid default).
// Throws ParameterError("solver", ...) listing the known names.
std::unique_ptr<Solver> makeSolver(const std::string& name);
std::vector<std::string> solverNames();

}  // namespace arcik
