#pragma once
// Summary statistics of a sample, as the aggregates and the objective use them.

#include <cstddef>
#include <vector>

namespace floatarm::study {

enum class Statistic { Mean, P90, Max };

struct Summary {
  std::size_t count = 0;
  double mean = 0.0;  // all NaN when count = 0
  double median = 0.0;
  double p90 = 0.0;
  double max = 0.0;
};

// Percentile p ∈ [0, 1] of a sorted, non-empty sample with linear interpolation
// between order statistics: h = (n − 1) p, x[⌊h⌋] + (h − ⌊h⌋)(x[⌊h⌋+1] − x[⌊h⌋])
// (numpy's default), so the median of an even sample is the mean of the middle two.
double percentile_sorted(const std::vector<double>& sorted, double p);

// Mean summed in sorted order, so it does not depend on the order of `values`;
// NaN when empty (non-finite values are the caller's to exclude).
double mean(std::vector<double> values);

// Mean, median, p90 and max of `values` (non-finite values are the caller's to exclude).
Summary summarize(std::vector<double> values);

// The chosen statistic of a non-empty sample.
double statistic(const std::vector<double>& values, Statistic which);

const char* to_string(Statistic statistic);

}  // namespace floatarm::study
