# cmake -DPYTHON=... -DSCRIPT=... -DRESULTS=... -DOUT=... -P check_bench_figure.cmake
# Runs plot_bench.py on the benchmark's smoke JSON and checks that the figure is a PNG; then
# checks that a JSON without the solvers section is refused with exit code 1 and one line.

file(REMOVE ${OUT})
execute_process(COMMAND ${PYTHON} ${SCRIPT} ${RESULTS} ${OUT} --quiet RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plot_bench.py exited with ${rc}: ${err}")
endif()
if(NOT EXISTS ${OUT})
  message(FATAL_ERROR "${OUT} not written")
endif()
file(READ ${OUT} magic LIMIT 8 HEX)
if(NOT magic STREQUAL "89504e470d0a1a0a")
  message(FATAL_ERROR "${OUT} is not a PNG (starts with ${magic})")
endif()
file(SIZE ${OUT} size)
if(size LESS 20000)
  message(FATAL_ERROR "${OUT} is suspiciously small (${size} bytes)")
endif()

get_filename_component(dir ${OUT} DIRECTORY)
file(WRITE ${dir}/bench_incomplete.json "{\"fk\": [], \"fk_batched_ns\": 1.0}\n")
file(REMOVE ${dir}/bench_incomplete.png)
execute_process(COMMAND ${PYTHON} ${SCRIPT} ${dir}/bench_incomplete.json ${dir}/bench_incomplete.png
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "plot_bench: error: .*solvers")
  message(FATAL_ERROR "incomplete JSON: expected exit 1 naming 'solvers', got ${rc}: ${err}")
endif()
if(EXISTS ${dir}/bench_incomplete.png)
  message(FATAL_ERROR "a figure was written for incomplete data")
endif()
message(STATUS "benchmark figure written; incomplete data refused")
