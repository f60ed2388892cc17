cmake_minimum_required(VERSION 3.19)
# ctest plan_scene_cli: --version, --list-planners and --planner (docs/plan_scene.md; docs/errors.md E57).
# -DPROGRAM=<plan_scene> -DSOURCE=<arcik source> -DDIR=<scratch> -DVERSION=<project version>
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
function(run_plan expected_rc)
  execute_process(COMMAND ${PROGRAM} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "plan_scene ${ARGN}: exit ${rc}, expected ${expected_rc}\nstdout: ${out}\nstderr: ${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
  set(last_err "${err}" PARENT_SCOPE)
endfunction()

# --version: the project version, no path; works without a scene.
run_plan(0 --version)
string(STRIP "${last_out}" v)
if(NOT v MATCHES "^plan_scene \\(arcik\\) ${VERSION}( \\(git [^ /]+\\))?$")
  message(FATAL_ERROR "--version printed '${v}'")
endif()

# --list-planners: one name a line, the default among them.
run_plan(0 --list-planners)
string(REGEX REPLACE "\n$" "" names "${last_out}")
string(REPLACE "\n" ";" names "${names}")
list(LENGTH names n)
if(n LESS 10 OR NOT "rrtconnect" IN_LIST names OR NOT "prm" IN_LIST names)
  message(FATAL_ERROR "--list-planners printed ${n} names: ${last_out}")
endif()

# --planner: an unknown name is exit 2 with the nearest known one, before any work.
run_plan(2 ${SOURCE}/scenes/paper_confined.yaml --planner rrtconect --out ${DIR}/bad.json --no-figure)
if(NOT last_err MATCHES "unknown planner 'rrtconect' \\(did you mean 'rrtconnect'\\?\\)" OR EXISTS ${DIR}/bad.json)
  message(FATAL_ERROR "unknown --planner: ${last_err}")
endif()
run_plan(2 ${SOURCE}/scenes/paper_confined.yaml --planner zzzzzzzz --out ${DIR}/bad.json --no-figure)
if(last_err MATCHES "did you mean" OR NOT last_err MATCHES "unknown planner")
  message(FATAL_ERROR "a far-off --planner got a suggestion: ${last_err}")
endif()
# A scene without a planning section has nothing to plan.
run_plan(2 ${SOURCE}/scenes/example_minimal.yaml --planner prm --out ${DIR}/bad.json --no-figure)
if(NOT last_err MATCHES "no planning section")
  message(FATAL_ERROR "--planner without planning: ${last_err}")
endif()
# A known one (any case) replaces the scene's planner, and the result says so.
execute_process(COMMAND ${PROGRAM} ${SOURCE}/scenes/paper_confined.yaml --planner BiTRRT --out ${DIR}/ok.json
                        --no-figure --quiet RESULT_VARIABLE rc)
if(NOT (rc EQUAL 0 OR rc EQUAL 3))  # 3: no motion found; the result is written all the same
  message(FATAL_ERROR "--planner BiTRRT: exit ${rc}")
endif()
file(READ ${DIR}/ok.json json)
string(JSON p GET "${json}" planning planner)
string(JSON tp GET "${json}" trajectory planner)
if(NOT p STREQUAL "bitrrt" OR NOT tp STREQUAL "bitrrt")
  message(FATAL_ERROR "--planner BiTRRT: the result records '${p}' / '${tp}'")
endif()
