#include "floatarm/study/metrics.hpp"

namespace floatarm::study {

std::string_view to_string(Metric metric) { return info(metric).name; }

std::optional<Metric> metric_from_name(std::string_view name) {
  for (const MetricInfo& m : kMetricTable) {
    if (m.name == name) return m.metric;
  }
  return std::nullopt;
}

double value_of(const ObjectiveComponents& components, Metric metric) {
  return components.*(info(metric).member);
}

}  // namespace floatarm::study
