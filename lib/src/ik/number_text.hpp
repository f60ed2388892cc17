#pragma once
// Numbers in messages (internal), shared by the parameter descriptions and the scene reader.

#include <string>

namespace arcik::detail {

// A printf exponent as people write it: "1e+06" -> "1e6", "1e-07" -> "1e-7".
std::string compactExponent(std::string s);

}  // namespace arcik::detail
