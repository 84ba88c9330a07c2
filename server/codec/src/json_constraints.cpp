// JSON <-> study::ConstraintSpec (docs/sweep-format.md, "constraints"):
//   [{"metric": "min_c_f_percent", "at_least": 1},
//    {"metric": "mean_energy_J", "at_most": 2, "reference": "paper"}]

#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/server/codec/json_reader.hpp"
#include "floatarm/server/codec/json_study.hpp"

namespace floatarm::server::codec {

study::Metric read_metric(const Json& value, const std::string& path) {
  const std::string name = read_string(value, path);
  if (const auto metric = study::metric_from_name(name)) return *metric;
  std::string listed;
  for (const study::MetricInfo& m : study::kMetricTable) {
    listed += (listed.empty() ? "\"" : ", \"") + std::string(m.name) + "\"";
  }
  throw core::SpecError(path, "must be one of " + listed + " (got \"" + escape_control(name) + "\")");
}

std::vector<study::ConstraintSpec> constraints_from_json(const Json& value, const std::string& path) {
  const Json& array = read_array(value, path);
  if (array.size() > study::kMaxConstraints) {
    throw core::SpecError(path,
                          "at most " + std::to_string(study::kMaxConstraints) + " constraints (got " +
                              std::to_string(array.size()) + ")",
                          core::SpecError::Kind::OverLimit);
  }
  std::vector<study::ConstraintSpec> out;
  for (std::size_t i = 0; i < array.size(); ++i) {
    ObjectReader reader(array[i], element_path(path, i));
    study::ConstraintSpec c;
    c.metric = read_metric(reader.require("metric"), reader.path_of("metric"));
    const bool at_most = reader.has("at_most");
    const bool at_least = reader.has("at_least");
    if (at_most == at_least) {
      throw core::SpecError(reader.path(), "needs exactly one of \"at_most\" and \"at_least\"");
    }
    c.sense = at_most ? study::ConstraintSense::AtMost : study::ConstraintSense::AtLeast;
    reader.read_number(at_most ? "at_most" : "at_least", c.limit);
    if (const Json* r = reader.get("reference")) {
      c.reference = read_enum<study::ConstraintReference>(
          *r, reader.path_of("reference"),
          {{"absolute", study::ConstraintReference::Absolute}, {"paper", study::ConstraintReference::Paper}});
    }
    reader.finish();
    out.push_back(c);
  }
  return out;
}

Json constraints_to_json(const std::vector<study::ConstraintSpec>& constraints) {
  Json out = Json::array();
  for (const study::ConstraintSpec& c : constraints) {
    Json item = Json::object();
    item["metric"] = std::string(study::to_string(c.metric));
    item[study::to_string(c.sense)] = c.limit;
    item["reference"] = study::to_string(c.reference);
    out.push_back(std::move(item));
  }
  return out;
}

}  // namespace floatarm::server::codec
