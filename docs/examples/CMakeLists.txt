# A motion planner of your own that links an installed arcik:
#   cmake -S docs/examples -B build-example -DCMAKE_PREFIX_PATH=/path/to/arcik/prefix
#   cmake --build build-example && ./build-example/plan_with_arcik
cmake_minimum_required(VERSION 3.16)
project(arcik_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Only what the planner needs: arcik::planning brings arcik::collision and arcik::core (README
# "Installing"); find_package(arcik) alone and arcik::arcik give every component.
find_package(arcik REQUIRED COMPONENTS planning)

add_executable(plan_with_arcik plan_with_arcik.cpp)
target_link_libraries(plan_with_arcik PRIVATE arcik::planning)

# A solver of your own against the installed headers (docs/solvers.md, "Writing your own solver"):
# the IK core alone.
add_executable(solve_with_differential_evolution differential_evolution.cpp solve_with_differential_evolution.cpp)
target_link_libraries(solve_with_differential_evolution PRIVATE arcik::core)
