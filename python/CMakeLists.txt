# The Python module `arcik` (docs/python.md): the extension arcik._arcik (pybind11) beside the
# package's Python files, in <build>/python/arcik, so that PYTHONPATH=<build>/python imports it.
# ARCIK_PYTHON: AUTO (built when pybind11 and the interpreter's headers are found), ON, OFF.
# The interpreter is /usr/bin/python3 unless Python_EXECUTABLE says otherwise (the one Debian's
# python3-pybind11, python3-numpy and python3-pytest are installed for).
if(ARCIK_PYTHON STREQUAL "ON")
  set(_arcik_py_required REQUIRED)
else()
  set(_arcik_py_required QUIET)
endif()
if(NOT ARCIK_BUILD_APPS)
  if(ARCIK_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "ARCIK_PYTHON=ON needs ARCIK_BUILD_APPS=ON (plan_scene's result code)")
  endif()
  message(STATUS "arcik: no Python module (ARCIK_BUILD_APPS is OFF)")
  return()
endif()
# A sanitized or fuzzing build's module would not load into a plain interpreter.
if((ARCIK_SANITIZE OR ARCIK_BUILD_FUZZERS) AND NOT ARCIK_PYTHON STREQUAL "ON")
  message(STATUS "arcik: no Python module in a sanitizer or fuzzing build (ARCIK_PYTHON=ON forces it)")
  return()
endif()
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter of the Python module")
endif()
find_package(Python 3.7 COMPONENTS Interpreter Development.Module ${_arcik_py_required})
if(NOT Python_FOUND)
  message(STATUS "arcik: Python headers not found: no Python module (Debian: python3-dev)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG ${_arcik_py_required})
if(NOT pybind11_FOUND)
  message(STATUS "arcik: pybind11 not found: no Python module (Debian: pybind11-dev python3-pybind11)")
  return()
endif()
message(STATUS "arcik: Python module for ${Python_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

set(ARCIK_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/arcik)
pybind11_add_module(_arcik src/module.cpp src/common.cpp src/model.cpp src/ik.cpp src/collision.cpp src/scene.cpp src/bench.cpp src/viewer.cpp)
target_link_libraries(_arcik PRIVATE arcik::arcik arcik_scene_report arcik_viewer arcik_build_flags)
target_include_directories(_arcik PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_compile_options(_arcik PRIVATE -Wall -Wextra)
set_target_properties(_arcik PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARCIK_PYTHON_PACKAGE_DIR})
# The program libraries it links are static: position-independent for a shared module.
set_target_properties(arcik_scene_report arcik_viewer arcik_app_support arcik_analysis PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The package's Python files, linked into the build tree's package folder.
file(GLOB ARCIK_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/arcik/*.py ${CMAKE_CURRENT_SOURCE_DIR}/arcik/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/arcik/py.typed)
file(MAKE_DIRECTORY ${ARCIK_PYTHON_PACKAGE_DIR})
foreach(_f IN LISTS ARCIK_PYTHON_FILES)
  get_filename_component(_name ${_f} NAME)
  file(CREATE_LINK ${_f} ${ARCIK_PYTHON_PACKAGE_DIR}/${_name} SYMBOLIC)
endforeach()

# cmake --install: the package into the interpreter's site folder under the prefix. Debian's
# python3 searches <prefix>/lib/python3/dist-packages for /usr and /usr/local; elsewhere the
# versioned site-packages (add it to PYTHONPATH for another prefix).
execute_process(COMMAND ${Python_EXECUTABLE} -c "import sys; print(int(any(p.endswith('/lib/python3/dist-packages') for p in sys.path)))"
                OUTPUT_VARIABLE _arcik_debian OUTPUT_STRIP_TRAILING_WHITESPACE)
if(_arcik_debian STREQUAL "1")
  set(_arcik_py_dir lib/python3/dist-packages)
else()
  set(_arcik_py_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
endif()
set(ARCIK_PYTHON_INSTALL_DIR ${_arcik_py_dir} CACHE STRING "Where cmake --install puts the arcik package (relative to the prefix)")
install(TARGETS _arcik LIBRARY DESTINATION ${ARCIK_PYTHON_INSTALL_DIR}/arcik COMPONENT python)
install(FILES ${ARCIK_PYTHON_FILES} DESTINATION ${ARCIK_PYTHON_INSTALL_DIR}/arcik COMPONENT python)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/arcik_workspace DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT python)

# The pytest suite (python/tests), one ctest entry per file; the C++ side of its identity tests.
if(ARCIK_BUILD_TESTS)
  add_executable(arcik_python_reference tests/reference.cpp)
  target_link_libraries(arcik_python_reference PRIVATE arcik::arcik arcik_build_flags)
  target_compile_options(arcik_python_reference PRIVATE -Wall -Wextra -Wpedantic)
  add_dependencies(_arcik arcik_python_reference plan_scene)
  file(GLOB ARCIK_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(_t IN LISTS ARCIK_PYTHON_TESTS)
    get_filename_component(_name ${_t} NAME_WE)
    string(REGEX REPLACE "^test_" "python_" _name ${_name})
    add_test(NAME ${_name} COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${_t}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${_name} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};ARCIK_BUILD_DIR=${PROJECT_BINARY_DIR};ARCIK_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg"
      TIMEOUT 300)
  endforeach()
endif()
