// Self-collision without a pair list: the exclusion rule kept per capsule, the chain tree's
// broad phase against brute force over every checked pair, and robots of tens of thousands of
// capsules (a stored pair list took 17 GB for 50 sections x 1000 capsules).
#include <catch2/catch.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "arcik/collision/collision_world.hpp"
#include "arcik/errors.hpp"
#include "arcik/io/scene.hpp"
#include "arcik/model/presets.hpp"
#include "collision/collision_test_util.hpp"

using namespace arcik;
using namespace arcik::testing;

namespace {

// Sections of varied lengths and radii (the rule's window then differs per pair of sections
// and is not monotone along the chain).
Robot mixedRobot(int sections, Rng& rng) {
  std::vector<Section> s(static_cast<std::size_t>(sections));
  for (auto& x : s) {
    x.length = rng.uniform(20, 120);
    x.radius = rng.uniform(0, 9);
    x.phi = rng.uniform(-kPi, kPi);
  }
  return Robot(s, "mixed");
}

// The rule as the header states it, from the sections directly.
bool ruleChecks(const Robot& robot, int per, int i, int j) {
  if (j <= i + 1) return false;
  double s = 0.0;
  std::vector<double> s0, s1, r;
  for (const Section& sec : robot.sections())
    for (int k = 0; k < per; ++k) {
      s0.push_back(s + sec.length * k / per);
      s1.push_back(s + sec.length * (k + 1) / per);
      r.push_back(sec.radius);
      if (k + 1 == per) s += sec.length;
    }
  const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
  return s0[b] - s1[a] >= 2.0 * (r[a] + r[b]) - 1e-9;
}

}  // namespace

TEST_CASE("the self broad phase equals brute force over every checked pair", "[collision][self]") {
  Rng rng(404);
  int colliding = 0, free = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const Robot robot = mixedRobot(3 + 3 * trial, rng);
    CollisionOptions opt;
    opt.capsules_per_section = 1 + 4 * (trial % 4);
    const CollisionChecker checker(robot, std::make_shared<CollisionWorld>(), opt);
    const int n = checker.numCapsules();
    std::int64_t count = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const bool rule = ruleChecks(robot, opt.capsules_per_section, i, j);
        CHECK(checker.selfPairChecked(i, j) == rule);
        CHECK(checker.selfPairChecked(j, i) == rule);
        count += rule;
      }
    CHECK(checker.numSelfPairs() == count);
    CHECK(!checker.selfPairChecked(-1, 3));
    CHECK(!checker.selfPairChecked(0, n));
    auto s = checker.makeScratch();
    std::vector<double> d;
    for (int t = 0; t < 40; ++t) {
      // Large bends curl the chain onto itself: both colliding and free configurations.
      const Eigen::VectorXd q = 2.5 * randomConfig(robot, rng);
      const std::vector<Capsule> caps = capsuleChain(robot, q, opt.capsules_per_section);
      std::vector<double> brute(caps.size(), kInfinity);
      double min_brute = kInfinity;
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
          if (checker.selfPairChecked(i, j)) {
            const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
            const double x = CollisionChecker::capsuleDistance(caps[a], caps[b]).distance;
            brute[a] = std::min(brute[a], x);
            brute[b] = std::min(brute[b], x);
            min_brute = std::min(min_brute, x);
          }
      CHECK(checker.clearance(q, s) == min_brute);
      const ClosestPair cp = checker.closestPair(q, s);
      CHECK(cp.distance == min_brute);
      if (cp.self()) CHECK(checker.selfPairChecked(cp.capsule, cp.other_capsule));
      CHECK(checker.inCollision(q, s) == (min_brute <= 0.0));
      colliding += min_brute <= 0.0;
      free += min_brute > 0.0;
      for (double cutoff : {-2.0, 0.0, 3.0, 40.0, kInfinity}) {
        checker.capsuleClearances(q, s, cutoff, d);
        REQUIRE(d.size() == caps.size());
        for (std::size_t i = 0; i < caps.size(); ++i) CHECK(d[i] == (brute[i] < cutoff ? brute[i] : kInfinity));
        if (std::isfinite(cutoff)) CHECK(checker.withinMargin(q, s, cutoff) == (min_brute < cutoff));
      }
    }
  }
  CHECK(colliding > 20);
  CHECK(free > 20);
}

TEST_CASE("50 sections x 1000 capsules: no pair list and queries in milliseconds", "[collision][self]") {
  std::vector<Section> sections(50);
  for (auto& s : sections) s.radius = 5.0;
  const Robot robot(sections, "long");
  CollisionOptions opt;
  opt.capsules_per_section = 1000;
  const CollisionChecker checker(robot, std::make_shared<CollisionWorld>(), opt);
  REQUIRE(checker.numCapsules() == 50000);
  // One radius everywhere: whether i and j are checked is monotone in j, so a binary search per
  // capsule counts the pairs (about 1.25e9).
  std::int64_t count = 0;
  for (int i = 0; i < 50000; ++i) {
    int lo = i + 1, hi = 50000;  // the first j with selfPairChecked(i, j), or 50000
    while (lo < hi) {
      const int mid = lo + (hi - lo) / 2;
      if (checker.selfPairChecked(i, mid))
        hi = mid;
      else
        lo = mid + 1;
    }
    count += 50000 - lo;
  }
  CHECK(count > 1200000000LL);
  CHECK(checker.numSelfPairs() == count);
  auto s = checker.makeScratch();
  std::vector<double> d;
  Rng rng(3);
  for (int t = 0; t < 3; ++t) {
    const Eigen::VectorXd q = t == 0 ? robot.straightConfiguration() : Eigen::VectorXd(randomConfig(robot, rng, 0.3));
    const auto t0 = std::chrono::steady_clock::now();
    const bool hit = checker.inCollision(q, s);
    const double c = checker.clearance(q, s);
    checker.capsuleClearances(q, s, 2.0, d);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(seconds < 2.0);  // all pairs one by one took seconds per query
    CHECK(c < kInfinity);
    CHECK(hit == (c <= 0.0));
    // Straight: the nearest checked pair is 223 capsules of 0.09 mm apart (>= 2 (5 + 5) mm).
    if (t == 0) CHECK(c == Approx(223 * 0.09 - 10.0).margin(1e-6));
  }
}

TEST_CASE("more capsules than kMaxCapsules are refused, in the API and in scenes", "[collision][self]") {
  std::vector<Section> sections(kMaxCapsules / 1000 + 1);
  const Robot robot(sections, "too long");
  CollisionOptions opt;
  opt.capsules_per_section = 1000;
  try {
    CollisionChecker checker(robot, std::make_shared<CollisionWorld>(), opt);
    FAIL("no ParameterError");
  } catch (const ParameterError& e) {
    CHECK(e.field() == "CollisionOptions::capsules_per_section");
    CHECK_THAT(e.what(), Catch::Contains(std::to_string(kMaxCapsules)));
  }
  opt.capsules_per_section = 990;  // within the limit again
  CHECK_NOTHROW(CollisionChecker(robot, std::make_shared<CollisionWorld>(), opt));
  std::string yaml = "robot:\n  sections:\n";
  for (std::size_t k = 0; k < sections.size(); ++k) yaml += "    - {length: 90}\n";
  yaml += "goal: {position: [0, 0, 100]}\ncollision:\n  capsules_per_section: 1000\n";
  try {
    parseScene(yaml, "long.yaml");
    FAIL("no SceneError");
  } catch (const SceneError& e) {
    CHECK(e.key() == "collision.capsules_per_section");
    CHECK(e.line() == static_cast<int>(sections.size()) + 5);
    CHECK_THAT(e.what(), Catch::Contains(std::to_string(kMaxCapsules)));
  }
  // No collision block: the default capsules per section count, and the error names the robot.
  const int too_long = kMaxCapsules / CollisionOptions{}.capsules_per_section + 1;
  std::string long_yaml = "robot:\n  sections:\n";
  for (int k = 0; k < too_long; ++k) long_yaml += "    - {length: 1}\n";
  long_yaml += "goal: {position: [0, 0, 100]}\n";
  try {
    parseScene(long_yaml, "longer.yaml");
    FAIL("no SceneError");
  } catch (const SceneError& e) {
    CHECK(e.key() == "robot");
    CHECK(e.line() == 2);
    CHECK_THAT(e.what(), Catch::Contains("default collision.capsules_per_section") &&
                             Catch::Contains(std::to_string(kMaxCapsules)));
  }
  long_yaml = "robot:\n  sections:\n";
  for (int k = 0; k + 1 < too_long; ++k) long_yaml += "    - {length: 1}\n";
  long_yaml += "goal: {position: [0, 0, 100]}\n";
  CHECK_NOTHROW(parseScene(long_yaml, "long_enough.yaml"));
}
