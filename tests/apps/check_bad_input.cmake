# cmake -DPROGRAM=... -DDIR=... -P check_bad_input.cmake
# Every bad input must exit with 2 and print exactly one line, "paper_experiments: error: ...",
# on stderr, and write nothing.

set(cases
  "--solvers|no_such_solver"
  "--solvers|pso,pso"
  "--runs|0"
  "--points|0"
  "--runs-per-point|0"
  "--population|1"
  "--iterations|0"
  "--experiment|3"
  "--form|papr"
  "--runs|many"
  "--no-such-option")
file(REMOVE_RECURSE ${DIR})
foreach(case IN LISTS cases)
  string(REPLACE "|" ";" args "${case}")
  execute_process(COMMAND ${PROGRAM} ${args} --out-dir ${DIR} --quiet --no-figures
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "'${args}': exit code ${rc}, expected 2 (stderr: ${err})")
  endif()
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines num_lines)
  if(NOT num_lines EQUAL 1 OR NOT err MATCHES "^paper_experiments: error: [^\n]+\n$")
    message(FATAL_ERROR "'${args}': stderr is not one 'paper_experiments: error: ...' line: '${err}'")
  endif()
  if(NOT out STREQUAL "")
    message(FATAL_ERROR "'${args}': wrote to stdout: '${out}'")
  endif()
  if(EXISTS ${DIR})
    message(FATAL_ERROR "'${args}': created ${DIR}")
  endif()
  message(STATUS "'${args}' -> 2: ${err}")
endforeach()
