find_package(Catch2 2 REQUIRED)
include(Catch)

# One test binary for the whole suite keeps link time low on 2 cores.
file(GLOB_RECURSE ARCIK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER ARCIK_TEST_SOURCES EXCLUDE REGEX "/(o0|install|viewer)/")  # programs of their own (below; tests/install, tests/viewer)
list(FILTER ARCIK_TEST_SOURCES EXCLUDE REGEX "/apps/registered_solver_apps.cpp$")  # a program of its own, below
# The experiment loops live with the programs (apps/analysis); without the apps, built here.
if(NOT TARGET arcik_analysis)
  add_subdirectory(${PROJECT_SOURCE_DIR}/apps/analysis ${CMAKE_CURRENT_BINARY_DIR}/analysis_lib)
endif()
# The third-party solver example is built into the suite too (tests/ik/test_custom_solver.cpp).
add_executable(arcik_tests ${ARCIK_TEST_SOURCES} ${PROJECT_SOURCE_DIR}/docs/examples/differential_evolution.cpp)
target_link_libraries(arcik_tests PRIVATE arcik::arcik Catch2::Catch2)
target_link_libraries(arcik_tests PRIVATE arcik_analysis)
# lib/src: the tests hold the internal kernels against their reference versions.
target_include_directories(arcik_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib/src
                                               ${PROJECT_SOURCE_DIR}/docs/examples)
target_compile_definitions(arcik_tests PRIVATE
  ARCIK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ARCIK_BINARY_DIR="${PROJECT_BINARY_DIR}")
catch_discover_tests(arcik_tests PROPERTIES TIMEOUT 300)

# The SIMD clones of the batched FK and the GA built at -O0, as in a Debug build, from the
# library's sources (tests/o0/simd_clones.cpp says why). Its own objects of those two files take
# precedence over the static library's.
if(NOT BUILD_SHARED_LIBS)
  add_executable(arcik_simd_o0 o0/simd_clones.cpp ${PROJECT_SOURCE_DIR}/lib/src/kinematics/forward_kinematics.cpp
                               ${PROJECT_SOURCE_DIR}/lib/src/ik/kernels/ga_breed.cpp)
  target_include_directories(arcik_simd_o0 PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
  target_compile_options(arcik_simd_o0 PRIVATE -O0 -fno-trapping-math -fno-math-errno -ffp-contract=off)
  target_link_libraries(arcik_simd_o0 PRIVATE arcik::arcik)
  target_include_directories(arcik_simd_o0 PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
  add_test(NAME simd_clones_at_O0 COMMAND arcik_simd_o0)
endif()

# End-to-end tests of paper_experiments (docs/experiments.md), run by ctest only.
if(TARGET paper_experiments)
  set(ARCIK_SMOKE_DIR ${CMAKE_BINARY_DIR}/smoke)
  add_test(NAME paper_experiments_smoke
           COMMAND paper_experiments --runs 3 --points 3 --out-dir ${ARCIK_SMOKE_DIR} --quiet --no-figures)
  set_tests_properties(paper_experiments_smoke PROPERTIES FIXTURES_SETUP experiments_smoke LABELS experiments)

  add_test(NAME paper_experiments_smoke_records
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:paper_experiments> -DDIR=${ARCIK_SMOKE_DIR}
                   -DRUNS=3 -DPOINTS=3 -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_experiment_records.cmake)
  # RESOURCE_LOCK: the figure test writes temporary files into the directory this test checks
  # for leftovers; run in parallel (ctest -j), it would see them.
  set_tests_properties(paper_experiments_smoke_records PROPERTIES
                       FIXTURES_REQUIRED experiments_smoke LABELS experiments RESOURCE_LOCK experiments_smoke_dir)

  add_test(NAME paper_experiments_bad_input
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:paper_experiments> -DDIR=${CMAKE_BINARY_DIR}/smoke_bad
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_bad_input.cmake)
  set_tests_properties(paper_experiments_bad_input PROPERTIES LABELS experiments)

  # --form canonical | paper | both: the paper's literal reading, recorded in every table.
  add_test(NAME paper_experiments_forms
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_forms.sh $<TARGET_FILE:paper_experiments>
                   ${CMAKE_BINARY_DIR}/paper_forms)
  set_tests_properties(paper_experiments_forms PROPERTIES LABELS experiments TIMEOUT 300)

  # The figures need Debian's matplotlib behind /usr/bin/python3; without it the test is not added.
  execute_process(COMMAND /usr/bin/python3 -c "import matplotlib, numpy"
                  RESULT_VARIABLE ARCIK_HAVE_MATPLOTLIB OUTPUT_QUIET ERROR_QUIET)
  if(ARCIK_HAVE_MATPLOTLIB EQUAL 0)
    add_test(NAME plot_experiments_figures
             COMMAND ${CMAKE_COMMAND} -DPYTHON=/usr/bin/python3
                     -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/plot_experiments.py -DDIR=${ARCIK_SMOKE_DIR}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_figures.cmake)
    set_tests_properties(plot_experiments_figures PROPERTIES
                         FIXTURES_REQUIRED experiments_smoke LABELS experiments RESOURCE_LOCK experiments_smoke_dir)
  else()
    message(STATUS "arcik: /usr/bin/python3 has no matplotlib/numpy: figure test skipped")
  endif()
endif()

# The installed package: cmake --install into a scratch prefix, then docs/examples builds
# against it with find_package(arcik) and plans a motion (docs/planning.md).
add_test(NAME installed_package_consumer
         COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_installed_package.cmake)
set_tests_properties(installed_package_consumer PROPERTIES LABELS install TIMEOUT 600)

# plan_scene end to end (docs/plan_scene.md): exit codes, JSON records, bad input, and the
# figure when /usr/bin/python3 has matplotlib.
if(TARGET plan_scene)
  set(ARCIK_CHECK_FIGURE OFF)
  if(ARCIK_HAVE_MATPLOTLIB EQUAL 0)
    set(ARCIK_CHECK_FIGURE ON)
  endif()
  add_test(NAME plan_scene_end_to_end
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:plan_scene> -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DDIR=${CMAKE_BINARY_DIR}/plan_scene_smoke -DCHECK_FIGURE=${ARCIK_CHECK_FIGURE}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_plan_scene.cmake)
  set_tests_properties(plan_scene_end_to_end PROPERTIES LABELS apps)
  # Ctrl-C, SIGTERM and --time-limit: the best result so far, marked as interrupted.
  add_test(NAME plan_scene_interrupt
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_interrupt.sh $<TARGET_FILE:plan_scene>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/plan_scene_interrupt)
  set_tests_properties(plan_scene_interrupt PROPERTIES LABELS apps TIMEOUT 120)
  # docs/scene_format.md: every yaml example loads, every quoted error message is plan_scene's.
  add_test(NAME docs_scene_examples
           COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_scene_examples.py $<TARGET_FILE:plan_scene>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/docs_scene_examples)
  set_tests_properties(docs_scene_examples PROPERTIES LABELS docs TIMEOUT 300)
  # The scenes with extensible sections, a placed base, tendons, direction and pose goals: every
  # claim of their results re-checked independently (tests/scenes/check_scene_claims.py), and
  # the success of their angular goals and the respect of tendon limits.
  execute_process(COMMAND /usr/bin/python3 -c "import numpy" RESULT_VARIABLE ARCIK_HAVE_NUMPY OUTPUT_QUIET ERROR_QUIET)
  if(ARCIK_HAVE_NUMPY EQUAL 0)
    set(ARCIK_CLAIM_SCENES ${PROJECT_SOURCE_DIR}/scenes/extensible_5dof.yaml ${PROJECT_SOURCE_DIR}/scenes/placed_base_6dof.yaml
                           ${PROJECT_SOURCE_DIR}/scenes/tendon_limited.yaml ${PROJECT_SOURCE_DIR}/scenes/paper_confined.yaml)
    add_test(NAME scene_claims
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/check_scene_claims.py --self-test
                     $<TARGET_FILE:plan_scene> ${CMAKE_BINARY_DIR}/scene_claims ${ARCIK_CLAIM_SCENES})
    add_test(NAME scene_angular_goals
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/check_scene_claims.py --require-angular
                     $<TARGET_FILE:plan_scene> ${CMAKE_BINARY_DIR}/scene_angular_goals ${ARCIK_CLAIM_SCENES})
    set_tests_properties(scene_claims scene_angular_goals PROPERTIES LABELS apps TIMEOUT 300)
  endif()
  # The figure of docs/model.md: the tendon displacements model_figure states against the
  # lengths of the tendon paths it samples, then the drawing.
  if(ARCIK_HAVE_MATPLOTLIB EQUAL 0)
    add_test(NAME model_figure
             COMMAND sh -c "\"$1\" \"$2/model_figure.json\" && /usr/bin/python3 \"$3\" --check \"$2/model_figure.json\" \"$2/model_figure.png\" && test -s \"$2/model_figure.png\""
                     sh $<TARGET_FILE:model_figure> ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/scripts/plot_model.py)
    set_tests_properties(model_figure PROPERTIES LABELS apps TIMEOUT 120)
  endif()
  # The plotting scripts (docs/errors.md E38-E40): large scenes within 500 MB, interruption and
  # write failures leave nothing behind.
  if(ARCIK_HAVE_MATPLOTLIB EQUAL 0)
    add_test(NAME plot_scene_large_figures
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_figure_limits.py large
                     $<TARGET_FILE:plan_scene> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/plot_scene_large)
    set_tests_properties(plot_scene_large_figures PROPERTIES LABELS apps TIMEOUT 300)
    add_test(NAME plot_scripts_interrupt
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_figure_limits.py interrupt
                     ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/plot_scripts_interrupt)
    set_tests_properties(plot_scripts_interrupt PROPERTIES LABELS apps TIMEOUT 180)
  endif()
  # Every program's outputs (docs/errors.md E30-E36): refused before the work, stale temporaries,
  # a stop during the figure (a fake slow plotter), Latin-1 names, strict numbers, --records.
  if(TARGET paper_experiments AND TARGET confined_experiment AND TARGET trajectory_experiment AND TARGET arcik_bench)
    add_test(NAME apps_outputs
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_outputs.sh $<TARGET_FILE_DIR:plan_scene>
                     ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/apps_outputs)
    set_tests_properties(apps_outputs PROPERTIES LABELS apps TIMEOUT 600)
  endif()
endif()
if(TARGET confined_experiment)
  add_test(NAME confined_experiment_smoke
           COMMAND confined_experiment --runs 10 --out-dir ${CMAKE_BINARY_DIR}/experiment3_smoke --quiet --no-figures)
  set_tests_properties(confined_experiment_smoke PROPERTIES LABELS experiments)
endif()
if(TARGET trajectory_experiment)
  add_test(NAME trajectory_experiment_smoke
           COMMAND trajectory_experiment --seeds 1 --out-dir ${CMAKE_BINARY_DIR}/trajectory_smoke --quiet --no-figures)
  set_tests_properties(trajectory_experiment_smoke PROPERTIES LABELS experiments)
endif()

# The benchmark program's smoke mode (a few iterations of every section) keeps it working.
if(TARGET arcik_bench)
  add_test(NAME arcik_bench_smoke COMMAND arcik_bench --smoke --out ${CMAKE_BINARY_DIR}/bench_smoke/arcik_bench.md
                                          --json ${CMAKE_BINARY_DIR}/bench_smoke/arcik_bench.json)
  set_tests_properties(arcik_bench_smoke PROPERTIES LABELS bench TIMEOUT 300 FIXTURES_SETUP bench_smoke)
  if(ARCIK_HAVE_MATPLOTLIB EQUAL 0)
    add_test(NAME plot_bench_figure
             COMMAND ${CMAKE_COMMAND} -DPYTHON=/usr/bin/python3 -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/plot_bench.py
                     -DRESULTS=${CMAKE_BINARY_DIR}/bench_smoke/arcik_bench.json -DOUT=${CMAKE_BINARY_DIR}/bench_smoke/bench.png
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_bench_figure.cmake)
    set_tests_properties(plot_bench_figure PROPERTIES FIXTURES_REQUIRED bench_smoke LABELS bench)
    add_test(NAME plot_tails_figure
             COMMAND ${CMAKE_COMMAND} -DPYTHON=/usr/bin/python3 -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/plot_tails.py
                     -DRESULTS=${CMAKE_BINARY_DIR}/bench_smoke/arcik_bench.json -DOUT=${CMAKE_BINARY_DIR}/bench_smoke/tails.png
                     -DPROG=plot_tails -DMISSING=pose -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_bench_figure.cmake)
    set_tests_properties(plot_tails_figure PROPERTIES FIXTURES_REQUIRED bench_smoke LABELS bench)
  endif()
endif()

# The include graph against the layers (docs/architecture.md): model -> kinematics -> collision
# -> cost -> ik -> planning -> io; no OMPL outside planning/, no FCL or yaml-cpp in installed
# headers. The self-test shows each rule catching a made-up violation.
add_test(NAME include_layers COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME include_layers_self_test COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_layers.py --self-test)
set_tests_properties(include_layers include_layers_self_test PROPERTIES LABELS layers)
# Code comments (docs/architecture.md): no issue numbers, and every file a comment names exists.
add_test(NAME code_comments COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_comments.py ${PROJECT_SOURCE_DIR})
add_test(NAME code_comments_self_test COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_comments.py --self-test)
set_tests_properties(code_comments code_comments_self_test PROPERTIES LABELS docs)

# Solver parameters by name (docs/solvers.md): --param and scenes' params in both programs,
# plan_scene --list-solvers, and a solver registered by a program of one's own
# (registered_solver_apps.cpp, over program_mains.hpp) run by name through both.
if(TARGET arcik_plan_scene AND TARGET arcik_paper_experiments)
  add_executable(registered_solver_apps apps/registered_solver_apps.cpp
                                        ${PROJECT_SOURCE_DIR}/docs/examples/differential_evolution.cpp)
  target_include_directories(registered_solver_apps PRIVATE ${PROJECT_SOURCE_DIR}/docs/examples)
  target_link_libraries(registered_solver_apps PRIVATE arcik::tools)
  target_compile_options(registered_solver_apps PRIVATE -Wall -Wextra -Wpedantic)
  add_test(NAME solver_params_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/check_params.sh $<TARGET_FILE_DIR:plan_scene>
                   $<TARGET_FILE_DIR:registered_solver_apps> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/solver_params_cli)
  set_tests_properties(solver_params_cli PROPERTIES LABELS apps TIMEOUT 300)
  # docs/solvers.md's parameter tables are the registry's (scripts/solver_tables.sh regenerates them).
  add_test(NAME docs_solver_tables
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/solver_tables.sh --check $<TARGET_FILE:plan_scene>
                   ${PROJECT_SOURCE_DIR}/docs/solvers.md)
  set_tests_properties(docs_solver_tables PROPERTIES LABELS docs)
endif()

# The interactive page and the demo scene's planned motion (tests/viewer/CMakeLists.txt).
if(TARGET plan_scene)
  add_subdirectory(viewer)
endif()
