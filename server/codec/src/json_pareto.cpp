// JSON <-> study::ParetoSpec and study::ParetoResult (docs/sweep-format.md, "pareto"):
//   {"objectives": ["first_error_mean_m", "mean_energy_J"], "method": "chebyshev",
//    "divisions": 10, "augmentation": 0.001, "reference": [0.5, 20000]}

#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_study.hpp"

namespace floatarm::server::codec {
namespace {

Json numbers(const std::vector<double>& values) {
  Json out = Json::array();
  for (double v : values) out.push_back(number_or_null(v));
  return out;
}

Json metric_names(const std::vector<study::Metric>& metrics) {
  Json out = Json::array();
  for (study::Metric m : metrics) out.push_back(std::string(study::to_string(m)));
  return out;
}

}  // namespace

study::ParetoSpec pareto_from_json(const Json& value, const std::string& path) {
  study::ParetoSpec spec;
  ObjectReader reader(value, path);
  const std::string objectives_path = reader.path_of("objectives");
  const Json& objectives = read_array(reader.require("objectives"), objectives_path);
  if (objectives.size() > study::kMaxParetoObjectives) {
    throw core::SpecError(objectives_path, "needs 2 to " + std::to_string(study::kMaxParetoObjectives) +
                                               " metrics (got " + std::to_string(objectives.size()) + ")");
  }
  for (std::size_t i = 0; i < objectives.size(); ++i) {
    spec.objectives.push_back(read_metric(objectives[i], element_path(objectives_path, i)));
  }
  if (const Json* m = reader.get("method")) {
    spec.method = read_enum<study::Scalarisation>(
        *m, reader.path_of("method"),
        {{"chebyshev", study::Scalarisation::Chebyshev}, {"weighted_sum", study::Scalarisation::WeightedSum}});
  }
  reader.read_integer("divisions", spec.divisions);
  reader.read_number("augmentation", spec.augmentation);
  if (const Json* r = reader.get("reference"); r && !r->is_null()) {
    const core::VecX reference = read_vector(*r, reader.path_of("reference"));
    spec.reference = std::vector<double>(reference.data(), reference.data() + reference.size());
  }
  reader.finish();
  return spec;
}

Json pareto_to_json(const study::ParetoSpec& spec) {
  Json out = Json::object();
  out["objectives"] = metric_names(spec.objectives);
  out["method"] = study::to_string(spec.method);
  out["divisions"] = spec.divisions;
  out["augmentation"] = spec.augmentation;
  out["reference"] = spec.reference ? numbers(*spec.reference) : Json(nullptr);
  return out;
}

Json pareto_result_to_json(const study::ParetoResult& r, const std::vector<study::Coefficient>& names) {
  Json out = Json::object();
  out["objectives"] = metric_names(r.objectives);
  out["method"] = study::to_string(r.method);
  out["scales"] = numbers(r.scales);
  out["paper_point"] = numbers(r.paper_point);
  out["reference"] = numbers(r.reference);
  out["hypervolume"] = number_or_null(r.hypervolume);
  out["paper_hypervolume"] = number_or_null(r.paper_hypervolume);
  out["knee_index"] = r.knee_index ? Json(*r.knee_index) : Json(nullptr);
  Json runs = Json::array();
  for (const study::ParetoRun& run : r.runs) {
    runs.push_back({{"weights", numbers(run.weights)},
                    {"result", std::string(study::to_string(run.result))},
                    {"message", run.message},
                    {"start", numbers(run.start)},
                    {"best_index", run.best_index ? Json(*run.best_index) : Json(nullptr)},
                    {"evaluations", run.evaluations}});
  }
  out["runs"] = std::move(runs);
  Json front = Json::array();
  for (const study::ParetoPoint& p : r.front) {
    Json coefficients = Json::object();
    for (std::size_t i = 0; i < names.size() && i < p.coefficients.size(); ++i) {
      coefficients[std::string(study::to_string(names[i]))] = p.coefficients[i];
    }
    front.push_back({{"index", p.index}, {"objectives", numbers(p.objectives)}, {"coefficients", coefficients}});
  }
  out["front"] = std::move(front);
  Json history = Json::array();
  for (const auto& [evaluations, hypervolume] : r.hypervolume_history) {
    history.push_back({{"evaluations", evaluations}, {"hypervolume", number_or_null(hypervolume)}});
  }
  out["hypervolume_history"] = std::move(history);
  return out;
}

}  // namespace floatarm::server::codec
