#include "floatarm/study/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace floatarm::study {
namespace {

double mean_of_sorted(const std::vector<double>& sorted) {
  return std::accumulate(sorted.begin(), sorted.end(), 0.0) / static_cast<double>(sorted.size());
}

}  // namespace

double percentile_sorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("percentile of an empty sample");
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const auto lower = static_cast<std::size_t>(std::floor(h));
  if (lower + 1 >= sorted.size()) return sorted.back();
  return sorted[lower] + (h - static_cast<double>(lower)) * (sorted[lower + 1] - sorted[lower]);
}

double mean(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  return mean_of_sorted(values);
}

Summary summarize(std::vector<double> values) {
  Summary s;
  s.count = values.size();
  if (values.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.mean = s.median = s.p90 = s.max = nan;
    return s;
  }
  std::sort(values.begin(), values.end());
  // Summed in sorted order, so the mean does not depend on the order points finished in.
  s.mean = mean_of_sorted(values);
  s.median = percentile_sorted(values, 0.5);
  s.p90 = percentile_sorted(values, 0.9);
  s.max = values.back();
  return s;
}

double statistic(const std::vector<double>& values, Statistic which) {
  const Summary s = summarize(values);
  switch (which) {
    case Statistic::Mean:
      return s.mean;
    case Statistic::P90:
      return s.p90;
    case Statistic::Max:
      return s.max;
  }
  return s.mean;
}

const char* to_string(Statistic statistic) {
  switch (statistic) {
    case Statistic::Mean:
      return "mean";
    case Statistic::P90:
      return "p90";
    case Statistic::Max:
      return "max";
  }
  return "?";
}

}  // namespace floatarm::study
