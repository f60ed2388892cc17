#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <string>
#include <limits>
#include <vector>

#include "analysis/statistics.hpp"
#include "arcik/errors.hpp"
#include "arcik/ik/rng.hpp"

using namespace arcik;
using Catch::Matchers::WithinAbs;

// Hand computations use MATLAB's prctile: sorted x_i sits at percent 100 (i - 0.5) / n, i.e.
// percent p sits at the 1-based position n p / 100 + 0.5 (clamped to [1, n]).

TEST_CASE("summarize {1,2,3,4} by the MATLAB percentile definition", "[stats]") {
  // n = 4: x_i at 12.5, 37.5, 62.5, 87.5 %.
  // q1: position 4 * 0.25 + 0.5 = 1.5 -> x_1 + 0.5 (x_2 - x_1) = 1.5; q3: 3.5 -> 3.5;
  // median: 2.5 -> 2.5. mean 2.5; sample variance (2.25 + 0.25 + 0.25 + 2.25) / 3 = 5/3.
  // IQR 2, fences 1.5 - 3 = -1.5 and 3.5 + 3 = 6.5: no outliers.
  const Summary s = summarize({3, 1, 4, 2});  // unsorted on purpose
  CHECK(s.count == 4);
  CHECK(s.min == 1.0);
  CHECK(s.max == 4.0);
  CHECK_THAT(s.q1, WithinAbs(1.5, 1e-15));
  CHECK_THAT(s.median, WithinAbs(2.5, 1e-15));
  CHECK_THAT(s.q3, WithinAbs(3.5, 1e-15));
  CHECK_THAT(s.mean, WithinAbs(2.5, 1e-15));
  CHECK_THAT(s.stddev, WithinAbs(std::sqrt(5.0 / 3.0), 1e-14));
  CHECK_THAT(s.iqr(), WithinAbs(2.0, 1e-15));
  CHECK_THAT(s.lower_fence, WithinAbs(-1.5, 1e-15));
  CHECK_THAT(s.upper_fence, WithinAbs(6.5, 1e-15));
  CHECK(s.outliers() == 0);
  CHECK(s.whisker_low == 1.0);
  CHECK(s.whisker_high == 4.0);
}

TEST_CASE("summarize finds outliers on both sides by the 1.5-IQR rule", "[stats]") {
  // Sorted: -50, 1, 2, 3, 4, 5, 6, 7, 8, 9, 100 (n = 11).
  // q1: position 11 * 0.25 + 0.5 = 3.25 -> x_3 + 0.25 (x_4 - x_3) = 2 + 0.25 = 2.25.
  // q3: position 8.75 -> x_8 + 0.75 (x_9 - x_8) = 7 + 0.75 = 7.75. median: position 6 -> x_6 = 5.
  // IQR 5.5; fences 2.25 - 8.25 = -6 and 7.75 + 8.25 = 16: -50 is low, 100 is high.
  // Whiskers end at the extreme non-outliers 1 and 9. mean = (45 - 50 + 100) / 11 = 95 / 11.
  const Summary s = summarize({5, 100, 1, 2, 3, 4, -50, 6, 7, 8, 9});
  CHECK_THAT(s.q1, WithinAbs(2.25, 1e-14));
  CHECK_THAT(s.q3, WithinAbs(7.75, 1e-14));
  CHECK_THAT(s.median, WithinAbs(5.0, 1e-14));
  CHECK_THAT(s.lower_fence, WithinAbs(-6.0, 1e-14));
  CHECK_THAT(s.upper_fence, WithinAbs(16.0, 1e-14));
  CHECK(s.outliers_low == 1);
  CHECK(s.outliers_high == 1);
  CHECK(s.outliers() == 2);
  CHECK(s.whisker_low == 1.0);
  CHECK(s.whisker_high == 9.0);
  CHECK_THAT(s.mean, WithinAbs(95.0 / 11.0, 1e-14));
  CHECK(s.min == -50.0);
  CHECK(s.max == 100.0);
}

TEST_CASE("summarize with ties: a value just beyond the fence is an outlier, one on it is not", "[stats]") {
  // Sorted 5, 5, 5, 5, 20 (n = 5). q1: position 1.75 -> 5. q3: position 4.25 -> 5 + 0.25 * 15 = 8.75.
  // IQR 3.75, upper fence 8.75 + 5.625 = 14.375 < 20: one high outlier.
  const Summary a = summarize({5, 5, 20, 5, 5});
  CHECK_THAT(a.q3, WithinAbs(8.75, 1e-14));
  CHECK(a.outliers_high == 1);
  CHECK(a.outliers_low == 0);
  CHECK(a.whisker_high == 5.0);
  // {0, 0, 0, 4}: q1 = 0, q3 at position 3.5 -> 0 + 0.5 * 4 = 2, upper fence 2 + 3 = 5 >= 4.
  const Summary b = summarize({0, 0, 0, 4});
  CHECK_THAT(b.q3, WithinAbs(2.0, 1e-15));
  CHECK(b.outliers() == 0);
  CHECK(b.whisker_high == 4.0);
}

TEST_CASE("summarize a single value", "[stats]") {
  const Summary s = summarize({7.25});
  CHECK(s.count == 1);
  CHECK(s.min == 7.25);
  CHECK(s.max == 7.25);
  CHECK(s.mean == 7.25);
  CHECK(s.median == 7.25);
  CHECK(s.q1 == 7.25);
  CHECK(s.q3 == 7.25);
  CHECK(s.stddev == 0.0);  // as MATLAB's std of one value
  CHECK(s.outliers() == 0);
}

TEST_CASE("percentile interpolates between and clamps outside the data", "[stats]") {
  const std::vector<double> x{4, 1, 3, 2};
  // Positions 4 p / 100 + 0.5: p = 0 -> 0.5 -> clamp to 1; p = 10 -> 0.9 -> 1; p = 12.5 -> 1 exactly;
  // p = 80 -> 3.7 -> 3 + 0.7 = 3.7; p = 90 -> 4.1 -> clamp to 4; p = 100 -> 4.
  CHECK(percentile(x, 0) == 1.0);
  CHECK(percentile(x, 10) == 1.0);
  CHECK_THAT(percentile(x, 12.5), WithinAbs(1.0, 1e-15));
  CHECK_THAT(percentile(x, 80), WithinAbs(3.7, 1e-14));
  CHECK(percentile(x, 90) == 4.0);
  CHECK(percentile(x, 100) == 4.0);
}

TEST_CASE("percentile returns each sorted value at its own percent", "[stats]") {
  // The defining property: x_i is the 100 (i - 0.5) / n percentile, for any data.
  Rng rng(42);
  for (int n : {2, 3, 7, 50}) {
    std::vector<double> x(static_cast<std::size_t>(n));
    for (auto& v : x) v = rng.uniform(-10.0, 10.0);
    std::vector<double> sorted = x;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 1; i <= n; ++i)
      CHECK_THAT(percentile(x, 100.0 * (i - 0.5) / n), WithinAbs(sorted[static_cast<std::size_t>(i - 1)], 1e-12));
    // And midway between two neighbours' percents gives their mean.
    CHECK_THAT(percentile(x, 100.0 * 1.0 / n), WithinAbs(0.5 * (sorted[0] + sorted[1]), 1e-12));
  }
}

TEST_CASE("statistics reject empty, NaN and infinite input and bad percents", "[stats]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(summarize({}), ParameterError);
  CHECK_THROWS_AS(summarize({1.0, nan, 2.0}), ParameterError);
  CHECK_THROWS_AS(summarize({1.0, inf}), ParameterError);
  CHECK_THROWS_AS(percentile({}, 50), ParameterError);
  CHECK_THROWS_AS(percentile({nan}, 50), ParameterError);
  CHECK_THROWS_AS(percentile({1.0, 2.0}, -1), ParameterError);
  CHECK_THROWS_AS(percentile({1.0, 2.0}, 100.5), ParameterError);
  CHECK_THROWS_AS(percentile({1.0, 2.0}, nan), ParameterError);
  try {
    summarize({1.0, nan});
    FAIL("no throw");
  } catch (const ParameterError& e) {
    CHECK(e.field() == "values");
    CHECK(std::string(e.what()).find("entry 1") != std::string::npos);
  }
}
