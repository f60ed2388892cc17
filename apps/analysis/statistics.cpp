#include "analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "arcik/errors.hpp"

namespace arcik {

namespace {

void checkSample(const std::vector<double>& values) {
  require(!values.empty(), "values", "must not be empty");
  for (std::size_t i = 0; i < values.size(); ++i)
    require(std::isfinite(values[i]), "values",
            "must be finite (entry " + std::to_string(i) + " is " + std::to_string(values[i]) + ")");
}

}  // namespace

namespace detail {

double percentileSorted(const std::vector<double>& x, double p) {
  const double n = static_cast<double>(x.size());
  // x_i (1-based) sits at percent 100 (i - 0.5) / n, so percent p sits at index
  // i = n p / 100 + 0.5; clamp outside [x_1, x_n] (MATLAB prctile).
  const double pos = n * p / 100.0 + 0.5;
  if (pos <= 1.0) return x.front();
  if (pos >= n) return x.back();
  const double lo = std::floor(pos);
  const auto i = static_cast<std::size_t>(lo) - 1;  // 0-based index of x_lo
  const double frac = pos - lo;
  return x[i] + frac * (x[i + 1] - x[i]);
}

}  // namespace detail

double percentile(std::vector<double> values, double p) {
  checkSample(values);
  require(std::isfinite(p) && p >= 0.0 && p <= 100.0, "p", "must be in [0, 100]");
  std::sort(values.begin(), values.end());
  return detail::percentileSorted(values, p);
}

Summary summarize(std::vector<double> values) {
  checkSample(values);
  std::sort(values.begin(), values.end());
  Summary s;
  s.count = values.size();
  s.min = values.front();
  s.max = values.back();
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(s.count);
  double ss = 0.0;  // two passes: no cancellation for large means with small spread
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.stddev = s.count > 1 ? std::sqrt(ss / static_cast<double>(s.count - 1)) : 0.0;
  s.median = detail::percentileSorted(values, 50.0);
  s.q1 = detail::percentileSorted(values, 25.0);
  s.q3 = detail::percentileSorted(values, 75.0);
  s.lower_fence = s.q1 - 1.5 * s.iqr();
  s.upper_fence = s.q3 + 1.5 * s.iqr();
  s.whisker_low = s.max;
  s.whisker_high = s.min;
  for (double v : values) {
    if (v < s.lower_fence) {
      ++s.outliers_low;
    } else if (v > s.upper_fence) {
      ++s.outliers_high;
    } else {
      s.whisker_low = std::min(s.whisker_low, v);
      s.whisker_high = std::max(s.whisker_high, v);
    }
  }
  return s;
}

}  // namespace arcik
