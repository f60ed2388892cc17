// libFuzzer harness: bytes -> a mesh obstacle (or an STL file) and robot configurations through
// the collision checker, against brute force (fuzz_checks.hpp, checkMesh).
// scripts/fuzz.sh mesh <seconds>; docs/hardening.md.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  arcik::fuzz::checkMesh(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
