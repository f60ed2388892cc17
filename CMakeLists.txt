cmake_minimum_required(VERSION 3.16)
project(arcik VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Collision-aware inverse kinematics and motion planning for continuum robots")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ARCIK_BUILD_TESTS "Build the Catch2 test suite" ON)
option(ARCIK_BUILD_APPS "Build the command-line programs" ON)
option(ARCIK_NATIVE "Tune for the build machine (-march=native); not portable" OFF)
option(ARCIK_BUILD_FUZZERS "Build the libFuzzer harnesses under fuzz/ (clang only; docs/hardening.md)" OFF)
# Sanitizers for every target of this build (docs/hardening.md): "address,undefined" or "thread".
# Any report aborts the program (-fno-sanitize-recover=all), so a test run under it fails.
set(ARCIK_SANITIZE "" CACHE STRING "Build with -fsanitize=<list>: address,undefined | thread | empty")

if(ARCIK_SANITIZE)
  if(ARCIK_SANITIZE MATCHES "thread" AND ARCIK_SANITIZE MATCHES "address")
    message(FATAL_ERROR "ARCIK_SANITIZE: thread cannot be combined with address")
  endif()
  # -O1 -g: readable stacks at a tolerable speed; frame pointers for the fast unwinder.
  add_compile_options(-fsanitize=${ARCIK_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g)
  add_link_options(-fsanitize=${ARCIK_SANITIZE})
endif()
if(ARCIK_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ARCIK_BUILD_FUZZERS needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  # Coverage instrumentation for the library; the harnesses add libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(ompl REQUIRED)
# FCL 0.7 (Debian: brings ccd, octomap, Eigen); private: no FCL type appears in arcik's headers.
find_package(fcl REQUIRED)

file(GLOB_RECURSE ARCIK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/src/*.cpp)
add_library(arcik ${ARCIK_SOURCES})
add_library(arcik::arcik ALIAS arcik)
target_include_directories(arcik PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/lib/include>
  $<INSTALL_INTERFACE:include>)
# The internal kernels (lib/src/ik/kernels: fast math, lanes, evaluation windows) are included as
# "ik/kernels/..." by the library and its tests only; they are not installed.
target_include_directories(arcik PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/lib/src)
# OMPL 1.5 ships no imported target: its planning types are part of arcik's public API. Its
# OMPL_LIBRARIES also names Boost and ODE development libraries that libompl.so already links
# itself; linking libompl alone spares users those -dev packages.
# arcik_ompl_target() (cmake/ArcikOmpl.cmake) wraps it as the imported target ompl::ompl, here
# and in the installed arcikConfig.cmake alike.
include(cmake/ArcikOmpl.cmake)
arcik_ompl_target()
target_link_libraries(arcik PUBLIC Eigen3::Eigen Threads::Threads ompl::ompl PRIVATE yaml-cpp fcl)
target_compile_options(arcik PRIVATE -Wall -Wextra -Wpedantic)
# The batched FK (forward_kinematics.cpp) chooses between series and ratio forms by selects;
# GCC turns those into vector blends only when it may evaluate both arms, which
# -fno-trapping-math allows. It changes no value: arcik never reads floating-point exception flags.
# Its AVX-512 clone must not fuse a * b + c (AVX-512F has FMA instructions, and GCC contracts by
# default): every width of the tip FK then does the same IEEE operations and gives the scalar
# FK's bits, in every build. (Eigen's own FMA intrinsics in -march=native builds, used by the
# Jacobian and the frames in this file, are not affected.)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/lib/src/kinematics/forward_kinematics.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=off")
# The GA's operators run on lanes (ga.cpp); GCC turns their per-lane sqrt into one vector
# instruction only when sqrt need not set errno. arcik never reads errno.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/lib/src/ik/solvers/ga.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
if(ARCIK_NATIVE)
  target_compile_options(arcik PUBLIC -march=native)
endif()
set_target_properties(arcik PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Installation: headers, the library and arcikConfig.cmake, so that other projects use
#   find_package(arcik REQUIRED)  and  target_link_libraries(app PRIVATE arcik::arcik)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(arcik PROPERTIES EXPORT_NAME arcik)
install(TARGETS arcik EXPORT arcikTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY lib/include/arcik DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(ARCIK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/arcik)
install(EXPORT arcikTargets NAMESPACE arcik:: DESTINATION ${ARCIK_CMAKE_DIR})
configure_package_config_file(cmake/arcikConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/arcikConfig.cmake
                              INSTALL_DESTINATION ${ARCIK_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/arcikConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/arcikConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/arcikConfigVersion.cmake
              cmake/ArcikOmpl.cmake
        DESTINATION ${ARCIK_CMAKE_DIR})

if(ARCIK_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(ARCIK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ARCIK_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
