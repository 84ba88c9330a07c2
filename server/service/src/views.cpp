#include "floatarm/server/service/views.hpp"

#include <cmath>
#include <ctime>
#include <sstream>

#include "floatarm/server/codec/csv.hpp"
#include "floatarm/server/codec/json_scenario.hpp"
#include "floatarm/server/codec/json_study.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/study/coefficients.hpp"
#include "floatarm/study/study.hpp"

namespace floatarm::server::service {
namespace {

using codec::Json;

using codec::number_or_null;

// Stored JSON text back as a value ("" = null).
Json stored(const std::string& text) { return text.empty() ? Json(nullptr) : Json::parse(text); }

core::ScenarioResult stored_result(const store::PointRow& row) {
  return codec::scenario_result_from_json(codec::parse_json(row.result_json));
}

Json error_json(const std::string& error, const std::string& field) {
  if (error.empty()) return nullptr;
  return {{"error", error}, {"field", field.empty() ? Json(nullptr) : Json(field)}};
}

std::string csv_text(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

// The fitted coefficients of a study beside the paper's values and their bounds.
Json coefficients_json(const std::string& spec_json, const Json& best) {
  const study::StudySpec spec = codec::study_from_json(codec::parse_json(spec_json));
  std::vector<const study::SweepSpec*> sweeps = {&spec.training};
  if (spec.validation) sweeps.push_back(&*spec.validation);
  Json names = Json::array(), paper = Json::array(), start = Json::array(), lower = Json::array(),
       upper = Json::array(), best_values = Json::array();
  for (const study::CoefficientSpec& c : study::resolve_coefficients(spec.coefficients, sweeps)) {
    const std::string name(study::to_string(c.name));
    names.push_back(name);
    paper.push_back(study::paper_value(c.name));
    start.push_back(number_or_null(c.start.value_or(NAN)));
    lower.push_back(number_or_null(c.lower.value_or(NAN)));
    upper.push_back(number_or_null(c.upper.value_or(NAN)));
    if (best.is_object() && best.contains("coefficients")) best_values.push_back(best["coefficients"].value(name, Json()));
  }
  return {{"names", names}, {"paper", paper}, {"start", start}, {"lower", lower}, {"upper", upper},
          {"best", best.is_object() ? best_values : Json(nullptr)}};
}

}  // namespace

Json time_json(store::TimeMs ms) {
  if (ms <= 0) return nullptr;
  const std::time_t seconds = static_cast<std::time_t>(ms / 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[80];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900, utc.tm_mon + 1,
                utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, static_cast<int>(ms % 1000));
  return text;
}

Json job_json(const store::JobRow& row, bool detail) {
  Json out = {{"id", row.id},
              {"url", "/api/v1/jobs/" + std::to_string(row.id)},
              {"state", std::string(store::to_string(row.state))},
              {"created_at", time_json(row.created_ms)},
              {"started_at", time_json(row.started_ms)},
              {"finished_at", time_json(row.finished_ms)},
              {"attempts", row.attempts},
              {"worker", row.worker.empty() ? Json(nullptr) : Json(row.worker)},
              {"cancel_requested", row.cancel_requested},
              {"error", error_json(row.error, row.error_field)},
              {"summary", stored(row.summary_json)}};
  if (detail) {
    out["scenario"] = stored(row.spec_json);
    out["result"] = stored(row.result_json);
  }
  return out;
}

Json sweep_json(const store::SweepRow& row) {
  const store::PointCounts& c = row.counts;
  const std::uint64_t done = c.succeeded + c.failed + c.cancelled;
  return {{"id", row.id},
          {"url", "/api/v1/sweeps/" + std::to_string(row.id)},
          {"state", std::string(store::to_string(row.state))},
          {"created_at", time_json(row.created_ms)},
          {"started_at", time_json(row.started_ms)},
          {"finished_at", time_json(row.finished_ms)},
          {"total_points", row.total_points},
          {"cancel_requested", row.cancel_requested},
          {"counts", {{"queued", c.queued}, {"running", c.running}, {"succeeded", c.succeeded},
                      {"failed", c.failed}, {"cancelled", c.cancelled}}},
          {"progress", {{"done", done}, {"total", row.total_points},
                        {"fraction", row.total_points ? double(done) / double(row.total_points) : 1.0}}}};
}

Json point_json(const store::PointRow& row) {
  Json out = {{"index", row.index},
              {"state", std::string(store::to_string(row.state))},
              {"attempts", row.attempts},
              {"mass_ratio", number_or_null(row.point.mass_ratio)},
              {"target_m", Json::array({row.point.target_x_m, row.point.target_y_m, row.point.target_z_m})},
              {"schedule_index", row.point.schedule_index},
              {"error", error_json(row.error, row.error_field)},
              {"result", nullptr}};
  if (row.state == store::State::Succeeded) {
    const core::ScenarioResult r = stored_result(row);
    Json errors = Json::array();
    for (const double e : r.errors_cm()) errors.push_back(number_or_null(e));
    out["result"] = {{"termination", core::to_string(r.termination)},
                     {"final_error_m", number_or_null(r.final_error_m)},
                     {"errors_cm", std::move(errors)},
                     {"servos", r.servos()},
                     {"num_updates", r.num_updates},
                     {"energy_J", number_or_null(r.energy_J)},
                     {"wall_time_s", row.wall_time_s}};
  }
  return out;
}

std::string points_csv(const std::vector<store::PointRow>& rows) {
  std::ostringstream out;
  out << "index,state,attempts,mass_ratio,target_x_m,target_y_m,target_z_m,schedule_index,termination,"
         "errors_cm,final_error_m,servos,num_updates,energy_J,wall_time_s,error\n";
  for (const store::PointRow& r : rows) {
    out << r.index << ',' << store::to_string(r.state) << ',' << r.attempts << ','
        << codec::format_number(r.point.mass_ratio) << ',' << codec::format_number(r.point.target_x_m) << ','
        << codec::format_number(r.point.target_y_m) << ',' << codec::format_number(r.point.target_z_m) << ','
        << r.point.schedule_index << ',';
    if (r.state == store::State::Succeeded) {
      const core::ScenarioResult s = stored_result(r);
      std::string errors;
      for (const double e : s.errors_cm()) {
        if (!errors.empty()) errors += ':';
        errors += std::isfinite(e) ? codec::format_number(e) : "nan";
      }
      out << core::to_string(s.termination) << ',' << errors << ','
          << codec::format_number(s.final_error_m) << ',' << s.servos() << ',' << s.num_updates
          << ',' << codec::format_number(s.energy_J) << ',' << codec::format_number(r.wall_time_s)
          << ",\n";
    } else {
      out << ",,,,,,," << csv_text(r.error) << '\n';
    }
  }
  return out.str();
}

Json study_json(const store::StudyRow& row, bool detail) {
  const Json best = stored(row.best_json);
  Json out = {{"id", row.id},
              {"url", "/api/v1/studies/" + std::to_string(row.id)},
              {"state", std::string(store::to_string(row.state))},
              {"created_at", time_json(row.created_ms)},
              {"started_at", time_json(row.started_ms)},
              {"finished_at", time_json(row.finished_ms)},
              {"attempts", row.attempts},
              {"worker", row.worker.empty() ? Json(nullptr) : Json(row.worker)},
              {"cancel_requested", row.cancel_requested},
              {"evaluations", row.evaluations},
              {"maxeval", row.maxeval},
              {"best_objective", row.best_objective ? number_or_null(*row.best_objective) : Json(nullptr)},
              {"error", error_json(row.error, row.error_field)}};
  if (detail) {
    out["spec"] = stored(row.spec_json);
    out["coefficients"] = coefficients_json(row.spec_json, best);
    out["best"] = best;
    out["result"] = stored(row.result_json);
  }
  return out;
}

Json evaluation_json(const store::EvaluationRow& row, const Json& coefficient_names) {
  const Json values = Json::parse(row.coefficients_json);
  Json coefficients = Json::object();
  for (std::size_t i = 0; i < coefficient_names.size() && i < values.size(); ++i) {
    coefficients[coefficient_names[i].get<std::string>()] = values[i];
  }
  return {{"index", row.index},
          {"phase", row.phase},
          {"coefficients", std::move(coefficients)},
          {"objective", number_or_null(row.objective)},
          {"components", stored(row.components_json)},
          {"wall_time_s", row.wall_time_s},
          {"failed", row.failed},
          {"message", row.message}};
}

}  // namespace floatarm::server::service
