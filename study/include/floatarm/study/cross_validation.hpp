#pragma once
// Leave-one-mass-ratio-out validation (issue 14 §4) of an optimised study,
// from its evaluations: for each training mass ratio m, the coefficients the
// study would have chosen without m (the successful feasible evaluation with
// the lowest mean first-movement error over the other mass ratios' points),
// and their error at m against the paper's and the chosen-with-m best's.
//
// The candidates are the evaluations the optimiser asked for with m in the
// training grid, so this measures how much the choice among them leans on m,
// not what an optimiser run without m would have found (that costs a run
// per fold). Uses by_mass_ratio of each evaluation; a grid of one mass ratio
// has no folds.

#include <cstdint>
#include <optional>
#include <vector>

#include "floatarm/study/evaluation_store.hpp"

namespace floatarm::study {

struct HeldOutMassRatio {
  double mass_ratio = 0.0;  // the held-out group's (mass_ratio_groups.hpp: a band of random R_M)
  double mass_ratio_low = 0.0;
  double mass_ratio_high = 0.0;
  std::uint64_t points = 0;
  std::optional<std::uint64_t> chosen_index;  // the evaluation chosen without m
  double chosen_error_m = 0.0;   // its mean first-movement error at m
  double paper_error_m = 0.0;    // the paper's at m
  double best_error_m = 0.0;     // the study's best's (chosen with m) at m
};

// `paper`: the paper's training components (by_mass_ratio), `best` the
// study's best evaluation. Empty when there are fewer than two mass ratios.
std::vector<HeldOutMassRatio> leave_one_mass_ratio_out(const std::vector<EvaluationRecord>& records,
                                                       const ObjectiveComponents& paper,
                                                       const EvaluationRecord& best);

}  // namespace floatarm::study
