#pragma once
// How sure a reported change is (issue 14 §4): the change of a statistic of
// the per-scenario errors from the paper's coefficients to the fitted ones,
// with a 95 % interval from a paired bootstrap over the scenarios (the same
// resampled scenarios for both sets, so what they share cancels). A set is
// called better only where the interval's upper end is below zero, worse only
// where its lower end is above zero; otherwise no difference is shown.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "floatarm/study/mass_ratio_groups.hpp"
#include "floatarm/study/objective.hpp"
#include "floatarm/study/statistics.hpp"

namespace floatarm::study {

enum class ChangeVerdict { Better, Worse, NoDifferenceShown, TooFewScenarios };

// Below this many scenarios a bootstrap interval says little (one scenario
// gives a point, not an interval): no verdict is given.
inline constexpr std::size_t kMinChangeScenarios = 10;

struct ChangeEstimate {
  std::optional<double> mass_ratio;  // none: every scenario of the grid (mass_ratio_groups.hpp)
  double mass_ratio_low = 0.0;       // the group's R_M range (a band of random R_M; else = mass_ratio)
  double mass_ratio_high = 0.0;
  std::uint64_t scenarios = 0;
  double paper = 0.0;       // the statistic of the paper's errors, m
  double fitted = 0.0;      // of the fitted ones, m
  double difference = 0.0;  // fitted − paper, m
  double low = 0.0;         // 95 % paired bootstrap interval of the difference, m
  double high = 0.0;
  ChangeVerdict verdict = ChangeVerdict::NoDifferenceShown;
};

// "better", "worse", "no difference shown", "too few scenarios"
const char* to_string(ChangeVerdict verdict);

inline constexpr unsigned kChangeResamples = 2000;

// `paper` and `fitted` are the errors of the same scenarios, in the same
// order. Throws std::invalid_argument when they differ in size or are empty.
ChangeEstimate estimate_change(const std::vector<double>& paper, const std::vector<double>& fitted,
                               Statistic statistic, std::uint64_t seed, unsigned resamples = kChangeResamples);

// The whole grid, then each of `groups` (mass_ratio_groups.hpp: each R_M of a
// grid's axis, or bands of random ones; the grid objective's by_mass_ratio)
// when there are several; `mass_ratios` holds each scenario's.
std::vector<ChangeEstimate> estimate_changes(const std::vector<double>& paper, const std::vector<double>& fitted,
                                             const std::vector<double>& mass_ratios,
                                             const std::vector<MassRatioGroup>& groups, Statistic statistic,
                                             std::uint64_t seed, unsigned resamples = kChangeResamples);

// The same for two values of a grid objective on one grid (their point_errors,
// point_mass_ratios, and the groups of `paper`'s by_mass_ratio).
std::vector<ChangeEstimate> estimate_changes(const ObjectiveValue& paper, const ObjectiveValue& fitted,
                                             Statistic statistic, std::uint64_t seed,
                                             unsigned resamples = kChangeResamples);

}  // namespace floatarm::study
