// paper_experiments: reproduces experiments 1 and 2 of Djedili et al. (sections 4.1, 4.2) for
// every solver of the factory, writes tables, records and figures. See docs/experiments.md.
//
// Exit codes: 0 success (also when only the figures failed), 1 a run-time failure (files),
// 2 bad input.

#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "app_main.hpp"
#include "app_support.hpp"
#include "program_mains.hpp"
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <iostream>
#include <set>
#include <sys/wait.h>

#include "arcik/errors.hpp"
#include "arcik/ik/solver_registry.hpp"
#include "arcik/io/atomic_file.hpp"
#include "arcik/model/presets.hpp"
#include "experiment_report.hpp"

namespace {

constexpr const char* kProgram = "paper_experiments";
constexpr int kMaxSolves = 10000;  // per solver and experiment (--runs, --points x --runs-per-point)

using arcik::app::BadInput;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Progress on stderr: one updating line on a terminal, a line per solver otherwise.
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(::isatty(::fileno(stderr)) != 0) {}
  void operator()(int experiment, const std::string& solver, int done, int total) const {
    if (quiet_) return;
    const char* unit = experiment == 1 ? "run" : "solve";
    if (tty_) {
      std::fprintf(stderr, "\rexp%d %s %s %d/%d ", experiment, solver.c_str(), unit, done, total);
      if (done == total) std::fputc('\n', stderr);
    } else if (done == total) {
      std::fprintf(stderr, "exp%d %s: %d/%d %ss done\n", experiment, solver.c_str(), done, total, unit);
    }
    std::fflush(stderr);
  }
  void note(const std::string& line) const {
    if (!quiet_) std::fprintf(stderr, "%s\n", line.c_str());
  }

 private:
  bool quiet_, tty_;
};

// Draws the figures with scripts/plot_experiments.py. Returns the exit status for a stop
// request (SIGINT / SIGTERM while it ran: 130 / 143), else 0 (also when the figures failed).
int makeFigures(const std::string& out_dir, bool ran1, bool ran2, bool quiet) {
  const std::string script = arcik::app::scriptPath("plot_experiments.py");
  struct stat st {};
  if (::stat(script.c_str(), &st) != 0) {
    std::fprintf(stderr, "%s: warning: figures not made: plot script %s not found\n", kProgram, script.c_str());
    return 0;
  }
  const std::string python = arcik::app::pythonInterpreter();
  std::vector<std::string> args{python, script, out_dir, "--experiments", ran1 && ran2 ? "1,2" : ran1 ? "1" : "2"};
  if (quiet) args.push_back("--quiet");
  const arcik::app::Interruption stop;  // Ctrl-C / SIGTERM while drawing: forwarded, then exit 130 / 143
  const arcik::app::ScriptOutcome r = arcik::app::runScript(args, false, stop);
  if (r.interrupted) {
    std::fprintf(stderr, "%s: interrupted (%s) while drawing the figures; the tables and data in %s are complete (exit status %d)\n",
                 kProgram, r.reason.c_str(), out_dir.c_str(), r.exit_code);
    return r.exit_code;
  }
  if (!r.ok) {
    const int code = r.child_status;
    std::fprintf(stderr,
                 "%s: warning: figures not made (%s %s%s); the tables and data in %s are complete\n",
                 kProgram, python.c_str(), r.reason.c_str(),
                 code == 127 ? ": python3 not found" : code == 3 ? ": matplotlib/numpy missing" : "",
                 out_dir.c_str());
  }
  return 0;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run(int argc, char** argv) {
  CLI::App app{"Reproduces experiments 1 and 2 of Djedili et al. (free-space IK of the DCM-S-CDCR) for every "
               "solver: Table 2, Table 3, records and figures."};
  std::string experiment = "all";
  std::string runs_text = "50", points_text = "11", rpp_text = "1", population_text = "20", iterations_text = "80",
              seed_text = "1";
  std::vector<std::string> solvers;
  std::string out_dir = "out/experiments";
  bool no_figures = false, quiet = false, list = false, no_warm_up = false;
  app.add_option("--experiment", experiment, "1, 2 or all")->capture_default_str();
  app.add_option("--runs", runs_text, "experiment 1: solves per solver (paper: 50)")->capture_default_str();
  app.add_option("--points", points_text, "experiment 2: line points t = 0..N-1 (default 11: t = 0..10)")
      ->capture_default_str();
  app.add_option("--runs-per-point", rpp_text, "experiment 2: solves per point and solver")
      ->capture_default_str();
  app.add_option("--solvers", solvers, "comma-separated solver names or aliases (default: all)")->delimiter(',');
  std::vector<std::string> param_texts;
  app.add_option("--param", param_texts,
                 "solver parameter key=value, repeatable; set for every listed solver that has it (plan_scene --list-solvers)");
  app.add_option("--seed", seed_text, "base seed; every solve's seed derives from it")->capture_default_str();
  app.add_option("--population", population_text, "agents per solver (paper: 20)")->capture_default_str();
  app.add_option("--iterations", iterations_text, "iterations per solve (paper: 80)")->capture_default_str();
  app.add_option("--out-dir", out_dir, "output directory")->capture_default_str();
  app.add_flag("--no-figures", no_figures, "do not call scripts/plot_experiments.py");
  app.add_flag("--no-warm-up", no_warm_up, "do not run one unrecorded solve per solver first");
  app.add_flag("--quiet", quiet, "no progress on stderr");
  app.add_flag("--list-solvers", list, "print the solver names, one a line, and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    throw BadInput(e.what());
  }
  if (list) {
    for (const auto& n : arcik::solverNames()) std::cout << n << '\n';
    return 0;
  }

  experiment = lower(experiment);
  if (experiment != "1" && experiment != "2" && experiment != "all")
    throw BadInput("--experiment: must be 1, 2 or all (got '" + experiment + "')");
  // Strict numbers (no wrapping, clamping, exponents or hex). Every record is held until the
  // end, so the counts are bounded: at most kMaxSolves solves per solver and experiment.
  using arcik::app::parseInt;
  const int runs = parseInt("--runs", runs_text, 1, kMaxSolves);
  const int points = parseInt("--points", points_text, 1, kMaxSolves);
  const int runs_per_point = parseInt("--runs-per-point", rpp_text, 1, kMaxSolves);
  if (static_cast<long long>(points) * runs_per_point > kMaxSolves)
    throw BadInput("--points x --runs-per-point: at most " + std::to_string(kMaxSolves) + " solves per solver (got " +
                   std::to_string(static_cast<long long>(points) * runs_per_point) + ")");
  const int population = parseInt("--population", population_text, 2, 1000000);
  const int iterations = parseInt("--iterations", iterations_text, 1, 2147483647);
  const std::uint64_t seed = arcik::app::parseUnsigned("--seed", seed_text, 0, UINT64_MAX);
  if (out_dir.empty()) throw BadInput("--out-dir: must not be empty");
  if (solvers.empty()) solvers = arcik::solverNames();
  std::set<std::string> seen;
  for (auto& s : solvers) {
    s = lower(s);
    try {
      s = arcik::solverInfo(s).name;  // an alias becomes the canonical name
    } catch (const arcik::ParameterError& e) {
      throw BadInput("--solvers: " + std::string(e.what()).substr(e.field().size() + 2));
    }
    if (!seen.insert(s).second) throw BadInput("--solvers: '" + s + "' is listed twice");
  }
  // Each --param goes to every listed solver that has it; one that none has is an error.
  std::map<std::string, arcik::ParamMap> solver_params;
  for (const auto& [key, value] : arcik::app::parseParamOptions(param_texts)) {
    bool used = false;
    std::vector<std::string> all_names;
    for (const auto& s : solvers)
      for (const auto& p : arcik::solverInfo(s).params) {
        all_names.push_back(p.name);
        if (p.name == key) solver_params[s].emplace(key, value), used = true;
      }
    if (!used)
      throw BadInput("--param " + key.substr(0, 64) + ": no listed solver has this parameter" +
                     arcik::didYouMeanHint(key, all_names) + " (plan_scene --list-solvers names them)");
  }
  for (const auto& [s, params] : solver_params) {
    try {
      arcik::makeSolver(s, params);
    } catch (const arcik::ParameterError& e) {
      throw BadInput("--param " + std::string(e.what()) + " (solver " + s + ")");
    }
  }

  arcik::ExperimentPlan plan;
  plan.solvers = solvers;
  plan.params = solver_params;
  plan.seed = seed;
  plan.population = population;
  plan.iterations = iterations;
  plan.runs = runs;
  plan.points = points;
  plan.runs_per_point = runs_per_point;
  plan.warm_up = !no_warm_up;
  plan.validate();

  // Every output checked before the work (docs/errors.md E30-E32).
  std::vector<arcik::OutputSpec> outputs;
  const std::string dir_label = "--out-dir file";
  if (experiment != "2") outputs.push_back({out_dir + "/exp1_runs.csv", dir_label});
  if (experiment != "1") outputs.push_back({out_dir + "/exp2_points.csv", dir_label});
  outputs.push_back({out_dir + "/results.json", dir_label});
  outputs.push_back({out_dir + "/tables.md", dir_label});
  if (!no_figures)
    for (const char* f : {"fig2_time_boxplot.png", "fig2_error_boxplot.png", "fig3_line_time.png", "fig4_line_error.png"})
      outputs.push_back({out_dir + "/" + f, dir_label});
  arcik::app::prepareOutputs(outputs, {arcik::app::scriptPath("plot_experiments.py")});

  const arcik::Robot robot = arcik::dcmSCdcr();
  arcik::ExperimentOutputs out;
  out.plan = &plan;
  out.robot = &robot;
  out.ran1 = experiment != "2";
  out.ran2 = experiment != "1";
  out.conditions = arcik::currentConditions();
  for (int i = 0; i < argc; ++i) out.conditions.command_line += (i ? " " : "") + std::string(argv[i]);

  const Progress progress(quiet);
  auto report = [&](int e, const std::string& s, int d, int t) { progress(e, s, d, t); };
  if (out.ran1) {
    const auto t0 = std::chrono::steady_clock::now();
    out.exp1 = arcik::runExperiment1(robot, plan, report);
    out.conditions.exp1_wall_s = secondsSince(t0);
    out.sum1 = arcik::summarizeBySolver(out.exp1, plan.solvers, plan.tolerance_mm);
  }
  if (out.ran2) {
    const auto t0 = std::chrono::steady_clock::now();
    out.exp2 = arcik::runExperiment2(robot, plan, report);
    out.conditions.exp2_wall_s = secondsSince(t0);
    out.sum2 = arcik::summarizeBySolver(out.exp2, plan.solvers, plan.tolerance_mm);
  }

  const std::string tables = arcik::markdownTables(out);
  if (out.ran1) arcik::writeFileAtomically(out_dir + "/exp1_runs.csv", arcik::experiment1Csv(robot, out.exp1));
  if (out.ran2) arcik::writeFileAtomically(out_dir + "/exp2_points.csv", arcik::experiment2Csv(robot, out.exp2));
  arcik::writeFileAtomically(out_dir + "/results.json", arcik::app::jsonText(arcik::resultsJson(out)) + "\n");
  arcik::writeFileAtomically(out_dir + "/tables.md", tables);
  std::cout << tables << std::flush;
  progress.note(std::string("wrote ") + (out.ran1 ? "exp1_runs.csv, " : "") + (out.ran2 ? "exp2_points.csv, " : "") +
                "results.json, tables.md in " + out_dir);
  return no_figures ? 0 : makeFigures(out_dir, out.ran1, out.ran2, quiet);
}

}  // namespace

int arcik::app::paperExperimentsMain(int argc, char** argv) {
  return guardedMain(kProgram, [&] { return run(argc, argv); });
}
