# libFuzzer harnesses (docs/hardening.md). Built only with ARCIK_BUILD_FUZZERS=ON and clang; the
# top level adds -fsanitize=fuzzer-no-link to the library, and ARCIK_SANITIZE (address,undefined
# in scripts/fuzz.sh) to everything.
foreach(harness fuzz_scene fuzz_stl fuzz_mesh)  # checks in fuzz_checks.hpp
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE arcik::arcik)
  target_compile_options(${harness} PRIVATE -Wall -Wextra -fsanitize=fuzzer)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()
