// The served OpenAPI document: the contract with the study tables' lists
// filled in (openapi_document.hpp).
#include "floatarm/server/codec/openapi_document.hpp"

#include <stdexcept>

#include "floatarm/server/codec/json_text.hpp"
#include "floatarm/study/coefficients.hpp"
#include "floatarm/study/metrics.hpp"
#include "floatarm/study/optimizer_spec.hpp"

namespace floatarm::server::codec {
namespace {

constexpr const char* kEnum = "x-floatarm-enum";
constexpr const char* kProperties = "x-floatarm-properties";
constexpr const char* kProperty = "x-floatarm-property";

template <class Table>
Json names_of(const Table& table) {
  Json names = Json::array();
  for (const auto& row : table) names.push_back(std::string(row.name));
  return names;
}

Json enum_of(const Json& table, bool nullable) {
  Json names;
  if (table == "coefficients") {
    names = names_of(study::kCoefficientTable);
  } else if (table == "algorithms") {
    names = names_of(study::kAlgorithmTable);
  } else if (table == "metrics") {
    names = names_of(study::kMetricTable);
  } else {
    throw std::invalid_argument(std::string(kEnum) + ": no table " + table.dump());
  }
  if (nullable) names.push_back(nullptr);
  return names;
}

// "update start T_u at R_M = 0 (eq 43), %"; a dimensionless one without the unit.
std::string description_of(const study::CoefficientInfo& c) {
  std::string text = std::string(c.meaning) + " (" + std::string(c.equation) + ")";
  if (c.unit != "–") text += ", " + std::string(c.unit);
  return text;
}

Json properties_of(const Json& table, const Json* schema) {
  if (table != "coefficients") {
    throw std::invalid_argument(std::string(kProperties) + ": no table " + table.dump());
  }
  if (schema == nullptr || !schema->is_object()) {
    throw std::invalid_argument(std::string(kProperties) + " needs an object " + kProperty);
  }
  Json properties = Json::object();
  for (const study::CoefficientInfo& c : study::kCoefficientTable) {
    Json property = *schema;
    if (!property.contains("$ref")) {
      property["description"] = description_of(c);
      property["default"] = study::paper_value(c.coefficient);
    }
    properties[std::string(c.name)] = std::move(property);
  }
  return properties;
}

// A copy of `value` with every marker replaced, members kept in their order.
Json filled(const Json& value) {
  if (value.is_array()) {
    Json out = Json::array();
    for (const Json& element : value) out.push_back(filled(element));
    return out;
  }
  if (!value.is_object()) return value;
  Json out = Json::object();
  for (const auto& [key, member] : value.items()) {
    if (key == kEnum) {
      out["enum"] = enum_of(member, value.value("nullable", false));
    } else if (key == kProperties) {
      const auto schema = value.find(kProperty);
      out["properties"] = properties_of(member, schema == value.end() ? nullptr : &*schema);
    } else if (key != kProperty) {
      out[key] = filled(member);
    }
  }
  return out;
}

}  // namespace

std::string openapi_document(std::string_view contract) {
  return filled(parse_json(contract)).dump(2) + "\n";
}

}  // namespace floatarm::server::codec
