#include "floatarm/server/codec/json_study.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_schedule.hpp"
#include "floatarm/server/codec/json_sweep.hpp"
#include "floatarm/study/metrics.hpp"

namespace floatarm::server::codec {
namespace {

// "\"a0\", \"a1\", ...": the names of a table's rows, for an error listing the choices.
template <class Table>
std::string quoted_names(const Table& table) {
  std::string listed;
  for (const auto& row : table) {
    listed += (listed.empty() ? "\"" : ", \"") + std::string(row.name) + "\"";
  }
  return listed;
}

study::Algorithm read_algorithm(const Json& value, const std::string& path) {
  const std::string name = read_string(value, path);
  if (const auto algorithm = study::algorithm_from_name(name)) return *algorithm;
  throw core::SpecError(
      path, "must be one of " + quoted_names(study::kAlgorithmTable) + " (got \"" +
                escape_control(name) + "\")");
}

// A finite number >= 0; absent leaves `out`.
void read_nonnegative(ObjectReader& reader, std::string_view key, double& out) {
  if (reader.read_number(key, out) && !(out >= 0.0)) {
    throw core::SpecError(reader.path_of(key), "must be a finite number >= 0");
  }
}

// The stopping criteria are checked here, under the document's names
// (maxeval, not study's max_evaluations; an optimizer's own members, not
// `stopping`), so study::validate, the backstop, finds nothing to name.
void read_stopping_members(ObjectReader& reader, study::StoppingCriteria& stopping) {
  if (const Json* m = reader.get("maxeval")) {
    stopping.max_evaluations =
        static_cast<int>(read_unsigned(*m, reader.path_of("maxeval"), kMaxEvaluations));
  }
  read_nonnegative(reader, "maxtime_s", stopping.max_time_s);
  read_nonnegative(reader, "ftol_rel", stopping.ftol_rel);
  read_nonnegative(reader, "xtol_rel", stopping.xtol_rel);
}

// study::validate's rule for one set of criteria: a budget (maxeval or
// maxtime_s) where the search would not stop by itself, else any criterion.
void check_stopping(const study::StoppingCriteria& s, const std::string& path, bool needs_budget) {
  if (needs_budget && s.max_evaluations == 0 && s.max_time_s == 0.0) {
    throw core::SpecError(path, "needs maxeval or maxtime_s > 0 (a global search never stops by itself)");
  }
  if (s.max_evaluations == 0 && s.max_time_s == 0.0 && s.ftol_rel == 0.0 && s.xtol_rel == 0.0) {
    throw core::SpecError(path, "needs at least one of maxeval, maxtime_s, ftol_rel and xtol_rel > 0");
  }
}

void write_stopping_members(Json& out, const study::StoppingCriteria& stopping) {
  out["maxeval"] = stopping.max_evaluations;
  out["maxtime_s"] = stopping.max_time_s;
  out["ftol_rel"] = stopping.ftol_rel;
  out["xtol_rel"] = stopping.xtol_rel;
}

study::StoppingCriteria stopping_from_json(const Json& value, const std::string& path,
                                           study::StoppingCriteria stopping) {
  ObjectReader reader(value, path);
  read_stopping_members(reader, stopping);
  reader.finish();
  return stopping;
}

Json stopping_to_json(const study::StoppingCriteria& stopping) {
  Json out = Json::object();
  write_stopping_members(out, stopping);
  return out;
}

void read_coefficient_members(ObjectReader& reader, study::CoefficientSpec& spec) {
  double v = 0.0;
  if (reader.read_number("lower", v)) spec.lower = v;
  if (reader.read_number("upper", v)) spec.upper = v;
  if (reader.read_number("start", v)) spec.start = v;
}

study::Coefficient coefficient_named(const std::string& name, const std::string& path) {
  if (const auto c = study::coefficient_from_name(name)) return *c;
  throw core::SpecError(
      path, "must be one of " + quoted_names(study::kCoefficientTable) + " (got \"" +
                escape_control(name) + "\")");
}

// Returns whether the coefficients were given by name ({"a0": {...}}).
bool read_study_members(ObjectReader& reader, study::StudySpec& spec) {
  spec.training = sweep_from_json(reader.require("training"), reader.path_of("training"));
  if (const Json* v = reader.get("validation")) {
    spec.validation = sweep_from_json(*v, reader.path_of("validation"));
  }
  const Json* c = reader.get("coefficients");
  if (c != nullptr) spec.coefficients = coefficient_specs_from_json(*c, reader.path_of("coefficients"));
  if (const Json* o = reader.get("objective")) spec.objective = objective_from_json(*o, reader.path_of("objective"));
  if (const Json* o = reader.get("optimizer")) spec.optimizer = optimizer_from_json(*o, reader.path_of("optimizer"));
  if (const Json* k = reader.get("constraints")) spec.constraints = constraints_from_json(*k, reader.path_of("constraints"));
  if (const Json* p = reader.get("pareto"); p && !p->is_null()) spec.pareto = pareto_from_json(*p, reader.path_of("pareto"));
  if (const Json* s = reader.get("sensitivity"); s && !s->is_null()) {
    spec.sensitivity = sensitivity_from_json(*s, reader.path_of("sensitivity"));
  }
  return c != nullptr && c->is_object();
}

// study::validate names a coefficient by its index in the list it is given
// (`coefficients[0].upper`); a document that gave them by name is told the
// name it wrote (`coefficients.a0.upper`), the list being in its order.
void validate_study(const study::StudySpec& spec, bool coefficients_by_name) {
  try {
    study::validate(spec);
  } catch (const core::SpecError& e) {
    if (!coefficients_by_name) throw;
    for (std::size_t i = 0; i < spec.coefficients.size(); ++i) {
      const std::string indexed = element_path("coefficients", i);
      if (e.field() == indexed || e.field().starts_with(indexed + ".")) {
        throw core::SpecError(
            member_path("coefficients", study::to_string(spec.coefficients[i].name)) +
                e.field().substr(indexed.size()),
            e.message(), e.kind());
      }
    }
    throw;
  }
}

// g_j, null where one is not a number (it never is: a failure is the penalty).
Json violations_to_json(const std::vector<double>& violations) {
  Json out = Json::array();
  for (double g : violations) out.push_back(number_or_null(g));
  return out;
}

Json report_to_json(const std::optional<study::ObjectiveReport>& report) {
  if (!report) return nullptr;
  Json out = Json::object();
  Json coefficients = Json::object();
  for (const study::CoefficientValue& c : report->coefficients) coefficients[std::string(study::to_string(c.name))] = c.value;
  out["coefficients"] = std::move(coefficients);
  out["failed"] = report->failed;
  out["message"] = report->message;
  out["objective"] = objective_value_to_json(report->value);
  out["constraint_violations"] = violations_to_json(report->constraint_violations);
  out["feasible"] = report->feasible;
  return out;
}

}  // namespace

study::OptimizerSpec optimizer_from_json(const Json& value, const std::string& path) {
  study::OptimizerSpec spec;
  ObjectReader reader(value, path);
  if (const Json* a = reader.get("algorithm")) spec.algorithm = read_algorithm(*a, reader.path_of("algorithm"));
  read_stopping_members(reader, spec.stopping);
  if (const Json* a = reader.get("local_algorithm")) {
    spec.local_algorithm = read_algorithm(*a, reader.path_of("local_algorithm"));
  }
  if (const Json* s = reader.get("local_stopping")) {
    spec.local_stopping = stopping_from_json(*s, reader.path_of("local_stopping"), spec.local_stopping);
  }
  if (const Json* p = reader.get("polish"); p && !p->is_null()) {
    spec.polish = read_algorithm(*p, reader.path_of("polish"));
  }
  if (const Json* s = reader.get("polish_stopping")) {
    spec.polish_stopping = stopping_from_json(*s, reader.path_of("polish_stopping"), spec.polish_stopping);
  }
  if (const Json* s = reader.get("seed")) spec.seed = read_unsigned(*s, reader.path_of("seed"));
  if (const Json* p = reader.get("population")) {
    spec.population = static_cast<unsigned>(read_unsigned(*p, reader.path_of("population"), 1u << 30));
  }
  reader.read_number("failed_objective", spec.failed_objective);
  reader.finish();
  check_stopping(spec.stopping, path, true);
  if (study::runs_local(spec.algorithm)) {
    check_stopping(spec.local_stopping, reader.path_of("local_stopping"), false);
  }
  if (spec.polish) check_stopping(spec.polish_stopping, reader.path_of("polish_stopping"), true);
  return spec;
}

Json optimizer_to_json(const study::OptimizerSpec& spec) {
  Json out = Json::object();
  out["algorithm"] = std::string(study::to_string(spec.algorithm));
  write_stopping_members(out, spec.stopping);
  out["local_algorithm"] = std::string(study::to_string(spec.local_algorithm));
  out["local_stopping"] = stopping_to_json(spec.local_stopping);
  out["polish"] = spec.polish ? Json(std::string(study::to_string(*spec.polish))) : Json(nullptr);
  out["polish_stopping"] = stopping_to_json(spec.polish_stopping);
  out["seed"] = spec.seed;
  out["population"] = spec.population;
  out["failed_objective"] = spec.failed_objective;
  return out;
}

study::ObjectiveSpec objective_from_json(const Json& value, const std::string& path) {
  study::ObjectiveSpec spec;
  ObjectReader reader(value, path);
  if (const Json* e = reader.get("error")) {
    spec.error = read_enum<study::ErrorMeasure>(*e, reader.path_of("error"),
                                                {{"first_movement", study::ErrorMeasure::FirstMovement},
                                                 {"final", study::ErrorMeasure::Final}});
  }
  if (const Json* s = reader.get("statistic")) {
    spec.statistic = read_enum<study::Statistic>(
        *s, reader.path_of("statistic"),
        {{"mean", study::Statistic::Mean}, {"p90", study::Statistic::P90}, {"max", study::Statistic::Max}});
  }
  reader.read_number("num_updates_weight_m", spec.num_updates_weight_m);
  reader.read_number("energy_weight_m_per_J", spec.energy_weight_m_per_J);
  reader.read_number("servos_weight_m", spec.servos_weight_m);
  reader.read_number("failed_point_error_m", spec.failed_point_error_m);
  reader.finish();
  study::validate(spec, path);
  return spec;
}

Json objective_to_json(const study::ObjectiveSpec& spec) {
  Json out = Json::object();
  out["error"] = study::to_string(spec.error);
  out["statistic"] = study::to_string(spec.statistic);
  out["num_updates_weight_m"] = spec.num_updates_weight_m;
  out["energy_weight_m_per_J"] = spec.energy_weight_m_per_J;
  out["servos_weight_m"] = spec.servos_weight_m;
  out["failed_point_error_m"] = spec.failed_point_error_m;
  return out;
}

std::vector<study::CoefficientSpec> coefficient_specs_from_json(const Json& value, const std::string& path) {
  std::vector<study::CoefficientSpec> specs;
  if (value.is_object()) {
    for (const auto& [name, body] : value.items()) {
      const std::string at = member_path(path, name);
      study::CoefficientSpec spec;
      spec.name = coefficient_named(name, at);
      ObjectReader reader(body, at);
      read_coefficient_members(reader, spec);
      reader.finish();
      specs.push_back(spec);
    }
    return specs;
  }
  const Json& array = read_array(value, path);
  for (std::size_t i = 0; i < array.size(); ++i) {
    ObjectReader reader(array[i], element_path(path, i));
    study::CoefficientSpec spec;
    spec.name = coefficient_named(read_string(reader.require("name"), reader.path_of("name")), reader.path_of("name"));
    read_coefficient_members(reader, spec);
    reader.finish();
    specs.push_back(spec);
  }
  return specs;
}

Json coefficient_specs_to_json(const std::vector<study::CoefficientSpec>& specs) {
  Json out = Json::object();
  for (const study::CoefficientSpec& spec : specs) {
    Json body = Json::object();
    if (spec.lower) body["lower"] = *spec.lower;
    if (spec.upper) body["upper"] = *spec.upper;
    if (spec.start) body["start"] = *spec.start;
    out[std::string(study::to_string(spec.name))] = std::move(body);
  }
  return out;
}

study::StudySpec study_from_json(const Json& value) {
  study::StudySpec spec;
  ObjectReader reader(value, "");
  const bool by_name = read_study_members(reader, spec);
  reader.finish();
  validate_study(spec, by_name);
  return spec;
}

Json study_to_json(const study::StudySpec& spec) {
  Json out = Json::object();
  out["training"] = sweep_to_json(spec.training);
  if (spec.validation) out["validation"] = sweep_to_json(*spec.validation);
  out["coefficients"] = coefficient_specs_to_json(spec.coefficients);
  out["objective"] = objective_to_json(spec.objective);
  out["optimizer"] = optimizer_to_json(spec.optimizer);
  out["constraints"] = constraints_to_json(spec.constraints);
  out["pareto"] = spec.pareto ? pareto_to_json(*spec.pareto) : Json(nullptr);
  out["sensitivity"] = spec.sensitivity ? sensitivity_to_json(*spec.sensitivity) : Json(nullptr);
  return out;
}

StudyDocument study_document_from_json(const Json& value) {
  StudyDocument document;
  ObjectReader reader(value, "");
  const bool by_name = read_study_members(reader, document.study);
  if (const Json* t = reader.get("threads")) {
    document.threads = static_cast<unsigned>(read_unsigned(*t, "threads", 4096));
  }
  reader.finish();
  validate_study(document.study, by_name);
  return document;
}

void check_evaluation_budget(const study::StudySpec& spec, std::uint64_t max_points) {
  const std::uint64_t points = study::point_count(spec.training);
  const study::OptimizerSpec& o = spec.optimizer;
  // A Pareto scan runs maxeval once per weight.
  const std::uint64_t runs =
      spec.pareto ? study::weight_count(spec.pareto->objectives.size(), spec.pareto->divisions) : 1;
  const auto main = static_cast<std::uint64_t>(o.stopping.max_evaluations) * runs;
  const auto polish = o.polish ? static_cast<std::uint64_t>(o.polish_stopping.max_evaluations) : 0;
  if (points > max_points) return;  // the sweep itself is over the limit: the service says so
  const auto over = [&](std::uint64_t evaluations, const std::string& field, const std::string& what) {
    if (evaluations <= max_points / points) return;  // evaluations * points <= max_points
    throw core::SpecError(field,
                          what + " evaluations of " + std::to_string(points) + " training points are " +
                              std::to_string(evaluations * points) + " points, more than the server's " +
                              std::to_string(max_points) + " points per submission; at most " +
                              std::to_string(max_points / points) + " evaluations",
                          core::SpecError::Kind::OverLimit);
  };
  if (spec.sensitivity) {  // the design's grids
    const std::uint64_t design = study::max_evaluations(spec);
    over(design, spec.sensitivity->method == study::SensitivityMethod::Morris ? "sensitivity.trajectories"
                                                                               : "sensitivity.samples",
         "the design's " + std::to_string(design));
    return;
  }
  over(main, "optimizer.maxeval",
       runs > 1 ? std::to_string(o.stopping.max_evaluations) + " × " + std::to_string(runs) + " weights = " +
                      std::to_string(main)
                : std::to_string(main));
  over(main + polish, "optimizer.polish_stopping.maxeval",
       std::to_string(main) + " + " + std::to_string(polish) + " (polish)");
}

Json study_document_to_json(const StudyDocument& document) {
  Json out = study_to_json(document.study);
  out["threads"] = document.threads;
  return out;
}

Json objective_components_to_json(const study::ObjectiveComponents& c) {
  Json components = Json::object();
  components["error_m"] = number_or_null(c.error_m);
  for (const study::MetricInfo& m : study::kMetricTable) components[std::string(m.name)] = number_or_null(c.*m.member);
  components["points"] = c.points;
  components["failed_points"] = c.failed_points;
  components["unfinished_points"] = c.unfinished_points;
  components["reached_points"] = c.reached_points;
  Json groups = Json::array();
  for (const study::MassRatioMetrics& g : c.by_mass_ratio) {
    Json group = {{"mass_ratio", g.mass_ratio},
                  {"mass_ratio_low", g.mass_ratio_low},
                  {"mass_ratio_high", g.mass_ratio_high},
                  {"points", g.points}};
    for (std::size_t i = 0; i < study::kMetricTable.size() && i < g.metrics.size(); ++i) {
      group[std::string(study::kMetricTable[i].name)] = number_or_null(g.metrics[i]);
    }
    groups.push_back(std::move(group));
  }
  components["by_mass_ratio"] = std::move(groups);
  return components;
}

study::ObjectiveComponents objective_components_from_json(const Json& components) {
  // A stored document: null (a non-finite number) is NaN; an absent member
  // (an evaluation stored before the metric existed) is NaN too.
  const auto number = [&](std::string_view key) {
    const auto it = components.find(key);
    return it != components.end() && it->is_number() ? it->get<double>()
                                                     : std::numeric_limits<double>::quiet_NaN();
  };
  study::ObjectiveComponents c;
  if (!components.is_object()) return c;
  c.error_m = number("error_m");
  for (const study::MetricInfo& m : study::kMetricTable) c.*m.member = number(m.name);
  c.points = components.value("points", std::uint64_t{0});
  c.failed_points = components.value("failed_points", std::uint64_t{0});
  c.unfinished_points = components.value("unfinished_points", std::uint64_t{0});
  c.reached_points = components.value("reached_points", std::uint64_t{0});
  if (const auto groups = components.find("by_mass_ratio"); groups != components.end() && groups->is_array()) {
    for (const Json& group : *groups) {
      if (!group.is_object()) continue;
      study::MassRatioMetrics g;
      g.mass_ratio = group.value("mass_ratio", std::numeric_limits<double>::quiet_NaN());
      // Stored before groups had ranges: one R_M each.
      g.mass_ratio_low = group.value("mass_ratio_low", g.mass_ratio);
      g.mass_ratio_high = group.value("mass_ratio_high", g.mass_ratio);
      g.points = group.value("points", std::uint64_t{0});
      for (const study::MetricInfo& m : study::kMetricTable) {
        const auto it = group.find(m.name);
        g.metrics.push_back(it != group.end() && it->is_number() ? it->get<double>()
                                                                 : std::numeric_limits<double>::quiet_NaN());
      }
      c.by_mass_ratio.push_back(std::move(g));
    }
  }
  return c;
}

Json objective_value_to_json(const study::ObjectiveValue& value) {
  Json out = Json::object();
  out["value"] = number_or_null(value.value);
  out["components"] = objective_components_to_json(value.components);
  return out;
}

Json evaluation_to_json(const study::EvaluationRecord& record, const std::vector<study::Coefficient>& names) {
  Json out = Json::object();
  out["index"] = record.index;
  out["phase"] = record.phase;
  Json coefficients = Json::object();
  for (std::size_t i = 0; i < names.size() && i < record.coefficients.size(); ++i) {
    coefficients[std::string(study::to_string(names[i]))] = record.coefficients[i];
  }
  out["coefficients"] = std::move(coefficients);
  out["objective"] = objective_value_to_json({record.objective, record.components, {}, {}});
  out["wall_time_s"] = record.wall_time_s;
  out["failed"] = record.failed;
  out["message"] = record.message;
  out["constraint_violations"] = violations_to_json(record.constraint_violations);
  out["feasible"] = record.feasible;
  return out;
}

Json study_result_to_json(const study::StudyResult& r) {
  Json out = Json::object();
  out["result"] = std::string(study::to_string(r.result));
  out["polish_result"] = r.polish_result ? Json(std::string(study::to_string(*r.polish_result))) : Json(nullptr);
  out["message"] = r.message;
  out["cancelled"] = r.cancelled;
  Json coefficients = Json::array();
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    Json c = Json::object();
    c["name"] = std::string(study::to_string(r.names[i]));
    c["paper"] = study::paper_value(r.names[i]);
    c["start"] = i < r.start.size() ? Json(r.start[i]) : Json(nullptr);
    c["fitted"] = i < r.fitted.size() ? Json(r.fitted[i]) : Json(nullptr);
    coefficients.push_back(std::move(c));
  }
  out["coefficients"] = std::move(coefficients);
  out["fitted_coefficients"] = coefficients_to_json(r.fitted_coefficients);
  out["best"] = r.best ? evaluation_to_json(*r.best, r.names) : Json(nullptr);
  out["evaluations"] = r.evaluations;
  out["failed_evaluations"] = r.failed_evaluations;
  out["infeasible_evaluations"] = r.infeasible_evaluations;
  Json constraints = constraints_to_json(r.constraints);
  for (std::size_t j = 0; j < constraints.size() && j < r.constraint_thresholds.size(); ++j) {
    constraints[j]["threshold"] = number_or_null(r.constraint_thresholds[j]);
  }
  out["constraints"] = std::move(constraints);
  out["pareto"] = r.pareto ? pareto_result_to_json(*r.pareto, r.names) : Json(nullptr);
  out["sensitivity"] = r.sensitivity ? sensitivity_result_to_json(*r.sensitivity, r.names) : Json(nullptr);
  const auto changes_json = [](const std::vector<study::ChangeEstimate>& changes) {
    Json list = Json::array();
    for (const study::ChangeEstimate& c : changes) {
      list.push_back({{"mass_ratio", c.mass_ratio ? Json(*c.mass_ratio) : Json(nullptr)},
                      {"mass_ratio_range", c.mass_ratio ? Json::array({c.mass_ratio_low, c.mass_ratio_high})
                                                        : Json(nullptr)},
                      {"scenarios", c.scenarios},
                      {"paper_m", number_or_null(c.paper)},
                      {"fitted_m", number_or_null(c.fitted)},
                      {"difference_m", number_or_null(c.difference)},
                      {"low_m", number_or_null(c.low)},
                      {"high_m", number_or_null(c.high)},
                      {"verdict", study::to_string(c.verdict)}});
    }
    return list;
  };
  out["changes"] = {{"training", changes_json(r.training_changes)}, {"validation", changes_json(r.validation_changes)}};
  Json folds = Json::array();
  for (const study::HeldOutMassRatio& f : r.cross_validation) {
    folds.push_back({{"mass_ratio", f.mass_ratio},
                     {"mass_ratio_range", Json::array({f.mass_ratio_low, f.mass_ratio_high})},
                     {"points", f.points},
                     {"chosen_index", f.chosen_index ? Json(*f.chosen_index) : Json(nullptr)},
                     {"chosen_error_m", number_or_null(f.chosen_error_m)},
                     {"paper_error_m", number_or_null(f.paper_error_m)},
                     {"best_error_m", number_or_null(f.best_error_m)}});
  }
  out["cross_validation"] = std::move(folds);
  out["replayed"] = r.replayed;
  out["discarded"] = r.discarded;
  out["wall_time_s"] = r.wall_time_s;
  Json training = Json::object();
  training["paper"] = report_to_json(r.paper_training);
  training["fitted"] = report_to_json(r.fitted_training);
  out["training"] = std::move(training);
  Json validation = Json::object();
  validation["paper"] = report_to_json(r.paper_validation);
  validation["fitted"] = report_to_json(r.fitted_validation);
  out["validation"] = std::move(validation);
  return out;
}

study::Algorithm algorithm_from_json(const Json& value, const std::string& path) {
  return read_algorithm(value, path);
}

}  // namespace floatarm::server::codec
