// The catalogue of bad requests of docs/api.md: each gets its status, the field
// it is about where there is one, a JSON error body, and the server stays
// healthy after it.

#include "api_fixture.hpp"

namespace floatarm::apitest {
namespace {

class BadRequests : public ApiTest {
 protected:
  // The request's reply is the expected error, and health still answers 200.
  void expect(const Reply& reply, int status, const std::optional<std::string>& field,
              const std::string& what) {
    EXPECT_TRUE(is_error(reply, status, field)) << what;
    Api probe = api();
    const Reply health = probe.get("/api/v1/health");
    EXPECT_EQ(health.status, 200) << "after " << what << ": " << health.describe();
  }
  void expect_null_field(const Reply& reply, const std::string& what) {
    if (!reply.is_json()) return;  // is_error already failed
    Json body = reply.json();
    EXPECT_TRUE(body["field"].is_null()) << what << ": " << reply.body;
  }
};

TEST_F(BadRequests, MalformedBodiesAre400) {
  start_server();
  Api http = api();
  for (const char* path : {"/api/v1/jobs", "/api/v1/sweeps", "/api/v1/studies", "/api/v1/heuristics"}) {
    const Reply truncated = http.post(path, std::string(R"({"model": )"));
    expect(truncated, 400, std::nullopt, std::string("truncated JSON to ") + path);
    expect_null_field(truncated, path);
    expect(http.post(path, std::string("")), 400, std::nullopt, std::string("empty body to ") + path);
  }
  // JSON has no NaN or Infinity literals: not JSON (1e999 is JSON, a 422 below).
  expect(http.post("/api/v1/jobs", std::string(R"({"movement_time_s": NaN})")), 400, std::nullopt,
         "NaN literal");
  expect(http.post("/api/v1/jobs", std::string(R"({"movement_time_s": Infinity})")), 400,
         std::nullopt, "Infinity literal");
  expect(http.post("/api/v1/jobs", std::string("{\"a\": 1} trailing")), 400, std::nullopt,
         "trailing text");
  // Nothing was queued by any of them.
  Json jobs = http.get("/api/v1/jobs").json();
  EXPECT_EQ(jobs["total"], 0) << jobs.dump();
}

TEST_F(BadRequests, InvalidValuesAre422WithTheCodecsFieldPath) {
  start_server();
  Api http = api();
  struct Case {
    const char* path;
    const char* body;
    const char* field;
  };
  const Case cases[] = {
      // Wrong types.
      {"/api/v1/jobs", R"({"model": {"paper": {"mass_ratio": "three"}}})", "model.paper.mass_ratio"},
      {"/api/v1/jobs", R"({"target_m": [0, "a"]})", "target_m[1]"},
      {"/api/v1/jobs", R"([])", nullptr},  // a document must be an object
      // JSON that decodes to something invalid: the string "NaN" is not a number.
      {"/api/v1/jobs", R"({"movement_time_s": "NaN"})", "movement_time_s"},
      {"/api/v1/jobs", R"({"movement_time_s": -1})", "movement_time_s"},
      // A number beyond a double's range names its field (issue 12, item 10).
      {"/api/v1/jobs", R"({"movement_time_s": 1e999})", "movement_time_s"},
      {"/api/v1/jobs", R"({"movement_time_s\u0000x": 5})", "movement_time_s\\u0000x"},
      {"/api/v1/jobs", R"({"controller": {"omega_n": 0}})", "controller.omega_n"},
      // Negative masses.
      {"/api/v1/jobs", R"({"model": {"links": [{"body": {"mass_kg": -1}}]}})",
       "model.links[0].body.mass_kg"},
      {"/api/v1/jobs", R"({"model": {"base": {"body": {"mass_kg": -600}}}})",
       "model.base.body.mass_kg"},
      {"/api/v1/jobs", R"({"model": {"paper": {"mass_ratio": -3}}})", "model.paper.mass_ratio"},
      // Unknown fields, at the top and deeper.
      {"/api/v1/jobs", R"({"movement_tme_s": 30})", "movement_tme_s"},
      {"/api/v1/jobs", R"({"controller": {"omega": 3}})", "controller.omega"},
      // Sweeps and studies: the same codec, their own paths.
      {"/api/v1/sweeps", R"({"base": {"movement_tme_s": 30}})", "base.movement_tme_s"},
      {"/api/v1/sweeps", R"({"axes": {"mass_ratios": [3, -1]}})", "axes.mass_ratios[1]"},
      {"/api/v1/sweeps", R"({"axes": {"mass_ratios": "x"}})", "axes.mass_ratios"},
      {"/api/v1/sweeps", R"({"axez": {}})", "axez"},
      {"/api/v1/studies", R"({"training": {"axes": {"mass_ratios": "x"}}})",
       "training.axes.mass_ratios"},
      {"/api/v1/studies", R"({"training": {}, "optimizer": {"algorithm": "NOPE"}})",
       "optimizer.algorithm"},
      // A field axis with a value its field cannot take, found when the axis is expanded
      // (issue 12: these were 500s).
      {"/api/v1/sweeps", R"({"axes": {"fields": [{"path": "servoing.max_servos", "values": [1.5]}]}})",
       "axes.fields[0].values[0]"},
      {"/api/v1/sweeps",
       R"({"axes": {"fields": [{"path": "integrator.substeps", "values": {"from": 1, "to": 3, "step": 0.5}}]}})",
       "axes.fields[0].values[1]"},
      {"/api/v1/sweeps", R"({"axes": {"fields": [{"path": "ik.max_iterations", "values": [1e300]}]}})",
       "axes.fields[0].values[0]"},
      {"/api/v1/studies",
       R"({"training": {"axes": {"fields": [{"path": "servoing.max_servos", "values": [0.5]}]}}})",
       "training.axes.fields[0].values[0]"},
  };
  for (const Case& c : cases) {
    const Reply reply = http.post(c.path, std::string(c.body));
    const std::string what = std::string(c.path) + " " + c.body;
    if (c.field) {
      expect(reply, 422, std::string(c.field), what);
    } else {
      expect(reply, 422, std::nullopt, what);
    }
  }
  EXPECT_EQ(http.get("/api/v1/jobs").json()["total"], 0);
  EXPECT_EQ(http.get("/api/v1/sweeps").json()["total"], 0);
  EXPECT_EQ(http.get("/api/v1/studies").json()["total"], 0);
}

TEST_F(BadRequests, HugeGridsAre413OnAxesWithoutRunningAnything) {
  start_server(ServerOptions::with({"--max-sweep-points", "1000"}));
  Api http = api();
  // 41 × 41 = 1681 points: within the document's max_points, beyond the server's limit.
  Json over_server;
  over_server["axes"]["targets"] = {{"x_m", {{"from", -2}, {"to", 2}, {"step", 0.1}}},
                                    {"y_m", {{"from", -2}, {"to", 2}, {"step", 0.1}}}};
  expect(http.post("/api/v1/sweeps", over_server), 413, std::string("axes"), "1681 points");
  // 16 million points: refused as quickly, not built.
  Json huge;
  huge["axes"]["targets"] = {{"x_m", {{"from", -2}, {"to", 2}, {"step", 0.001}}},
                             {"y_m", {{"from", -2}, {"to", 2}, {"step", 0.001}}}};
  const auto t0 = Clock::now();
  const Reply reply = http.post("/api/v1/sweeps", huge);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  expect(reply, 413, std::string("axes"), "16 million points");
  EXPECT_LT(seconds, 5.0);
  // A sweep beyond its own max_points.
  Json own_limit;
  own_limit["max_points"] = 4;
  own_limit["axes"]["mass_ratios"] = {1, 2, 3, 4, 5};
  expect(http.post("/api/v1/sweeps", own_limit), 413, std::string("axes"), "5 points, max_points 4");
  // A study whose training or validation grid is too large.
  Json study;
  study["training"] = over_server;
  expect(http.post("/api/v1/studies", study), 413, std::string("training.axes"),
         "a study's 1681-point training grid");
  Json study2;
  study2["training"]["axes"]["targets"] = Json::array({Json::array({1, 1})});
  study2["validation"] = over_server;
  expect(http.post("/api/v1/studies", study2), 413, std::string("validation.axes"),
         "a study's 1681-point validation grid");
  // Within the limit it is accepted.
  Json fits;
  fits["axes"]["targets"] = {{"x_m", {1}}, {"y_m", {1, 2}}};
  const Reply ok = http.post("/api/v1/sweeps", fits);
  EXPECT_EQ(ok.status, 202) << ok.describe();
  EXPECT_EQ(http.get("/api/v1/sweeps").json()["total"], 1);
}

TEST_F(BadRequests, UnknownIdsAndRoutesAre404) {
  start_server();
  Api http = api();
  for (const char* path :
       {"/api/v1/jobs/999999", "/api/v1/sweeps/999999", "/api/v1/studies/999999",
        "/api/v1/jobs/999999/trajectory", "/api/v1/sweeps/999999/results",
        "/api/v1/studies/999999/evaluations", "/api/v1/nothing-here", "/api/v2/jobs",
        "/api/v1/jobs/1/nothing"}) {
    const Reply r = http.get(path);
    expect(r, 404, std::nullopt, std::string("GET ") + path);
  }
  for (const char* path : {"/api/v1/jobs/999999/cancel", "/api/v1/sweeps/999999/cancel",
                           "/api/v1/studies/999999/cancel", "/api/v1/nothing-here"}) {
    expect(http.post(path, ""), 404, std::nullopt, std::string("POST ") + path);
  }
}

TEST_F(BadRequests, OversizedBodiesAre413) {
  start_server(ServerOptions::with({"--max-body-bytes", "4096"}));
  Api http = api();
  // A valid scenario padded with whitespace past the limit.
  const std::string padded = "{" + std::string(8000, ' ') + "}";
  expect(http.post("/api/v1/jobs", padded), 413, std::nullopt, "8 kB body, limit 4 kB");
  const std::string big(200000, ' ');
  expect(http.post("/api/v1/sweeps", "{" + big + "}"), 413, std::nullopt, "200 kB body");
  // Under the limit the same document is accepted.
  const Reply ok = http.post("/api/v1/jobs", "{" + std::string(1000, ' ') + "}");
  EXPECT_EQ(ok.status, 202) << ok.describe();
}

class TokenGuard : public BadRequests, public ::testing::WithParamInterface<bool> {};

// Each refusal on one keep-alive connection, with and without TCP_NODELAY (a
// 401 sent before the body was read must not leave the body to be parsed as
// the next request).
TEST_P(TokenGuard, MutationsOnly) {
  start_server(ServerOptions::with({"--token", "s3cret-token"}));
  Api http = api();
  http.set_tcp_nodelay(GetParam());
  const std::string job = R"({"movement_time_s": 5, "servoing": {"max_servos": 0}})";
  expect(http.post("/api/v1/jobs", job), 401, std::nullopt, "no token");
  expect(http.post_with_headers("/api/v1/jobs", job, {{"Authorization", "Bearer wrong"}}), 401,
         std::nullopt, "wrong token");
  expect(http.post_with_headers("/api/v1/jobs", job, {{"Authorization", "s3cret-token"}}), 401,
         std::nullopt, "token without Bearer");
  expect(http.post_with_headers("/api/v1/jobs", job, {{"Authorization", "Bearer s3cret-token2"}}),
         401, std::nullopt, "longer token");
  expect(http.post("/api/v1/sweeps", std::string("{}")), 401, std::nullopt, "sweep without token");
  expect(http.post("/api/v1/studies", std::string("{}")), 401, std::nullopt, "study without token");
  expect(http.post("/api/v1/jobs/1/cancel", ""), 401, std::nullopt, "cancel without token");
  EXPECT_EQ(http.get("/api/v1/jobs").json()["total"], 0) << "nothing was queued";

  // Reads stay open, and the heuristics are not a mutation.
  EXPECT_EQ(http.get("/api/v1/jobs").status, 200);
  EXPECT_EQ(http.get("/api/v1/health").status, 200);
  EXPECT_EQ(http.get("/api/v1/openapi.json").status, 200);
  const Reply heuristics =
      http.post("/api/v1/heuristics", std::string(R"({"points": [{"mass_ratio": 3, "delta_e_percent": 50}]})"));
  EXPECT_EQ(heuristics.status, 200) << heuristics.describe();

  // With the token: accepted.
  Api authorised = api();
  authorised.set_token("s3cret-token");
  const Reply ok = authorised.post("/api/v1/jobs", job);
  ASSERT_EQ(ok.status, 202) << ok.describe();
  auto [done, final] = wait_for_state(http, url_of("jobs", ok.json()["id"]), 60s);
  EXPECT_TRUE(final && done["state"] == "succeeded") << done.dump();
}

INSTANTIATE_TEST_SUITE_P(Nagle, TokenGuard, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? std::string("NoDelay") : std::string("Nagle");
                         });

TEST_F(BadRequests, TokenFromTheEnvironment) {
  ServerOptions options;
  options.extra_env["FLOATARM_TOKEN"] = "from-env";
  start_server(options);
  Api http = api();
  expect(http.post("/api/v1/jobs", std::string("{}")), 401, std::nullopt, "no token");
  Api authorised = api();
  authorised.set_token("from-env");
  const Reply ok = authorised.post("/api/v1/jobs", std::string("{}"));
  EXPECT_EQ(ok.status, 202) << ok.describe();
}

TEST_F(BadRequests, FullQueueIs429) {
  start_server(ServerOptions::with({"--queue-limit", "3"}));
  Api http = api();
  // Jobs of about a second each: two run, the queue fills behind them.
  const std::string slow = kSlowScenario;
  std::vector<Json> accepted;
  Reply refused;
  for (int i = 0; i < 12; ++i) {
    const Reply r = http.post("/api/v1/jobs", slow);
    if (r.status == 202) {
      accepted.push_back(r.json());
      continue;
    }
    refused = r;
    break;
  }
  EXPECT_TRUE(is_error(refused, 429, std::nullopt)) << "after " << accepted.size() << " accepted";
  EXPECT_GE(accepted.size(), 3u) << "the limit is 3 queued units";
  EXPECT_LE(accepted.size(), 5u) << "3 queued + 2 running at most";
  Json health = http.get("/api/v1/health").json();
  EXPECT_EQ(health["queue"]["limit"], 3) << health.dump();
  EXPECT_LE(health["queue"]["queued"].get<int>(), 3) << health.dump();
  // A sweep of more points than the queue holds is refused as well.
  Json sweep;
  sweep["axes"]["mass_ratios"] = {3, 5, 10, 25};
  expect(http.post("/api/v1/sweeps", sweep), 429, std::nullopt, "a sweep into a full queue");
  // Cancel what was accepted; the queue drains and takes work again.
  for (Json& a : accepted) http.post(url_of("jobs", a["id"]) + "/cancel", "");
  auto [after, drained] = poll_until(
      [&] { return http.get("/api/v1/health").json(); },
      [](Json& h) { return h["queue"]["queued"] == 0 && h["queue"]["running"] == 0; }, 60s);
  EXPECT_TRUE(drained) << after.dump();
  const Reply again = http.post("/api/v1/jobs", std::string(R"({"movement_time_s": 5})"));
  EXPECT_EQ(again.status, 202) << again.describe();
}

TEST_F(BadRequests, BadQueryParameters) {
  start_server();
  Api http = api();
  expect(http.get("/api/v1/jobs?limit=abc"), 400, std::nullopt, "limit=abc");
  expect(http.get("/api/v1/jobs?offset=x"), 400, std::nullopt, "offset=x");
  expect(http.get("/api/v1/jobs?state=bogus"), 422, std::string("state"), "state=bogus");
  expect(http.get("/api/v1/sweeps?state=bogus"), 422, std::string("state"), "sweeps state=bogus");
  expect(http.get("/api/v1/studies?state=bogus"), 422, std::string("state"), "studies state=bogus");
  expect(http.get("/api/v1/jobs?limit=0"), 422, std::string("limit"), "limit=0");
  expect(http.get("/api/v1/jobs?limit=1001"), 422, std::string("limit"), "limit=1001");
  expect(http.get("/api/v1/jobs?offset=-1"), 422, std::string("offset"), "offset=-1");
  EXPECT_EQ(http.get("/api/v1/jobs?limit=1000").status, 200);
  EXPECT_EQ(http.get("/api/v1/jobs?limit=1").status, 200);

  // On a sweep's results: numbers that are not numbers, an unknown state.
  Json fits;
  fits["axes"]["targets"] = {{"x_m", {1}}, {"y_m", {1, 2}}};
  Json sweep = submit(http, "/api/v1/sweeps", fits.dump());
  ASSERT_TRUE(sweep.contains("id"));
  const std::string results = url_of("sweeps", sweep["id"]) + "/results";
  expect(http.get(results + "?mass_ratio=heavy"), 400, std::nullopt, "mass_ratio=heavy");
  expect(http.get(results + "?target_x=left"), 400, std::nullopt, "target_x=left");
  expect(http.get(results + "?schedule=first"), 400, std::nullopt, "schedule=first");
  expect(http.get(results + "?state=bogus"), 422, std::string("state"), "results state=bogus");
  expect(http.get(results + "?limit=abc"), 400, std::nullopt, "results limit=abc");
  EXPECT_EQ(http.get(results + "?mass_ratio=3").status, 200);
}

TEST_F(BadRequests, HealthAndOpenApi) {
  start_server();
  Api http = api();
  const Reply health = http.get("/api/v1/health");
  ASSERT_EQ(health.status, 200) << health.describe();
  Json h = health.json();
  EXPECT_EQ(h["status"], "ok");
  EXPECT_TRUE(h["version"].is_string());
  EXPECT_EQ(h["workers"], 2);
  EXPECT_EQ(h["queue"]["queued"], 0);
  EXPECT_EQ(h["queue"]["running"], 0);
  EXPECT_EQ(h["queue"]["limit"], 200000);
  const Reply openapi = http.get("/api/v1/openapi.json");
  ASSERT_EQ(openapi.status, 200) << openapi.describe();
  Json doc = openapi.json();
  ASSERT_TRUE(doc["openapi"].is_string());
  EXPECT_TRUE(doc["openapi"].get<std::string>().starts_with("3.")) << doc["openapi"];
  // Every route of docs/api.md is described.
  for (const char* path :
       {"/api/v1/health", "/api/v1/jobs", "/api/v1/jobs/{id}", "/api/v1/jobs/{id}/trajectory",
        "/api/v1/jobs/{id}/cancel", "/api/v1/sweeps", "/api/v1/sweeps/{id}",
        "/api/v1/sweeps/{id}/results", "/api/v1/sweeps/{id}/cancel", "/api/v1/studies",
        "/api/v1/studies/{id}", "/api/v1/studies/{id}/evaluations", "/api/v1/studies/{id}/cancel",
        "/api/v1/heuristics", "/api/v1/coefficients", "/api/v1/workers"}) {
    EXPECT_TRUE(doc["paths"].contains(path)) << "OpenAPI lacks " << path;
  }
  // No CORS headers unless --cors-origin.
  EXPECT_TRUE(health.header("Access-Control-Allow-Origin").empty());
  // The server's own process, as the store knows it: 2 worker threads, alive.
  const Reply workers = http.get("/api/v1/workers");
  ASSERT_EQ(workers.status, 200) << workers.describe();
  Json w = workers.json();
  EXPECT_EQ(w["backend"], "sqlite");
  EXPECT_EQ(w["lease_s"], 1.0);  // the tests' --lease-s
  ASSERT_EQ(w["items"].size(), 1u) << w.dump();
  EXPECT_EQ(w["items"][0]["role"], "serve");
  EXPECT_EQ(w["items"][0]["threads"], 2);
  EXPECT_EQ(w["items"][0]["status"], "running");
  EXPECT_EQ(w["items"][0]["id"].get<std::string>().rfind(w["items"][0]["host"].get<std::string>() + "/", 0), 0u);
}

}  // namespace
}  // namespace floatarm::apitest
