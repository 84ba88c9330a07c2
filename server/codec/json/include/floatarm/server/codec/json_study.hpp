#pragma once
// JSON <-> study::StudySpec and the study's results (docs/sweep-format.md):
//   {"training": <sweep>, "validation": <sweep>,
//    "coefficients": {"a0": {"lower", "upper", "start"}, ...}
//                    | [{"name": "a0", "lower", "upper", "start"}, ...],
//    "objective": {"error", "statistic", "num_updates_weight_m", "energy_weight_m_per_J",
//                  "servos_weight_m", "failed_point_error_m"},
//    "optimizer": {"algorithm", "maxeval", "maxtime_s", "ftol_rel", "xtol_rel",
//                  "local_algorithm", "local_stopping", "polish", "polish_stopping",
//                  "seed", "population", "failed_objective"},
//    "constraints": [{"metric", "at_most" | "at_least", "reference"}, ...],
//    "pareto": {"objectives", "method", "divisions", "augmentation", "reference"},
//    "sensitivity": {"method", "trajectories", "levels", "samples", "bootstrap", "seed", "metrics"}}
// Absent members take the structs' defaults. Unknown fields are rejected and
// every error names its full path (`optimizer.algorithm`, `training.axes`).
#include <cstdint>

#include "floatarm/server/codec/json.hpp"
#include "floatarm/study/study.hpp"

namespace floatarm::server::codec {

// The most evaluations a stopping criterion's maxeval may ask for (main,
// local_stopping and polish_stopping alike; docs/study.md).
inline constexpr int kMaxEvaluations = 100000;

// A study document as `floatarm study` reads it: the study plus "threads"
// (sweep workers per evaluation, 0 = one per core).
struct StudyDocument {
  study::StudySpec study;
  unsigned threads = 0;
};

// Decodes and validates (study::validate).
study::StudySpec study_from_json(const Json& study);
Json study_to_json(const study::StudySpec& study);

StudyDocument study_document_from_json(const Json& document);

// A server runs at most `max_points` points per submission: the evaluations
// maxeval (plus polish_stopping's) asks for, each a run of the training
// sweep, must stay within them. Throws SpecError(optimizer.maxeval, OverLimit).
void check_evaluation_budget(const study::StudySpec& study, std::uint64_t max_points);
Json study_document_to_json(const StudyDocument& document);

// An algorithm by the table's name (optimizer_spec.hpp); the error lists them.
study::Algorithm algorithm_from_json(const Json& value, const std::string& path);
study::OptimizerSpec optimizer_from_json(const Json& optimizer, const std::string& path = "optimizer");
Json optimizer_to_json(const study::OptimizerSpec& optimizer);
study::ObjectiveSpec objective_from_json(const Json& objective, const std::string& path = "objective");
Json objective_to_json(const study::ObjectiveSpec& objective);
std::vector<study::CoefficientSpec> coefficient_specs_from_json(const Json& coefficients,
                                                                const std::string& path = "coefficients");
Json coefficient_specs_to_json(const std::vector<study::CoefficientSpec>& coefficients);
std::vector<study::ConstraintSpec> constraints_from_json(const Json& constraints,
                                                         const std::string& path = "constraints");
Json constraints_to_json(const std::vector<study::ConstraintSpec>& constraints);
// A metric of the evaluation vector by name (study/metrics.hpp); the error lists them.
study::Metric read_metric(const Json& value, const std::string& path);
study::ParetoSpec pareto_from_json(const Json& pareto, const std::string& path = "pareto");
Json pareto_to_json(const study::ParetoSpec& pareto);
Json pareto_result_to_json(const study::ParetoResult& result, const std::vector<study::Coefficient>& names);
study::SensitivitySpec sensitivity_from_json(const Json& sensitivity, const std::string& path = "sensitivity");
Json sensitivity_to_json(const study::SensitivitySpec& sensitivity);
Json sensitivity_result_to_json(const study::SensitivityResult& result, const std::vector<study::Coefficient>& names);

// The objective's components (a stored evaluation's components_json and the
// API's "components"); read back with NaN for null.
Json objective_components_to_json(const study::ObjectiveComponents& components);
study::ObjectiveComponents objective_components_from_json(const Json& components);
Json objective_value_to_json(const study::ObjectiveValue& value);
Json evaluation_to_json(const study::EvaluationRecord& record, const std::vector<study::Coefficient>& names);
// The result: fitted vs paper coefficients, the NLopt result code, the
// objective and its components on training and validation.
Json study_result_to_json(const study::StudyResult& result);

}  // namespace floatarm::server::codec
