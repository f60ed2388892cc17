#pragma once
// The programs' main logic as functions, so that a program of one's own can register solvers
// (arcik/ik/solver_registry.hpp) and then run plan_scene or paper_experiments with them by name:
//
//   int main(int argc, char** argv) {
//     arcik::registerSolver({"random_search", {}, "uniform random sampling", {}}, params, factory);
//     return arcik::app::planSceneMain(argc, argv);
//   }
//
// Each parses argv as the program does (argv[0] is the program's name), catches every error
// (one line on stderr) and returns the program's exit status (docs/plan_scene.md,
// docs/experiments.md). Not reentrant: they install signal handlers and write to stdout.

namespace arcik::app {

int planSceneMain(int argc, char** argv);
int paperExperimentsMain(int argc, char** argv);

}  // namespace arcik::app
