#include "floatarm/server/codec/json_schedule_bound.hpp"

#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_schedule.hpp"
#include "floatarm/server/codec/json_study.hpp"
#include "floatarm/server/codec/json_sweep.hpp"

namespace floatarm::server::codec {
namespace {

constexpr int kMostEvaluations = 100000;  // per search, as schedule_bound_cost checks

std::vector<study::NamedCoefficients> compare_from_json(const Json& value, const std::string& path) {
  const Json& list = read_array(value, path);
  std::vector<study::NamedCoefficients> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    ObjectReader reader(list[i], element_path(path, i));
    study::NamedCoefficients set;
    set.name = read_string(reader.require("name"), reader.path_of("name"));
    if (const Json* c = reader.get("coefficients")) {
      set.coefficients = with_prefix(reader.path_of("coefficients"), [&] { return coefficients_from_json(*c); });
    }
    reader.finish();
    out.push_back(std::move(set));
  }
  return out;
}

std::vector<int> counts_from_json(const Json& value, const std::string& path) {
  const Json& list = read_array(value, path);
  std::vector<int> out;
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(read_integer(list[i], element_path(path, i)));
  return out;
}

Json vec3_json(const core::Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

}  // namespace

ScheduleBoundDocument schedule_bound_document_from_json(const Json& document) {
  ObjectReader reader(document, "");
  ScheduleBoundDocument out;
  study::ScheduleBoundSpec& spec = out.bound;
  spec.grid = sweep_from_json(reader.require("grid"), "grid");
  if (const Json* n = reader.get("num_updates")) spec.num_updates = counts_from_json(*n, "num_updates");
  if (const Json* c = reader.get("compare")) spec.compare = compare_from_json(*c, "compare");
  reader.read_bool("fit_family", spec.fit_family);
  if (const Json* a = reader.get("algorithm")) spec.algorithm = algorithm_from_json(*a, "algorithm");
  if (const Json* m = reader.get("maxeval")) {
    spec.maxeval = static_cast<int>(read_unsigned(*m, "maxeval", kMostEvaluations));
  }
  if (const Json* m = reader.get("family_maxeval")) {
    spec.family_maxeval = static_cast<int>(read_unsigned(*m, "family_maxeval", kMostEvaluations));
  }
  if (const Json* m = reader.get("max_runs")) spec.max_runs = read_unsigned(*m, "max_runs");
  if (const Json* t = reader.get("threads")) out.threads = static_cast<unsigned>(read_unsigned(*t, "threads", 1024));
  reader.finish();
  try {
    study::schedule_bound_cost(spec);
  } catch (const core::SpecError& e) {
    // The grid's own fields already carry "grid."; the sweep's size is the grid's.
    if (e.field().rfind("base.", 0) == 0 || e.field().rfind("axes", 0) == 0) throw e.prefixed("grid");
    throw;
  }
  return out;
}

Json schedule_bound_spec_to_json(const study::ScheduleBoundSpec& spec) {
  Json compare = Json::array();
  for (const study::NamedCoefficients& set : spec.compare) {
    compare.push_back({{"name", set.name}, {"coefficients", coefficients_to_json(set.coefficients)}});
  }
  return {{"grid", sweep_to_json(spec.grid)},
          {"num_updates", spec.num_updates},
          {"compare", compare},
          {"fit_family", spec.fit_family},
          {"algorithm", std::string(study::to_string(spec.algorithm))},
          {"maxeval", spec.maxeval},
          {"family_maxeval", spec.family_maxeval},
          {"max_runs", spec.max_runs}};
}

Json schedule_bound_result_to_json(const study::ScheduleBoundResult& result) {
  Json scenarios = Json::array();
  for (const study::ScenarioBound& s : result.scenarios) {
    Json best = Json::array();
    for (const study::InstantsBest& b : s.best) {
      best.push_back({{"num_updates", b.num_updates},
                      {"error_m", b.error_m},
                      {"performed_updates", b.performed_updates},
                      {"at_percent", b.at_percent},
                      {"evaluations", b.evaluations},
                      {"searched_from_compared", b.searched_from_compared}});
    }
    Json compared = Json::array();
    for (const study::ComparedAtScenario& c : s.compared) {
      compared.push_back({{"name", c.name},
                          {"error_m", c.error_m},
                          {"num_updates", c.num_updates},
                          {"best_error_m", c.best_error_m},
                          {"regret_m", c.regret_m},
                          {"completed", c.completed}});
    }
    Json row = {{"index", s.index},           {"mass_ratio", s.mass_ratio},
                {"target_m", vec3_json(s.target_m)}, {"no_update_error_m", s.no_update_error_m},
                {"best", best},               {"compared", compared}};
    if (s.family) {
      row["family"] = {{"error_m", s.family->error_m},
                       {"num_updates", s.family->num_updates},
                       {"coefficients", coefficients_to_json(s.family->coefficients)},
                       {"best_error_m", s.family->best_error_m},
                       {"evaluations", s.family->evaluations}};
    }
    if (!s.error.empty()) row["error"] = s.error;
    scenarios.push_back(std::move(row));
  }
  Json groups = Json::array();
  for (const study::MassRatioBound& m : result.by_mass_ratio) {
    Json compared = Json::array();
    for (const study::ComparedSummary& c : m.compared) {
      compared.push_back({{"name", c.name},
                          {"mean_error_m", c.mean_error_m},
                          {"mean_num_updates", c.mean_num_updates},
                          {"mean_regret_m", c.mean_regret_m},
                          {"max_regret_m", c.max_regret_m},
                          {"mean_relative_regret", c.mean_relative_regret}});
    }
    Json row = {{"mass_ratio", m.mass_ratio},
                {"mass_ratio_range", Json::array({m.mass_ratio_low, m.mass_ratio_high})},
                {"scenarios", m.scenarios},
                {"excluded_scenarios", m.excluded_scenarios},
                {"num_updates", m.num_updates},
                {"mean_best_error_m", m.mean_best_error_m},
                {"mean_no_update_error_m", m.mean_no_update_error_m},
                {"compared", compared}};
    if (m.mean_family_error_m) {
      row["family"] = {{"mean_error_m", *m.mean_family_error_m},
                       {"mean_num_updates", *m.mean_family_num_updates},
                       {"mean_shape_gap_m", *m.mean_family_shape_gap_m}};
    }
    groups.push_back(std::move(row));
  }
  return {{"scenarios", scenarios},
          {"by_mass_ratio", groups},
          {"runs", result.runs},
          {"wall_time_s", result.wall_time_s},
          {"cancelled", result.cancelled}};
}

}  // namespace floatarm::server::codec
