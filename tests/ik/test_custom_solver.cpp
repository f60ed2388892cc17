// The third-party solver example (docs/examples/differential_evolution.*), written against the
// installed headers only, on the paper's robot: the extension API (Solver::validate, search and
// the SearchContext) is enough for a complete solver.

#include <catch2/catch.hpp>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/ik/problem.hpp"
#include "arcik/model/presets.hpp"
#include "differential_evolution.hpp"

using namespace arcik;

namespace {

const Eigen::Vector3d kPaperTarget(60, 60, 270);  // Djedili et al., section 4

// A zero-residual term that records every configuration evaluated (single-threaded use).
class RecordingTerm final : public ResidualTerm {
 public:
  std::string name() const override { return "recording"; }
  int size() const override { return 1; }
  void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d&, Eigen::Ref<Eigen::VectorXd> out) const override {
    seen.push_back(q);
    out.setZero();
  }
  mutable std::vector<Eigen::VectorXd> seen;
};

}  // namespace

TEST_CASE("the example DE solver converges on the paper's target", "[solver][custom]") {
  const example::DifferentialEvolution de;
  CHECK(de.name() == "de");
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  int converged = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SolveOptions o;
    o.seed = seed;
    o.iterations = 300;
    const SolveResult r = de.solve(problem, o);
    INFO(r.report());
    CHECK(r.solver == "de");
    CHECK(r.iterations == 300);
    CHECK(r.evaluations == 20 + 300 * 20);  // NP per generation, through evaluateBatch
    for (std::size_t i = 1; i < r.history.size(); ++i) CHECK(r.history[i] <= r.history[i - 1]);  // elitist selection
    converged += r.error_mm < 0.5;
  }
  CHECK(converged >= 4);
}

TEST_CASE("the example DE solver is deterministic per seed and stops like the built-in ones", "[solver][custom]") {
  const example::DifferentialEvolution de;
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  SolveOptions o;
  o.seed = 11;
  const SolveResult a = de.solve(problem, o), b = de.solve(problem, o);
  CHECK(a.q == b.q);
  CHECK(a.history == b.history);
  o.seed = 12;
  CHECK(de.solve(problem, o).q != a.q);
  // The context's stop policy: the evaluation cap and stop_at_tolerance hold without any check
  // in the example's code.
  o.max_evaluations = 97;
  CHECK(de.solve(problem, o).evaluations == 97);
  o.max_evaluations = 0;
  o.iterations = 2000;
  o.stop_at_tolerance = true;
  o.tolerance_mm = 0.5;
  const SolveResult early = de.solve(problem, o);
  CHECK(early.converged());
  CHECK(early.iterations < 2000);
}

TEST_CASE("the example DE solver evaluates only within the bounds", "[solver][custom]") {
  const Robot robot = dcmSCdcr();
  for (const Eigen::Vector3d& target : {kPaperTarget, Eigen::Vector3d(400, -250, -50)}) {
    auto recorder = std::make_shared<RecordingTerm>();
    IkProblem problem(robot, target);
    problem.addTerm(recorder);
    SolveOptions o;
    o.seed = 3;
    const SolveResult r = example::DifferentialEvolution().solve(problem, o);
    REQUIRE(static_cast<long long>(recorder->seen.size()) >= r.evaluations);
    for (const auto& q : recorder->seen) REQUIRE(robot.withinBounds(q));
    CHECK(robot.withinBounds(r.q));
  }
}

TEST_CASE("the example DE solver validates its parameters and the options it needs", "[solver][custom]") {
  auto field = [](auto make) {
    try {
      make();
    } catch (const ParameterError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(field([] { example::DifferentialEvolution(example::DeParams{0.0, 0.9}); }).find("DeParams::weight") != std::string::npos);
  CHECK(field([] { example::DifferentialEvolution(example::DeParams{0.5, 1.5}); }).find("DeParams::crossover") != std::string::npos);
  // Solver::validate runs before the search: population 3 is fine for SolveOptions, not for DE.
  SolveOptions o;
  o.population = 3;
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  CHECK(field([&] { example::DifferentialEvolution().solve(problem, o); }).find("SolveOptions::population") != std::string::npos);
  o.population = 4;
  CHECK_NOTHROW(example::DifferentialEvolution().solve(problem, o));
}

TEST_CASE("the example includes installed headers only", "[solver][custom]") {
  for (const char* file : {"differential_evolution.hpp", "differential_evolution.cpp"}) {
    std::ifstream in(std::string(ARCIK_SOURCE_DIR) + "/docs/examples/" + file);
    REQUIRE(in);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("#include \"", 0) != 0) continue;
      INFO(file << ": " << line);
      const bool own = line == "#include \"differential_evolution.hpp\"";
      CHECK((own || line.rfind("#include \"arcik/", 0) == 0));
      CHECK(line.find("detail") == std::string::npos);
    }
  }
}
