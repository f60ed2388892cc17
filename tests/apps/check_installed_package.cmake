# Installs arcik into a temporary prefix, builds docs/examples against it with
# find_package(arcik) and runs the example: the installed package works for a consumer.
# -DBINARY_DIR=<arcik build> -DSOURCE_DIR=<arcik source> -DWORK=<scratch dir>
file(REMOVE_RECURSE ${WORK})
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok\n${out}")
endfunction()
run("install" ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${WORK}/prefix)
if(NOT EXISTS ${WORK}/prefix/lib/cmake/arcik/arcikConfig.cmake AND
   NOT EXISTS ${WORK}/prefix/lib64/cmake/arcik/arcikConfig.cmake)
  file(GLOB_RECURSE found ${WORK}/prefix/*arcikConfig.cmake)
  if(NOT found)
    message(FATAL_ERROR "no arcikConfig.cmake installed under ${WORK}/prefix")
  endif()
endif()
run("configure the example" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/docs/examples -B ${WORK}/build
    -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_BUILD_TYPE=Release)
run("build the example" ${CMAKE_COMMAND} --build ${WORK}/build)
run("run the example" ${WORK}/build/plan_with_arcik)
run("run the custom solver example" ${WORK}/build/solve_with_differential_evolution)
