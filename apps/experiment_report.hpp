#pragma once
// The outputs of paper_experiments: CSV records, the JSON results file and the Markdown tables
// with the paper's numbers beside arcik's. Presentation only; the run loops are in
// apps/analysis/experiments.hpp. Kept out of the library because it needs nlohmann_json and
// because the paper's reference numbers are about this program, not about the library.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/experiments.hpp"
#include "arcik/model/robot.hpp"

namespace arcik {

// Where and how the numbers were produced (results.json "conditions", tables.md header).
struct RunConditions {
  std::string machine;       // uname: sysname release version machine
  std::string cpu;           // /proc/cpuinfo "model name", empty when unknown
  std::string compiler;      // __VERSION__
  std::string build_type;    // CMAKE_BUILD_TYPE
  std::string date_utc;      // ISO 8601
  std::string arcik_version;
  std::string command_line;
  double exp1_wall_s = 0.0;  // wall time of each experiment, including warm-up and progress
  double exp2_wall_s = 0.0;
};
// Fills everything but the command line and the wall times.
RunConditions currentConditions();

// One line per solve; the header names the robot's variables (theta1..n).
std::string experiment1Csv(const Robot& robot, const std::vector<SolveRecord>& records);
std::string experiment2Csv(const Robot& robot, const std::vector<SolveRecord>& records);

// Which reading of the paper a run used (docs/experiments.md, "Two readings of the paper").
//   canonical: Karaboga's ABC update, Yang's BA frequency, the Webster & Jones rotation;
//   paper: the literal text: ABC update=paper (Eq. 2), BA frequency=paper (Eq. 6), the robot's
//     rotation rot(u, theta) (Eqs. 13-14, RotationConvention::paper).
enum class ExperimentForm { canonical, paper };
const char* experimentFormName(ExperimentForm f);

struct ExperimentOutputs {
  ExperimentForm form = ExperimentForm::canonical;
  const ExperimentPlan* plan = nullptr;
  const Robot* robot = nullptr;  // robot->rotation() is the form's convention
  bool ran1 = false, ran2 = false;
  std::vector<SolveRecord> exp1, exp2;
  std::vector<SolverSummary> sum1, sum2;
  RunConditions conditions;
};

// Table 2 and Table 3 as Markdown, each of arcik's rows followed by the paper's.
std::string markdownTables(const ExperimentOutputs& out);
// Conditions, plan, summaries, every record and the paper's reference numbers; the form at the
// top ("form", "robot_rotation") and in each experiment's table.
nlohmann::json resultsJson(const ExperimentOutputs& out);
// Both forms' Table 2 and Table 3 beside the paper's numbers, one row per solver (tables.md of
// `--form both`).
std::string markdownFormComparison(const ExperimentOutputs& canonical, const ExperimentOutputs& paper);

}  // namespace arcik
