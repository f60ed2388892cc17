#pragma once
// Solvers by name: one process-wide registry from a name (or alias) to a factory that builds the
// solver from a parameter map, with each solver's parameter descriptions (arcik/ik/params.hpp).
// Scenes (`solver: {name: abc, params: {limit: 50}}`), the programs' `--solver` / `--param` and
// docs/solvers.md all read it. The built-in solvers are registered on first use; a program adds
// its own with registerSolver (docs/solvers.md, "Adding a solver").
//
// Thread safety: every function may be called from any thread (a mutex guards the table).
// Register third-party solvers at start-up, before any solving, scene loading or listing: a
// name registered while other threads look names up is seen by some lookups and not others.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "arcik/ik/params.hpp"
#include "arcik/ik/solver.hpp"

namespace arcik {

// Builds a solver from parameter values (names as in SolverInfo::params; missing ones keep
// their defaults). Throws ParameterError(<parameter name>, ...) for a bad value.
using SolverFactory = std::function<std::unique_ptr<Solver>(const ParamMap& params)>;

// A registered solver, as listed.
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct SolverInfo {
  std::string name;                  // lower case: letters, digits, '_'; what Solver::name() returns
  std::vector<std::string> aliases;  // other names for it ("bat" for "ba")
  std::string summary;               // one line: the algorithm and its reference
  std::vector<ParamInfo> params;     // its parameters, in order
};

// Adds a solver. Throws ParameterError("solver", ...) when the name or an alias is empty, not
// lower case letters, digits and '_', or already names a solver; or when `factory` is empty.
void registerSolver(SolverInfo info, SolverFactory factory);

// The same, from a parameter description and a function building the solver from its
// parameter struct: registerSolver<MyParams>({"my", {}, "my search (Smith 2001)"}, myParams(),
//     [](const MyParams& p) { return std::make_unique<MySolver>(p); });
// info.params is filled from the description.
template <class P, class Make>
void registerSolver(SolverInfo info, const ParamDescription<P>& params, Make make) {
  info.params = params.params();
  registerSolver(std::move(info), [params, make](const ParamMap& values) -> std::unique_ptr<Solver> {
    return make(params.make(values));
  });
}

// A new solver of that name or alias (case-insensitive) with `params` set. Throws
// ParameterError("solver", ...) for an unknown name (listing the known ones, with a
// did-you-mean), ParameterError(<parameter>, ...) for an unknown parameter of that solver (with a
// did-you-mean) or a bad value.
std::unique_ptr<Solver> makeSolver(const std::string& name, const ParamMap& params = {});

// The canonical names, in registration order (built-ins: abc, aco, ba, ga, pso, lm, pso_lm).
std::vector<std::string> solverNames();
// Every name a solver answers to: canonical names and aliases.
std::vector<std::string> solverNamesAndAliases();
// Every registered solver, in registration order.
std::vector<SolverInfo> registeredSolvers();
// The solver a name or alias (case-insensitive) names; throws ParameterError("solver", ...) as makeSolver.
SolverInfo solverInfo(const std::string& name);
// Whether a name or alias (case-insensitive) names a solver.
bool hasSolver(const std::string& name);

// Every parameter of the solver with the value it gets from `params` (typed: long long, double,
// bool; enums by name) or else its default, for records of a run. Throws as makeSolver.
ParamMap solverParamValues(const std::string& name, const ParamMap& params = {});

// One line per solver: "ba (bat): Bat algorithm (Yang 2010): f_min, f_max, ...". 
std::string solverListText();
// The parameter tables of docs/solvers.md (Markdown), one per solver.
std::string solverParamsMarkdown();

}  // namespace arcik
