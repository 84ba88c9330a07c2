// Studies, evaluations and results as text and rows (study_documents.hpp).
#include "floatarm/server/codec/study_documents.hpp"

#include <limits>

#include "floatarm/server/codec/json_study.hpp"
#include "floatarm/server/codec/json_sweep.hpp"
#include "floatarm/server/codec/json_text.hpp"

namespace floatarm::server::codec {

study::StudySpec decode_study_submission(std::string_view text, std::uint64_t max_points) {
  ParseLimits limits = request_limits(static_cast<std::size_t>(max_points));
  add_sweep_limits(limits, "training", max_points);
  add_sweep_limits(limits, "validation", max_points);
  study::StudySpec study = study_document_from_json(parse_json(text, limits)).study;
  check_evaluation_budget(study, max_points);
  return study;
}

std::string encode_study(const study::StudySpec& study) { return study_to_json(study).dump(); }

study::StudySpec decode_study(std::string_view text) { return study_from_json(parse_json(text)); }

std::string encode_study_result(const study::StudyResult& result) {
  return study_result_to_json(result).dump();
}

store::EvaluationRow evaluation_row(const study::EvaluationRecord& record) {
  store::EvaluationRow row;
  row.index = record.index;
  row.phase = record.phase;
  // Doubles are written with 17 significant digits, so the replay's
  // bit-for-bit comparison of coefficients holds after the round trip.
  row.coefficients_json = Json(record.coefficients).dump();
  row.objective = record.objective;
  // The constraints' g_j travel with the components (no column of their own).
  Json components = objective_components_to_json(record.components);
  if (!record.constraint_violations.empty()) {
    Json violations = Json::array();
    for (double g : record.constraint_violations) violations.push_back(number_or_null(g));
    components["constraint_violations"] = std::move(violations);
    components["feasible"] = record.feasible;
  }
  row.components_json = components.dump();
  row.wall_time_s = record.wall_time_s;
  row.failed = record.failed;
  row.message = record.message;
  return row;
}

study::EvaluationRecord evaluation_record(const store::EvaluationRow& row) {
  study::EvaluationRecord record;
  record.index = row.index;
  record.phase = row.phase;
  record.coefficients = parse_json(row.coefficients_json).get<std::vector<double>>();
  record.objective = row.objective;
  if (!row.components_json.empty()) {
    const Json components = parse_json(row.components_json);
    record.components = objective_components_from_json(components);
    if (const auto g = components.find("constraint_violations"); g != components.end() && g->is_array()) {
      for (const Json& v : *g) {
        record.constraint_violations.push_back(v.is_number() ? v.get<double>()
                                                             : std::numeric_limits<double>::quiet_NaN());
      }
    }
    record.feasible = components.value("feasible", true);
  }
  record.wall_time_s = row.wall_time_s;
  record.failed = row.failed;
  record.message = row.message;
  return record;
}

std::string encode_evaluation(const study::EvaluationRecord& record,
                              const std::vector<study::Coefficient>& names) {
  return evaluation_to_json(record, names).dump();
}

}  // namespace floatarm::server::codec
