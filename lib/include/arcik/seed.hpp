#pragma once
// Seeds: the one place where arcik derives a seed from another. Every derived stream (a batch's
// targets, a scene's runs, an experiment's records, a planner's goal attempts and waypoint
// candidates) is deriveSeed of the user's seed, so the same seed gives the same results and a
// single solve of a batch can be reproduced from (seed, stream, index) alone.
//
// Thread safety: reentrant constexpr functions.

#include <cstdint>

namespace arcik {

// splitmix64 (Steele, Lea & Flood 2014, "Fast splittable pseudorandom number generators";
// Vigna's constants): its output for state `x`, i.e. the finaliser applied to x + 0x9e37...
// Consecutive or otherwise related inputs give unrelated outputs.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// One step of the splitmix64 generator: advances `state` and returns its next output (how
// xoshiro's state is filled from one seed).
constexpr std::uint64_t splitmix64Next(std::uint64_t& state) {
  const std::uint64_t out = splitmix64(state);
  state += 0x9e3779b97f4a7c15ULL;
  return out;
}

// The seed of element `index` of sub-stream `stream` of `seed`:
//   splitmix64(splitmix64(splitmix64(seed) ^ stream) ^ index).
// `stream` tells apart uses of the same seed (e.g. a waypoint, or a hash of a solver's name;
// 0 where a caller has one stream), `index` the element within it (a target, a run, an
// attempt). Neighbouring seeds, streams and indices give unrelated seeds.
constexpr std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return splitmix64(splitmix64(splitmix64(seed) ^ stream) ^ index);
}

}  // namespace arcik
