#pragma once
// The statistics of a sweep's summary: free functions on plain numbers.

#include <vector>

namespace softplan::sweep {

struct Interval {
  double low = 0.0;
  double high = 1.0;
};

// The Wilson score interval of a success rate (E. B. Wilson 1927): for s successes in n trials
// and the normal quantile z (1.96: 95 %),
//   centre = (p + z^2/2n) / (1 + z^2/n),  half = z / (1 + z^2/n) * sqrt(p(1-p)/n + z^2/4n^2),
// p = s/n. Unlike p +- z sqrt(p(1-p)/n) it stays inside [0, 1] and is not empty at p = 0 or 1.
// n = 0 gives [0, 1] (nothing is known).
[[nodiscard]] Interval wilson_interval(int successes, int trials, double z = 1.959963984540054);

// The p-quantile (0 <= p <= 1) by linear interpolation between order statistics (Hyndman and
// Fan's type 7, R's and NumPy's default): h = (n-1)p, q = x[floor h] + (h - floor h)(x[floor h+1]
// - x[floor h]). `values` need not be sorted; empty gives NaN.
[[nodiscard]] double quantile(std::vector<double> values, double p);

// Median and interquartile range (Q1, Q3) of `values`, NaN when empty.
struct Quartiles {
  double q1 = 0.0;
  double median = 0.0;
  double q3 = 0.0;
  int count = 0;
};
[[nodiscard]] Quartiles quartiles(const std::vector<double>& values);

}  // namespace softplan::sweep
