// JSON <-> study::SensitivitySpec and study::SensitivityResult (docs/sweep-format.md, "sensitivity"):
//   {"method": "morris", "trajectories": 10, "levels": 4, "seed": 1,
//    "metrics": ["first_error_mean_m", "mean_energy_J"]}
//   {"method": "sobol", "samples": 64, "bootstrap": 200, "seed": 1, "metrics": [...]}

#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_study.hpp"
#include "floatarm/server/codec/json_sweep.hpp"

namespace floatarm::server::codec {
namespace {

Json index_json(const study::SensitivityIndex& i) {
  return {{"value", number_or_null(i.value)},
          {"standard_error", number_or_null(i.standard_error)},
          {"low", number_or_null(i.low)},
          {"high", number_or_null(i.high)}};
}

}  // namespace

study::SensitivitySpec sensitivity_from_json(const Json& value, const std::string& path) {
  study::SensitivitySpec spec;
  ObjectReader reader(value, path);
  if (const Json* m = reader.get("method")) {
    spec.method = read_enum<study::SensitivityMethod>(
        *m, reader.path_of("method"),
        {{"morris", study::SensitivityMethod::Morris}, {"sobol", study::SensitivityMethod::Sobol}});
  }
  const bool morris = spec.method == study::SensitivityMethod::Morris;
  for (const char* key : {"trajectories", "levels"}) {
    if (!morris) reader.forbid(key, "is a Morris design's; a Sobol design has samples and bootstrap");
  }
  for (const char* key : {"samples", "bootstrap"}) {
    if (morris) reader.forbid(key, "is a Sobol design's; a Morris design has trajectories and levels");
  }
  if (const Json* t = reader.get("trajectories")) {
    spec.trajectories = static_cast<unsigned>(read_unsigned(*t, reader.path_of("trajectories"), 1u << 20));
  }
  if (const Json* l = reader.get("levels")) {
    spec.levels = static_cast<unsigned>(read_unsigned(*l, reader.path_of("levels"), 1000));
  }
  if (const Json* n = reader.get("samples")) spec.samples = read_unsigned(*n, reader.path_of("samples"), 1u << 20);
  if (const Json* b = reader.get("bootstrap")) {
    spec.bootstrap = static_cast<unsigned>(read_unsigned(*b, reader.path_of("bootstrap"), 10000));
  }
  if (const Json* s = reader.get("seed")) spec.seed = read_unsigned(*s, reader.path_of("seed"));
  if (const Json* m = reader.get("metrics")) {
    const std::string at = reader.path_of("metrics");
    const Json& metrics = read_array(*m, at);
    if (metrics.size() > study::kMetricTable.size()) {
      throw core::SpecError(at, "lists more metrics than there are");
    }
    spec.metrics.clear();
    for (std::size_t i = 0; i < metrics.size(); ++i) spec.metrics.push_back(read_metric(metrics[i], element_path(at, i)));
  }
  reader.finish();
  return spec;
}

Json sensitivity_to_json(const study::SensitivitySpec& spec) {
  Json out = Json::object();
  out["method"] = study::to_string(spec.method);
  if (spec.method == study::SensitivityMethod::Morris) {
    out["trajectories"] = spec.trajectories;
    out["levels"] = spec.levels;
  } else {
    out["samples"] = spec.samples;
    out["bootstrap"] = spec.bootstrap;
  }
  out["seed"] = spec.seed;
  Json metrics = Json::array();
  for (study::Metric m : spec.metrics) metrics.push_back(std::string(study::to_string(m)));
  out["metrics"] = std::move(metrics);
  return out;
}

Json sensitivity_result_to_json(const study::SensitivityResult& r, const std::vector<study::Coefficient>& names) {
  Json out = Json::object();
  out["method"] = study::to_string(r.method);
  out["design_size"] = r.design_size;
  Json coefficients = Json::array();
  for (study::Coefficient c : names) coefficients.push_back(std::string(study::to_string(c)));
  out["coefficients"] = std::move(coefficients);
  Json indices = Json::array();
  for (const study::MetricSensitivity& m : r.indices) {
    Json item = {{"metric", std::string(study::to_string(m.metric))},
                 {"mass_ratio", m.mass_ratio ? Json(*m.mass_ratio) : Json(nullptr)},
                 {"computed", m.computed},
                 {"failed", m.failed},
                 {"message", m.message}};
    if (m.computed && r.method == study::SensitivityMethod::Morris) {
      Json mu = Json::array(), mu_star = Json::array(), sigma = Json::array();
      for (std::size_t i = 0; i < m.morris.mu.size(); ++i) {
        mu.push_back(number_or_null(m.morris.mu[i]));
        mu_star.push_back(number_or_null(m.morris.mu_star[i]));
        sigma.push_back(number_or_null(m.morris.sigma[i]));
      }
      item["mu"] = std::move(mu);
      item["mu_star"] = std::move(mu_star);
      item["sigma"] = std::move(sigma);
    }
    if (m.computed && r.method == study::SensitivityMethod::Sobol) {
      Json first = Json::array(), total = Json::array();
      for (const study::SensitivityIndex& i : m.sobol.first_order) first.push_back(index_json(i));
      for (const study::SensitivityIndex& i : m.sobol.total) total.push_back(index_json(i));
      item["first_order"] = std::move(first);
      item["total"] = std::move(total);
      item["variance"] = number_or_null(m.sobol.variance);
    }
    indices.push_back(std::move(item));
  }
  out["indices"] = std::move(indices);
  return out;
}

}  // namespace floatarm::server::codec
