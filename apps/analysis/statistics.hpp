#pragma once
// Descriptive statistics of a sample, as the paper's box plots show them (Fig. 2, Table 2).
//
// Percentiles follow MATLAB's prctile/quantile (the paper used MATLAB R2016a's boxplot): the
// sorted values x_1 <= ... <= x_n sit at the percents 100 (i - 0.5) / n; a percent between two
// of them interpolates linearly, and a percent below the first or above the last is clamped to
// the minimum or maximum. So {1, 2, 3, 4} has q1 = 1.5 and q3 = 3.5 (numpy's default would give
// 1.75 and 3.25). Outliers follow boxplot's default 'Whisker' 1.5: values below
// q1 - 1.5 IQR or above q3 + 1.5 IQR, with IQR = q3 - q1.

#include <cstddef>
#include <vector>

namespace arcik {

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
struct Summary {
  std::size_t count = 0;
  double min = 0.0, max = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double q1 = 0.0, q3 = 0.0;           // 25th and 75th percentiles (MATLAB definition)
  double stddev = 0.0;                 // sample standard deviation (n - 1); 0 for n = 1, as MATLAB's std
  double lower_fence = 0.0;            // q1 - 1.5 IQR
  double upper_fence = 0.0;            // q3 + 1.5 IQR
  double whisker_low = 0.0;            // smallest value not below lower_fence (box plot whisker end)
  double whisker_high = 0.0;           // largest value not above upper_fence
  std::size_t outliers_low = 0;        // values < lower_fence
  std::size_t outliers_high = 0;       // values > upper_fence

  double iqr() const { return q3 - q1; }
  std::size_t outliers() const { return outliers_low + outliers_high; }
};

// Thread safety: reentrant; pure functions of their arguments.
// Throws ParameterError("values", ...) when `values` is empty or holds a NaN or an infinity.
Summary summarize(std::vector<double> values);

// The p-th percentile (0 <= p <= 100) by MATLAB's definition above. Throws ParameterError for
// an empty or non-finite sample, or p outside [0, 100].
double percentile(std::vector<double> values, double p);

namespace detail {
// percentile() on values already sorted ascending and checked.
double percentileSorted(const std::vector<double>& sorted, double p);
}  // namespace detail

}  // namespace arcik
