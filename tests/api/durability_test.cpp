// Durability: SIGKILL in the middle of a sweep, restart on the same database,
// and every point ends exactly once with the results of a clean run; SIGTERM
// exits 0 promptly and the work carries on at the next start.

#include <sqlite3.h>
#include <sys/wait.h>

#include <map>
#include <set>
#include <thread>

#include "api_fixture.hpp"
#include "sweep_results.hpp"

namespace floatarm::apitest {
namespace {

// A sweep of a few hundred points: about 1.2 s of CPU in a release build, so
// 0.6 s on 2 idle workers and a few seconds on a loaded machine (fewer points
// under the sanitizers).
Json durable_sweep() {
  Json doc;
  doc["base"]["movement_time_s"] = 40;
  doc["base"]["servoing"]["max_servos"] = 1;
  doc["axes"]["mass_ratios"] = kSanitized ? Json({3, 25}) : Json({3, 10, 25});
  doc["axes"]["targets"] = {{"x_m", {{"from", -2}, {"to", 2}, {"step", 0.5}}},
                            {"y_m", {{"from", -2}, {"to", 2}, {"step", 0.5}}}};
  return doc;  // 3 × 9 × 9 = 243 points (162 sanitized)
}

// What the server's 2 workers hold at most: a claimed batch of points each
// (--claim-batch, default 16), running one by one.
constexpr int kHeldAtMost = 2 * 16;

// The points of sweep `sweep_id` that the database says are running, read
// on a connection of its own (the server may be stopped). Empty on error.
std::set<int> running_points_in_file(const fs::path& db, long long sweep_id) {
  std::set<int> running;
  sqlite3* connection = nullptr;
  if (sqlite3_open_v2(db.c_str(), &connection, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(connection, 2000);
    sqlite3_stmt* query = nullptr;
    const char* sql =
        "SELECT point_index FROM sweep_points WHERE sweep_id = ?1 AND state = 'running'";
    if (sqlite3_prepare_v2(connection, sql, -1, &query, nullptr) == SQLITE_OK) {
      sqlite3_bind_int64(query, 1, sweep_id);
      while (sqlite3_step(query) == SQLITE_ROW) running.insert(sqlite3_column_int(query, 0));
    }
    sqlite3_finalize(query);
  }
  sqlite3_close(connection);
  return running;
}

long long id_of(const std::string& url) { return std::stoll(url.substr(url.rfind('/') + 1)); }

class Durability : public ApiTest {
 protected:
  // SIGKILL while points of the sweep at `url` run, without a race: the server
  // is stopped (SIGSTOP), its running points are read from the file, and it is
  // killed while still stopped, so nothing finishes between the read and the
  // kill. Returns the points running at the kill, read from the file after it.
  // A stop that falls between two points (none running) is undone and tried
  // again a few milliseconds later; fails when no stop in 10 s found one.
  std::set<int> kill9_while_points_run(const std::string& url) {
    const auto deadline = Clock::now() + 10s;
    while (Clock::now() < deadline) {
      server().send_signal(SIGSTOP);
      int status = 0;
      if (::waitpid(server().pid(), &status, WUNTRACED) != server().pid() || !WIFSTOPPED(status)) {
        ADD_FAILURE() << "the server did not stop: " << ServerProcess::describe_status(status);
        return {};
      }
      if (!running_points_in_file(server().db(), id_of(url)).empty()) {
        server().kill9();  // SIGKILL ends a stopped process too
        // Read again now that nothing holds the file: the first connection
        // recovers the write-ahead log as the restarted server will, so this
        // is what it finds (the stopped read may miss a commit whose
        // write-ahead-log frame was written but not yet indexed).
        return running_points_in_file(server().db(), id_of(url));
      }
      server().send_signal(SIGCONT);
      std::this_thread::sleep_for(3ms);
    }
    ADD_FAILURE() << "no point of " << url << " was running at any stop in 10 s";
    server().kill9();
    return {};
  }

  // durable_sweep(), submitted and running: some, not all, of its points done.
  struct RunningSweep {
    Json doc;
    int total = 0;
    std::string url;
    Json before;  // the sweep when a tenth of its points were done
  };
  // Fails (fatally) when the submission is refused or no tenth is done within 60 s.
  void start_sweep_until_a_tenth_is_done(Api& http, RunningSweep& sweep) {
    sweep.doc = durable_sweep();
    Json accepted = submit(http, "/api/v1/sweeps", sweep.doc.dump());
    ASSERT_TRUE(accepted.contains("id"));
    sweep.total = accepted["total_points"].get<int>();
    sweep.url = url_of("sweeps", accepted["id"]);
    const int total = sweep.total;
    auto [before, some] = poll_until(
        [&] { return http.get(sweep.url).json(); },
        [&](Json& s) { return s.contains("counts") && done_of(s) >= total / 10; }, 60s, 5ms);
    ASSERT_TRUE(some) << before.dump();
    sweep.before = before;
  }

  // The points of a finished sweep: each index 0..N-1 exactly once, all
  // succeeded, each equal to the CLI's run of the same document. Returns the
  // attempts per index.
  std::vector<int> expect_complete_and_equal_to_cli(Api& http, const std::string& url,
                                                    const Json& doc, int total,
                                                    bool compare_with_cli = true) {
    std::vector<Json> items = all_results(http, url, total);
    EXPECT_EQ(items.size(), static_cast<std::size_t>(total));
    std::vector<int> attempts(static_cast<std::size_t>(total), 0);
    std::set<int> seen;
    for (std::size_t i = 0; i < items.size(); ++i) {
      Json& item = items[i];
      const int index = item["index"].get<int>();
      EXPECT_EQ(index, static_cast<int>(i)) << "results in index order";
      EXPECT_TRUE(seen.insert(index).second) << "index " << index << " twice";
      EXPECT_EQ(item["state"], "succeeded") << item.dump();
      if (index >= 0 && index < total) attempts[static_cast<std::size_t>(index)] = item["attempts"].get<int>();
    }
    EXPECT_EQ(seen.size(), static_cast<std::size_t>(total));
    if (!seen.empty()) {
      EXPECT_EQ(*seen.begin(), 0);
      EXPECT_EQ(*seen.rbegin(), total - 1);
    }

    if (!compare_with_cli) return attempts;
    const fs::path file = write("sweep.json", doc.dump());
    const CliRun cli = run_cli({"sweep", "--threads", "2", "--output-json",
                                (dir_ / "cli.json").string(), file.string()});
    EXPECT_TRUE(cli.exit_code == 0 || cli.exit_code == 1) << cli.err;
    Json expected = Json::parse(read_file(dir_ / "cli.json"));
    EXPECT_EQ(expected["points"].size(), items.size());
    const std::size_t n = std::min(items.size(), expected["points"].size());
    int mismatches = 0;
    for (std::size_t i = 0; i < n && mismatches < 5; ++i) {
      Json& p = expected["points"][i];
      Json& r = items[i]["result"];
      const bool same = r["final_error_m"] == p["final_error_m"] && r["errors_cm"] == p["errors_cm"] &&
                        r["termination"] == p["termination"] && r["energy_J"] == p["energy_J"] &&
                        r["num_updates"] == p["num_updates"] && r["servos"] == p["servos"];
      EXPECT_TRUE(same) << "point " << i << ": API " << r.dump() << " CLI " << p.dump();
      if (!same) ++mismatches;
    }
    return attempts;
  }
};

TEST_F(Durability, KillNineDuringASweepLosesAndDuplicatesNothing) {
  start_server();
  Api http = api();
  // Some, not all, points done.
  RunningSweep started;
  ASSERT_NO_FATAL_FAILURE(start_sweep_until_a_tenth_is_done(http, started));
  const Json& doc = started.doc;
  const int total = started.total;
  ASSERT_GE(total, 150);
  const std::string& url = started.url;
  Json& before = started.before;
  const std::set<int> running_at_kill = kill9_while_points_run(url);
  ASSERT_FALSE(running_at_kill.empty());
  ASSERT_LT(done_of(before), total) << "the sweep finished before the kill: make it larger";

  // Restart on the same database: nothing is lost, and it carries on.
  start_server();
  Api again = api();
  Json restarted = again.get(url).json();
  ASSERT_TRUE(restarted.contains("counts")) << restarted.dump();
  EXPECT_EQ(restarted["total_points"], total);
  EXPECT_EQ(count_of(restarted, "queued") + count_of(restarted, "running") + done_of(restarted), total)
      << restarted.dump();
  EXPECT_GE(count_of(restarted, "succeeded"), count_of(before, "succeeded"))
      << "a point that succeeded before the kill stays succeeded";

  auto [sweep, final] = wait_for_state(again, url, 180s);
  ASSERT_TRUE(final) << sweep.dump();
  EXPECT_EQ(sweep["state"], "succeeded") << sweep.dump();
  EXPECT_EQ(count_of(sweep, "succeeded"), total) << sweep.dump();
  EXPECT_EQ(done_of(sweep), total);

  const std::vector<int> attempts = expect_complete_and_equal_to_cli(again, url, doc, total);
  // A point running at the kill is claimed again with its attempt counted:
  // exactly the points running at the kill, at most one per worker.
  std::set<int> retried;
  for (std::size_t i = 0; i < attempts.size(); ++i) {
    EXPECT_TRUE(attempts[i] == 1 || attempts[i] == 2) << "point " << i << ": " << attempts[i];
    if (attempts[i] == 2) retried.insert(static_cast<int>(i));
  }
  EXPECT_EQ(retried, running_at_kill) << "the points retried are the ones running at the kill";
  EXPECT_LE(retried.size(), static_cast<std::size_t>(kHeldAtMost))
      << "more points retried than the workers hold (2 workers x a batch of 4)";
}

TEST_F(Durability, SigtermExitsPromptlyAndTheSweepCompletesOnRestart) {
  start_server();
  Api http = api();
  RunningSweep started;
  ASSERT_NO_FATAL_FAILURE(start_sweep_until_a_tenth_is_done(http, started));
  const Json& doc = started.doc;
  const int total = started.total;
  const std::string& url = started.url;
  // Jobs queued behind the sweep must survive the restart too.
  std::vector<Json> jobs;
  for (int i = 0; i < 3; ++i) jobs.push_back(submit(http, "/api/v1/jobs", kQuickScenario));

  const auto t0 = Clock::now();
  server().send_signal(SIGTERM);
  const int status = server().wait_exit(10000ms);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_TRUE(ServerProcess::exited_with(status, 0))
      << ServerProcess::describe_status(status) << "; stderr: " << server().stderr_text();
  EXPECT_LT(seconds, 5.0) << "SIGTERM took " << seconds << " s";

  start_server();
  Api again = api();
  auto [sweep, final] = wait_for_state(again, url, 180s);
  ASSERT_TRUE(final) << sweep.dump();
  EXPECT_EQ(sweep["state"], "succeeded") << sweep.dump();
  EXPECT_EQ(count_of(sweep, "succeeded"), total);
  // (The kill -9 test compares the points with the CLI; here completeness will do.)
  const std::vector<int> attempts =
      expect_complete_and_equal_to_cli(again, url, doc, total, /*compare_with_cli=*/false);
  // SIGTERM stops running points and queues them again with the attempt given
  // back: none counts two attempts.
  for (std::size_t i = 0; i < attempts.size(); ++i) {
    EXPECT_EQ(attempts[i], 1) << "point " << i;
  }
  for (Json& j : jobs) {
    ASSERT_TRUE(j.contains("id"));
    auto [job, done] = wait_for_state(again, url_of("jobs", j["id"]), 60s);
    EXPECT_TRUE(done && job["state"] == "succeeded") << job.dump();
    EXPECT_EQ(job["attempts"], 1) << job.dump();
  }
}

TEST_F(Durability, APointAtItsLastAttemptIsAbandonedNotRetried) {
  start_server(ServerOptions::with({"--max-attempts", "1"}));
  Api http = api();
  RunningSweep started;
  ASSERT_NO_FATAL_FAILURE(start_sweep_until_a_tenth_is_done(http, started));
  const int total = started.total;
  const std::string& url = started.url;
  Json& before = started.before;
  const std::set<int> running_at_kill = kill9_while_points_run(url);
  ASSERT_FALSE(running_at_kill.empty());
  ASSERT_LT(done_of(before), total) << "the sweep finished before the kill";

  start_server();
  Api again = api();
  auto [sweep, final] = wait_for_state(again, url, 180s);
  ASSERT_TRUE(final) << sweep.dump();
  // Every point ended: the sweep succeeded, with the points running at the
  // kill failed ("lease expired after 1 attempts") instead of run again.
  EXPECT_EQ(sweep["state"], "succeeded") << sweep.dump();
  EXPECT_EQ(done_of(sweep), total);
  const int failed = count_of(sweep, "failed");
  EXPECT_EQ(failed, static_cast<int>(running_at_kill.size())) << sweep.dump();
  EXPECT_LE(failed, kHeldAtMost) << "more points abandoned than the workers hold: " << sweep.dump();
  Json abandoned = again.get(url + "/results?state=failed").json();
  EXPECT_EQ(abandoned["total"], failed);
  for (Json& item : abandoned["items"]) {
    EXPECT_EQ(running_at_kill.count(item["index"].get<int>()), 1u)
        << "abandoned, but not running at the kill: " << item.dump();
    EXPECT_EQ(item["attempts"], 1) << item.dump();
    ASSERT_TRUE(item["error"].is_object() || item["error"].is_string()) << item.dump();
    EXPECT_NE(item["error"].dump().find("lease expired after 1 attempts"), std::string::npos) << item.dump();
    EXPECT_TRUE(item["result"].is_null()) << item.dump();
  }
  Json retried = again.get(url + "/results?state=succeeded&limit=1000").json();
  for (Json& item : retried["items"]) EXPECT_EQ(item["attempts"], 1) << item.dump();
}

// Every study kind (issue 14 §9): one optimiser run, a constrained run, and a
// Pareto scan (a run per weight, each warm-started from the one before).
struct StudyKind {
  const char* name;
  const char* extra;  // members merged into the document
  std::size_t evaluations;  // what an uninterrupted run records, at most
  std::size_t kill_after;   // evaluations recorded before the kill
};

class DurableStudies : public ApiTest, public ::testing::WithParamInterface<StudyKind> {};

TEST_P(DurableStudies, KillNineDuringAStudyResumesFromItsEvaluations) {
  start_server();
  Api http = api();
  Json doc = Json::parse(R"({
    "training": {
      "base": {"movement_time_s": 30, "servoing": {"max_servos": 0}},
      "axes": {"targets": [[1, 1], [-1, 2], [0.5, 1.5], [-0.5, 1]]}
    },
    "coefficients": {"a0": {"lower": 40, "upper": 70}, "a1": {}},
    "optimizer": {"algorithm": "BOBYQA", "maxeval": 16}
  })");
  doc.merge_patch(Json::parse(GetParam().extra));
  const std::size_t at_most = GetParam().evaluations;
  Json accepted = submit(http, "/api/v1/studies", doc.dump());
  ASSERT_TRUE(accepted.contains("id")) << accepted.dump();
  const std::string url = url_of("studies", accepted["id"]);
  auto [early, some] = poll_until(
      [&] { return http.get(url + "/evaluations").json(); },
      [](Json& p) { return p["items"].is_array() && p["items"].size() >= GetParam().kill_after; }, 60s, 5ms);
  ASSERT_TRUE(some) << early.dump();
  server().kill9();
  ASSERT_NE(http.get(url).status, 200) << "the server is gone";
  ASSERT_LT(early["items"].size(), at_most) << "the study finished before the kill";

  start_server();
  Api again = api();
  auto [study, final] = wait_for_state(again, url, 120s);
  ASSERT_TRUE(final) << study.dump();
  EXPECT_EQ(study["state"], "succeeded") << study.dump();
  EXPECT_EQ(study["attempts"], 2) << study.dump();
  Json all = again.get(url + "/evaluations").json();
  Json& items = all["items"];
  ASSERT_TRUE(items.is_array());
  EXPECT_EQ(study["evaluations"], items.size());
  EXPECT_LE(items.size(), at_most);
  for (std::size_t i = 0; i < items.size(); ++i) EXPECT_EQ(items[i]["index"], i);
  // The evaluations recorded before the kill are kept as they were (replayed
  // from the store, not recomputed: even their wall times are the same).
  ASSERT_GE(items.size(), early["items"].size());
  for (std::size_t i = 0; i < early["items"].size(); ++i) {
    EXPECT_EQ(items[i], early["items"][i]) << "evaluation " << i;
  }
  // The result counts them as replayed (answered from the store).
  ASSERT_TRUE(study["result"].is_object()) << study.dump();
  EXPECT_GE(study["result"]["replayed"].get<std::size_t>(), early["items"].size())
      << study["result"].dump();
  EXPECT_EQ(study["result"]["discarded"], 0) << study["result"].dump();
  // And the whole sequence is the one an uninterrupted run asks for, with the
  // same answer: the best point, the constraints' verdicts, the front.
  const fs::path file = write("study.json", doc.dump());
  const CliRun cli = run_cli({"study", "--output-json", (dir_ / "cli.json").string(),
                              file.string()});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  Json expected = Json::parse(read_file(dir_ / "cli.json"));
  ASSERT_EQ(expected["evaluation_records"].size(), items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    EXPECT_EQ(items[i]["coefficients"], expected["evaluation_records"][i]["coefficients"])
        << "evaluation " << i;
    EXPECT_EQ(items[i]["phase"], expected["evaluation_records"][i]["phase"]) << "evaluation " << i;
    EXPECT_EQ(items[i]["feasible"], expected["evaluation_records"][i]["feasible"]) << "evaluation " << i;
    EXPECT_EQ(items[i]["constraint_violations"], expected["evaluation_records"][i]["constraint_violations"])
        << "evaluation " << i;
  }
  EXPECT_EQ(study["result"]["best"]["coefficients"], expected["best"]["coefficients"]);
  EXPECT_EQ(study["result"]["pareto"], expected["pareto"]);
  EXPECT_EQ(study["result"]["sensitivity"], expected["sensitivity"]);
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, DurableStudies,
    ::testing::Values(StudyKind{"one_run", "{}", 16, 3},
                      StudyKind{"constrained",
                                R"({"optimizer": {"algorithm": "COBYLA", "maxeval": 16},
                                    "constraints": [{"metric": "max_num_updates", "at_most": 14}]})",
                                16, 3},
                      StudyKind{"pareto",
                                R"({"optimizer": {"algorithm": "SBPLX", "maxeval": 6},
                                    "pareto": {"objectives": ["first_error_mean_m", "mean_energy_J"],
                                               "divisions": 2}})",
                                18, 8},  // in the second weight's run
                      StudyKind{"sensitivity",
                                R"({"sensitivity": {"method": "morris", "trajectories": 6}})", 18, 5}),
    [](const ::testing::TestParamInfo<StudyKind>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace floatarm::apitest
