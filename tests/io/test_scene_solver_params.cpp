// The `solver.params` section of scene files: the solver's own parameters by the names, types
// and ranges of its description (arcik/ik/params.hpp); errors at file:line:column with the key.

#include <catch2/catch.hpp>

#include "arcik/ik/solver_registry.hpp"
#include "arcik/io/scene.hpp"

using namespace arcik;

namespace {

const std::string kHead = "robot: {preset: dcm_s_cdcr}\ngoal: {position: [0, 0, 300]}\n";

SceneError errorOf(const std::string& text) {
  try {
    parseScene(text, "inline.yaml");
  } catch (const SceneError& e) {
    return e;
  }
  FAIL("no SceneError for:\n" << text);
  throw;  // unreachable
}

}  // namespace

TEST_CASE("solver params: read by the solver's description", "[scene][registry]") {
  Scene s = parseScene(kHead + "solver: {name: abc, params: {limit: 50, update: paper}}\n", "s.yaml");
  CHECK(s.solver.name == "abc");
  REQUIRE(s.solver.params.size() == 2);
  CHECK(s.solver.params.at("limit") == ParamValue(50));
  CHECK(s.solver.params.at("update") == ParamValue("paper"));
  CHECK_NOTHROW(makeSolver(s.solver.name, s.solver.params));

  // An alias names the solver; the canonical name is stored.
  s = parseScene(kHead + "solver:\n  name: bat\n  params:\n    frequency: paper\n    f_max: 3\n", "s.yaml");
  CHECK(s.solver.name == "ba");
  CHECK(s.solver.params.at("frequency") == ParamValue("paper"));
  CHECK(s.solver.params.at("f_max") == ParamValue(3.0));

  // The hybrid's nested parameters, and the default solver when no name is given.
  s = parseScene(kHead + "solver: {params: {pso.inertia: 0.5, lm.max_iterations: 9, polish_every: 1}}\n", "s.yaml");
  CHECK(s.solver.name == "pso_lm");
  CHECK(s.solver.params.size() == 3);
  s = parseScene(kHead + "solver: {name: pso, params: {synchronous: true}}\n", "s.yaml");
  CHECK(s.solver.params.at("synchronous") == ParamValue(true));
  s = parseScene(kHead + "solver: {name: ga}\n", "s.yaml");
  CHECK(s.solver.params.empty());
}

TEST_CASE("solver params: unknown keys, with a did-you-mean", "[scene][registry]") {
  CHECK_THAT(errorOf(kHead + "solver: {name: abc, params: {limt: 50}}\n").what(),
             Catch::Equals("inline.yaml:3:30: solver.params.limt: unknown key for solver 'abc'; did you mean 'limit'?"));
  // The key of another solver.
  CHECK_THAT(errorOf(kHead + "solver: {name: pso, params: {limit: 50}}\n").what(),
             Catch::StartsWith("inline.yaml:3:30: solver.params.limit: unknown key for solver 'pso' (allowed: inertia,"));
  CHECK_THAT(errorOf(kHead + "solver: {params: {inertia: 0.5}}\n").what(),
             Catch::Contains("solver.params.inertia: unknown key for solver 'pso_lm'"));
  CHECK_THAT(errorOf(kHead + "solver: {name: abc, params: [limit, 50]}\n").what(),
             Catch::Contains("solver.params: expected a map (keys: limit, update)"));
  CHECK_THAT(errorOf(kHead + "solver: {name: abc, params: {limit: 1, limit: 2}}\n").what(),
             Catch::Contains("solver.params.limit: duplicate key"));
}

TEST_CASE("solver params: types and ranges name the key", "[scene][registry]") {
  CHECK_THAT(errorOf(kHead + "solver: {name: abc, params: {limit: -1}}\n").what(),
             Catch::Equals("inline.yaml:3:37: solver.params.limit: must be an integer >= 0 (got -1)"));
  CHECK_THAT(errorOf(kHead + "solver: {name: abc, params: {limit: 2.5}}\n").what(),
             Catch::Contains("solver.params.limit: expected an integer, got '2.5'"));
  CHECK_THAT(errorOf(kHead + "solver: {name: abc, params: {update: papr}}\n").what(),
             Catch::Contains("solver.params.update: unknown value of update 'papr'; did you mean 'paper'?"));
  CHECK_THAT(errorOf(kHead + "solver: {name: pso, params: {inertia: 1}}\n").what(),
             Catch::Contains("solver.params.inertia: must be in [0, 1) (got 1)"));
  CHECK_THAT(errorOf(kHead + "solver: {name: pso, params: {inertia: .nan}}\n").what(),
             Catch::Contains("solver.params.inertia: must be a finite number"));
  CHECK_THAT(errorOf(kHead + "solver: {name: pso, params: {synchronous: yes}}\n").what(),
             Catch::Contains("solver.params.synchronous: expected true or false, got 'yes'"));
  CHECK_THAT(errorOf(kHead + "solver: {name: aco, params: {archive_size: 1}}\n").what(),
             Catch::Contains("solver.params.archive_size: must be 0 or an integer in [2, 1000000] (got 1)"));
  // A rule across fields, at the key it names.
  const SceneError e = errorOf(kHead + "solver:\n  name: ba\n  params:\n    f_min: 3\n    f_max: 2.5\n");
  CHECK(e.key() == "solver.params.f_max");
  CHECK(e.line() == 7);
  CHECK_THAT(e.message(), Catch::Equals("must be > f_min"));
  CHECK_THAT(errorOf(kHead + "solver: {params: {lm.initial_damping: 1e11}}\n").what(),
             Catch::Contains("solver.params: lm.max_damping: must be > initial_damping"));
}
