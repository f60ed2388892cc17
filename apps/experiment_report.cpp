#include "experiment_report.hpp"

#include <sys/utsname.h>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>

#include "app_support.hpp"
#include "arcik/ik/solver_registry.hpp"

namespace arcik {

namespace {

// The paper's Table 2 (Djedili et al., section 4.1: MATLAB R2016a, Xeon E5-1620, 20 agents x 80
// iterations, 50 runs, target [60, 60, 270] mm). PSO's garbled "01.45" and ".27.37" read as
// 1.45 and 27.37 ms.
struct PaperTable2Row {
  const char* solver;
  double time_min, error_min, time_mean, error_mean, time_max, error_max;
  int time_outliers, error_outliers;
};
constexpr PaperTable2Row kPaperTable2[] = {
    {"abc", 28.47, 0.00294, 30.01, 0.04976, 95.41, 0.24402, 6, 1},
    {"aco", 63.32, 0.00095, 66.59, 0.09237, 139.76, 0.18610, 4, 0},
    {"ba", 41.58, 0.00838, 102.85, 0.10670, 166.01, 0.29773, 13, 7},
    {"ga", 56.30, 0.00020, 59.19, 0.00923, 108.86, 0.09073, 11, 2},
    {"pso", 1.45, 0.00214, 21.33, 0.01774, 27.37, 0.14830, 11, 3},
};

// The paper's Table 3 (section 4.2, line [10t, 0, 360 - 10t]): mean time (ms), mean error (mm).
struct PaperTable3Row {
  const char* solver;
  double time_mean, error_mean;
};
constexpr PaperTable3Row kPaperTable3[] = {
    {"abc", 36.3, 0.0689}, {"aco", 70.1, 0.0908}, {"ba", 104.7, 0.1153}, {"ga", 53.6, 0.0118}, {"pso", 24.7, 0.0234},
};

const PaperTable2Row* paper2(const std::string& solver) {
  for (const auto& r : kPaperTable2)
    if (solver == r.solver) return &r;
  return nullptr;
}
const PaperTable3Row* paper3(const std::string& solver) {
  for (const auto& r : kPaperTable3)
    if (solver == r.solver) return &r;
  return nullptr;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
std::string num(double v) { return fmt("%.17g", v); }
std::string ms(double v) { return fmt("%.3f", v); }
std::string mm(double v) { return fmt("%.3g", v); }

std::string csvRecords(const Robot& robot, const std::vector<SolveRecord>& records, bool with_point) {
  std::ostringstream os;
  os << "solver," << (with_point ? "t,run" : "run") << ",seed,target_x,target_y,target_z";
  for (const auto& n : robot.variableNames()) os << ',' << n;
  os << ",tip_x,tip_y,tip_z,error_mm,time_ms,evaluations,iterations,status\n";
  for (const auto& r : records) {
    os << r.solver << ',';
    if (with_point) os << r.point << ',';
    os << r.run << ',' << r.seed;
    for (int i = 0; i < 3; ++i) os << ',' << num(r.target[i]);
    for (int i = 0; i < r.result.q.size(); ++i) os << ',' << num(r.result.q[i]);
    for (int i = 0; i < 3; ++i) os << ',' << num(r.result.tip[i]);
    os << ',' << num(r.result.error_mm) << ',' << fmt("%.6f", r.result.time_ms) << ',' << r.result.evaluations << ','
       << r.result.iterations << ',' << toString(r.result.status) << '\n';
  }
  return os.str();
}

nlohmann::json summaryJson(const Summary& s) {
  return {{"count", s.count},          {"min", s.min},
          {"max", s.max},              {"mean", s.mean},
          {"median", s.median},        {"q1", s.q1},
          {"q3", s.q3},                {"stddev", s.stddev},
          {"lower_fence", s.lower_fence}, {"upper_fence", s.upper_fence},
          {"whisker_low", s.whisker_low}, {"whisker_high", s.whisker_high},
          {"outliers_low", s.outliers_low}, {"outliers_high", s.outliers_high}};
}

nlohmann::json summariesJson(const std::vector<SolverSummary>& sums) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& s : sums)
    a.push_back({{"solver", s.solver},
                 {"time_ms", summaryJson(s.time_ms)},
                 {"error_mm", summaryJson(s.error_mm)},
                 {"evaluations", summaryJson(s.evaluations)},
                 {"within_tolerance", s.within_tolerance}});
  return a;
}

nlohmann::json recordsJson(const Robot& robot, const std::vector<SolveRecord>& records) {
  const auto names = robot.variableNames();
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : records) {
    nlohmann::json q = nlohmann::json::object();  // every variable, by name
    for (int i = 0; i < r.result.q.size(); ++i) q[names[static_cast<std::size_t>(i)]] = r.result.q[i];
    a.push_back({{"solver", r.solver},
                 {"t", r.point},
                 {"run", r.run},
                 {"seed", r.seed},
                 {"target", {r.target.x(), r.target.y(), r.target.z()}},
                 {"q", q},
                 {"tip", {r.result.tip.x(), r.result.tip.y(), r.result.tip.z()}},
                 {"error_mm", r.result.error_mm},
                 {"time_ms", r.result.time_ms},
                 {"evaluations", r.result.evaluations},
                 {"iterations", r.result.iterations},
                 {"status", toString(r.result.status)}});
  }
  return a;
}

// What the form sets, as one sentence of tables.md.
std::string formLine(const ExperimentOutputs& out) {
  return out.form == ExperimentForm::paper
             ? "Form: the paper's literal reading: ABC update=paper (Eq. 2), BA frequency=paper (Eq. 6), robot "
               "rotation " + std::string(rotationConventionName(out.robot->rotation())) + " (Eqs. 13-14)."
             : "Form: canonical: ABC update and BA frequency as --param gives them (defaults karaboga, yang), robot "
               "rotation " + std::string(rotationConventionName(out.robot->rotation())) + ".";
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  }
  return "";
}

}  // namespace

RunConditions currentConditions() {
  RunConditions c;
  struct utsname u {};
  if (::uname(&u) == 0)
    c.machine = std::string(u.sysname) + " " + u.release + " " + u.version + " " + u.machine;
  c.cpu = cpuModel();
#if defined(__clang__)
  c.compiler = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  c.compiler = std::string("GCC ") + __VERSION__;
#elif defined(__VERSION__)
  c.compiler = __VERSION__;
#endif
#ifdef ARCIK_BUILD_TYPE
  c.build_type = ARCIK_BUILD_TYPE;
#endif
#ifdef ARCIK_VERSION
  c.arcik_version = ARCIK_VERSION;
#endif
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  c.date_utc = buf;
  return c;
}

const char* experimentFormName(ExperimentForm f) { return f == ExperimentForm::paper ? "paper" : "canonical"; }

std::string experiment1Csv(const Robot& robot, const std::vector<SolveRecord>& records) {
  return csvRecords(robot, records, false);
}
std::string experiment2Csv(const Robot& robot, const std::vector<SolveRecord>& records) {
  return csvRecords(robot, records, true);
}

std::string markdownTables(const ExperimentOutputs& out) {
  const ExperimentPlan& plan = *out.plan;
  const RunConditions& c = out.conditions;
  std::ostringstream os;
  os << "# Paper experiments 1 and 2 (Djedili et al., sections 4.1 and 4.2), " << experimentFormName(out.form)
     << " form\n\n"
     << formLine(out) << "\n"
     << "Robot " << out.robot->name() << "; population " << plan.population << ", " << plan.iterations
     << " iterations (no early stop); base seed " << plan.seed << "; tolerance " << plan.tolerance_mm << " mm.\n"
     << "Machine: " << c.machine << (c.cpu.empty() ? "" : "; " + c.cpu) << ". Compiler " << c.compiler
     << ", build " << (c.build_type.empty() ? "unknown" : c.build_type) << ". Date " << c.date_utc << ".\n"
     << "Paper: MATLAB R2016a on an Intel Xeon E5-1620 @ 3.60 GHz, same population and iterations.\n";

  if (out.ran1) {
    os << "\n## Table 2 (" << experimentFormName(out.form) << " form): target [" << plan.target1.x() << ", " << plan.target1.y() << ", " << plan.target1.z()
       << "] mm, " << plan.runs << " runs per solver\n\n"
       << "Times in ms (SolveResult::time_ms), errors in mm. Outliers by the 1.5-IQR rule (MATLAB boxplot "
          "whiskers), quartiles by MATLAB's prctile.\n\n"
       << "| solver | source | min time | mean time | max time | min error | mean error | max error "
          "| time outliers | error outliers | mean evaluations | runs <= "
       << plan.tolerance_mm << " mm |\n"
       << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& s : out.sum1) {
      os << "| " << s.solver << " | arcik | " << ms(s.time_ms.min) << " | " << ms(s.time_ms.mean) << " | "
         << ms(s.time_ms.max) << " | " << mm(s.error_mm.min) << " | " << mm(s.error_mm.mean) << " | "
         << mm(s.error_mm.max) << " | " << s.time_ms.outliers() << " | " << s.error_mm.outliers() << " | "
         << fmt("%.0f", s.evaluations.mean) << " | " << s.within_tolerance << "/" << s.time_ms.count << " |\n";
      if (const auto* p = paper2(s.solver))
        os << "| " << s.solver << " | paper | " << fmt("%.2f", p->time_min) << " | " << fmt("%.2f", p->time_mean)
           << " | " << fmt("%.2f", p->time_max) << " | " << fmt("%.5f", p->error_min) << " | "
           << fmt("%.5f", p->error_mean) << " | " << fmt("%.5f", p->error_max) << " | " << p->time_outliers << " | "
           << p->error_outliers << " | - | - |\n";
    }
  }
  if (out.ran2) {
    os << "\n## Table 3 (" << experimentFormName(out.form) << " form): line [10t, 0, 360 - 10t] mm, t = 0.." << plan.points - 1 << ", " << plan.runs_per_point
       << (plan.runs_per_point == 1 ? " solve" : " solves") << " per point and solver\n\n"
       << "| solver | mean time (ms), arcik | mean time (ms), paper | mean error (mm), arcik "
          "| mean error (mm), paper | max error (mm), arcik | solves <= "
       << plan.tolerance_mm << " mm |\n"
       << "|---|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& s : out.sum2) {
      const auto* p = paper3(s.solver);
      os << "| " << s.solver << " | " << ms(s.time_ms.mean) << " | " << (p ? fmt("%.1f", p->time_mean) : "-") << " | "
         << mm(s.error_mm.mean) << " | " << (p ? fmt("%.4f", p->error_mean) : "-") << " | " << mm(s.error_mm.max)
         << " | " << s.within_tolerance << "/" << s.time_ms.count << " |\n";
    }
  }
  return os.str();
}

std::string markdownFormComparison(const ExperimentOutputs& canonical, const ExperimentOutputs& paper) {
  std::ostringstream os;
  os << "# Paper experiments 1 and 2: both readings beside the paper\n\n"
     << "- " << formLine(canonical) << "\n- " << formLine(paper) << "\n\n"
     << "Population " << canonical.plan->population << ", " << canonical.plan->iterations
     << " iterations (no early stop); base seed " << canonical.plan->seed << ". Machine: " << canonical.conditions.machine
     << (canonical.conditions.cpu.empty() ? "" : "; " + canonical.conditions.cpu)
     << ". Paper: MATLAB R2016a, Xeon E5-1620.\n";
  auto find = [](const std::vector<SolverSummary>& sums, const std::string& name) -> const SolverSummary* {
    for (const auto& s : sums)
      if (s.solver == name) return &s;
    return nullptr;
  };
  auto cells = [](const SolverSummary* s) {
    return s ? ms(s->time_ms.mean) + " | " + mm(s->error_mm.mean) + " | " + mm(s->error_mm.min) + " | " +
                   mm(s->error_mm.max)
             : std::string("- | - | - | -");
  };
  if (canonical.ran1 && paper.ran1) {
    os << "\n## Table 2: target [60, 60, 270] mm, " << canonical.plan->runs
       << " runs per solver: mean time (ms), mean / min / max error (mm)\n\n"
       << "| solver | paper: time | mean err | min err | max err | canonical: time | mean err | min err | max err "
          "| paper form: time | mean err | min err | max err |\n"
       << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& name : canonical.plan->solvers) {
      const auto* p = paper2(name);
      os << "| " << name << " | "
         << (p ? fmt("%.2f", p->time_mean) + " | " + fmt("%.5f", p->error_mean) + " | " + fmt("%.5f", p->error_min) +
                     " | " + fmt("%.5f", p->error_max)
               : std::string("- | - | - | -"))
         << " | " << cells(find(canonical.sum1, name)) << " | " << cells(find(paper.sum1, name)) << " |\n";
    }
  }
  if (canonical.ran2 && paper.ran2) {
    os << "\n## Table 3: line [10t, 0, 360 - 10t] mm, t = 0.." << canonical.plan->points - 1
       << ": mean time (ms), mean / min / max error (mm)\n\n"
       << "| solver | paper: time | mean err | canonical: time | mean err | min err | max err "
          "| paper form: time | mean err | min err | max err |\n"
       << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& name : canonical.plan->solvers) {
      const auto* p = paper3(name);
      os << "| " << name << " | "
         << (p ? fmt("%.1f", p->time_mean) + " | " + fmt("%.4f", p->error_mean) : std::string("- | -")) << " | "
         << cells(find(canonical.sum2, name)) << " | " << cells(find(paper.sum2, name)) << " |\n";
    }
  }
  return os.str();
}

nlohmann::json resultsJson(const ExperimentOutputs& out) {
  const ExperimentPlan& plan = *out.plan;
  const RunConditions& c = out.conditions;
  nlohmann::json j;
  j["conditions"] = {{"machine", c.machine},           {"cpu", c.cpu},
                     {"compiler", c.compiler},         {"build_type", c.build_type},
                     {"date_utc", c.date_utc},         {"arcik_version", c.arcik_version},
                     {"command_line", c.command_line}, {"robot", out.robot->name()},
                     {"exp1_wall_s", c.exp1_wall_s},   {"exp2_wall_s", c.exp2_wall_s}};
  j["form"] = experimentFormName(out.form);
  j["robot_rotation"] = rotationConventionName(out.robot->rotation());
  j["budget"] = {{"population", plan.population},
                 {"iterations", plan.iterations},
                 {"stop_at_tolerance", false},
                 {"tolerance_mm", plan.tolerance_mm},
                 {"seed", plan.seed},
                 {"warm_up", plan.warm_up},
                 {"initial_guess", "none (random search, as in the paper)"}};
  j["solvers"] = plan.solvers;
  nlohmann::json params = nlohmann::json::object();
  for (const auto& s : plan.solvers) {
    const auto given = plan.params.find(s);
    params[s] = app::paramsJson(solverParamValues(s, given != plan.params.end() ? given->second : ParamMap{}));
  }
  j["solver_params"] = params;
  if (out.ran1)
    j["experiment1"] = {{"form", experimentFormName(out.form)},
                        {"target", {plan.target1.x(), plan.target1.y(), plan.target1.z()}},
                        {"runs", plan.runs},
                        {"summaries", summariesJson(out.sum1)},
                        {"records", recordsJson(*out.robot, out.exp1)}};
  if (out.ran2)
    j["experiment2"] = {{"form", experimentFormName(out.form)},
                        {"line", "[10t, 0, 360 - 10t]"},
                        {"points", plan.points},
                        {"runs_per_point", plan.runs_per_point},
                        {"summaries", summariesJson(out.sum2)},
                        {"records", recordsJson(*out.robot, out.exp2)}};
  nlohmann::json t2 = nlohmann::json::array(), t3 = nlohmann::json::array();
  for (const auto& r : kPaperTable2)
    t2.push_back({{"solver", r.solver},
                  {"time_min_ms", r.time_min},
                  {"time_mean_ms", r.time_mean},
                  {"time_max_ms", r.time_max},
                  {"error_min_mm", r.error_min},
                  {"error_mean_mm", r.error_mean},
                  {"error_max_mm", r.error_max},
                  {"time_outliers", r.time_outliers},
                  {"error_outliers", r.error_outliers}});
  for (const auto& r : kPaperTable3)
    t3.push_back({{"solver", r.solver}, {"time_mean_ms", r.time_mean}, {"error_mean_mm", r.error_mean}});
  j["paper_reference"] = {{"source", "Djedili et al., Tables 2 and 3 (MATLAB R2016a, Xeon E5-1620)"},
                          {"table2", t2},
                          {"table3", t3}};
  return j;
}

}  // namespace arcik
