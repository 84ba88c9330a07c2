#pragma once
// What a study minimises: an Objective maps a set of heuristic coefficients to
// a number. The grid objective (grid_objective.hpp) runs a sweep; the quadratic
// one (quadratic_objective.hpp) is a synthetic test function with a known
// optimum. The study machinery (study.hpp) is the same for both.

#include <cstdint>
#include <limits>
#include <string>

#include "floatarm/study/cancellation.hpp"
#include "floatarm/study/coefficients.hpp"

namespace floatarm::study {

// The parts of an objective value (for the grid objective; a synthetic
// objective leaves the ones it has no use for at their defaults).
struct ObjectiveComponents {
  double error_m = std::numeric_limits<double>::quiet_NaN();  // the statistic of the error
  double mean_num_updates = 0.0;                              // NUM_u over the points that ran
  double mean_energy_J = 0.0;                                 // EN_j
  double mean_servos = 0.0;
  std::uint64_t points = 0;
  std::uint64_t failed_points = 0;      // the run threw: penalty error
  std::uint64_t unfinished_points = 0;  // the first movement ended early
  std::uint64_t reached_points = 0;
};

struct ObjectiveValue {
  double value = 0.0;
  ObjectiveComponents components;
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
