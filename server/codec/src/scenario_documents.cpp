// Scenarios, results and trajectories as text (scenario_documents.hpp).
#include "floatarm/server/codec/scenario_documents.hpp"

#include <sstream>

#include "floatarm/server/codec/csv.hpp"
#include "floatarm/server/codec/json_scenario.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/server/codec/json_trajectory.hpp"

namespace floatarm::server::codec {

core::ScenarioSpec decode_scenario(std::string_view text) {
  // A job's body: no list of its own is long, so the document's room alone.
  return scenario_from_json(parse_json(text, request_limits(0)));
}

std::string encode_scenario(const core::ScenarioSpec& spec) { return scenario_to_json(spec).dump(); }

std::string encode_scenario_result(const core::ScenarioResult& result) {
  return scenario_result_to_json(result, false).dump();
}

core::ScenarioResult decode_scenario_result(std::string_view text) {
  return scenario_result_from_json(parse_json(text));
}

std::string encode_job_summary(const core::ScenarioResult& result) {
  Json errors = Json::array();
  for (const double e : result.errors_cm()) errors.push_back(number_or_null(e));
  return Json({{"termination", core::to_string(result.termination)},
               {"final_error_m", number_or_null(result.final_error_m)},
               {"errors_cm", std::move(errors)},
               {"servos", result.servos()},
               {"num_updates", result.num_updates},
               {"energy_J", number_or_null(result.energy_J)}})
      .dump();
}

std::string encode_trajectory(const core::ScenarioSpec& spec, const core::ScenarioResult& result,
                              std::size_t max_samples) {
  return trajectory_to_json(spec, result, max_samples).dump();
}

std::string trajectory_csv(std::string_view trajectory_document) {
  const Json document = parse_json(trajectory_document);
  std::ostringstream out;
  const Json& columns = document.at("columns");
  for (std::size_t c = 0; c < columns.size(); ++c) {
    out << (c ? "," : "") << columns[c].get<std::string>();
  }
  out << '\n';
  for (const Json& row : document.at("rows")) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) out << ',';
      if (!row[c].is_null()) out << format_number(row[c].get<double>());
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace floatarm::server::codec
