// A sweep through HTTP: 2 mass ratios × 2 × 2 targets on the paper's default
// scenario; counts, filtered results, CSV and aggregates, each against the
// CLI's `floatarm sweep --output-json/--output-csv` of the same document.

#include <map>
#include <set>

#include "api_fixture.hpp"

namespace floatarm::apitest {
namespace {

Json tiny_sweep() {
  Json doc;
  doc["base"] = Json::parse(read_file(kExamples / "scenarios" / "paper-default.json"));
  doc["axes"]["mass_ratios"] = {3, 25};
  doc["axes"]["targets"] = {{"x_m", {-1, 1}}, {"y_m", {1, 2}}};
  doc["threads"] = 1;  // accepted and ignored by the server
  return doc;
}

class Sweeps : public ApiTest {};

TEST_F(Sweeps, TinySweepMatchesTheCli) {
  start_server();
  Api http = api();
  Json doc = tiny_sweep();
  const fs::path file = write("sweep.json", doc.dump(2));

  const Reply posted = http.post("/api/v1/sweeps", doc);
  ASSERT_EQ(posted.status, 202) << posted.describe();
  Json accepted = posted.json();
  const std::string url = url_of("sweeps", accepted["id"]);
  EXPECT_EQ(posted.header("Location"), url);
  EXPECT_EQ(accepted["url"], url);
  EXPECT_EQ(accepted["total_points"], 8);
  // Every point is a row before the 202.
  {
    const Reply early = http.get(url + "/results");
    ASSERT_EQ(early.status, 200) << early.describe();
    EXPECT_EQ(early.json()["total"], 8) << early.body.substr(0, 300);
  }

  auto [sweep, final] = wait_for_state(http, url, 60s);
  ASSERT_TRUE(final) << sweep.dump();
  ASSERT_EQ(sweep["state"], "succeeded") << sweep.dump();
  EXPECT_EQ(sweep["total_points"], 8);
  EXPECT_EQ(sweep["counts"]["succeeded"], 8) << sweep["counts"].dump();
  for (const char* s : {"queued", "running", "failed", "cancelled"}) {
    EXPECT_EQ(sweep["counts"][s], 0) << s;
  }
  expect_ordered_timestamps(sweep);
  ASSERT_TRUE(sweep["spec"].is_object()) << sweep.dump();

  const CliRun cli = run_cli({"sweep", "--output-json", (dir_ / "cli.json").string(),
                              "--output-csv", (dir_ / "cli.csv").string(), file.string()});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  Json expected = Json::parse(read_file(dir_ / "cli.json"));
  ASSERT_EQ(expected["points"].size(), 8u);

  // Aggregates: the same function over the same points (order-independent).
  ASSERT_TRUE(sweep["aggregates"].is_object()) << sweep.dump();
  EXPECT_EQ(sweep["aggregates"]["overall"], expected["aggregates"]["overall"]);
  EXPECT_EQ(sweep["aggregates"]["axes"], expected["aggregates"]["axes"]);
  EXPECT_EQ(sweep["aggregates"]["tables"], expected["aggregates"]["tables"]);

  // Results: every point once, in index order, each equal to the CLI's.
  const Reply results = http.get(url + "/results");
  ASSERT_EQ(results.status, 200) << results.describe();
  Json r = results.json();
  EXPECT_EQ(r["total"], 8);
  ASSERT_EQ(r["items"].size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    Json& item = r["items"][i];
    Json& cli_point = expected["points"][i];
    EXPECT_EQ(item["index"], i);
    EXPECT_EQ(item["state"], "succeeded");
    EXPECT_EQ(item["attempts"], 1);
    EXPECT_EQ(item["mass_ratio"], cli_point["mass_ratio"]) << "point " << i;
    EXPECT_EQ(item["target_m"], cli_point["target_m"]) << "point " << i;
    EXPECT_EQ(item["schedule_index"], cli_point["schedule_index"]) << "point " << i;
    EXPECT_TRUE(item["error"].is_null()) << item.dump();
    for (const char* key :
         {"termination", "final_error_m", "errors_cm", "servos", "num_updates", "energy_J"}) {
      EXPECT_EQ(item["result"][key], cli_point[key]) << "point " << i << " " << key;
    }
    EXPECT_TRUE(item["result"]["wall_time_s"].is_number()) << item.dump();
  }

  // Filters.
  const auto indices = [&](const std::string& query) {
    const Reply reply = http.get(url + "/results?" + query);
    EXPECT_EQ(reply.status, 200) << query << ": " << reply.describe();
    std::vector<int> out;
    if (reply.status != 200) return out;
    Json body = reply.json();
    for (Json& item : body["items"]) out.push_back(item["index"].get<int>());
    if (query.find("limit=") == std::string::npos) {
      EXPECT_EQ(body["total"], out.size()) << query;
    }
    return out;
  };
  const auto expected_indices = [&](auto keep) {
    std::vector<int> out;
    for (Json& p : expected["points"]) {
      if (keep(p)) out.push_back(p["index"].get<int>());
    }
    return out;
  };
  EXPECT_EQ(indices("mass_ratio=25"),
            expected_indices([](Json& p) { return p["mass_ratio"] == 25.0; }));
  EXPECT_EQ(indices("mass_ratio=3").size(), 4u);
  EXPECT_EQ(indices("target_x=1"), expected_indices([](Json& p) { return p["target_m"][0] == 1.0; }));
  EXPECT_EQ(indices("target_x=-1&target_y=2"), expected_indices([](Json& p) {
              return p["target_m"][0] == -1.0 && p["target_m"][1] == 2.0;
            }));
  EXPECT_EQ(indices("mass_ratio=3&target_x=1&target_y=1"), expected_indices([](Json& p) {
              return p["mass_ratio"] == 3.0 && p["target_m"][0] == 1.0 && p["target_m"][1] == 1.0;
            }));
  EXPECT_EQ(indices("mass_ratio=3&target_x=1&target_y=1").size(), 1u);
  // Matched within 1e-9 m.
  EXPECT_EQ(indices("target_y=2.0000000001").size(), 4u);
  EXPECT_TRUE(indices("mass_ratio=7").empty());
  EXPECT_EQ(indices("state=succeeded").size(), 8u);
  EXPECT_TRUE(indices("state=failed").empty());
  EXPECT_TRUE(indices("state=queued").empty());
  EXPECT_EQ(indices("limit=3&offset=3"), (std::vector<int>{3, 4, 5}));
  const std::vector<int> heavy = expected_indices([](Json& p) { return p["mass_ratio"] == 25.0; });
  ASSERT_EQ(heavy.size(), 4u);
  EXPECT_EQ(indices("mass_ratio=25&limit=2&offset=1"), std::vector<int>(heavy.begin() + 1, heavy.begin() + 3));
  {
    Json page = http.get(url + "/results?mass_ratio=25&limit=2&offset=1").json();
    EXPECT_EQ(page["total"], 4) << "total counts every match, not the page";
    EXPECT_EQ(page["limit"], 2);
    EXPECT_EQ(page["offset"], 1);
  }

  // CSV: docs/api.md does not list its columns; those it shares with the
  // CLI's --output-csv (at least these) hold the CLI's values, point by point.
  const Reply csv = http.get(url + "/results?format=csv");
  ASSERT_EQ(csv.status, 200) << csv.describe();
  const std::vector<std::string> api_lines = csv_lines(csv.body);
  const std::vector<std::string> cli_lines = csv_lines(read_file(dir_ / "cli.csv"));
  ASSERT_EQ(api_lines.size(), cli_lines.size()) << csv.body.substr(0, 500);
  const std::vector<std::string> api_header = csv_fields(api_lines[0]);
  const std::vector<std::string> cli_header = csv_fields(cli_lines[0]);
  std::map<std::string, std::size_t> api_column;
  for (std::size_t c = 0; c < api_header.size(); ++c) api_column[api_header[c]] = c;
  for (const char* name : {"index", "mass_ratio", "target_x_m", "target_y_m", "target_z_m",
                           "schedule_index", "termination", "errors_cm", "final_error_m", "servos",
                           "num_updates", "energy_J", "error"}) {
    EXPECT_TRUE(api_column.count(name)) << "the API CSV lacks the column " << name << ": "
                                        << api_lines[0];
  }
  for (std::size_t k = 1; k < cli_lines.size(); ++k) {
    const std::vector<std::string> a = csv_fields(api_lines[k]);
    const std::vector<std::string> c = csv_fields(cli_lines[k]);
    ASSERT_EQ(a.size(), api_header.size()) << api_lines[k];
    for (std::size_t col = 0; col < cli_header.size(); ++col) {
      const auto it = api_column.find(cli_header[col]);
      if (it == api_column.end()) continue;
      EXPECT_EQ(a[it->second], c[col]) << "row " << k << " column " << cli_header[col];
    }
  }
  // A filtered CSV holds only the filtered rows.
  const Reply filtered = http.get(url + "/results?format=csv&mass_ratio=25");
  ASSERT_EQ(filtered.status, 200) << filtered.describe();
  EXPECT_EQ(csv_lines(filtered.body).size(), 5u) << filtered.body;

  // The list.
  const Reply list = http.get("/api/v1/sweeps");
  ASSERT_EQ(list.status, 200) << list.describe();
  Json l = list.json();
  EXPECT_EQ(l["total"], 1);
  ASSERT_EQ(l["items"].size(), 1u);
  EXPECT_EQ(l["items"][0]["id"], accepted["id"]);
  EXPECT_EQ(l["items"][0]["counts"], sweep["counts"]);
  EXPECT_EQ(http.get("/api/v1/sweeps?state=succeeded").json()["total"], 1);
  EXPECT_EQ(http.get("/api/v1/sweeps?state=running").json()["total"], 0);

  // Finished: cancel is a conflict.
  EXPECT_TRUE(is_error(http.post(url + "/cancel", ""), 409, std::nullopt));
}

TEST_F(Sweeps, CancelEndsEveryPoint) {
  start_server();
  Api http = api();
  Json doc;
  doc["axes"]["mass_ratios"] = {3, 5, 10, 25};
  doc["axes"]["targets"] = {{"x_m", {{"from", -2}, {"to", 2}, {"step", 0.5}}},
                            {"y_m", {{"from", -2}, {"to", 2}, {"step", 1}}}};  // 4 × 9 × 5 = 180
  Json accepted = submit(http, "/api/v1/sweeps", doc.dump());
  ASSERT_TRUE(accepted.contains("id"));
  EXPECT_EQ(accepted["total_points"], 180);
  const std::string url = url_of("sweeps", accepted["id"]);
  const Reply cancel = http.post(url + "/cancel", "");
  ASSERT_EQ(cancel.status, 200) << cancel.describe();

  auto [sweep, final] = wait_for_state(http, url, 60s);
  ASSERT_TRUE(final) << sweep.dump();
  EXPECT_EQ(sweep["state"], "cancelled") << sweep.dump();
  Json& counts = sweep["counts"];
  EXPECT_EQ(counts["queued"], 0) << counts.dump();
  EXPECT_EQ(counts["running"], 0) << counts.dump();
  EXPECT_GT(counts["cancelled"].get<int>(), 0) << counts.dump();
  EXPECT_EQ(counts["succeeded"].get<int>() + counts["failed"].get<int>() +
                counts["cancelled"].get<int>(),
            180)
      << counts.dump();
  Json cancelled = http.get(url + "/results?state=cancelled&limit=1000").json();
  EXPECT_EQ(cancelled["total"], counts["cancelled"]);
  for (Json& item : cancelled["items"]) {
    EXPECT_EQ(item["state"], "cancelled");
    EXPECT_TRUE(item["result"].is_null()) << item.dump();
  }
  EXPECT_TRUE(is_error(http.post(url + "/cancel", ""), 409, std::nullopt));
  EXPECT_EQ(http.get("/api/v1/sweeps?state=cancelled").json()["total"], 1);
}

}  // namespace
}  // namespace floatarm::apitest
