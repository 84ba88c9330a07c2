#pragma once
// The same study under several optimisers (issue 14 §1): for each algorithm,
// the study run with only optimizer.algorithm changed (the local algorithm,
// stopping, seed and the rest as written), each with a cache of its own so
// the wall times compare; one row per algorithm with its best objective,
// evaluations and wall time, and the fitted coefficients on validation.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "floatarm/study/study.hpp"

namespace floatarm::study {

struct AlgorithmComparison {
  Algorithm algorithm = Algorithm::Bobyqa;
  OptimizerResult result = OptimizerResult::Failure;
  std::string message;
  std::optional<double> best_objective;     // of the best successful feasible evaluation
  std::optional<double> validation_objective;  // the fitted coefficients on validation
  std::uint64_t evaluations = 0;
  std::uint64_t failed_evaluations = 0;
  std::uint64_t infeasible_evaluations = 0;
  double wall_time_s = 0.0;
  std::vector<double> fitted;
};

// Throws SpecError for a study each algorithm cannot run (a Pareto scan or a
// sensitivity study: `pareto`; constraints with an algorithm that takes none:
// `optimizer.algorithm`). `options.cache` and `options.store` are ignored:
// each run has its own.
// `on_row`, when set, is called with each row as its run ends (progress).
std::vector<AlgorithmComparison> compare_algorithms(const StudySpec& spec, const std::vector<Algorithm>& algorithms,
                                                    const StudyOptions& options = {},
                                                    const std::function<void(const AlgorithmComparison&)>& on_row = {});

}  // namespace floatarm::study
