// The API's responses as text (api_documents.hpp; docs/api.md).
#include "floatarm/server/codec/api_documents.hpp"

#include <cmath>
#include <ctime>
#include <sstream>

#include "floatarm/server/codec/csv.hpp"
#include "floatarm/server/codec/json_study.hpp"
#include "floatarm/server/codec/json_sweep_results.hpp"
#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/server/codec/scenario_documents.hpp"
#include "floatarm/study/coefficients.hpp"
#include "floatarm/study/metrics.hpp"
#include "floatarm/study/study.hpp"

namespace floatarm::server::codec {
namespace {

// Stored JSON text back as a value ("" = null).
Json stored(const std::string& text) { return text.empty() ? Json(nullptr) : Json::parse(text); }

Json state_json(store::State state) { return std::string(store::to_string(state)); }

// "2026-12-15T02:10:00.123Z", or null for 0 (not yet).
Json time_json(store::TimeMs ms) {
  if (ms <= 0) return nullptr;
  const std::time_t seconds = static_cast<std::time_t>(ms / 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[80];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                static_cast<int>(ms % 1000));
  return text;
}

Json error_json(const std::string& error, const std::string& field) {
  if (error.empty()) return nullptr;
  return {{"error", error}, {"field", field.empty() ? Json(nullptr) : Json(field)}};
}

// The lifecycle's members every unit (a job, a study) shows, in this order:
// id, url, state, created_at, started_at, finished_at, attempts, worker,
// cancel_requested.
Json unit_json(const store::UnitRow& row, const std::string& collection) {
  return {{"id", row.id},
          {"url", "/api/v1/" + collection + "/" + std::to_string(row.id)},
          {"state", state_json(row.state)},
          {"created_at", time_json(row.created_ms)},
          {"started_at", time_json(row.started_ms)},
          {"finished_at", time_json(row.finished_ms)},
          {"attempts", row.attempts},
          {"worker", row.worker.empty() ? Json(nullptr) : Json(row.worker)},
          {"cancel_requested", row.cancel_requested}};
}

template <class Row, class View>
std::string page_document(const store::PageOf<Row>& page, const store::Page& request, View&& view) {
  Json items = Json::array();
  for (const Row& row : page.items) items.push_back(view(row));
  return Json({{"items", std::move(items)},
               {"total", page.total},
               {"limit", request.limit},
               {"offset", request.offset}})
      .dump();
}

Json job_json(const store::JobRow& row, bool detail) {
  Json out = unit_json(row, "jobs");
  out["error"] = error_json(row.error, row.error_field);
  out["summary"] = stored(row.summary_json);
  if (detail) {
    out["scenario"] = stored(row.spec_json);
    out["result"] = stored(row.result_json);
  }
  return out;
}

Json sweep_json(const store::SweepRow& row) {
  const store::PointCounts& c = row.counts;
  const std::uint64_t done = c.succeeded + c.failed + c.cancelled;
  const double fraction = row.total_points ? double(done) / double(row.total_points) : 1.0;
  return {{"id", row.id},
          {"url", "/api/v1/sweeps/" + std::to_string(row.id)},
          {"state", state_json(row.state)},
          {"created_at", time_json(row.created_ms)},
          {"started_at", time_json(row.started_ms)},
          {"finished_at", time_json(row.finished_ms)},
          {"total_points", row.total_points},
          {"cancel_requested", row.cancel_requested},
          {"study", row.study_id != 0 ? Json(row.study_id) : Json(nullptr)},
          {"counts",
           {{"queued", c.queued},
            {"running", c.running},
            {"succeeded", c.succeeded},
            {"failed", c.failed},
            {"cancelled", c.cancelled}}},
          {"progress", {{"done", done}, {"total", row.total_points}, {"fraction", fraction}}}};
}

// One point of a results page, with the values of the field axes from the grid.
Json point_json(const study::SweepGrid& grid, const store::PointRow& row) {
  Json out = {{"index", row.index},
              {"state", state_json(row.state)},
              {"attempts", row.attempts},
              {"worker", row.worker.empty() ? Json(nullptr) : Json(row.worker)},
              {"mass_ratio", number_or_null(row.point.mass_ratio)},
              {"target_m",
               Json::array({row.point.target_x_m, row.point.target_y_m, row.point.target_z_m})},
              {"schedule_index", row.point.schedule_index},
              {"error", error_json(row.error, row.error_field)},
              {"result", nullptr}};
  if (row.state == store::State::Succeeded) {
    const core::ScenarioResult r = decode_scenario_result(row.result_json);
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
  // The values of the field axes (docs/sweep-format.md).
  Json values = Json::object();
  const std::vector<study::FieldAxis>& fields = grid.spec().axes.fields;
  const study::SweepPoint p = grid.point(row.index);
  for (std::size_t i = 0; i < fields.size() && i < p.field_values.size(); ++i) {
    values[fields[i].path] = p.field_values[i];
  }
  out["fields"] = std::move(values);
  return out;
}

// The fitted coefficients of a study beside the paper's values and their bounds.
Json coefficients_json(const std::string& spec_json, const Json& best) {
  const study::StudySpec spec = study_from_json(parse_json(spec_json));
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
    if (best.is_object() && best.contains("coefficients")) {
      best_values.push_back(best["coefficients"].value(name, Json()));
    }
  }
  return {{"names", names}, {"paper", paper}, {"start", start}, {"lower", lower},
          {"upper", upper}, {"best", best.is_object() ? best_values : Json(nullptr)}};
}

Json study_json(const store::StudyRow& row, bool detail) {
  Json out = unit_json(row, "studies");
  out["evaluations"] = row.evaluations;
  out["maxeval"] = row.maxeval;
  out["best_objective"] = row.best_objective ? number_or_null(*row.best_objective) : Json(nullptr);
  out["error"] = error_json(row.error, row.error_field);
  if (detail) {
    const Json best = stored(row.best_json);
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
  // The stored components carry the constraints' g_j (study_documents.cpp).
  Json components = stored(row.components_json);
  Json violations = Json::array();
  bool feasible = true;
  if (components.is_object() && components.contains("constraint_violations")) {
    violations = std::move(components["constraint_violations"]);
    feasible = components.value("feasible", true);
    components.erase("constraint_violations");
    components.erase("feasible");
  }
  return {{"index", row.index},
          {"phase", row.phase},
          {"coefficients", std::move(coefficients)},
          {"objective", number_or_null(row.objective)},
          {"components", std::move(components)},
          {"wall_time_s", row.wall_time_s},
          {"failed", row.failed},
          {"message", row.message},
          {"constraint_violations", std::move(violations)},
          {"feasible", feasible}};
}

}  // namespace

std::string error_document(const std::string& message, const std::string& field) {
  return Json({{"error", message}, {"field", field.empty() ? Json(nullptr) : Json(field)}}).dump();
}

std::string submitted_document(const Submitted& submitted) {
  Json out = {{"id", submitted.id}, {"state", "queued"}, {"url", submitted.location()}};
  if (submitted.total_points) out["total_points"] = *submitted.total_points;
  return out.dump();
}

std::string study_cost_document(const StudyCost& cost) {
  return Json({{"evaluations", cost.evaluations},
               {"training_points", cost.training_points},
               {"validation_points", cost.validation_points},
               {"scenarios", cost.evaluations * cost.training_points},
               {"report_scenarios", 2 * (cost.training_points + cost.validation_points)},
               {"max_sweep_points", cost.max_sweep_points}})
      .dump();
}

std::string health_document(const Health& health) {
  return Json({{"status", "ok"},
               {"version", health.version},
               {"workers", health.workers},
               {"queue",
                {{"queued", health.queued},
                 {"running", health.running},
                 {"limit", health.queue_limit}}}})
      .dump();
}

std::string workers_document(const std::vector<store::ProcessRow>& processes, const std::string& backend,
                             store::TimeMs lease_ms, store::TimeMs now_ms) {
  Json items = Json::array();
  for (const store::ProcessRow& p : processes) {
    const char* status = p.stopped_ms > 0                        ? "stopped"
                         : now_ms - p.heartbeat_ms > lease_ms ? "silent"
                                                                : "running";
    items.push_back({{"id", p.id},
                     {"host", p.host},
                     {"pid", p.pid},
                     {"role", p.role},
                     {"threads", p.threads},
                     {"version", p.version},
                     {"started_at", time_json(p.started_ms)},
                     {"heartbeat_at", time_json(p.heartbeat_ms)},
                     {"stopped_at", time_json(p.stopped_ms)},
                     {"status", status},
                     {"holds", {{"jobs", p.jobs_held}, {"points", p.points_held}, {"studies", p.studies_held}}}});
  }
  return Json({{"backend", backend}, {"lease_s", static_cast<double>(lease_ms) / 1000.0}, {"items", std::move(items)}})
      .dump();
}

std::string coefficients_document(const CoefficientTables& tables) {
  Json coefficients = Json::array();
  for (const study::CoefficientInfo& c : tables.coefficients) {
    coefficients.push_back({{"name", c.name},
                            {"symbol", c.symbol},
                            {"paper", study::paper_value(c.coefficient)},
                            {"lower", c.default_bounds.lower},
                            {"upper", c.default_bounds.upper},
                            {"unit", c.unit},
                            {"equation", c.equation},
                            {"meaning", c.meaning}});
  }
  Json algorithms = Json::array();
  for (const study::AlgorithmInfo& a : tables.algorithms) {
    algorithms.push_back({{"name", a.name},
                          {"nlopt", a.nlopt},
                          {"kind", a.global ? "global" : "local"},
                          {"stochastic", a.stochastic},
                          {"min_dimension", a.min_dimension},
                          {"constraints", a.constraints},
                          {"runs_local", a.runs_local},
                          {"description", a.description}});
  }
  Json metrics = Json::array();
  for (const study::MetricInfo& m : study::kMetricTable) {
    metrics.push_back({{"name", m.name}, {"unit", m.unit}, {"description", m.description}});
  }
  return Json({{"coefficients", std::move(coefficients)},
               {"algorithms", std::move(algorithms)},
               {"metrics", std::move(metrics)},
               {"default_algorithm", study::to_string(tables.default_algorithm)}})
      .dump();
}

std::string job_document(const store::JobRow& row, bool detail) {
  return job_json(row, detail).dump();
}

std::string jobs_document(const store::PageOf<store::JobRow>& jobs, const store::Page& page) {
  return page_document(jobs, page, [](const store::JobRow& r) { return job_json(r, false); });
}

std::string sweep_document(const SweepDetail& sweep) {
  Json out = sweep_json(sweep.row);
  out["spec"] = stored(sweep.row.spec_json);
  Json aggregates = sweep.aggregates ? aggregates_to_json(*sweep.aggregates) : Json::object();
  aggregates["points_aggregated"] = sweep.points_aggregated;
  out["aggregates"] = std::move(aggregates);
  return out.dump();
}

std::string sweep_document(const store::SweepRow& row) { return sweep_json(row).dump(); }

std::string sweeps_document(const store::PageOf<store::SweepRow>& sweeps, const store::Page& page) {
  return page_document(sweeps, page, sweep_json);
}

std::string sweep_results_document(const SweepResults& results) {
  return page_document(results.points, results.page,
                       [&](const store::PointRow& r) { return point_json(*results.grid, r); });
}

std::string sweep_results_csv(const SweepResults& results) {
  std::ostringstream out;
  out << "index,state,attempts,mass_ratio,target_x_m,target_y_m,target_z_m,schedule_index,"
         "termination,errors_cm,final_error_m,servos,num_updates,energy_J,wall_time_s,error\n";
  for (const store::PointRow& r : results.points.items) {
    out << r.index << ',' << store::to_string(r.state) << ',' << r.attempts << ','
        << format_number(r.point.mass_ratio) << ',' << format_number(r.point.target_x_m) << ','
        << format_number(r.point.target_y_m) << ',' << format_number(r.point.target_z_m) << ','
        << r.point.schedule_index << ',';
    if (r.state == store::State::Succeeded) {
      out << result_csv_cells(decode_scenario_result(r.result_json)) << ','
          << format_number(r.wall_time_s) << ",\n";
    } else {
      out << ",,,,,,," << csv_field(r.error) << '\n';
    }
  }
  return out.str();
}

std::string study_document(const store::StudyRow& row, bool detail) {
  return study_json(row, detail).dump();
}

std::string studies_document(const store::PageOf<store::StudyRow>& studies,
                             const store::Page& page) {
  return page_document(studies, page,
                       [](const store::StudyRow& r) { return study_json(r, false); });
}

std::string study_evaluations_document(const StudyEvaluations& evaluations) {
  const Json names = study_json(evaluations.study, true)["coefficients"]["names"];
  Json items = Json::array();
  for (const store::EvaluationRow& e : evaluations.items) items.push_back(evaluation_json(e, names));
  return Json({{"items", std::move(items)},
               {"next_after", evaluations.next_after},
               {"evaluations", evaluations.study.evaluations},
               {"state", state_json(evaluations.study.state)}})
      .dump();
}

}  // namespace floatarm::server::codec
