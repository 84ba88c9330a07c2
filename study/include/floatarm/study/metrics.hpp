#pragma once
// The evaluation vector (issue 14 §3): every figure a grid evaluation records,
// named once. Constraints (constraints.hpp) and the objectives of a
// multi-objective study pick their metric from this table, and the codec writes
// the components under these names.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "floatarm/study/objective.hpp"

namespace floatarm::study {

enum class Metric {
  FirstErrorMean,
  FirstErrorP90,
  FirstErrorMax,
  FinalErrorMean,
  MeanNumUpdates,
  MaxNumUpdates,
  MeanEnergy,
  MeanServos,
  MeanBaseDisplacement,
  MeanBaseRotation,
  MinCf,
  LinearFallbackShare,
};

struct MetricInfo {
  Metric metric;
  std::string_view name;  // in documents, and the ObjectiveComponents member's name
  std::string_view unit;
  double ObjectiveComponents::*member;
  std::string_view description;
};

inline constexpr std::array<MetricInfo, 12> kMetricTable = {{
    {Metric::FirstErrorMean, "first_error_mean_m", "m", &ObjectiveComponents::first_error_mean_m,
     "mean over the points of e_i, the error after the first movement (ACC_e)"},
    {Metric::FirstErrorP90, "first_error_p90_m", "m", &ObjectiveComponents::first_error_p90_m,
     "90th percentile of e_i"},
    {Metric::FirstErrorMax, "first_error_max_m", "m", &ObjectiveComponents::first_error_max_m,
     "the worst e_i"},
    {Metric::FinalErrorMean, "final_error_mean_m", "m", &ObjectiveComponents::final_error_mean_m,
     "mean final error, after endpoint servoing"},
    {Metric::MeanNumUpdates, "mean_num_updates", "updates", &ObjectiveComponents::mean_num_updates,
     "mean NUM_u over the points that ran"},
    {Metric::MaxNumUpdates, "max_num_updates", "updates", &ObjectiveComponents::max_num_updates,
     "the largest NUM_u of a point"},
    {Metric::MeanEnergy, "mean_energy_J", "J", &ObjectiveComponents::mean_energy_J,
     "mean EN_j (eq 52) over the points that ran"},
    {Metric::MeanServos, "mean_servos", "servos", &ObjectiveComponents::mean_servos,
     "mean number of endpoint servos"},
    {Metric::MeanBaseDisplacement, "mean_base_displacement_m", "m",
     &ObjectiveComponents::mean_base_displacement_m,
     "mean displacement of the base from its start to the end of the run"},
    {Metric::MeanBaseRotation, "mean_base_rotation_rad", "rad",
     &ObjectiveComponents::mean_base_rotation_rad,
     "mean rotation of the base from its start to the end of the run"},
    {Metric::MinCf, "min_c_f_percent", "%", &ObjectiveComponents::min_c_f_percent,
     "the smallest c_f (eq 47) of a first movement on the heuristic schedule; <= 0 is eq 46's "
     "linear fallback"},
    {Metric::LinearFallbackShare, "linear_fallback_share", "", &ObjectiveComponents::linear_fallback_share,
     "share of heuristic first movements with c_f <= 0 (eq 46's linear fallback)"},
}};

static_assert([] {
  for (std::size_t i = 0; i < kMetricTable.size(); ++i) {
    if (kMetricTable[i].metric != static_cast<Metric>(i)) return false;
  }
  return true;
}());

constexpr const MetricInfo& info(Metric metric) { return kMetricTable[static_cast<std::size_t>(metric)]; }

std::string_view to_string(Metric metric);
std::optional<Metric> metric_from_name(std::string_view name);
double value_of(const ObjectiveComponents& components, Metric metric);

}  // namespace floatarm::study
