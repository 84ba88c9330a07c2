#pragma once
// What a study minimises: an Objective maps a set of heuristic coefficients to
// a number. The grid objective (grid_objective.hpp) runs a sweep; the quadratic
// one (quadratic_objective.hpp) is a synthetic test function with a known
// optimum. The study machinery (study.hpp) is the same for both.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "floatarm/study/cancellation.hpp"
#include "floatarm/study/coefficients.hpp"

namespace floatarm::study {

// The parts of an objective value, the evaluation vector (issue 14 §3, named
// in metrics.hpp). The grid objective fills every one; a synthetic objective
// leaves the ones it has no use for at their defaults. The error statistics
// are over every point's e_i (grid_objective.hpp: a failed point counts with
// the penalty); the means over the points that ran.
// The metrics of the points of one mass-ratio group (mass_ratio_groups.hpp: an
// R_M of the grid's axis, or a band of random ones from mass_ratio_low to
// mass_ratio_high), in kMetricTable's order (metrics.hpp); NaN where every
// point of it failed.
struct MassRatioMetrics {
  double mass_ratio = 0.0;
  double mass_ratio_low = 0.0;
  double mass_ratio_high = 0.0;
  std::uint64_t points = 0;
  std::vector<double> metrics;
};

struct ObjectiveComponents {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double error_m = kNaN;  // the objective's own statistic of the error
  double first_error_mean_m = kNaN;
  double first_error_p90_m = kNaN;
  double first_error_max_m = kNaN;
  double final_error_mean_m = kNaN;
  double mean_num_updates = 0.0;  // NUM_u
  double max_num_updates = 0.0;
  double mean_energy_J = 0.0;  // EN_j
  double mean_servos = 0.0;
  double mean_base_displacement_m = 0.0;
  double mean_base_rotation_rad = 0.0;
  double min_c_f_percent = kNaN;      // eq 47 over heuristic first movements; NaN when none
  double linear_fallback_share = 0.0;  // of those, the share with c_f <= 0
  std::uint64_t points = 0;
  std::uint64_t failed_points = 0;      // the run threw: penalty error
  std::uint64_t unfinished_points = 0;  // the first movement ended early
  std::uint64_t reached_points = 0;
  // The metrics per mass ratio, ascending, when the grid has several (for
  // sensitivity per band of R_M and leave-one-mass-ratio-out validation).
  std::vector<MassRatioMetrics> by_mass_ratio;
};

struct ObjectiveValue {
  double value = 0.0;
  ObjectiveComponents components;
  // Each point's e_i (m) and R_M, in point-index order (the grid objective's;
  // not stored with an evaluation): what a change's interval resamples.
  std::vector<double> point_errors;
  std::vector<double> point_mass_ratios;
};

class Objective {
 public:
  virtual ~Objective() = default;
  // Called from one thread at a time (the study's). May throw: the study then
  // records a failed evaluation. When `cancel` is set it should return (or
  // throw) soon; the study discards that evaluation.
  virtual ObjectiveValue evaluate(const CoefficientValues& coefficients,
                                  const CancellationToken& cancel) = 0;
};

}  // namespace floatarm::study
