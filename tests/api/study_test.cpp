// A study through HTTP: a 4-point training grid, 5 BOBYQA evaluations; the
// evaluations read incrementally with ?after=N, the best against the minimum
// of the evaluations, the result (paper against fitted), and the evaluation
// sequence against the CLI's run of the same document (NLopt is deterministic).

#include <limits>
#include <set>

#include "api_fixture.hpp"

namespace floatarm::apitest {
namespace {

constexpr int kMaxEval = 5;

Json tiny_study() {
  return Json::parse(R"({
    "training": {
      "base": {"movement_time_s": 5, "servoing": {"max_servos": 0}},
      "axes": {"targets": [[1, 1], [-1, 2], [0.5, 1.5], [-0.5, 1]]}
    },
    "validation": {
      "base": {"movement_time_s": 5, "servoing": {"max_servos": 0}},
      "axes": {"targets": [[0.5, 1.5]]}
    },
    "coefficients": {"a0": {"lower": 40, "upper": 70}, "a1": {}},
    "objective": {"error": "first_movement", "statistic": "mean"},
    "optimizer": {"algorithm": "BOBYQA", "maxeval": 5},
    "threads": 1
  })");
}

// docs/api.md: an evaluation's "objective" is its value. Tolerates the CLI's
// {"value": ...} form (reported as a failure) so the rest of the test runs.
double objective_of(Json& item) {
  Json& o = item["objective"];
  if (o.is_number()) return o.get<double>();
  ADD_FAILURE() << "evaluation objective is not a number: " << item.dump();
  if (o.is_object() && o["value"].is_number()) return o["value"].get<double>();
  return std::numeric_limits<double>::quiet_NaN();
}

class Studies : public ApiTest {
 protected:
  // Submits `doc` and waits until it succeeded: its url and final state.
  void run_to_success(Api& http, const Json& doc, std::string& url, Json& study) {
    const Json accepted = submit(http, "/api/v1/studies", doc.dump());
    ASSERT_TRUE(accepted.contains("id")) << accepted.dump();
    url = url_of("studies", accepted["id"]);
    auto [state, final] = wait_for_state(http, url, 90s);
    study = state;
    ASSERT_TRUE(final) << study.dump();
    ASSERT_EQ(study["state"], "succeeded") << study.dump();
  }
};

TEST_F(Studies, TinyStudyIncrementalEvaluationsAndResult) {
  start_server();
  Api http = api();
  Json doc = tiny_study();
  const fs::path file = write("study.json", doc.dump(2));

  const Reply posted = http.post("/api/v1/studies", doc);
  ASSERT_EQ(posted.status, 202) << posted.describe();
  Json accepted = posted.json();
  const std::string url = url_of("studies", accepted["id"]);
  EXPECT_EQ(posted.header("Location"), url);
  EXPECT_EQ(accepted["url"], url);

  // Read the evaluations as they come: each page continues the last.
  std::vector<Json> seen;
  std::optional<long long> after;
  Json study;
  const auto deadline = Clock::now() + 90s;
  bool finished = false;
  while (Clock::now() < deadline) {
    const bool was_final = finished;
    const Reply s = http.get(url);
    ASSERT_EQ(s.status, 200) << s.describe();
    study = s.json();
    finished = is_final_state(study["state"].get<std::string>());
    const std::string query =
        after ? url + "/evaluations?after=" + std::to_string(*after) : url + "/evaluations";
    const Reply page = http.get(query);
    ASSERT_EQ(page.status, 200) << query << ": " << page.describe();
    Json p = page.json();
    ASSERT_TRUE(p["items"].is_array()) << page.body;
    for (Json& item : p["items"]) {
      const long long index = item["index"].get<long long>();
      const long long want = seen.empty() ? 0 : seen.back()["index"].get<long long>() + 1;
      EXPECT_EQ(index, want) << "a gap or a duplicate after " << (after ? *after : -1);
      seen.push_back(item);
    }
    if (!seen.empty()) {
      EXPECT_EQ(p["next_after"], seen.back()["index"]) << page.body;
      after = p["next_after"].get<long long>();
    }
    if (was_final) break;  // one more page after the final state
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(finished) << study.dump();
  ASSERT_EQ(study["state"], "succeeded") << study.dump();
  expect_ordered_timestamps(study);
  EXPECT_EQ(study["attempts"], 1);
  EXPECT_EQ(study["maxeval"], kMaxEval);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(study["evaluations"], seen.size());
  EXPECT_LE(seen.size(), static_cast<std::size_t>(kMaxEval));

  // ?after at the end: nothing new.
  {
    Json p = http.get(url + "/evaluations?after=" + std::to_string(*after)).json();
    EXPECT_TRUE(p["items"].empty()) << p.dump();
    EXPECT_EQ(p["next_after"], *after) << p.dump();
  }
  // The whole list at once is what the pages gave.
  {
    Json all = http.get(url + "/evaluations").json();
    ASSERT_EQ(all["items"].size(), seen.size());
    for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(all["items"][i], seen[i]);
    Json tail = http.get(url + "/evaluations?after=1&limit=2").json();
    ASSERT_EQ(tail["items"].size(), std::min<std::size_t>(2, seen.size() - 2));
    EXPECT_EQ(tail["items"][0]["index"], 2);
  }

  // best_objective = min over the successful evaluations (the first on a tie).
  double best = std::numeric_limits<double>::infinity();
  long long best_index = -1;
  for (Json& e : seen) {
    ASSERT_TRUE(e["coefficients"].is_object()) << e.dump();
    EXPECT_TRUE(e["coefficients"].contains("a0") && e["coefficients"].contains("a1")) << e.dump();
    EXPECT_TRUE(e.contains("components")) << e.dump();
    EXPECT_EQ(e["phase"], 0);
    if (e["failed"].get<bool>()) continue;
    const double v = objective_of(e);
    if (v < best) {
      best = v;
      best_index = e["index"].get<long long>();
    }
  }
  ASSERT_GE(best_index, 0) << "no successful evaluation";
  EXPECT_EQ(study["best_objective"].get<double>(), best);
  ASSERT_TRUE(study["best"].is_object()) << study.dump();
  EXPECT_EQ(study["best"]["index"], best_index);

  Json& c = study["coefficients"];
  EXPECT_EQ(c["names"], Json({"a0", "a1"}));
  EXPECT_EQ(c["paper"], Json({55.0, 35.0}));
  EXPECT_EQ(c["start"], Json({55.0, 35.0}));
  EXPECT_EQ(c["lower"], Json({40.0, 0.0}));
  EXPECT_EQ(c["upper"], Json({70.0, 35.0}));
  ASSERT_TRUE(c["best"].is_array()) << c.dump();
  EXPECT_EQ(c["best"][0], seen[static_cast<std::size_t>(best_index)]["coefficients"]["a0"]);
  EXPECT_EQ(c["best"][1], seen[static_cast<std::size_t>(best_index)]["coefficients"]["a1"]);

  // The result: paper against fitted. The start is the paper's values, so the
  // paper's training objective is evaluation 0's and the fitted one the best.
  Json& result = study["result"];
  ASSERT_TRUE(result.is_object()) << study.dump();
  EXPECT_EQ(result["training"]["paper"]["objective"]["value"].get<double>(), objective_of(seen[0]));
  EXPECT_EQ(result["training"]["fitted"]["objective"]["value"].get<double>(), best);
  EXPECT_LE(best, objective_of(seen[0]));
  EXPECT_TRUE(result["validation"]["paper"]["objective"]["value"].is_number()) << result.dump();
  EXPECT_TRUE(result["validation"]["fitted"]["objective"]["value"].is_number()) << result.dump();
  EXPECT_EQ(result["evaluations"], seen.size());

  // The CLI's run of the same document asks for the same coefficients.
  const CliRun cli = run_cli({"study", "--output-json", (dir_ / "cli.json").string(),
                              file.string()});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  Json expected = Json::parse(read_file(dir_ / "cli.json"));
  ASSERT_EQ(expected["evaluation_records"].size(), seen.size());
  for (std::size_t i = 0; i < seen.size(); ++i) {
    Json& e = expected["evaluation_records"][i];
    EXPECT_EQ(seen[i]["coefficients"], e["coefficients"]) << "evaluation " << i;
    EXPECT_EQ(objective_of(seen[i]), e["objective"]["value"].get<double>()) << "evaluation " << i;
  }
  EXPECT_EQ(result["fitted_coefficients"], expected["fitted_coefficients"]);
  EXPECT_EQ(result["result"], expected["result"]);

  // The list, and a conflict on cancelling a finished study.
  Json list = http.get("/api/v1/studies").json();
  EXPECT_EQ(list["total"], 1);
  ASSERT_EQ(list["items"].size(), 1u);
  for (const char* key : {"id", "state", "created_at", "started_at", "finished_at", "attempts",
                          "evaluations", "maxeval", "best_objective"}) {
    EXPECT_TRUE(list["items"][0].contains(key)) << key;
  }
  EXPECT_EQ(list["items"][0]["best_objective"], study["best_objective"]);
  EXPECT_TRUE(is_error(http.post(url + "/cancel", ""), 409, std::nullopt));
}

TEST_F(Studies, CancelKeepsTheBestSoFar) {
  start_server();
  Api http = api();
  Json doc = tiny_study();
  doc["optimizer"]["maxeval"] = 400;
  doc["training"]["base"]["movement_time_s"] = 30;  // slower evaluations
  Json accepted = submit(http, "/api/v1/studies", doc.dump());
  ASSERT_TRUE(accepted.contains("id"));
  const std::string url = url_of("studies", accepted["id"]);
  // Wait for a first evaluation, then cancel.
  auto [first, got] = poll_until(
      [&] { return http.get(url + "/evaluations").json(); },
      [](Json& p) { return p["items"].is_array() && !p["items"].empty(); }, 60s);
  ASSERT_TRUE(got) << first.dump();
  const Reply cancel = http.post(url + "/cancel", "");
  ASSERT_EQ(cancel.status, 200) << cancel.describe();
  auto [study, final] = wait_for_state(http, url, 60s);
  ASSERT_TRUE(final) << study.dump();
  EXPECT_EQ(study["state"], "cancelled") << study.dump();
  EXPECT_LT(study["evaluations"].get<int>(), 400);
  EXPECT_GE(study["evaluations"].get<int>(), 1);
  EXPECT_TRUE(study["best"].is_object()) << "the best so far is kept: " << study.dump();
  EXPECT_TRUE(study["best_objective"].is_number()) << study.dump();
  EXPECT_TRUE(is_error(http.post(url + "/cancel", ""), 409, std::nullopt));
}

// A constrained study: COBYLA with EN_j at most the paper's. Every evaluation
// carries its g (the paper's start exactly on the threshold), the evaluation
// vector comes with each, and the best is the lowest feasible one.
TEST_F(Studies, AConstrainedStudyShowsEveryEvaluationsConstraint) {
  start_server();
  Api http = api();
  Json doc = tiny_study();
  doc["optimizer"] = {{"algorithm", "COBYLA"}, {"maxeval", 8}};
  doc["constraints"] = Json::parse(R"([{"metric": "mean_energy_J", "at_most": 1, "reference": "paper"}])");
  std::string url;
  Json study;
  ASSERT_NO_FATAL_FAILURE(run_to_success(http, doc, url, study));
  Json& result = study["result"];
  ASSERT_EQ(result["constraints"].size(), 1u) << result.dump();
  EXPECT_EQ(result["constraints"][0]["metric"], "mean_energy_J");
  EXPECT_EQ(result["constraints"][0]["reference"], "paper");
  const double threshold = result["constraints"][0]["threshold"].get<double>();
  EXPECT_EQ(threshold, result["training"]["paper"]["objective"]["components"]["mean_energy_J"].get<double>());

  Json items = http.get(url + "/evaluations").json()["items"];
  ASSERT_FALSE(items.empty());
  double best = std::numeric_limits<double>::infinity();
  int infeasible = 0;
  for (Json& e : items) {
    Json& c = e["components"];
    for (const char* metric : {"first_error_mean_m", "first_error_p90_m", "first_error_max_m", "final_error_mean_m",
                               "max_num_updates", "mean_base_displacement_m", "mean_base_rotation_rad",
                               "min_c_f_percent", "linear_fallback_share"}) {
      EXPECT_TRUE(c[metric].is_number()) << metric << ": " << e.dump();
    }
    EXPECT_FALSE(c.contains("constraint_violations")) << "g is the evaluation's, not a component: " << e.dump();
    ASSERT_EQ(e["constraint_violations"].size(), 1u) << e.dump();
    const double g = e["constraint_violations"][0].get<double>();
    EXPECT_EQ(g, c["mean_energy_J"].get<double>() - threshold) << e.dump();
    EXPECT_EQ(e["feasible"].get<bool>(), g <= 1e-6 * std::max(1.0, std::abs(threshold))) << e.dump();
    if (!e["feasible"].get<bool>()) ++infeasible;
    if (e["feasible"].get<bool>() && !e["failed"].get<bool>()) best = std::min(best, objective_of(e));
  }
  // The start is the paper's coefficients: on the threshold, feasible.
  EXPECT_EQ(items[0]["constraint_violations"][0], 0.0);
  EXPECT_TRUE(items[0]["feasible"].get<bool>());
  EXPECT_EQ(result["infeasible_evaluations"], infeasible);
  EXPECT_EQ(study["best_objective"].get<double>(), best);
  EXPECT_TRUE(result["training"]["fitted"]["feasible"].get<bool>()) << result.dump();
}

// NUM_u <= 14 at every point: COBYLA's steps 2 and 3 break it with a lower
// objective than any feasible evaluation; the study's best is still feasible.
TEST_F(Studies, TheBestIsTheLowestFeasibleEvaluation) {
  start_server();
  Api http = api();
  Json doc = tiny_study();
  doc["optimizer"] = {{"algorithm", "COBYLA"}, {"maxeval", 8}};
  doc["constraints"] = Json::parse(R"([{"metric": "max_num_updates", "at_most": 14}])");
  std::string url;
  Json study;
  ASSERT_NO_FATAL_FAILURE(run_to_success(http, doc, url, study));
  Json items = http.get(url + "/evaluations").json()["items"];
  double feasible_best = std::numeric_limits<double>::infinity();
  double infeasible_best = std::numeric_limits<double>::infinity();
  for (Json& e : items) {
    const double g = e["constraint_violations"][0].get<double>();
    EXPECT_EQ(g, e["components"]["max_num_updates"].get<double>() - 14.0) << e.dump();
    double& best = e["feasible"].get<bool>() ? feasible_best : infeasible_best;
    best = std::min(best, objective_of(e));
  }
  ASSERT_LT(infeasible_best, feasible_best) << "the case this test is about did not arise";
  EXPECT_EQ(study["best_objective"].get<double>(), feasible_best);
  EXPECT_TRUE(study["best"]["feasible"].get<bool>()) << study.dump();
  EXPECT_EQ(study["result"]["best"]["objective"]["value"].get<double>(), feasible_best);
  EXPECT_GT(study["result"]["infeasible_evaluations"].get<int>(), 0);
}

// A two-objective study over HTTP: three weights, the front in the result,
// checked against the evaluations served (nothing on it is dominated by any
// of them, and every evaluation off it is dominated by a point on it).
TEST_F(Studies, AParetoScanServesItsFront) {
  start_server();
  Api http = api();
  Json doc = tiny_study();
  doc["optimizer"] = {{"algorithm", "COBYLA"}, {"maxeval", 6}};
  doc["pareto"] = {{"objectives", {"first_error_mean_m", "mean_energy_J"}}, {"divisions", 2}};
  std::string url;
  Json study;
  ASSERT_NO_FATAL_FAILURE(run_to_success(http, doc, url, study));
  EXPECT_EQ(study["maxeval"], 3 * 6);  // maxeval per weight
  Json& pareto = study["result"]["pareto"];
  ASSERT_TRUE(pareto.is_object()) << study["result"].dump();
  EXPECT_EQ(pareto["runs"].size(), 3u);
  EXPECT_EQ(pareto["hypervolume_history"].size(), 3u);
  EXPECT_EQ(pareto["objectives"], Json({"first_error_mean_m", "mean_energy_J"}));

  Json items = http.get(url + "/evaluations").json()["items"];
  const auto point = [](Json& e) {
    return std::pair{e["components"]["first_error_mean_m"].get<double>(), e["components"]["mean_energy_J"].get<double>()};
  };
  const auto dominates = [](std::pair<double, double> a, std::pair<double, double> b) {
    return a.first <= b.first && a.second <= b.second && (a.first < b.first || a.second < b.second);
  };
  std::set<long long> on_front;
  ASSERT_FALSE(pareto["front"].empty());
  for (Json& q : pareto["front"]) {
    const auto index = q["index"].get<std::size_t>();
    on_front.insert(static_cast<long long>(index));
    ASSERT_LT(index, items.size());
    const auto p = point(items[index]);
    EXPECT_EQ(q["objectives"][0].get<double>(), p.first);
    EXPECT_EQ(q["objectives"][1].get<double>(), p.second);
    for (Json& e : items) EXPECT_FALSE(dominates(point(e), p)) << e.dump() << " dominates " << q.dump();
  }
  for (Json& e : items) {
    if (on_front.count(e["index"].get<long long>())) continue;
    bool dominated_or_equal = false;
    for (Json& q : pareto["front"]) {
      const auto f = point(items[q["index"].get<std::size_t>()]);
      dominated_or_equal = dominated_or_equal || dominates(f, point(e)) || f == point(e);
    }
    EXPECT_TRUE(dominated_or_equal) << e.dump();
  }
  ASSERT_TRUE(pareto["knee_index"].is_number());
  EXPECT_EQ(study["result"]["best"]["index"], pareto["knee_index"]);
  EXPECT_GE(pareto["hypervolume"].get<double>(), pareto["paper_hypervolume"].get<double>() - 1e-12);
}

// The cost before submitting (issue 14 §5): checked as a submission is,
// nothing stored.
TEST_F(Studies, TheCostOfAStudyIsShownBeforeItIsSubmitted) {
  start_server();
  Api http = api();
  Json doc = tiny_study();
  doc["sensitivity"] = {{"method", "sobol"}, {"samples", 8}};
  const Reply reply = http.post("/api/v1/studies/cost", doc);
  ASSERT_EQ(reply.status, 200) << reply.describe();
  const Json cost = reply.json();
  EXPECT_EQ(cost["evaluations"], 8 * (2 + 2));  // N (k + 2), a0 and a1
  EXPECT_EQ(cost["training_points"], 4);
  EXPECT_EQ(cost["validation_points"], 1);
  EXPECT_EQ(cost["scenarios"], 8 * 4 * 4);
  EXPECT_EQ(cost["report_scenarios"], 2 * (4 + 1));
  EXPECT_TRUE(cost["max_sweep_points"].is_number());
  EXPECT_EQ(http.get("/api/v1/studies").json()["total"], 0) << "nothing was submitted";
  // The errors of a submission.
  doc["sensitivity"]["samples"] = 100000;
  EXPECT_TRUE(is_error(http.post("/api/v1/studies/cost", doc), 413, "sensitivity.samples"));
  doc["sensitivity"] = {{"levels", 3}};
  EXPECT_TRUE(is_error(http.post("/api/v1/studies/cost", doc), 422, "sensitivity.levels"));
}

TEST_F(Studies, AConstraintTheAlgorithmCannotTakeIs422NamingTheField) {
  start_server();
  Api http = api();
  Json doc = tiny_study();
  doc["constraints"] = Json::parse(R"([{"metric": "min_c_f_percent", "at_least": 1}])");
  EXPECT_TRUE(is_error(http.post("/api/v1/studies", doc), 422, "optimizer.algorithm"));
  doc["optimizer"]["algorithm"] = "COBYLA";
  doc["constraints"][0]["metric"] = "speed";
  EXPECT_TRUE(is_error(http.post("/api/v1/studies", doc), 422, "constraints[0].metric"));
}

}  // namespace
}  // namespace floatarm::apitest
