#pragma once
// The multi-process tests' fixture: a `floatarm serve --workers 0` front end
// (ServerProcess) and `floatarm worker` processes (WorkerProcess) on one
// store, a PostgreSQL database of the test's own on the shared throwaway
// server (tests/support/postgres_server.hpp) or a SQLite file, and the reads
// the tests check a finished sweep with. Every process a test starts is
// stopped in TearDown (SIGTERM, a clean exit expected) or killed by its
// destructor, whatever happened.

#include <algorithm>
#include <set>
#include <sstream>

#include "api_fixture.hpp"
#include "postgres_server.hpp"
#include "sweep_results.hpp"
#include "worker_process.hpp"

namespace floatarm::apitest {

// The points one worker thread claims at once while a sweep has many queued
// (floatarm worker --claim-batch, default 16): what a killed or stopped worker
// of one thread can hold.
inline constexpr std::size_t kClaimBatch = 16;


using floatarm::testing::PostgresServer;
using floatarm::testing::TestDatabase;

// 5 mass ratios x 20 x 20 targets = 2000 points of about 2.5 ms of CPU each
// in a release build (10 s of movement with one servo): 5 s of CPU in all,
// a few seconds of wall time on 2 cores.
inline Json scale_sweep() {
  Json doc;
  doc["base"]["movement_time_s"] = 10;
  doc["base"]["servoing"]["max_servos"] = 1;
  doc["axes"]["mass_ratios"] = {3, 5, 10, 25, 50};
  doc["axes"]["targets"] = {{"x_m", {{"from", -2}, {"to", 1.8}, {"step", 0.2}}},
                            {"y_m", {{"from", -2}, {"to", 1.8}, {"step", 0.2}}}};
  return doc;
}
constexpr int kScalePoints = 2000;

// The first mass ratio of scale_sweep() only: 400 points.
inline Json small_sweep() {
  Json doc = scale_sweep();
  doc["axes"]["mass_ratios"] = {3};
  return doc;
}
constexpr int kSmallPoints = 400;

// What a finished sweep's results say, point by point.
struct FinishedSweep {
  std::vector<Json> items;       // in index order
  std::vector<int> attempts;     // by index
  std::vector<std::string> workers;  // by index
};

// The results of a finished sweep of `total` points: each index 0..total-1
// exactly once, in order, all succeeded.
inline FinishedSweep read_finished(Api& http, const std::string& url, int total) {
  FinishedSweep out;
  out.items = all_results(http, url, total);
  EXPECT_EQ(out.items.size(), static_cast<std::size_t>(total));
  out.attempts.assign(static_cast<std::size_t>(total), 0);
  out.workers.assign(static_cast<std::size_t>(total), "");
  std::set<int> seen;
  int not_succeeded = 0;
  for (std::size_t i = 0; i < out.items.size(); ++i) {
    const Json& item = out.items[i];
    const int index = item.at("index").get<int>();
    EXPECT_EQ(index, static_cast<int>(i)) << "results in index order";
    EXPECT_TRUE(seen.insert(index).second) << "index " << index << " twice";
    if (item.at("state") != "succeeded" && ++not_succeeded <= 5) ADD_FAILURE() << item.dump();
    if (index < 0 || index >= total) continue;
    out.attempts[static_cast<std::size_t>(index)] = item.at("attempts").get<int>();
    if (item.at("worker").is_string()) out.workers[static_cast<std::size_t>(index)] = item["worker"];
  }
  EXPECT_EQ(not_succeeded, 0);
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(total));
  return out;
}

// A point's result without its wall time (the one value that differs between runs).
inline Json physics_of(const Json& item) {
  Json result = item.at("result");
  if (result.is_object()) result.erase("wall_time_s");
  return result;
}

inline std::string sql_quoted(const std::string& text) {
  std::string q = "'";
  for (const char c : text) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

inline std::set<int> parse_index_list(const std::string& text) {
  std::set<int> out;
  std::stringstream in(text);
  std::string piece;
  while (std::getline(in, piece, ',')) {
    if (!piece.empty()) out.insert(std::stoi(piece));
  }
  return out;
}

inline long long id_from_url(const std::string& url) { return std::stoll(url.substr(url.rfind('/') + 1)); }

class ScaleTest : public ApiTest {
 protected:
  void TearDown() override {
    for (auto& worker : workers_) {
      if (!worker->alive()) continue;
      const int status = worker->stop();
      EXPECT_TRUE(ServerProcess::exited_with(status, 0))
          << "worker " << worker->name() << " did not stop cleanly: "
          << ServerProcess::describe_status(status) << "; stderr: " << worker->stderr_text();
    }
    for (auto& server : servers_) {
      if (!server->alive()) continue;
      const int status = server->stop();
      EXPECT_TRUE(ServerProcess::exited_with(status, 0))
          << "a server did not stop cleanly: " << ServerProcess::describe_status(status)
          << "; stderr: " << server->stderr_text();
    }
    workers_.clear();
    servers_.clear();
    ApiTest::TearDown();
  }

  // `floatarm serve --db db --workers N --lease-s S`, started.
  ServerProcess& start_front(const std::string& db, int workers = 0, std::string lease_s = "1",
                             std::vector<std::string> extra = {}) {
    ServerOptions options = ServerOptions::with(std::move(extra), workers);
    options.lease_s = std::move(lease_s);
    options.log_dir = dir_.path();
    servers_.push_back(std::make_unique<ServerProcess>(kCli, db, options));
    servers_.back()->start();
    return *servers_.back();
  }

  // `floatarm worker --db db --threads N --lease-s S`, started (its id read).
  WorkerProcess& start_worker(const std::string& db, WorkerOptions options = {}) {
    const std::string name = "worker" + std::to_string(workers_.size() + 1);
    workers_.push_back(std::make_unique<WorkerProcess>(kCli, db, dir_.path(), name, options));
    workers_.back()->start();
    return *workers_.back();
  }

  // The same, launched only: wait_ready() on it later, so several start at once.
  WorkerProcess& launch_worker(const std::string& db, WorkerOptions options = {}) {
    const std::string name = "worker" + std::to_string(workers_.size() + 1);
    workers_.push_back(std::make_unique<WorkerProcess>(kCli, db, dir_.path(), name, options));
    workers_.back()->launch();
    return *workers_.back();
  }

  // POSTs the sweep and returns its url (fatal on refusal: check with HasFatalFailure).
  std::string submit_sweep(Api& http, const Json& doc, int expected_total) {
    const Json accepted = submit(http, "/api/v1/sweeps", doc.dump());
    EXPECT_TRUE(accepted.contains("id")) << accepted.dump();
    if (!accepted.contains("id")) return "";
    EXPECT_EQ(accepted["total_points"], expected_total);
    return url_of("sweeps", accepted["id"]);
  }

  // POSTs the study and waits until it has recorded `evaluations`; its url
  // (empty on a failure, which is recorded: check HasFatalFailure).
  std::string submit_study_until(Api& http, const Json& doc, std::size_t evaluations) {
    const Json accepted = submit(http, "/api/v1/studies", doc.dump());
    EXPECT_TRUE(accepted.contains("id")) << accepted.dump();
    if (!accepted.contains("id")) return "";
    const std::string url = url_of("studies", accepted["id"]);
    auto [some, started] = poll_until(
        [&] { return http.get(url + "/evaluations").json(); },
        [&](const Json& p) { return p["items"].is_array() && p["items"].size() >= evaluations; }, 60s, 5ms);
    EXPECT_TRUE(started) << some.dump();
    return started ? url : "";
  }

  // The study's evaluations (`items`) and best point are those of the same
  // document run once, uninterrupted, by `floatarm study` in this process.
  void expect_an_uninterrupted_runs(const Json& doc, const Json& study, const Json& items) {
    const fs::path file = write("study.json", doc.dump());
    const CliRun cli = run_cli({"study", "--output-json", (dir_ / "cli.json").string(), file.string()});
    ASSERT_EQ(cli.exit_code, 0) << cli.err;
    const Json expected = Json::parse(read_file(dir_ / "cli.json"));
    // Where the two first differ says what diverged (the coefficients asked, or a grid's value).
    const Json& records = expected["evaluation_records"];
    for (std::size_t i = 0; i < std::min(items.size(), records.size()); ++i) {
      ASSERT_EQ(items[i]["coefficients"], records[i]["coefficients"]) << "evaluation " << i;
      ASSERT_EQ(items[i]["objective"], records[i]["objective"]["value"])
          << "evaluation " << i << ": " << items[i].dump() << "\nuninterrupted: " << records[i].dump();
    }
    ASSERT_EQ(records.size(), items.size());
    if (study.contains("result") && study["result"].is_object()) {  // the answer, whatever the kind
      EXPECT_EQ(study["result"]["best"]["coefficients"], expected["best"]["coefficients"]);  // not its wall time
      EXPECT_EQ(study["result"]["best"]["objective"], expected["best"]["objective"]);
      EXPECT_EQ(study["result"]["pareto"], expected["pareto"]);
    }
    if (doc.contains("pareto")) return;  // a scan's best so far is per weight; its answer is the knee
    ASSERT_TRUE(study["best"].is_object()) << study.dump();
    EXPECT_EQ(study["best"]["coefficients"], expected["best"]["coefficients"]) << study["best"].dump();
    EXPECT_EQ(study["best"]["objective"]["value"], expected["best"]["objective"]["value"]) << study["best"].dump();
  }

  // GET url until `done` points of it are done; returns the sweep.
  Json wait_until_done(Api& http, const std::string& url, int done, std::chrono::milliseconds timeout = 60s) {
    auto [sweep, reached] = poll_until(
        [&] {
          const Reply r = http.get(url);
          return r.status == 200 && r.is_json() ? r.json() : Json::object();
        },
        [&](const Json& s) { return s.contains("counts") && done_of(s) >= done; }, timeout, 5ms);
    EXPECT_TRUE(reached) << "fewer than " << done << " points done: " << sweep.dump();
    return sweep;
  }

  // Which processes ran the points: a count of points per process id.
  std::map<std::string, int> points_per_process(const FinishedSweep& finished) const {
    std::map<std::string, int> out;
    for (const std::string& worker : finished.workers) {
      bool known = false;
      for (const auto& w : workers_) {
        if (w->owns(worker)) {
          ++out[w->id()];
          known = true;
        }
      }
      if (!known) ++out["(not a worker process: " + worker + ")"];
    }
    return out;
  }

  // Stops `worker` (SIGSTOP) at a moment it holds a point, without a race:
  // stopped, the points it holds are read (`held_now`, from the store); if
  // none, it is resumed and stopped again a few milliseconds later. Returns
  // the points it holds with the worker still stopped; empty (and resumed)
  // when no stop in 20 s found one.
  std::set<int> pause_while_holding(WorkerProcess& worker, const std::function<std::set<int>()>& held_now) {
    const auto deadline = Clock::now() + 20s;
    while (Clock::now() < deadline) {
      if (!worker.pause()) {
        ADD_FAILURE() << "worker " << worker.name() << " did not stop; stderr: " << worker.stderr_text();
        return {};
      }
      // A statement the worker sent just before the stop may still be running
      // in the database server: a short wait lets it commit before the read.
      std::this_thread::sleep_for(20ms);
      std::set<int> held = held_now();
      if (!held.empty()) return held;
      worker.resume();
      std::this_thread::sleep_for(3ms);
    }
    ADD_FAILURE() << "worker " << worker.name() << " held no point at any stop in 20 s";
    return {};
  }

  std::vector<std::unique_ptr<ServerProcess>> servers_;
  std::vector<std::unique_ptr<WorkerProcess>> workers_;
};

// With a database of the test's own on the shared PostgreSQL server (skipped
// without one, failed when FLOATARM_REQUIRE_POSTGRES=1), or on a server of the
// test's own (use_own_server) when the test crashes it.
class PostgresScaleTest : public ScaleTest {
 protected:
  void SetUp() override {
    FLOATARM_POSTGRES_OR_SKIP(pg_);
    database_ = std::make_unique<TestDatabase>(*pg_, floatarm::testing::current_test_hint());
    server_of_store_ = pg_;
    database_name_ = database_->name();
    uri_ = database_->uri();
  }
  // The processes first: they end while their database is still there.
  void TearDown() override {
    ScaleTest::TearDown();
    more_databases_.clear();
    database_.reset();
    own_pg_.reset();
  }

  // Another database on the shared server (dropped after the processes end).
  std::string another_database_uri(const std::string& hint) {
    more_databases_.push_back(std::make_unique<TestDatabase>(*pg_, hint));
    return more_databases_.back()->uri();
  }

  // A PostgreSQL server of this test's own (it may crash and restart it) with
  // a database on it, which uri_ and the reads below then name.
  void use_own_server() {
    own_pg_ = std::make_unique<PostgresServer>();
    database_name_ = own_pg_->create_database(floatarm::testing::current_test_hint());
    server_of_store_ = own_pg_.get();
    uri_ = own_pg_->uri(database_name_);
  }

  std::string query(const std::string& sql) const { return server_of_store_->query_value(database_name_, sql); }

  // Points of the sweep `sweep_id` that the database says are running under
  // one of `worker`'s threads, read on a connection of its own.
  std::set<int> running_under(long long sweep_id, const WorkerProcess& worker) const {
    return parse_index_list(
        query("SELECT COALESCE(string_agg(point_index::text, ',' ORDER BY point_index), '') "
              "FROM sweep_points WHERE sweep_id = " +
              std::to_string(sweep_id) + " AND state = 'running' AND starts_with(worker, " +
              sql_quoted(worker.id() + "#") + ")"));
  }

  // "state attempts worker" of one point, read from the database.
  std::string point_row(long long sweep_id, int index) const {
    return query("SELECT state || ' ' || attempts || ' ' || worker FROM sweep_points WHERE sweep_id = " +
                 std::to_string(sweep_id) + " AND point_index = " + std::to_string(index));
  }

  int succeeded_in_database(long long sweep_id) const {
    return std::stoi(query("SELECT COUNT(*) FROM sweep_points WHERE sweep_id = " + std::to_string(sweep_id) +
                           " AND state = 'succeeded'"));
  }

  using ScaleTest::pause_while_holding;
  // ... with the points it holds read from the database.
  std::set<int> pause_while_holding(WorkerProcess& worker, long long sweep_id) {
    return pause_while_holding(worker, [&] { return running_under(sweep_id, worker); });
  }

  PostgresServer* pg_ = nullptr;  // the shared server
  std::unique_ptr<TestDatabase> database_;
  std::vector<std::unique_ptr<TestDatabase>> more_databases_;
  std::unique_ptr<PostgresServer> own_pg_;
  PostgresServer* server_of_store_ = nullptr;
  std::string database_name_;
  std::string uri_;
};

}  // namespace floatarm::apitest
