#include "floatarm/study/algorithm_comparison.hpp"

#include "floatarm/core/spec_error.hpp"

namespace floatarm::study {

std::vector<AlgorithmComparison> compare_algorithms(const StudySpec& spec, const std::vector<Algorithm>& algorithms,
                                                    const StudyOptions& options,
                                                    const std::function<void(const AlgorithmComparison&)>& on_row) {
  if (spec.pareto || spec.sensitivity) {
    throw core::SpecError(spec.pareto ? "pareto" : "sensitivity",
                          "algorithms are compared on a single-objective study");
  }
  // Every run is checked before the first one starts.
  std::vector<StudySpec> runs;
  for (Algorithm algorithm : algorithms) {
    StudySpec s = spec;
    s.optimizer.algorithm = algorithm;
    validate(s);
    runs.push_back(std::move(s));
  }
  std::vector<AlgorithmComparison> rows;
  for (const StudySpec& s : runs) {
    InMemoryEvaluationCache cache;
    InMemoryEvaluationStore store;
    StudyOptions o = options;
    o.cache = &cache;
    o.store = &store;
    const StudyResult r = run_study(s, o);
    AlgorithmComparison row;
    row.algorithm = s.optimizer.algorithm;
    row.result = r.result;
    row.message = r.message;
    if (r.best) row.best_objective = r.best->objective;
    if (r.fitted_validation && !r.fitted_validation->failed) row.validation_objective = r.fitted_validation->value.value;
    row.evaluations = r.evaluations;
    row.failed_evaluations = r.failed_evaluations;
    row.infeasible_evaluations = r.infeasible_evaluations;
    row.wall_time_s = r.wall_time_s;
    row.fitted = r.fitted;
    if (on_row) on_row(row);
    rows.push_back(std::move(row));
    if (r.cancelled) break;
  }
  return rows;
}

}  // namespace floatarm::study
