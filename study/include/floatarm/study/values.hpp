#pragma once
// The values of one sweep axis: a list, a range by step, or a range by count
// (linear or logarithmic spacing). A range's length is known without
// expanding it, so an oversized sweep is refused before anything is built.

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace floatarm::study {

// The values as given, in order (JSON: an array).
using ValueList = std::vector<double>;

// from, from + step, from + 2 step, ... while <= to, `to` included when the
// last step lands within kRangeEndTolerance·step of it (then it is exactly
// `to`, so 0.1 to 0.3 by 0.1 ends at 0.3, not 0.30000000000000004).
// JSON: {"from": .., "to": .., "step": ..}.
struct StepRange {
  double from = 0.0;
  double to = 0.0;
  double step = 1.0;  // > 0; to >= from
};

// `count` values from `from` to `to`, both included; evenly spaced, or
// geometrically when `log` (then from, to > 0). count = 1 gives [from].
// JSON: {"from": .., "to": .., "count": .., "log": false}.
struct CountRange {
  double from = 0.0;
  double to = 1.0;
  std::uint64_t count = 2;  // >= 1
  bool log = false;
};

using Values = std::variant<ValueList, StepRange, CountRange>;

// Relative to the step: how close the last step must land to `to` to include it.
inline constexpr double kRangeEndTolerance = 1e-9;

// Saturated count for ranges too long to count in 64 bits.
inline constexpr std::uint64_t kUncountable = UINT64_MAX;

// Number of values; validates the finite-ness, step and bounds, throwing
// SpecError below `path` (`axes.mass_ratios.step: must be > 0`). Never expands.
std::uint64_t value_count(const Values& values, const std::string& path);

// The values in order (validates as value_count does).
std::vector<double> expand_values(const Values& values, const std::string& path);

}  // namespace floatarm::study
