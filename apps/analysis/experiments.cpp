#include "analysis/experiments.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "arcik/errors.hpp"
#include "arcik/ik/problem.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/seed.hpp"

namespace arcik {

namespace {

// FNV-1a: a fixed, portable string hash (std::hash is implementation-defined).
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

SolveOptions solveOptions(const ExperimentPlan& plan, std::uint64_t seed) {
  SolveOptions o;
  o.population = plan.population;
  o.iterations = plan.iterations;
  o.tolerance_mm = plan.tolerance_mm;
  o.stop_at_tolerance = false;  // the paper spends the whole budget
  o.seed = seed;
  return o;
}

struct Job {
  int point;
  Eigen::Vector3d target;
};

std::vector<SolveRecord> runJobs(const Robot& robot, const ExperimentPlan& plan, int experiment,
                                 const std::vector<Job>& jobs, int runs_per_job, const ExperimentProgress& progress) {
  plan.validate();
  const IkProblem base(robot, jobs.front().target);
  std::vector<SolveRecord> records;
  records.reserve(plan.solvers.size() * jobs.size() * static_cast<std::size_t>(runs_per_job));
  const int total = static_cast<int>(jobs.size()) * runs_per_job;
  for (const auto& name : plan.solvers) {
    const auto it = plan.params.find(name);
    const auto solver = makeSolver(name, it != plan.params.end() ? it->second : ParamMap{});
    if (plan.warm_up) solver->solve(base, solveOptions(plan, experimentSeed(plan.seed, name, 0, 0, 0)));
    int done = 0;
    for (const Job& job : jobs) {
      const IkProblem problem = base.withTarget(job.target);
      for (int r = 0; r < runs_per_job; ++r) {
        SolveRecord rec;
        rec.experiment = experiment;
        rec.solver = name;
        rec.point = job.point;
        rec.run = r;
        rec.seed = experimentSeed(plan.seed, name, experiment, job.point, r);
        rec.target = job.target;
        rec.result = solver->solve(problem, solveOptions(plan, rec.seed));
        rec.result.history.clear();  // not reported; keeps the records small
        records.push_back(std::move(rec));
        if (progress) progress(experiment, name, ++done, total);
      }
    }
  }
  return records;
}

}  // namespace

void ExperimentPlan::validate() const {
  require(!solvers.empty(), "ExperimentPlan::solvers", "must name at least one solver");
  std::set<std::string> seen;
  for (const auto& s : solvers) {
    std::string lower = s;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    require(s == lower, "ExperimentPlan::solvers", "names must be lower case (got '" + s + "')");
    const auto it = params.find(s);
    (void)makeSolver(s, it != params.end() ? it->second : ParamMap{});  // ParameterError("solver" / <parameter>, ...)
    require(seen.insert(s).second, "ExperimentPlan::solvers", "lists '" + s + "' twice");
  }
  for (const auto& entry : params)
    require(seen.count(entry.first) == 1, "ExperimentPlan::params",
            "has parameters for '" + entry.first + "', which is not in the solvers");
  require(population >= 2, "ExperimentPlan::population", "must be >= 2 (got " + std::to_string(population) + ")");
  require(iterations >= 1, "ExperimentPlan::iterations", "must be >= 1 (got " + std::to_string(iterations) + ")");
  require(std::isfinite(tolerance_mm) && tolerance_mm >= 0.0, "ExperimentPlan::tolerance_mm", "must be >= 0");
  require(target1.allFinite(), "ExperimentPlan::target1", "must be finite");
  require(runs >= 1, "ExperimentPlan::runs", "must be >= 1 (got " + std::to_string(runs) + ")");
  require(points >= 1, "ExperimentPlan::points", "must be >= 1 (got " + std::to_string(points) + ")");
  require(runs_per_point >= 1, "ExperimentPlan::runs_per_point",
          "must be >= 1 (got " + std::to_string(runs_per_point) + ")");
}

Eigen::Vector3d lineTarget(double t) { return {10.0 * t, 0.0, 360.0 - 10.0 * t}; }

std::uint64_t experimentSeed(std::uint64_t base, const std::string& solver, int experiment, int point, int run) {
  const std::uint64_t per_experiment = deriveSeed(base, fnv1a(solver), static_cast<std::uint64_t>(experiment));
  return deriveSeed(per_experiment, static_cast<std::uint64_t>(point), static_cast<std::uint64_t>(run));
}

std::vector<SolveRecord> runExperiment1(const Robot& robot, const ExperimentPlan& plan,
                                        const ExperimentProgress& progress) {
  return runJobs(robot, plan, 1, {Job{0, plan.target1}}, plan.runs, progress);
}

std::vector<SolveRecord> runExperiment2(const Robot& robot, const ExperimentPlan& plan,
                                        const ExperimentProgress& progress) {
  std::vector<Job> jobs;
  for (int t = 0; t < std::max(plan.points, 1); ++t) jobs.push_back(Job{t, lineTarget(t)});
  return runJobs(robot, plan, 2, jobs, plan.runs_per_point, progress);
}

std::vector<SolverSummary> summarizeBySolver(const std::vector<SolveRecord>& records,
                                             const std::vector<std::string>& solvers, double tolerance_mm) {
  std::vector<SolverSummary> out;
  for (const auto& name : solvers) {
    std::vector<double> time, error, evals;
    SolverSummary s;
    s.solver = name;
    for (const auto& r : records) {
      if (r.solver != name) continue;
      time.push_back(r.result.time_ms);
      error.push_back(r.result.error_mm);
      evals.push_back(static_cast<double>(r.result.evaluations));
      if (r.result.error_mm <= tolerance_mm) ++s.within_tolerance;
    }
    if (time.empty()) continue;
    s.time_ms = summarize(std::move(time));
    s.error_mm = summarize(std::move(error));
    s.evaluations = summarize(std::move(evals));
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace arcik
