#pragma once
// Sensitivity studies over the heuristic's coefficients (issue 14 §5): which
// of them matter, for which metric, and at which mass ratios. A study with
// `sensitivity` set does not optimise: it evaluates the training grid at
// every point of a Morris or Saltelli design over the coefficients' box (the
// study's lower and upper bounds; sensitivity.hpp has the maths), in order,
// as its evaluations (so they are stored, resumed and spread over every
// worker like an optimiser's), then computes the indices of each chosen
// metric over the whole grid and per mass ratio (by_mass_ratio).
//
// Cost: r (k + 1) grids for Morris, N (k + 2) for Sobol (k coefficients):
// design_size(), refused above kMaxSensitivityEvaluations and, on a server,
// when the grids' points exceed its budget.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "floatarm/study/metrics.hpp"
#include "floatarm/study/sensitivity.hpp"

namespace floatarm::study {

enum class SensitivityMethod { Morris, Sobol };

struct SensitivitySpec {
  SensitivityMethod method = SensitivityMethod::Morris;
  unsigned trajectories = 10;  // Morris r
  unsigned levels = 4;         // Morris p
  std::uint64_t samples = 64;  // Sobol N
  unsigned bootstrap = 200;    // Sobol B
  std::uint64_t seed = 1;
  std::vector<Metric> metrics = {Metric::FirstErrorMean, Metric::MeanEnergy, Metric::MeanNumUpdates};
};

inline constexpr std::uint64_t kMaxSensitivityEvaluations = 20000;

const char* to_string(SensitivityMethod method);  // "morris", "sobol"

// The evaluations the design asks for: r (k + 1) or N (k + 2).
std::uint64_t design_size(const SensitivitySpec& spec, std::size_t inputs);

// Throws SpecError below `path` (`sensitivity.levels: must be even and >= 2`),
// OverLimit when the design is larger than kMaxSensitivityEvaluations.
void validate(const SensitivitySpec& spec, std::size_t inputs, const std::string& path = "sensitivity");

// The indices of one metric over the whole grid or one mass ratio.
struct MetricSensitivity {
  Metric metric = Metric::FirstErrorMean;
  std::optional<double> mass_ratio;  // none: the whole training grid
  std::uint64_t failed = 0;          // design points whose value is not a number
  std::string message;               // why there are no indices, if there are none
  bool computed = false;
  MorrisIndices morris;  // Morris
  SobolIndices sobol;    // Sobol
};

struct SensitivityResult {
  SensitivityMethod method = SensitivityMethod::Morris;
  std::uint64_t design_size = 0;
  InputBox box;                             // the coefficients' box, the study's order
  std::vector<MetricSensitivity> indices;  // per metric: the whole grid, then each mass ratio
};

}  // namespace floatarm::study
