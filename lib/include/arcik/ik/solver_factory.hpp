#pragma once
// Solvers by name: makeSolver(name, params) and solverNames() live in the solver registry.
#include "arcik/ik/solver_registry.hpp"
