// The one seed-derivation utility (arcik/seed.hpp) and its users.
#include <catch2/catch.hpp>
#include <set>
#include <string>

#include "analysis/experiments.hpp"
#include "analysis/scene_runs.hpp"
#include "arcik/ik/batch.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/seed.hpp"

using namespace arcik;

TEST_CASE("splitmix64 and deriveSeed", "[seed]") {
  // splitmix64's first outputs for state 0 (Vigna's reference splitmix64.c).
  std::uint64_t state = 0;
  CHECK(splitmix64Next(state) == 0xe220a8397b1dcdafULL);
  CHECK(splitmix64Next(state) == 0x6e789e6aa1b965f4ULL);
  CHECK(splitmix64Next(state) == 0x06c45d188009454fULL);
  CHECK(splitmix64(0) == 0xe220a8397b1dcdafULL);
  static_assert(deriveSeed(1, 2, 3) == splitmix64(splitmix64(splitmix64(1) ^ 2) ^ 3), "the documented formula");
  // Neighbouring seeds, streams and indices give distinct seeds.
  std::set<std::uint64_t> seen;
  for (std::uint64_t s = 0; s < 8; ++s)
    for (std::uint64_t t = 0; t < 8; ++t)
      for (std::uint64_t i = 0; i < 8; ++i) seen.insert(deriveSeed(s, t, i));
  CHECK(seen.size() == 512);
}

TEST_CASE("every derived stream goes through deriveSeed", "[seed]") {
  CHECK(batchSeed(42, 7) == deriveSeed(42, 0, 7));
  CHECK(sceneRunSeed(42, 0) == 42);  // run 0 is the seed itself
  CHECK(sceneRunSeed(42, 7) == batchSeed(42, 7));
  // experimentSeed: stream = FNV-1a of the solver's name, index = the experiment; then the
  // point and the run.
  std::uint64_t fnv = 0xcbf29ce484222325ULL;
  for (unsigned char c : std::string("pso")) fnv = (fnv ^ c) * 0x100000001b3ULL;
  CHECK(experimentSeed(5, "pso", 1, 2, 3) == deriveSeed(deriveSeed(5, fnv, 1), 2, 3));
  CHECK(experimentSeed(5, "pso", 1, 2, 3) != experimentSeed(5, "abc", 1, 2, 3));
  CHECK(experimentSeed(5, "pso", 1, 2, 3) != experimentSeed(5, "pso", 1, 2, 4));
}

TEST_CASE("the solvers' generator is seeded by splitmix64 steps", "[seed][rng]") {
  // xoshiro256++'s state is four splitmix64 outputs of the seed: its first output follows.
  std::uint64_t state = 9;
  std::uint64_t s[4];
  for (auto& w : s) w = splitmix64Next(state);
  const auto rotl = [](std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
  Rng rng(9);
  CHECK(rng.next() == rotl(s[0] + s[3], 23) + s[0]);
}
