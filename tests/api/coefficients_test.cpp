// GET /api/v1/coefficients: the coefficients a study may fit and the NLopt
// algorithms it may run, as the dashboard reads them; the same lists as the
// codec accepts (its error lists them) and as the served OpenAPI document's.

#include <string>
#include <vector>

#include "api_fixture.hpp"

namespace floatarm::apitest {
namespace {

class Coefficients : public ApiTest {};

const std::vector<std::string> kCoefficientNames = {"a0", "a1", "a2",      "k0",    "k1",
                                                    "c0", "c1", "divisor", "t_last"};
const std::vector<std::string> kAlgorithmNames = {"BOBYQA",     "COBYLA", "SBPLX",    "NEWUOA",
                                                  "NELDERMEAD", "PRAXIS", "DIRECT_L", "CRS2_LM",
                                                  "ISRES",      "ESCH",   "MLSL",     "AUGLAG"};

std::vector<std::string> names_of(const Json& rows) {
  std::vector<std::string> names;
  for (const Json& row : rows) names.push_back(row["name"].get<std::string>());
  return names;
}

// "\"a\", \"b\"", as the codec lists the choices.
std::string quoted(const std::vector<std::string>& names) {
  std::string listed;
  for (const std::string& n : names) listed += (listed.empty() ? "\"" : ", \"") + n + "\"";
  return listed;
}

Json tables(Api& http) {
  const Reply r = http.get("/api/v1/coefficients");
  EXPECT_EQ(r.status, 200) << r.describe();
  EXPECT_EQ(r.header("Content-Type"), "application/json");
  return r.is_json() ? r.json() : Json::object();
}

TEST_F(Coefficients, TheTablesWithThePapersValuesAndTheDefaultBounds) {
  start_server();
  Api http = api();
  const Json t = tables(http);
  ASSERT_EQ(names_of(t["coefficients"]), kCoefficientNames) << t.dump();
  // docs/study.md's table.
  const std::vector<double> paper = {55, 35, 15, 1.2, 0.002, 25, 60, 20, 96};
  const std::vector<double> lower = {20, 0, 1, 0.5, -0.002, 1, 20, 5, 80};
  const std::vector<double> upper = {65, 35, 100, 2.0, 0.002, 60, 90, 60, 100};
  const std::vector<std::string> units = {"%", "%", "–", "–", "1/%", "%", "%", "–", "%"};
  for (std::size_t i = 0; i < kCoefficientNames.size(); ++i) {
    const Json& c = t["coefficients"][i];
    EXPECT_EQ(c["paper"].get<double>(), paper[i]) << c.dump();
    EXPECT_EQ(c["lower"].get<double>(), lower[i]) << c.dump();
    EXPECT_EQ(c["upper"].get<double>(), upper[i]) << c.dump();
    EXPECT_EQ(c["unit"], units[i]) << c.dump();
    for (const char* text : {"symbol", "equation", "meaning"}) {
      EXPECT_FALSE(c[text].get<std::string>().empty()) << c.dump();
    }
  }
  EXPECT_EQ(t["coefficients"][8]["symbol"], "T_last");
  EXPECT_EQ(t["coefficients"][0]["equation"], "eq 43");

  ASSERT_EQ(names_of(t["algorithms"]), kAlgorithmNames) << t.dump();
  for (const Json& a : t["algorithms"]) {
    const std::string name = a["name"].get<std::string>();
    const bool global = name == "DIRECT_L" || name == "CRS2_LM" || name == "ISRES" ||
                        name == "ESCH" || name == "MLSL";
    EXPECT_EQ(a["kind"], global ? "global" : "local") << a.dump();
    EXPECT_EQ(a["stochastic"], global && name != "DIRECT_L") << a.dump();
    const bool two = name == "BOBYQA" || name == "NEWUOA" || name == "PRAXIS";
    EXPECT_EQ(a["min_dimension"], two ? 2 : 1) << a.dump();
    EXPECT_FALSE(a["description"].get<std::string>().empty()) << a.dump();
    EXPECT_EQ(a["constraints"], name == "COBYLA" || name == "ISRES" || name == "AUGLAG") << a.dump();
    EXPECT_EQ(a["runs_local"], name == "MLSL" || name == "AUGLAG") << a.dump();
  }
  // The metrics a constraint (or an objective of a multi-objective study) may name.
  const std::vector<std::string> metrics = {
      "first_error_mean_m", "first_error_p90_m", "first_error_max_m",        "final_error_mean_m",
      "mean_num_updates",   "max_num_updates",   "mean_energy_J",            "mean_servos",
      "mean_base_displacement_m", "mean_base_rotation_rad", "min_c_f_percent", "linear_fallback_share"};
  ASSERT_EQ(names_of(t["metrics"]), metrics) << t.dump();
  for (const Json& m : t["metrics"]) {
    EXPECT_TRUE(m["unit"].is_string()) << m.dump();
    EXPECT_FALSE(m["description"].get<std::string>().empty()) << m.dump();
  }
  EXPECT_EQ(t["algorithms"][3]["nlopt"], "LN_NEWUOA_BOUND");
  EXPECT_EQ(t["default_algorithm"], "BOBYQA");
}

TEST_F(Coefficients, AreTheChoicesTheCodecAndTheOpenApiDocumentHave) {
  start_server();
  Api http = api();
  const Json t = tables(http);
  const std::vector<std::string> coefficients = names_of(t["coefficients"]);
  const std::vector<std::string> algorithms = names_of(t["algorithms"]);

  const Reply bad_algorithm =
      http.post("/api/v1/studies", R"({"training": {}, "optimizer": {"algorithm": "SIMPLEX"}})");
  ASSERT_TRUE(is_error(bad_algorithm, 422, "optimizer.algorithm"));
  EXPECT_EQ(bad_algorithm.json()["error"],
            "optimizer.algorithm: must be one of " + quoted(algorithms) + " (got \"SIMPLEX\")");
  const Reply bad_coefficient =
      http.post("/api/v1/studies", R"({"training": {}, "coefficients": {"zz": {}}})");
  ASSERT_TRUE(is_error(bad_coefficient, 422, "coefficients.zz"));
  EXPECT_EQ(bad_coefficient.json()["error"],
            "coefficients.zz: must be one of " + quoted(coefficients) + " (got \"zz\")");

  // The served OpenAPI document's lists are the tables'.
  const Reply openapi = http.get("/api/v1/openapi.json");
  ASSERT_EQ(openapi.status, 200) << openapi.describe();
  const Json schemas = openapi.json()["components"]["schemas"];
  EXPECT_EQ(schemas["CoefficientName"]["enum"], Json(coefficients));
  EXPECT_EQ(schemas["Algorithm"]["enum"], Json(algorithms));
  Json polish = Json(algorithms);
  polish.push_back(nullptr);
  EXPECT_EQ(schemas["OptimizerSpec"]["properties"]["polish"]["enum"], polish);
  const Json& members = schemas["HeuristicCoefficients"]["properties"];
  ASSERT_EQ(members.size(), coefficients.size());
  for (const Json& c : t["coefficients"]) {
    const std::string name = c["name"].get<std::string>();
    ASSERT_TRUE(members.contains(name)) << name;
    EXPECT_EQ(members[name]["default"], c["paper"]) << name;
  }
  for (const std::string& name : coefficients) {
    EXPECT_TRUE(schemas["CoefficientSpecs"]["oneOf"][0]["properties"].contains(name)) << name;
  }
}

TEST_F(Coefficients, IsAReadThatNeedsNoToken) {
  start_server(ServerOptions::with({"--token", "coefficient-token"}));
  Api http = api();
  EXPECT_EQ(names_of(tables(http)["coefficients"]), kCoefficientNames);
}

}  // namespace
}  // namespace floatarm::apitest
