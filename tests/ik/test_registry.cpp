// The solver registry and the parameter descriptions (arcik/ik/params.hpp): names and aliases,
// parameters by name (typed values and text), every range edge refused with the field named,
// and the descriptions agreeing with the structs' defaults and validate().

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>

#include "arcik/errors.hpp"
#include "arcik/ik/solver_params.hpp"
#include "arcik/ik/solver_registry.hpp"
#include "arcik/ik/solvers/abc.hpp"
#include "arcik/ik/solvers/aco.hpp"
#include "arcik/ik/solvers/bat.hpp"
#include "arcik/ik/solvers/ga.hpp"
#include "arcik/ik/solvers/levenberg_marquardt.hpp"
#include "arcik/ik/solvers/pso.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"

using namespace arcik;

namespace {

// The ParameterError thrown by f, or a failed check.
ParameterError errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e;
  }
  FAIL("no ParameterError");
  return ParameterError("", "");
}

template <class S>
const S& as(const std::unique_ptr<Solver>& s) {
  const auto* p = dynamic_cast<const S*>(s.get());
  REQUIRE(p != nullptr);
  return *p;
}

}  // namespace

TEST_CASE("registry: the built-in names, the bat alias, case-insensitive", "[registry]") {
  CHECK(solverNames() == std::vector<std::string>{"abc", "aco", "ba", "ga", "pso", "lm", "pso_lm"});
  CHECK(makeSolver("bat")->name() == "ba");
  CHECK(makeSolver("BA")->name() == "ba");
  CHECK(makeSolver("Bat")->name() == "ba");
  CHECK(solverInfo("bat").name == "ba");
  CHECK(hasSolver("bat"));
  CHECK_FALSE(hasSolver("bats"));
  const auto all = solverNamesAndAliases();
  CHECK(std::find(all.begin(), all.end(), "bat") != all.end());
  const ParameterError e = errorOf([] { makeSolver("bta"); });
  CHECK(e.field() == "solver");
  CHECK_THAT(e.what(), Catch::Contains("did you mean 'bat'?") || Catch::Contains("did you mean 'ba'?"));
  CHECK_THAT(std::string(errorOf([] { makeSolver("simulated_annealing"); }).what()),
             Catch::Contains("known solvers: abc, aco, ba, bat, ga, pso, lm, pso_lm"));
}

TEST_CASE("registry: parameters by name, typed or as text", "[registry]") {
  CHECK(as<AbcSolver>(makeSolver("abc", {{"limit", 50}})).params().limit == 50);
  CHECK(as<AbcSolver>(makeSolver("abc", {{"limit", "50"}})).params().limit == 50);
  CHECK(as<AbcSolver>(makeSolver("abc", {{"update", "paper"}})).params().update == AbcParams::Update::paper);
  CHECK(as<AbcSolver>(makeSolver("abc", {{"update", "PAPER"}})).params().update == AbcParams::Update::paper);
  CHECK(as<AbcSolver>(makeSolver("abc")).params().update == AbcParams::Update::karaboga);
  CHECK(as<BatSolver>(makeSolver("bat", {{"frequency", "paper"}})).params().frequency == BatParams::Frequency::paper);
  CHECK(as<AcoSolver>(makeSolver("aco", {{"q", 1}})).params().q == 1.0);  // an integer for a number
  CHECK(as<AcoSolver>(makeSolver("aco", {{"xi", "0.5"}})).params().xi == 0.5);
  CHECK(as<PsoSolver>(makeSolver("pso", {{"synchronous", true}})).params().synchronous);
  CHECK(as<PsoSolver>(makeSolver("pso", {{"synchronous", "true"}})).params().synchronous);
  const auto hybrid = makeSolver("pso_lm", {{"pso.inertia", 0.5}, {"lm.max_iterations", 7}, {"polish_every", 3}});
  const auto& h = as<PsoLmSolver>(hybrid);
  CHECK(h.params().pso.inertia == 0.5);
  CHECK(h.params().lm.max_iterations == 7);
  CHECK(h.params().polish_every == 3);
}

TEST_CASE("registry: bad names, types and values name the key and its range", "[registry]") {
  ParameterError e = errorOf([] { makeSolver("abc", {{"limt", 5}}); });
  CHECK(e.field() == "limt");
  CHECK_THAT(e.what(), Catch::Contains("solver 'abc' has no parameter 'limt'; did you mean 'limit'?"));
  e = errorOf([] { makeSolver("pso_lm", {{"inertia", 0.5}}); });
  CHECK(e.field() == "inertia");
  CHECK_THAT(e.what(), Catch::Contains("did you mean 'pso.inertia'?"));  // the prefix forgotten
  e = errorOf([] { makeSolver("abc", {{"limit", -1}}); });
  CHECK(e.field() == "limit");
  CHECK_THAT(e.what(), Catch::Contains("must be an integer >= 0 (got -1)"));
  e = errorOf([] { makeSolver("abc", {{"limit", 2.5}}); });
  CHECK_THAT(e.what(), Catch::Contains("expected an integer (got 2.5)"));
  e = errorOf([] { makeSolver("abc", {{"limit", "1e3"}}); });
  CHECK_THAT(e.what(), Catch::Contains("expected an integer"));
  e = errorOf([] { makeSolver("abc", {{"limit", "99999999999"}}); });
  CHECK_THAT(e.what(), Catch::Contains("integer in [0, 2147483647]") || Catch::Contains("integer >= 0"));
  e = errorOf([] { makeSolver("abc", {{"update", "papr"}}); });
  CHECK(e.field() == "update");
  CHECK_THAT(e.what(), Catch::Contains("must be one of karaboga, paper (got papr); did you mean 'paper'?"));
  e = errorOf([] { makeSolver("pso", {{"inertia", 1.0}}); });
  CHECK(e.field() == "inertia");
  CHECK_THAT(e.what(), Catch::Contains("must be in [0, 1) (got 1)"));
  e = errorOf([] { makeSolver("pso", {{"inertia", "nan"}}); });
  CHECK_THAT(e.what(), Catch::Contains("finite"));
  e = errorOf([] { makeSolver("pso", {{"inertia", "0.5x"}}); });
  CHECK_THAT(e.what(), Catch::Contains("expected a number (got 0.5x)"));
  e = errorOf([] { makeSolver("pso", {{"synchronous", "yes"}}); });
  CHECK_THAT(e.what(), Catch::Contains("expected true or false"));
  e = errorOf([] { makeSolver("aco", {{"archive_size", 1}}); });
  CHECK_THAT(e.what(), Catch::Contains("must be 0 or an integer in [2, 1000000] (got 1)"));
  // Rules across fields, reported at the key they name.
  e = errorOf([] { makeSolver("ba", {{"f_min", 3.0}}); });
  CHECK(e.field() == "f_max");
  CHECK_THAT(e.what(), Catch::Contains("must be > f_min"));
  e = errorOf([] { makeSolver("pso_lm", {{"lm.max_damping", 1e-4}}); });
  CHECK(e.field() == "lm.max_damping");
  e = errorOf([] { makeSolver("pso", {{"cognitive", 0}, {"social", 0}}); });
  CHECK(e.field() == "social");
  CHECK_THAT(e.what(), Catch::Contains("cognitive + social > 0"));
}

TEST_CASE("descriptions: every range edge is refused, by name and by validate()", "[registry]") {
  for (const SolverInfo& s : registeredSolvers()) {
    for (const ParamInfo& p : s.params) {
      if (p.type != ParamType::Int && p.type != ParamType::Double) continue;
      const bool integer = p.type == ParamType::Int;
      std::vector<double> outside;
      const double step = integer ? 1.0 : 1e-9 * std::max(1.0, std::abs(p.range.min));
      if (std::isfinite(p.range.min) && p.range.min > std::numeric_limits<int>::min())
        outside.push_back(p.range.min_open ? p.range.min : p.range.min - step);
      if (std::isfinite(p.range.max) && p.range.max < std::numeric_limits<int>::max())
        outside.push_back(p.range.max_open ? p.range.max : p.range.max + (integer ? 1.0 : 1e-9 * std::max(1.0, p.range.max)));
      if (!integer) outside.push_back(std::numeric_limits<double>::quiet_NaN());
      for (double x : outside) {
        if (p.range.zero && x == 0.0) continue;
        CAPTURE(s.name, p.name, x);
        const ParamValue v = integer ? ParamValue(static_cast<long long>(x)) : ParamValue(x);
        const ParameterError e = errorOf([&] { makeSolver(s.name, {{p.name, v}}); });
        CHECK(e.field() == p.name);
        CHECK_THAT(e.what(), Catch::Contains("(got "));
      }
      // The defaults themselves are allowed.
      CAPTURE(s.name, p.name);
      CHECK_NOTHROW(makeSolver(s.name, {{p.name, p.default_value}}));
    }
  }
  // validate() on the structs names the struct's field (the nested struct's for the hybrid).
  CHECK(errorOf([] { AbcParams p; p.limit = -1; p.validate(); }).field() == "AbcParams::limit");
  CHECK(errorOf([] { AbcParams p; p.update = static_cast<AbcParams::Update>(7); p.validate(); }).field() ==
        "AbcParams::update");
  CHECK(errorOf([] { BatParams p; p.f_max = 0.0; p.f_min = 0.0; p.validate(); }).field() == "BatParams::f_max");
  CHECK(errorOf([] { BatParams p; p.frequency = static_cast<BatParams::Frequency>(-1); p.validate(); }).field() ==
        "BatParams::frequency");
  CHECK(errorOf([] { PsoLmParams p; p.pso.max_velocity = 2.0; p.validate(); }).field() == "PsoParams::max_velocity");
  CHECK(errorOf([] { PsoLmParams p; p.lm.max_damping = 1e-9; p.validate(); }).field() == "LmParams::max_damping");
}

TEST_CASE("descriptions: defaults and listings agree with the structs", "[registry]") {
  const auto abc = solverInfo("abc").params;
  REQUIRE(abc.size() == 2);
  CHECK(abc[0].name == "limit");
  CHECK(abc[0].type == ParamType::Int);
  CHECK(abc[0].default_value == "0");
  CHECK(abc[1].name == "update");
  CHECK(abc[1].type == ParamType::Enum);
  CHECK(abc[1].values == std::vector<std::string>{"karaboga", "paper"});
  CHECK(abc[1].default_value == "karaboga");
  CHECK(solverInfo("ba").params.back().rangeText() == "yang | paper");
  CHECK(psoParameters().values(PsoParams{}).at("inertia").text() == "0.7298");
  CHECK(psoParameters().values(PsoParams{}).at("synchronous").text() == "false");
  CHECK(lmParameters().values(LmParams{}).at("min_step").text() == "1e-13");
  // Every parameter of every built-in solver is listed with a doc, and the hybrid's are the
  // PSO's and LM's under prefixes.
  for (const SolverInfo& s : registeredSolvers())
    for (const ParamInfo& p : s.params) {
      CAPTURE(s.name, p.name);
      CHECK_FALSE(p.doc.empty());
      CHECK_FALSE(p.default_value.empty());
    }
  CHECK(solverInfo("pso_lm").params.size() == psoParameters().params().size() + lmParameters().params().size() + 3);  // polish_every, restart_samples, restart_exclusion
  const std::string list = solverListText();
  CHECK_THAT(list, Catch::Contains("ba (also bat): Bat algorithm (Yang 2010); parameters: f_min, f_max"));
  const std::string md = solverParamsMarkdown();
  CHECK_THAT(md, Catch::Contains("| `update` | enum | karaboga \\| paper | `karaboga` |"));
}

TEST_CASE("registry: registerSolver refuses bad and taken names", "[registry]") {
  auto factory = [](const ParamMap&) -> std::unique_ptr<Solver> { return std::make_unique<PsoSolver>(); };
  CHECK(errorOf([&] { registerSolver({"pso", {}, "again", {}}, factory); }).field() == "solver");
  CHECK_THAT(errorOf([&] { registerSolver({"my_pso", {"bat"}, "alias taken", {}}, factory); }).what(),
             Catch::Contains("'bat': the name is taken"));
  CHECK_THAT(errorOf([&] { registerSolver({"My-PSO", {}, "bad name", {}}, factory); }).what(),
             Catch::Contains("lower-case letters"));
  CHECK_THAT(errorOf([&] { registerSolver({"dup", {"dup"}, "alias = name", {}}, factory); }).what(),
             Catch::Contains("taken"));
  CHECK_THAT(errorOf([&] { registerSolver({"empty_factory", {}, "", {}}, SolverFactory{}); }).what(),
             Catch::Contains("factory is empty"));
  CHECK_FALSE(hasSolver("my_pso"));
  CHECK_FALSE(hasSolver("dup"));
}
