// A job's whole life through HTTP: submit, poll, the stored result against the
// CLI's run of the same file (both are bitwise deterministic), the trajectory
// as JSON and CSV, cancellation, and the job list with filters and pages.

#include <algorithm>
#include <cmath>
#include <set>

#include "api_fixture.hpp"

namespace floatarm::apitest {
namespace {

class Jobs : public ApiTest {};

TEST_F(Jobs, PaperDefaultMatchesTheCli) {
  start_server();
  Api http = api();
  const fs::path scenario = kExamples / "scenarios" / "paper-default.json";
  const std::string document = read_file(scenario);

  const Reply posted = http.post("/api/v1/jobs", document);
  ASSERT_EQ(posted.status, 202) << posted.describe();
  Json accepted = posted.json();
  ASSERT_TRUE(accepted["id"].is_number_integer()) << posted.body;
  const std::string url = url_of("jobs", accepted["id"]);
  EXPECT_EQ(accepted["url"], url);
  EXPECT_EQ(posted.header("Location"), url);
  ASSERT_TRUE(accepted["state"].is_string());
  EXPECT_TRUE(accepted["state"] == "queued" || accepted["state"] == "running" ||
              accepted["state"] == "succeeded")
      << posted.body;  // docs/api.md shows "queued"; a fast worker may already hold it

  auto [job, final] = wait_for_state(http, url, 60s);
  ASSERT_TRUE(final) << "job never finished: " << job.dump();
  ASSERT_EQ(job["state"], "succeeded") << job.dump();
  EXPECT_EQ(job["id"], accepted["id"]);
  EXPECT_EQ(job["attempts"], 1);
  expect_ordered_timestamps(job);
  EXPECT_TRUE(job["error"].is_null()) << job.dump();
  EXPECT_TRUE(job.contains("worker")) << job.dump();
  ASSERT_TRUE(job["scenario"].is_object()) << job.dump();
  // "The spec with every default written out": at least the fields the file has.
  EXPECT_EQ(job["scenario"]["movement_time_s"], 30.0);
  EXPECT_TRUE(job["scenario"].contains("controller")) << job["scenario"].dump();
  EXPECT_TRUE(job["scenario"].contains("record")) << job["scenario"].dump();

  // The reference: `floatarm run --json` of the same file.
  const CliRun cli = run_cli({"run", "--json", scenario.string()});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  Json expected = Json::parse(cli.out);
  Json& result = job["result"];
  ASSERT_TRUE(result.is_object()) << job.dump();
  EXPECT_FALSE(result.contains("trajectory")) << "the result is without the trajectory";
  for (const char* key : {"termination", "termination_movement", "final_error_m", "servos",
                          "num_updates", "energy_J", "errors_cm", "simulated_time_s", "base"}) {
    EXPECT_EQ(result[key], expected[key]) << key;
  }
  ASSERT_EQ(result["movements"].size(), expected["movements"].size());
  for (std::size_t i = 0; i < expected["movements"].size(); ++i) {
    EXPECT_EQ(result["movements"][i], expected["movements"][i]) << "movement " << i;
  }
  // The summary repeats the result.
  Json& summary = job["summary"];
  ASSERT_TRUE(summary.is_object()) << job.dump();
  EXPECT_EQ(summary["termination"], expected["termination"]);
  EXPECT_EQ(summary["final_error_m"], expected["final_error_m"]);
  EXPECT_EQ(summary["servos"], expected["servos"]);
  EXPECT_EQ(summary["num_updates"], expected["num_updates"]);
  EXPECT_EQ(summary["energy_J"], expected["energy_J"]);

  // Cancelling a finished job is a conflict, and changes nothing.
  EXPECT_TRUE(is_error(http.post(url + "/cancel", ""), 409, std::nullopt));
  EXPECT_EQ(http.get(url).json()["state"], "succeeded");
}

TEST_F(Jobs, TrajectoryJsonAndCsvAreConsistentWithTheCli) {
  start_server();
  Api http = api();
  const fs::path scenario = kExamples / "scenarios" / "paper-default.json";
  Json accepted = submit(http, "/api/v1/jobs", read_file(scenario));
  ASSERT_TRUE(accepted.contains("id"));
  const std::string url = url_of("jobs", accepted["id"]);
  auto [job, final] = wait_for_state(http, url, 60s);
  ASSERT_TRUE(final && job["state"] == "succeeded") << job.dump();

  const Reply tr = http.get(url + "/trajectory");
  ASSERT_EQ(tr.status, 200) << tr.describe();
  Json t = tr.json();
  const CliRun cli = run_cli({"run", "--trajectory", (dir_ / "cli.csv").string(),
                              scenario.string()});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const std::string cli_csv = read_file(dir_ / "cli.csv");
  const std::vector<std::string> cli_lines = csv_lines(cli_csv);
  ASSERT_GT(cli_lines.size(), 2u);

  // Columns: the CSV's, in order.
  ASSERT_TRUE(t["columns"].is_array()) << tr.body.substr(0, 300);
  const std::vector<std::string> header = csv_fields(cli_lines[0]);
  ASSERT_EQ(t["columns"].size(), header.size());
  for (std::size_t c = 0; c < header.size(); ++c) EXPECT_EQ(t["columns"][c], header[c]);
  const auto column = [&](const std::string& name) -> std::size_t {
    const auto it = std::find(header.begin(), header.end(), name);
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t bx = column("base_x_m");
  const std::size_t by = column("base_y_m");
  const std::size_t ex = column("end_effector_x_m");
  const std::size_t ey = column("end_effector_y_m");
  const std::size_t ez = column("end_effector_z_m");
  ASSERT_LT(ez, header.size());

  // Rows: one per stored sample; 36 s at 0.1 s is far below the 2 000 cap, so
  // every recorded sample is stored and the rows are the CLI's CSV rows.
  Json& rows = t["rows"];
  ASSERT_TRUE(rows.is_array());
  EXPECT_EQ(t["stored_samples"], rows.size());
  EXPECT_EQ(t["recorded_samples"], rows.size());
  ASSERT_EQ(rows.size(), cli_lines.size() - 1);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), header.size()) << "row " << k;
    const std::vector<std::string> fields = csv_fields(cli_lines[k + 1]);
    for (std::size_t c = 0; c < header.size(); ++c) {
      const double cli_value = std::strtod(fields[c].c_str(), nullptr);
      ASSERT_TRUE(rows[k][c].is_number()) << "row " << k << " column " << header[c];
      EXPECT_EQ(rows[k][c].get<double>(), cli_value) << "row " << k << " column " << header[c];
    }
  }
  // Time never goes back; the movement index never decreases.
  for (std::size_t k = 1; k < rows.size(); ++k) {
    EXPECT_LE(rows[k - 1][0].get<double>(), rows[k][0].get<double>());
    EXPECT_LE(rows[k - 1][1].get<double>(), rows[k][1].get<double>());
  }

  // chain_m: one polyline per row, base origin, two joints, end-effector; the
  // first point is the base position and the last the end-effector of that
  // row; the bodies are rigid, so each segment keeps its length.
  Json& chain = t["chain_m"];
  ASSERT_TRUE(chain.is_array());
  ASSERT_EQ(chain.size(), rows.size());
  const std::size_t points = chain[0].size();
  EXPECT_EQ(points, 4u) << "base origin, 2 joint axes, end-effector: " << chain[0].dump();
  const auto distance = [](const Json& a, const Json& b) {
    double s = 0;
    for (int i = 0; i < 3; ++i) {
      const double d = a[i].get<double>() - b[i].get<double>();
      s += d * d;
    }
    return std::sqrt(s);
  };
  std::vector<double> lengths;
  for (std::size_t p = 1; p < points; ++p) lengths.push_back(distance(chain[0][p - 1], chain[0][p]));
  for (std::size_t k = 0; k < chain.size(); ++k) {
    ASSERT_EQ(chain[k].size(), points) << "row " << k;
    for (const Json& point : chain[k]) ASSERT_EQ(point.size(), 3u);
    EXPECT_NEAR(chain[k][0][0].get<double>(), rows[k][bx].get<double>(), 1e-12) << "row " << k;
    EXPECT_NEAR(chain[k][0][1].get<double>(), rows[k][by].get<double>(), 1e-12) << "row " << k;
    EXPECT_NEAR(chain[k][0][2].get<double>(), 0.0, 1e-12) << "planar base, row " << k;
    Json& tip = chain[k][points - 1];
    EXPECT_NEAR(tip[0].get<double>(), rows[k][ex].get<double>(), 1e-9) << "row " << k;
    EXPECT_NEAR(tip[1].get<double>(), rows[k][ey].get<double>(), 1e-9) << "row " << k;
    EXPECT_NEAR(tip[2].get<double>(), rows[k][ez].get<double>(), 1e-9) << "row " << k;
    for (std::size_t p = 1; p < points; ++p) {
      EXPECT_NEAR(distance(chain[k][p - 1], chain[k][p]), lengths[p - 1], 1e-9)
          << "row " << k << " segment " << p;
    }
  }
  // The paper's arm: two 2 m links, the last two segments.
  ASSERT_GE(lengths.size(), 2u);
  EXPECT_NEAR(lengths[lengths.size() - 2], 2.0, 1e-9);
  EXPECT_NEAR(lengths[lengths.size() - 1], 2.0, 1e-9);

  ASSERT_EQ(t["target_m"].size(), 3u);
  EXPECT_EQ(t["target_m"][0], 0.0);
  EXPECT_EQ(t["target_m"][1], 1.0);
  EXPECT_EQ(t["target_m"][2], 0.0);
  ASSERT_EQ(t["movements"].size(), job["result"]["movements"].size());
  for (std::size_t i = 0; i < t["movements"].size(); ++i) {
    Json& m = t["movements"][i];
    Json& r = job["result"]["movements"][i];
    EXPECT_EQ(m["index"], r["index"]);
    EXPECT_EQ(m["start_time_s"], r["start_time_s"]);
    EXPECT_EQ(m["duration_s"], r["duration_s"]);
    EXPECT_EQ(m["error_m"], r["error_m"]);
    EXPECT_EQ(m["update_times_s"], r["update_times_s"]);
  }

  // The CSV is the CLI's.
  const Reply csv = http.get(url + "/trajectory?format=csv");
  ASSERT_EQ(csv.status, 200) << csv.describe();
  EXPECT_NE(csv.header("Content-Type").find("text/csv"), std::string::npos)
      << csv.header("Content-Type");
  EXPECT_EQ(csv.body, cli_csv);
}

// docs/api.md, Storage: a job keeps at most 2 000 samples, every k-th, the
// last one kept. 300 s sampled every 10 ms is 30 001 samples.
TEST_F(Jobs, TrajectoryIsDecimatedToTheCap) {
  start_server();
  Api http = api();
  const std::string scenario =
      R"({"movement_time_s": 300, "servoing": {"max_servos": 0}, "record": {"sample_period_s": 0.01}})";
  const fs::path file = write("long.json", scenario);
  Json accepted = submit(http, "/api/v1/jobs", scenario);
  ASSERT_TRUE(accepted.contains("id"));
  const std::string url = url_of("jobs", accepted["id"]);
  auto [job, final] = wait_for_state(http, url, 120s);
  ASSERT_TRUE(final && job["state"] == "succeeded") << job.dump();

  const CliRun cli = run_cli({"run", "--trajectory", (dir_ / "cli.csv").string(), file.string()});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const std::vector<std::string> all = csv_lines(read_file(dir_ / "cli.csv"));
  ASSERT_GT(all.size(), 20000u);
  const std::size_t recorded = all.size() - 1;

  const Reply tr = http.get(url + "/trajectory");
  ASSERT_EQ(tr.status, 200) << tr.describe();
  Json t = tr.json();
  Json& rows = t["rows"];
  EXPECT_EQ(t["recorded_samples"], recorded);
  EXPECT_EQ(t["stored_samples"], rows.size());
  ASSERT_LE(rows.size(), 2000u);
  ASSERT_GE(rows.size(), 1000u) << "every k-th sample with the smallest k that fits";
  EXPECT_EQ(t["chain_m"].size(), rows.size());
  // The stored rows are CLI rows 0, k, 2k, ... and the last one.
  const auto time_of_cli_row = [&](std::size_t i) {
    return std::strtod(csv_fields(all[i + 1])[0].c_str(), nullptr);
  };
  ASSERT_GE(rows.size(), 3u);
  const double dt = 0.01;
  const auto k = static_cast<std::size_t>(std::llround(rows[1][0].get<double>() / dt));
  ASSERT_GE(k, 2u);
  EXPECT_LE((recorded + k - 1) / k, 2000u);
  for (std::size_t j = 0; j + 1 < rows.size(); ++j) {
    ASSERT_LT(j * k, recorded);
    EXPECT_EQ(rows[j][0].get<double>(), time_of_cli_row(j * k)) << "stored row " << j;
  }
  EXPECT_EQ(rows.back()[0].get<double>(), time_of_cli_row(recorded - 1)) << "the last one kept";
  // The CSV holds the same rows.
  const Reply csv = http.get(url + "/trajectory?format=csv");
  ASSERT_EQ(csv.status, 200) << csv.describe();
  const std::vector<std::string> lines = csv_lines(csv.body);
  ASSERT_EQ(lines.size(), rows.size() + 1);
  EXPECT_EQ(lines[0], all[0]);
  EXPECT_EQ(lines.back(), all.back());
}

TEST_F(Jobs, TrajectoryOfAnUnfinishedJobIsAConflictAndAQueuedJobCancels) {
  start_server(ServerOptions::with({}, 1));
  Api http = api();
  // One worker: the first slow job holds it, the second stays queued.
  Json first = submit(http, "/api/v1/jobs", kSlowScenario);
  Json second = submit(http, "/api/v1/jobs", kSlowScenario);
  ASSERT_TRUE(first.contains("id") && second.contains("id"));
  EXPECT_NE(first["id"], second["id"]);
  const std::string url1 = url_of("jobs", first["id"]);
  const std::string url2 = url_of("jobs", second["id"]);

  EXPECT_TRUE(is_error(http.get(url2 + "/trajectory"), 409, std::nullopt));
  const Reply cancelled = http.post(url2 + "/cancel", "");
  ASSERT_EQ(cancelled.status, 200) << cancelled.describe();
  EXPECT_EQ(cancelled.json()["state"], "cancelled") << "a queued job is cancelled at once";
  EXPECT_EQ(http.get(url2).json()["state"], "cancelled");
  EXPECT_TRUE(is_error(http.post(url2 + "/cancel", ""), 409, std::nullopt));
  EXPECT_TRUE(is_error(http.get(url2 + "/trajectory"), 409, std::nullopt));
  Json j2 = http.get(url2).json();
  EXPECT_TRUE(j2["result"].is_null()) << j2.dump();

  // The running one: cancel, it ends cancelled when its run returns.
  const Reply c1 = http.post(url1 + "/cancel", "");
  ASSERT_EQ(c1.status, 200) << c1.describe();
  auto [j1, final] = wait_for_state(http, url1, 60s);
  ASSERT_TRUE(final) << j1.dump();
  EXPECT_EQ(j1["state"], "cancelled") << j1.dump();
  EXPECT_TRUE(j1["result"].is_null()) << "the result of a cancelled run is discarded";
}

TEST_F(Jobs, ListFiltersByStateAndPages) {
  start_server();
  Api http = api();
  std::vector<long long> ids;
  for (int i = 0; i < 5; ++i) {
    Json a = submit(http, "/api/v1/jobs", kQuickScenario);
    ASSERT_TRUE(a.contains("id"));
    ids.push_back(a["id"].get<long long>());
  }
  for (long long id : ids) {
    auto [job, final] = wait_for_state(http, "/api/v1/jobs/" + std::to_string(id), 60s);
    ASSERT_TRUE(final && job["state"] == "succeeded") << job.dump();
  }
  // One more, cancelled while queued behind a slow one, so the filter has
  // something to leave out. (With 2 workers, two slow ones hold them.)
  Json s1 = submit(http, "/api/v1/jobs", kSlowScenario);
  Json s2 = submit(http, "/api/v1/jobs", kSlowScenario);
  Json queued = submit(http, "/api/v1/jobs", kSlowScenario);
  ASSERT_TRUE(queued.contains("id"));
  for (Json* j : {&s1, &s2, &queued}) http.post(url_of("jobs", (*j)["id"]) + "/cancel", "");
  for (Json* j : {&s1, &s2, &queued}) {
    auto [job, final] = wait_for_state(http, url_of("jobs", (*j)["id"]), 60s);
    ASSERT_TRUE(final) << job.dump();
    EXPECT_EQ(job["state"], "cancelled") << job.dump();
  }

  const Reply all = http.get("/api/v1/jobs");
  ASSERT_EQ(all.status, 200) << all.describe();
  Json list = all.json();
  EXPECT_EQ(list["total"], 8);
  EXPECT_EQ(list["limit"], 100);
  EXPECT_EQ(list["offset"], 0);
  ASSERT_EQ(list["items"].size(), 8u);
  // Newest first.
  for (std::size_t i = 1; i < list["items"].size(); ++i) {
    EXPECT_GT(list["items"][i - 1]["id"].get<long long>(), list["items"][i]["id"].get<long long>());
  }
  for (Json& item : list["items"]) {
    for (const char* key : {"id", "state", "created_at", "started_at", "finished_at", "attempts",
                            "worker", "error", "summary"}) {
      EXPECT_TRUE(item.contains(key)) << key << " in " << item.dump();
    }
  }

  Json ok = http.get("/api/v1/jobs?state=succeeded").json();
  EXPECT_EQ(ok["total"], 5);
  ASSERT_EQ(ok["items"].size(), 5u);
  std::set<long long> seen;
  for (Json& item : ok["items"]) {
    EXPECT_EQ(item["state"], "succeeded");
    EXPECT_TRUE(item["summary"].is_object()) << item.dump();
    seen.insert(item["id"].get<long long>());
  }
  EXPECT_EQ(seen, std::set<long long>(ids.begin(), ids.end()));
  Json cancelled = http.get("/api/v1/jobs?state=cancelled").json();
  EXPECT_EQ(cancelled["total"], 3);
  for (Json& item : cancelled["items"]) {
    EXPECT_EQ(item["state"], "cancelled");
    EXPECT_TRUE(item["summary"].is_null()) << item.dump();
  }
  EXPECT_EQ(http.get("/api/v1/jobs?state=failed").json()["total"], 0);

  // Pages of 2 over the succeeded ones: disjoint, in order, together all 5.
  std::vector<long long> paged;
  for (int offset = 0; offset < 8; offset += 2) {
    const Reply page =
        http.get("/api/v1/jobs?state=succeeded&limit=2&offset=" + std::to_string(offset));
    ASSERT_EQ(page.status, 200) << page.describe();
    Json p = page.json();
    EXPECT_EQ(p["total"], 5);
    EXPECT_EQ(p["limit"], 2);
    EXPECT_EQ(p["offset"], offset);
    EXPECT_EQ(p["items"].size(), static_cast<std::size_t>(std::clamp(5 - offset, 0, 2)));
    for (Json& item : p["items"]) paged.push_back(item["id"].get<long long>());
  }
  std::vector<long long> newest_first(ids.rbegin(), ids.rend());
  EXPECT_EQ(paged, newest_first);
}

}  // namespace
}  // namespace floatarm::apitest
