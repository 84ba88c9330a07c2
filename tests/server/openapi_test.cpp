// server/http/openapi.json, the contract of `floatarm serve`: valid JSON, every
// $ref resolves, every route of server/http/src/api_server.cpp is described
// with the statuses it can give, and the text survives being compiled in as a
// raw string (server/CMakeLists.txt). The checks run on the document as served
// (codec::openapi_document: the contract with the study tables' lists filled
// in), and those lists are the tables'.

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "floatarm/server/codec/openapi_document.hpp"
#include "floatarm/study/coefficients.hpp"
#include "floatarm/study/metrics.hpp"
#include "floatarm/study/optimizer_spec.hpp"

namespace floatarm::server {
namespace {

using Json = nlohmann::json;

std::string document_text() {
  std::ifstream in(FLOATARM_OPENAPI_PATH, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// As `floatarm serve` serves it.
const Json& document() {
  static const Json doc = Json::parse(codec::openapi_document(document_text()));
  return doc;
}

// Route -> the statuses its handler can answer (the token's 401 on POSTs included).
struct Route {
  std::string path;
  std::string method;
  std::set<std::string> statuses;
};

const std::vector<Route>& routes() {
  static const std::vector<Route> all = {
      {"/api/v1/health", "get", {"200", "500"}},
      {"/api/v1/workers", "get", {"200", "500"}},
      {"/api/v1/openapi.json", "get", {"200"}},
      {"/api/v1/heuristics", "post", {"200", "400", "413", "422", "500"}},
      {"/api/v1/coefficients", "get", {"200", "500"}},
      {"/api/v1/jobs", "post", {"202", "400", "401", "413", "422", "429", "500"}},
      {"/api/v1/jobs", "get", {"200", "400", "422", "500"}},
      {"/api/v1/jobs/{id}", "get", {"200", "404", "500"}},
      {"/api/v1/jobs/{id}/trajectory", "get", {"200", "404", "409", "422", "500"}},
      {"/api/v1/jobs/{id}/cancel", "post", {"200", "400", "401", "404", "409", "413", "500"}},
      {"/api/v1/sweeps", "post", {"202", "400", "401", "413", "422", "429", "500"}},
      {"/api/v1/sweeps", "get", {"200", "400", "422", "500"}},
      {"/api/v1/sweeps/{id}", "get", {"200", "404", "500"}},
      {"/api/v1/sweeps/{id}/results", "get", {"200", "400", "404", "422", "500"}},
      {"/api/v1/sweeps/{id}/cancel", "post", {"200", "400", "401", "404", "409", "413", "500"}},
      {"/api/v1/studies", "post", {"202", "400", "401", "413", "422", "429", "500"}},
      {"/api/v1/studies/cost", "post", {"200", "400", "401", "413", "422", "500"}},
      {"/api/v1/studies", "get", {"200", "400", "422", "500"}},
      {"/api/v1/studies/{id}", "get", {"200", "404", "500"}},
      {"/api/v1/studies/{id}/evaluations", "get", {"200", "400", "404", "422", "500"}},
      {"/api/v1/studies/{id}/cancel", "post", {"200", "400", "401", "404", "409", "413", "500"}},
  };
  return all;
}

// Follows a local reference ("#/components/...") to what it names.
const Json* resolve(const std::string& ref) {
  if (!ref.starts_with("#/")) return nullptr;
  const Json::json_pointer pointer(ref.substr(1));
  return document().contains(pointer) ? &document().at(pointer) : nullptr;
}

const Json& followed(const Json& value) {
  if (value.is_object() && value.contains("$ref")) {
    const Json* target = resolve(value["$ref"].get<std::string>());
    if (target != nullptr) return *target;
  }
  return value;
}

void walk(const Json& value, const std::string& at, const std::function<void(const Json&, const std::string&)>& f) {
  f(value, at);
  if (value.is_object()) {
    for (const auto& [key, member] : value.items()) walk(member, at + "/" + key, f);
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) walk(value[i], at + "/" + std::to_string(i), f);
  }
}

const Json& operation(const Route& route) { return document().at("paths").at(route.path).at(route.method); }

// The parameters of an operation, its path item's included, by name.
std::map<std::string, Json> parameters_of(const Route& route) {
  std::map<std::string, Json> out;
  const Json& item = document().at("paths").at(route.path);
  for (const Json* list : {&item, &operation(route)}) {
    if (!list->contains("parameters")) continue;
    for (const Json& p : (*list)["parameters"]) {
      const Json& parameter = followed(p);
      out[parameter["name"].get<std::string>()] = parameter;
    }
  }
  return out;
}

TEST(OpenApi, IsOpenApi303AndSurvivesTheRawString) {
  const std::string text = document_text();
  ASSERT_FALSE(text.empty()) << FLOATARM_OPENAPI_PATH;
  EXPECT_EQ(text.find(")floatarm_openapi\""), std::string::npos);
  EXPECT_EQ(text.find('@'), std::string::npos) << "file(CONFIGURE ... @ONLY) would substitute @VAR@";
  EXPECT_EQ(document()["openapi"], "3.0.3");
  EXPECT_TRUE(document()["info"]["title"].is_string());
  EXPECT_TRUE(document()["info"]["version"].is_string());
}

TEST(OpenApi, EveryReferenceResolves) {
  std::size_t refs = 0;
  walk(document(), "", [&](const Json& value, const std::string& at) {
    if (!value.is_object() || !value.contains("$ref")) return;
    ++refs;
    ASSERT_TRUE(value["$ref"].is_string()) << at;
    EXPECT_NE(resolve(value["$ref"].get<std::string>()), nullptr) << at << ": " << value["$ref"];
  });
  EXPECT_GT(refs, 100u);
  // Discriminator mappings are references too.
  walk(document(), "", [&](const Json& value, const std::string& at) {
    if (!value.is_object() || !value.contains("discriminator") || !value["discriminator"].contains("mapping")) return;
    for (const auto& [name, target] : value["discriminator"]["mapping"].items()) {
      EXPECT_NE(resolve(target.get<std::string>()), nullptr) << at << ": " << name;
    }
  });
}

TEST(OpenApi, DescribesExactlyTheRoutesOfTheServer) {
  std::set<std::string> expected, described;
  for (const Route& route : routes()) expected.insert(route.path + " " + route.method);
  for (const auto& [path, item] : document()["paths"].items()) {
    for (const auto& [method, op] : item.items()) {
      if (method != "parameters") described.insert(path + " " + method);
    }
  }
  EXPECT_EQ(described, expected);
}

TEST(OpenApi, EachRouteListsTheStatusesItCanGive) {
  for (const Route& route : routes()) {
    ASSERT_TRUE(document()["paths"].contains(route.path)) << route.path;
    ASSERT_TRUE(document()["paths"][route.path].contains(route.method)) << route.method << " " << route.path;
    const Json& responses = operation(route).at("responses");
    std::set<std::string> statuses;
    for (const auto& [status, response] : responses.items()) statuses.insert(status);
    EXPECT_EQ(statuses, route.statuses) << route.method << " " << route.path;
    for (const auto& [status, response] : responses.items()) {
      const Json& r = followed(response);
      EXPECT_TRUE(r["description"].is_string()) << route.path << " " << status;
      if (status[0] == '4' || status[0] == '5') {
        EXPECT_EQ(r["content"]["application/json"]["schema"]["$ref"], "#/components/schemas/Error")
            << route.method << " " << route.path << " " << status;
      }
    }
    if (responses.contains("202")) {
      EXPECT_TRUE(followed(responses["202"])["headers"].contains("Location")) << route.path;
    }
  }
}

TEST(OpenApi, TheErrorSchemaIsErrorAndField) {
  const Json& error = document()["components"]["schemas"]["Error"];
  EXPECT_EQ(error["required"], Json::array({"error", "field"}));
  EXPECT_EQ(error["properties"]["error"]["type"], "string");
  EXPECT_EQ(error["properties"]["field"]["type"], "string");
  EXPECT_EQ(error["properties"]["field"]["nullable"], true);
}

TEST(OpenApi, TheTokenGuardsEveryPostButHeuristics) {
  ASSERT_EQ(document()["components"]["securitySchemes"]["bearerAuth"]["scheme"], "bearer");
  EXPECT_FALSE(document().contains("security")) << "reads stay open: no document-wide security";
  for (const Route& route : routes()) {
    ASSERT_TRUE(document()["paths"].contains(route.path)) << route.path;
    const Json& op = operation(route);
    if (route.method == "post" && route.path != "/api/v1/heuristics") {
      EXPECT_EQ(op.value("security", Json()), Json::parse(R"([{"bearerAuth": []}])")) << route.path;
    } else {
      EXPECT_TRUE(!op.contains("security") || op["security"].empty()) << route.method << " " << route.path;
    }
  }
}

TEST(OpenApi, QueryParametersHaveTheServersRanges) {
  for (const Route& route : routes()) {
    if (route.method != "get") continue;
    const std::map<std::string, Json> parameters = parameters_of(route);
    if (route.path.find("{id}") != std::string::npos) {
      ASSERT_TRUE(parameters.contains("id")) << route.path;
      EXPECT_EQ(parameters.at("id")["in"], "path");
      EXPECT_EQ(parameters.at("id")["required"], true);
    }
    const bool list = route.path == "/api/v1/jobs" || route.path == "/api/v1/sweeps" ||
                      route.path == "/api/v1/studies";
    if (list || route.path == "/api/v1/sweeps/{id}/results") {
      for (const char* name : {"state", "limit", "offset"}) {
        EXPECT_TRUE(parameters.contains(name)) << route.path << " " << name;
      }
      EXPECT_EQ(followed(parameters.at("state")["schema"])["enum"],
                Json::array({"queued", "running", "succeeded", "failed", "cancelled"}));
      EXPECT_EQ(parameters.at("limit")["schema"]["minimum"], 1);
      EXPECT_EQ(parameters.at("limit")["schema"]["default"], 100);
      EXPECT_EQ(parameters.at("offset")["schema"]["minimum"], 0);
    }
    if (list) {
      EXPECT_EQ(parameters.at("limit")["schema"]["maximum"], 1000) << route.path;
    }
  }
  const Route results{"/api/v1/sweeps/{id}/results", "get", {}};
  const std::map<std::string, Json> p = parameters_of(results);
  EXPECT_EQ(p.at("mass_ratio")["schema"]["type"], "number");
  EXPECT_EQ(p.at("target_x")["schema"]["type"], "number");
  EXPECT_EQ(p.at("target_y")["schema"]["type"], "number");
  EXPECT_EQ(p.at("schedule")["schema"]["type"], "integer");
  EXPECT_EQ(p.at("format")["schema"]["enum"], Json::array({"json", "csv"}));
  const std::map<std::string, Json> trajectory = parameters_of({"/api/v1/jobs/{id}/trajectory", "get", {}});
  EXPECT_EQ(trajectory.at("format")["schema"]["enum"], Json::array({"json", "csv"}));
  const std::map<std::string, Json> evaluations = parameters_of({"/api/v1/studies/{id}/evaluations", "get", {}});
  EXPECT_EQ(evaluations.at("after")["schema"]["type"], "integer");
  EXPECT_EQ(evaluations.at("limit")["schema"]["maximum"], 10000);
  EXPECT_EQ(evaluations.at("limit")["schema"]["default"], 1000);
}

// docs/api.md, "Idempotent submissions": the three submissions, and only they.
TEST(OpenApi, TheSubmissionsTakeAnIdempotencyKeyAndSayWhenTheyReplay) {
  for (const Route& route : routes()) {
    const bool submission = route.method == "post" && (route.path == "/api/v1/jobs" ||
                                                        route.path == "/api/v1/sweeps" ||
                                                        route.path == "/api/v1/studies");
    const std::map<std::string, Json> parameters = parameters_of(route);
    EXPECT_EQ(parameters.contains("Idempotency-Key"), submission) << route.method << " " << route.path;
    if (!submission) continue;
    const Json& key = parameters.at("Idempotency-Key");
    EXPECT_EQ(key["in"], "header");
    EXPECT_EQ(key["required"], false);
    EXPECT_EQ(key["schema"]["minLength"], 1);
    EXPECT_EQ(key["schema"]["maxLength"], 255);
    const Json& accepted = followed(operation(route)["responses"]["202"]);
    ASSERT_TRUE(accepted["headers"].contains("Idempotent-Replayed")) << route.path;
    EXPECT_EQ(accepted["headers"]["Idempotent-Replayed"]["schema"]["enum"], Json::array({"true"}));
  }
}

TEST(OpenApi, HasTheResourceSchemas) {
  const Json& schemas = document()["components"]["schemas"];
  for (const char* name : {"Error", "Job", "JobSummary", "Sweep", "SweepSummary", "Point", "Study", "StudySummary",
                           "Evaluation", "Trajectory", "Health", "JobPage", "SweepPage", "PointPage", "StudyPage",
                           "EvaluationPage", "Scenario", "SweepDocument", "StudyDocument", "HeuristicsRequest",
                           "HeuristicsResponse", "CoefficientTables"}) {
    EXPECT_TRUE(schemas.contains(name)) << name;
  }
  for (const char* page : {"JobPage", "SweepPage", "PointPage", "StudyPage"}) {
    EXPECT_EQ(schemas[page]["required"], Json::array({"items", "total", "limit", "offset"})) << page;
  }
  // The spec bodies are closed, as the codec refuses unknown members.
  for (const char* body : {"Scenario", "SweepDocument", "SweepSpec", "StudyDocument", "StudySpec", "HeuristicsRequest"}) {
    EXPECT_EQ(schemas[body]["additionalProperties"], false) << body;
  }
  EXPECT_EQ(schemas["StudyDocument"]["required"], Json::array({"training"}));
  EXPECT_EQ(schemas["HeuristicsRequest"]["required"], Json::array({"points"}));
}

// The lists of the study tables are not written in the contract (which marks
// where they go), and the served document has exactly the tables'.
TEST(OpenApi, TheContractMarksTheTablesListsInsteadOfCopyingThem) {
  const Json contract = Json::parse(document_text());
  const Json& schemas = contract["components"]["schemas"];
  EXPECT_FALSE(schemas["CoefficientName"].contains("enum"));
  EXPECT_EQ(schemas["CoefficientName"]["x-floatarm-enum"], "coefficients");
  EXPECT_FALSE(schemas["Algorithm"].contains("enum"));
  EXPECT_EQ(schemas["Algorithm"]["x-floatarm-enum"], "algorithms");
  EXPECT_FALSE(schemas["OptimizerSpec"]["properties"]["polish"].contains("enum"));
  EXPECT_FALSE(schemas["HeuristicCoefficients"].contains("properties"));
  EXPECT_FALSE(schemas["CoefficientSpecs"]["oneOf"][0].contains("properties"));
  for (const char* name : {"\"a0\"", "\"t_last\"", "\"BOBYQA\"", "\"MLSL\""}) {
    EXPECT_EQ(document_text().find(name), std::string::npos) << name;
  }
  walk(document(), "", [](const Json& value, const std::string& at) {
    if (!value.is_object()) return;
    for (const auto& [key, member] : value.items()) {
      EXPECT_FALSE(key.starts_with("x-floatarm")) << at << "/" << key;
    }
  });
}

TEST(OpenApi, TheServedListsAreTheStudyTables) {
  Json coefficients = Json::array(), algorithms = Json::array();
  for (const study::CoefficientInfo& c : study::kCoefficientTable) coefficients.push_back(c.name);
  for (const study::AlgorithmInfo& a : study::kAlgorithmTable) algorithms.push_back(a.name);
  ASSERT_EQ(coefficients.size(), 9u);
  ASSERT_EQ(algorithms.size(), 12u);
  const Json& schemas = document()["components"]["schemas"];
  Json metrics = Json::array();
  for (const study::MetricInfo& m : study::kMetricTable) metrics.push_back(m.name);
  EXPECT_EQ(schemas["Metric"]["enum"], metrics);
  EXPECT_EQ(schemas["CoefficientName"]["enum"], coefficients);
  EXPECT_EQ(schemas["Algorithm"]["enum"], algorithms);
  Json polish = algorithms;
  polish.push_back(nullptr);
  EXPECT_EQ(schemas["OptimizerSpec"]["properties"]["polish"]["enum"], polish);
  EXPECT_EQ(schemas["OptimizerSpec"]["properties"]["polish"]["nullable"], true);

  // The members in the table's order: the order the codec writes them.
  const nlohmann::ordered_json served =
      nlohmann::ordered_json::parse(codec::openapi_document(document_text()));
  const auto& values = served["components"]["schemas"]["HeuristicCoefficients"]["properties"];
  const auto& bounds = served["components"]["schemas"]["CoefficientSpecs"]["oneOf"][0]["properties"];
  ASSERT_EQ(values.size(), study::kCoefficientTable.size());
  ASSERT_EQ(bounds.size(), study::kCoefficientTable.size());
  auto value = values.begin();
  auto bound = bounds.begin();
  for (const study::CoefficientInfo& c : study::kCoefficientTable) {
    EXPECT_EQ(value.key(), c.name);
    EXPECT_EQ((*value)["type"], "number");
    EXPECT_EQ((*value)["default"], study::paper_value(c.coefficient)) << c.name;
    EXPECT_TRUE((*value)["description"].get<std::string>().starts_with(c.meaning)) << c.name;
    EXPECT_EQ(bound.key(), c.name);
    EXPECT_EQ(*bound, nlohmann::ordered_json({{"$ref", "#/components/schemas/CoefficientBounds"}}));
    ++value;
    ++bound;
  }
  EXPECT_EQ(values["a0"]["default"], 55);
  EXPECT_EQ(values["t_last"]["description"], "time of the last update (eqs 49–50), %");
}

TEST(OpenApi, AnUnknownMarkerIsRefused) {
  EXPECT_THROW(codec::openapi_document(R"({"x-floatarm-enum": "colours"})"), std::invalid_argument);
  EXPECT_THROW(codec::openapi_document(R"({"x-floatarm-properties": "coefficients"})"),
               std::invalid_argument);
  EXPECT_THROW(codec::openapi_document("{"), std::invalid_argument);
  EXPECT_EQ(Json::parse(codec::openapi_document(R"({"a": {"x-floatarm-enum": "algorithms"}})")),
            Json::parse(R"({"a": {"enum": ["BOBYQA", "COBYLA", "SBPLX", "NEWUOA", "NELDERMEAD",
                           "PRAXIS", "DIRECT_L", "CRS2_LM", "ISRES", "ESCH", "MLSL", "AUGLAG"]}})"));
}

}  // namespace
}  // namespace floatarm::server
