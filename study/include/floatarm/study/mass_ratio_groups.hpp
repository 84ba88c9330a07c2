#pragma once
// The groups of a grid's scenarios by mass ratio, for every per-R_M breakdown
// (the evaluation vector's by_mass_ratio, the changes' intervals, the
// leave-one-mass-ratio-out folds, the schedule bound): one group per R_M of a
// grid's axis; for mass ratios drawn at random (docs/sweep-format.md "Random
// points"), where every scenario has its own R_M and a group of one says
// nothing, kMassRatioBands bands of as equal a count as ties allow.

#include <cstddef>
#include <vector>

namespace floatarm::study {

inline constexpr std::size_t kMassRatioBands = 5;

struct MassRatioGroup {
  double mass_ratio = 0.0;  // the value; for a band, the median of its scenarios' R_M
  double low = 0.0;         // the smallest R_M in the group (= mass_ratio for a value)
  double high = 0.0;        // the largest
};

// Ascending; empty for no values. Values equal to each other stay in one group.
std::vector<MassRatioGroup> mass_ratio_groups(std::vector<double> mass_ratios, bool drawn_at_random);

// The group `mass_ratio` belongs to (low <= R_M <= high); groups.size() when none.
std::size_t group_of(const std::vector<MassRatioGroup>& groups, double mass_ratio);

}  // namespace floatarm::study
