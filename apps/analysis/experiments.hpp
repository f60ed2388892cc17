#pragma once
// The paper's free-space experiments (Djedili et al., section 4.1 and 4.2) as reusable run loops:
// which solves to run, with which seeds, and the per-solve records and per-solver summaries.
// No files and no printing here: apps/paper_experiments writes CSV, JSON and Markdown.
//
// Experiment 1: target [60, 60, 270] mm, `runs` independent solves per solver (paper: 50).
// Experiment 2: the line [10t, 0, 360 - 10t] mm, t = 0 .. points - 1 (paper: range not given,
//               arcik: 11 points, t = 0..10, see docs/experiments.md), `runs_per_point` solves per point.
// Both are random searches as in the paper: no solve is seeded with the straight start pose or
// with the previous point's solution (SolveOptions::initial_guess stays empty).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "analysis/statistics.hpp"
#include "arcik/ik/params.hpp"
#include "arcik/ik/solver.hpp"
#include "arcik/model/robot.hpp"

namespace arcik {

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct ExperimentPlan {
  std::vector<std::string> solvers;  // factory names (makeSolver); order kept in the outputs
  std::map<std::string, ParamMap> params;  // by solver name: its parameters (makeSolver(name, params))
  std::uint64_t seed = 1;            // base seed; each solve's seed is experimentSeed(...)
  int population = 20;               // paper section 4
  int iterations = 80;               // paper section 4
  double tolerance_mm = 0.01;        // a solve "reached" the target within this (no early stop)
  Eigen::Vector3d target1{60.0, 60.0, 270.0};  // paper section 4.1
  int runs = 50;                     // experiment 1 solves per solver (paper section 4.1)
  int points = 11;                   // experiment 2 line points t = 0 .. points - 1
  int runs_per_point = 1;            // experiment 2 solves per point and solver (paper: one curve)
  // One unrecorded solve per solver before the timed ones, so the first record does not pay
  // for cold caches and lazy page mapping.
  bool warm_up = true;

  // Throws ParameterError("ExperimentPlan::<field>", ...); unknown solver names throw from
  // makeSolver as ParameterError("solver", ...).
  void validate() const;
};

// Thread safety: reentrant; the functions below keep no state; progress is called on the calling thread.
// The target of experiment 2 at line parameter t (paper section 4.2).
Eigen::Vector3d lineTarget(double t);

// The seed of one solve: deriveSeed(deriveSeed(base, fnv1a(solver), experiment), point, run)
// (arcik/seed.hpp). It depends on the solver's name, not on its position in
// the list, so a solve gives the same result whichever other solvers run beside it.
std::uint64_t experimentSeed(std::uint64_t base, const std::string& solver, int experiment, int point, int run);

// One solve, as written to exp1_runs.csv / exp2_points.csv.
// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct SolveRecord {
  int experiment = 0;  // 1 or 2
  std::string solver;  // factory name, lower case
  int point = 0;       // experiment 2: line parameter t; experiment 1: 0
  int run = 0;         // repetition, from 0
  std::uint64_t seed = 0;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  SolveResult result;
};

// Called after every solve: done of total solves for this solver in this experiment.
using ExperimentProgress =
    std::function<void(int experiment, const std::string& solver, int done, int total)>;

// Runs experiment 1 (all solvers, solver after solver). Validates the plan first.
std::vector<SolveRecord> runExperiment1(const Robot& robot, const ExperimentPlan& plan,
                                        const ExperimentProgress& progress = {});
// Runs experiment 2: for each solver, points in order of t, runs_per_point at each.
std::vector<SolveRecord> runExperiment2(const Robot& robot, const ExperimentPlan& plan,
                                        const ExperimentProgress& progress = {});

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct SolverSummary {
  std::string solver;
  Summary time_ms;               // SolveResult::time_ms
  Summary error_mm;              // SolveResult::error_mm
  Summary evaluations;           // SolveResult::evaluations
  std::size_t within_tolerance = 0;  // solves with error_mm <= tolerance_mm
};

// One summary per solver of `solvers` that has records, in the order of `solvers`.
std::vector<SolverSummary> summarizeBySolver(const std::vector<SolveRecord>& records,
                                             const std::vector<std::string>& solvers, double tolerance_mm);

}  // namespace arcik
