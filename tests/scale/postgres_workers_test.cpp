// Several `floatarm worker` processes and a `floatarm serve --workers 0` front
// end on one PostgreSQL database: every point of a 2000-point sweep runs
// exactly once and gives the results of one process; a worker killed (-9) or
// stopped (SIGSTOP) past its lease has its point redone once and its late
// result refused; the front end killed, or the database crashed and
// restarted, loses and duplicates nothing; a study whose worker is killed is
// resumed by another with the evaluations of an uninterrupted run.

#include <cstdio>
#include <cstring>

#include "scale_fixture.hpp"

namespace floatarm::apitest {
namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Timings for the report: on stdout (run the program to see them) and as test properties.
void report_timing(const char* what, double seconds) {
  std::printf("[   timing ] %s: %.2f s\n", what, seconds);
  ::testing::Test::RecordProperty(what, std::to_string(seconds));
}

// At most `limit` failures of one kind are printed.
class FailureBudget {
 public:
  explicit FailureBudget(int limit) : left_(limit) {}
  bool take() { return left_-- > 0; }

 private:
  int left_;
};

TEST_F(PostgresScaleTest, FourWorkerProcessesRunEveryPointOnceWithTheResultsOfOneProcess) {
  ServerProcess& front = start_front(uri_);
  for (int i = 0; i < 4; ++i) start_worker(uri_);
  Api http = front.api();
  const Json doc = scale_sweep();

  const auto t0 = Clock::now();
  const std::string url = submit_sweep(http, doc, kScalePoints);
  ASSERT_FALSE(url.empty());
  auto [sweep, final] = wait_for_state(http, url, 120s);
  ASSERT_TRUE(final) << sweep.dump();
  report_timing("four worker processes, 2000 points", seconds_since(t0));
  EXPECT_EQ(sweep["state"], "succeeded") << sweep.dump();
  EXPECT_EQ(count_of(sweep, "succeeded"), kScalePoints) << sweep.dump();
  EXPECT_EQ(counted_of(sweep), kScalePoints) << sweep.dump();

  const FinishedSweep many = read_finished(http, url, kScalePoints);
  FailureBudget budget(5);
  int retried = 0;
  for (int i = 0; i < kScalePoints; ++i) {
    if (many.attempts[static_cast<std::size_t>(i)] == 1) continue;
    ++retried;
    if (budget.take()) ADD_FAILURE() << "point " << i << ": " << many.items[static_cast<std::size_t>(i)].dump();
  }
  EXPECT_EQ(retried, 0) << "points claimed more than once";
  const std::map<std::string, int> per_process = points_per_process(many);
  EXPECT_GE(per_process.size(), 2u) << "one process did every point";
  for (const auto& [process, points] : per_process) {
    EXPECT_EQ(process.rfind("(not", 0), std::string::npos) << process << ": " << points << " points";
    std::printf("[   points ] %s: %d\n", process.c_str(), points);
  }

  // GET /workers lists the four worker processes and the front end, running.
  const Json listed = http.get("/api/v1/workers").json();
  EXPECT_EQ(listed["backend"], "postgresql") << listed.dump();
  int running_workers = 0;
  for (const Json& item : listed["items"]) {
    if (item["role"] == "worker" && item["status"] == "running") ++running_workers;
  }
  EXPECT_EQ(running_workers, 4) << listed.dump();

  // The same sweep in one process (serve --workers 1) on a second database:
  // the physics is deterministic, so each point's result is the same.
  ServerProcess& single = start_front(another_database_uri("single"), 1);
  Api one = single.api();
  const auto t1 = Clock::now();
  const std::string single_url = submit_sweep(one, doc, kScalePoints);
  ASSERT_FALSE(single_url.empty());
  auto [alone, alone_final] = wait_for_state(one, single_url, 120s);
  ASSERT_TRUE(alone_final) << alone.dump();
  report_timing("one process, 2000 points", seconds_since(t1));
  EXPECT_EQ(alone["state"], "succeeded") << alone.dump();
  const FinishedSweep reference = read_finished(one, single_url, kScalePoints);
  ASSERT_EQ(reference.items.size(), many.items.size());
  FailureBudget mismatches(5);
  int different = 0;
  for (std::size_t i = 0; i < many.items.size(); ++i) {
    const Json a = physics_of(many.items[i]);
    const Json b = physics_of(reference.items[i]);
    EXPECT_TRUE(a.is_object()) << many.items[i].dump();
    if (a == b) continue;
    ++different;
    if (mismatches.take()) ADD_FAILURE() << "point " << i << ": four processes " << a << ", one " << b;
  }
  EXPECT_EQ(different, 0);
}

TEST_F(PostgresScaleTest, AWorkerKilledWhileItHoldsAPointHasItRedoneOnceAfterItsLease) {
  ServerProcess& front = start_front(uri_);
  for (int i = 0; i < 4; ++i) start_worker(uri_);
  Api http = front.api();
  const std::string url = submit_sweep(http, scale_sweep(), kScalePoints);
  ASSERT_FALSE(url.empty());
  const long long id = id_from_url(url);
  const Json before = wait_until_done(http, url, kScalePoints / 20);
  ASSERT_FALSE(HasFailure());

  WorkerProcess& victim = *workers_[1];
  const std::set<int> held = pause_while_holding(victim, id);
  ASSERT_FALSE(held.empty());
  EXPECT_LE(held.size(), kClaimBatch) << "a worker of one thread holds one batch of points at a time";
  // GET /workers says so too.
  const Json listed_stopped = http.get("/api/v1/workers").json();
  bool listed_holding = false;
  for (const Json& item : listed_stopped["items"]) {
    if (item["id"] == victim.id()) listed_holding = item["holds"]["points"] == static_cast<int>(held.size());
  }
  EXPECT_TRUE(listed_holding) << victim.id() << " holding " << held.size() << ": " << listed_stopped.dump();
  victim.kill9();
  const auto killed_at = Clock::now();
  // Read again once nothing of it can commit: what the database will take back.
  std::this_thread::sleep_for(100ms);
  const std::set<int> held_at_kill = running_under(id, victim);
  EXPECT_EQ(held_at_kill, held) << "the points read while it was stopped are the ones it held at the kill";
  const Json at_kill = http.get(url).json();
  ASSERT_LT(done_of(at_kill), kScalePoints) << "the sweep finished before the kill: make it larger";

  // The front end lists it as silent once its heartbeat is a lease old.
  auto [listed, silent] = poll_until(
      [&] { return http.get("/api/v1/workers").json(); },
      [&](const Json& l) {
        for (const Json& item : l["items"]) {
          if (item["id"] == victim.id()) return item["status"] == "silent";
        }
        return false;
      },
      10s, 50ms);
  EXPECT_TRUE(silent) << listed.dump();

  // Its point comes back after the lease and is redone once by another.
  const int point = *held.begin();
  auto [row, redone] = poll_until([&] { return point_row(id, point); },
                                  [](const std::string& r) { return r.rfind("succeeded ", 0) == 0; }, 30s, 10ms);
  EXPECT_TRUE(redone) << row;
  report_timing("kill -9 to the point redone (lease 1 s)", seconds_since(killed_at));

  auto [sweep, final] = wait_for_state(http, url, 120s);
  ASSERT_TRUE(final) << sweep.dump();
  EXPECT_EQ(sweep["state"], "succeeded") << sweep.dump();
  EXPECT_EQ(count_of(sweep, "succeeded"), kScalePoints) << sweep.dump();
  EXPECT_EQ(counted_of(sweep), kScalePoints) << sweep.dump();
  const FinishedSweep finished = read_finished(http, url, kScalePoints);
  FailureBudget budget(5);
  for (int i = 0; i < kScalePoints; ++i) {
    const int expected = held_at_kill.count(i) != 0 ? 2 : 1;
    const std::size_t k = static_cast<std::size_t>(i);
    if (finished.attempts[k] != expected && budget.take()) {
      ADD_FAILURE() << "point " << i << " (expected " << expected << " attempts): " << finished.items[k].dump();
    }
    if (held_at_kill.count(i) != 0) {
      EXPECT_FALSE(victim.owns(finished.workers[k])) << "redone by another worker: " << finished.items[k].dump();
    }
  }
}

TEST_F(PostgresScaleTest, AWorkerStoppedPastItsLeaseHasItsLateResultRefused) {
  ServerProcess& front = start_front(uri_);
  for (int i = 0; i < 4; ++i) start_worker(uri_);
  Api http = front.api();
  const std::string url = submit_sweep(http, scale_sweep(), kScalePoints);
  ASSERT_FALSE(url.empty());
  const long long id = id_from_url(url);
  wait_until_done(http, url, kScalePoints / 20);
  ASSERT_FALSE(HasFailure());

  WorkerProcess& sleeper = *workers_[2];
  const std::set<int> held = pause_while_holding(sleeper, id);
  ASSERT_FALSE(held.empty());
  ASSERT_LE(held.size(), kClaimBatch) << "a worker of one thread holds one batch of points at a time";
  const auto stopped_at = Clock::now();
  const int point = *held.begin();
  const std::string owned = "starts_with(worker, " + sql_quoted(sleeper.id() + "#") + ")";

  // The others take the point back once its lease passed and redo it.
  auto [row, redone] = poll_until([&] { return point_row(id, point); },
                                  [](const std::string& r) { return r.rfind("succeeded 2 ", 0) == 0; }, 30s, 10ms);
  ASSERT_TRUE(redone) << "point " << point << ": " << row;
  report_timing("SIGSTOP to the point redone by another (lease 1 s)", seconds_since(stopped_at));
  const std::string replacement = row.substr(std::strlen("succeeded 2 "));
  EXPECT_FALSE(sleeper.owns(replacement)) << row;
  std::this_thread::sleep_until(stopped_at + 3s);
  // On an idle machine the three others may finish the sweep meanwhile: the
  // late result must be refused all the same, but there is nothing more to claim.
  const bool finished_meanwhile = done_of(http.get(url).json()) == kScalePoints;
  if (finished_meanwhile) std::printf("[     note ] the sweep finished while the worker was stopped\n");

  // SIGCONT: it finishes its run (or sees the lease lost) and its result is
  // refused; then it goes on. Its heartbeat comes back ("silent" becomes
  // "running" in GET /workers), and its next claim comes after the late
  // finish (one thread), so a point claimed after the resume means the late
  // finish was tried.
  const int claimed_before = std::stoi(query("SELECT COUNT(*) FROM sweep_points WHERE sweep_id = " +
                                             std::to_string(id) + " AND " + owned));
  const auto resumed_at = Clock::now();
  sleeper.resume();
  auto [listed, beating] = poll_until(
      [&] { return http.get("/api/v1/workers").json(); },
      [&](const Json& l) {
        for (const Json& item : l["items"]) {
          if (item["id"] == sleeper.id()) return item["status"] == "running";
        }
        return false;
      },
      10s, 20ms);
  EXPECT_TRUE(beating) << "the resumed worker's heartbeat did not come back: " << listed.dump();
  if (finished_meanwhile) {
    std::this_thread::sleep_for(1s);  // time for the late result to arrive
  } else {
    auto [claimed_after, went_on] = poll_until(
        [&] {
          return std::stoi(query("SELECT COUNT(*) FROM sweep_points WHERE sweep_id = " + std::to_string(id) +
                                 " AND " + owned));
        },
        [&](int n) { return n > claimed_before; }, 20s, 10ms);
    EXPECT_TRUE(went_on) << "the resumed worker claimed nothing more; stderr: " << sleeper.stderr_text();
    report_timing("SIGCONT to the resumed worker's next claim", seconds_since(resumed_at));
  }
  EXPECT_EQ(point_row(id, point), row) << "the late result changed the point";

  auto [sweep, final] = wait_for_state(http, url, 120s);
  ASSERT_TRUE(final) << sweep.dump();
  EXPECT_EQ(sweep["state"], "succeeded") << sweep.dump();
  EXPECT_EQ(count_of(sweep, "succeeded"), kScalePoints) << sweep.dump();
  EXPECT_EQ(counted_of(sweep), kScalePoints) << "counts stay consistent: " << sweep.dump();
  const FinishedSweep finished = read_finished(http, url, kScalePoints);
  const std::size_t p = static_cast<std::size_t>(point);
  EXPECT_EQ(finished.attempts[p], 2) << finished.items[p].dump();
  EXPECT_EQ(finished.workers[p], replacement) << finished.items[p].dump();
  FailureBudget budget(5);
  for (int i = 0; i < kScalePoints; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    // Every point of its batch was taken back and redone; the rest ran once.
    const int expected = held.count(i) != 0 ? 2 : 1;
    if (finished.attempts[k] != expected && budget.take()) ADD_FAILURE() << finished.items[k].dump();
  }
  EXPECT_TRUE(sleeper.alive()) << "the resumed worker went on; stderr: " << sleeper.stderr_text();
}

TEST_F(PostgresScaleTest, TheFrontEndKilledLeavesTheWorkersRunningAndARestartSeesTheEnd) {
  ServerProcess& front = start_front(uri_);
  for (int i = 0; i < 3; ++i) start_worker(uri_);
  Api http = front.api();
  const std::string url = submit_sweep(http, scale_sweep(), kScalePoints);
  ASSERT_FALSE(url.empty());
  const long long id = id_from_url(url);
  wait_until_done(http, url, kScalePoints / 10);
  ASSERT_FALSE(HasFailure());

  front.kill9();
  const int at_kill = succeeded_in_database(id);
  ASSERT_LT(at_kill, kScalePoints) << "the sweep finished before the kill";
  // The workers go on without it.
  auto [later, going_on] = poll_until([&] { return succeeded_in_database(id); },
                                      [&](int n) { return n >= std::min(at_kill + 100, kScalePoints); }, 30s, 20ms);
  EXPECT_TRUE(going_on) << at_kill << " succeeded at the kill, " << later << " since";

  front.start();  // a new front end on the same database
  Api again = front.api();
  auto [sweep, final] = wait_for_state(again, url, 120s);
  ASSERT_TRUE(final) << sweep.dump();
  EXPECT_EQ(sweep["state"], "succeeded") << sweep.dump();
  EXPECT_EQ(count_of(sweep, "succeeded"), kScalePoints) << sweep.dump();
  EXPECT_EQ(counted_of(sweep), kScalePoints) << sweep.dump();
  const FinishedSweep finished = read_finished(again, url, kScalePoints);
  FailureBudget budget(5);
  for (int i = 0; i < kScalePoints; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (finished.attempts[k] != 1 && budget.take()) ADD_FAILURE() << "the front end held nothing: " << finished.items[k].dump();
  }
  for (const auto& [process, points] : points_per_process(finished)) {
    EXPECT_EQ(process.rfind("(not", 0), std::string::npos) << process << ": " << points << " points";
  }
}

TEST_F(PostgresScaleTest, TheDatabaseCrashedAndRestartedMidSweepLosesAndDuplicatesNothing) {
  ASSERT_NO_THROW(use_own_server());
  ServerProcess& front = start_front(uri_);
  constexpr int kWorkers = 3;
  for (int i = 0; i < kWorkers; ++i) start_worker(uri_);
  Api http = front.api();
  const std::string url = submit_sweep(http, scale_sweep(), kScalePoints);
  ASSERT_FALSE(url.empty());
  const long long id = id_from_url(url);
  wait_until_done(http, url, kScalePoints / 10);
  ASSERT_FALSE(HasFailure());

  own_pg_->crash();  // pg_ctl stop -m immediate
  const auto crashed_at = Clock::now();
  std::this_thread::sleep_for(3s);
  own_pg_->restart();
  const auto restarted_at = Clock::now();
  report_timing("database away (crash to restarted)", std::chrono::duration<double>(restarted_at - crashed_at).count());
  const int at_restart = succeeded_in_database(id);
  ASSERT_LT(at_restart, kScalePoints) << "the sweep finished before the crash";

  // The workers reconnect by themselves (back-off up to 5 s) and go on.
  auto [later, reconnected] = poll_until([&] { return succeeded_in_database(id); },
                                         [&](int n) { return n > at_restart; }, 30s, 20ms);
  EXPECT_TRUE(reconnected) << "no point finished in 30 s after the restart";
  report_timing("restart to the first point finished after it", seconds_since(restarted_at));

  // And so does the front end.
  auto [sweep, final] = wait_for_state(http, url, 120s);
  ASSERT_TRUE(final) << sweep.dump() << "; front end stderr: " << front.stderr_text();
  report_timing("restart to the sweep finished", seconds_since(restarted_at));
  EXPECT_EQ(sweep["state"], "succeeded") << sweep.dump();
  EXPECT_EQ(count_of(sweep, "succeeded"), kScalePoints) << sweep.dump();
  EXPECT_EQ(counted_of(sweep), kScalePoints) << sweep.dump();
  const FinishedSweep finished = read_finished(http, url, kScalePoints);
  int retried = 0;
  FailureBudget budget(5);
  for (int i = 0; i < kScalePoints; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (finished.attempts[k] == 2) ++retried;
    if ((finished.attempts[k] < 1 || finished.attempts[k] > 2) && budget.take()) ADD_FAILURE() << finished.items[k].dump();
  }
  // Only a point held at the crash can have had its lease pass: one batch per worker thread.
  EXPECT_LE(retried, kWorkers * static_cast<int>(kClaimBatch)) << "points claimed twice";
  std::printf("[   points ] redone after the outage: %d\n", retried);

  // Every worker process is back (heartbeats again).
  const Json listed = http.get("/api/v1/workers").json();
  int running_workers = 0;
  for (const Json& item : listed["items"]) {
    if (item["role"] == "worker" && item["status"] == "running") ++running_workers;
  }
  EXPECT_EQ(running_workers, kWorkers) << listed.dump();
}

// Lost connections and then the database away in the middle of a study (its
// grids spread over two worker processes): the driver retries instead of
// recording a failed evaluation, its lease passes during the outage, and the
// study resumed after the restart has the evaluations and the best point of
// an uninterrupted run.
TEST_F(PostgresScaleTest, AStudyOutlivesLostConnectionsAndADatabaseRestartWithTheEvaluationsOfAnUninterruptedRun) {
  ASSERT_NO_THROW(use_own_server());
  // Leases of 1 s pass during the outage and may pass during the cuts on a
  // loaded machine: attempts enough that none of that fails a unit.
  const std::vector<std::string> attempts = {"--max-attempts", "20"};
  ServerProcess& front = start_front(uri_, 0, "1", attempts);
  WorkerOptions options;
  options.extra_args = attempts;
  for (int i = 0; i < 2; ++i) start_worker(uri_, options);
  Api http = front.api();
  const Json doc = Json::parse(R"({
    "training": {
      "base": {"movement_time_s": 30, "servoing": {"max_servos": 0}},
      "axes": {"targets": [[1, 1], [-1, 2], [0.5, 1.5], [-0.5, 1], [1.2, 1.4], [-1.1, 1.6]]}
    },
    "coefficients": {"a0": {"lower": 40, "upper": 70}, "a1": {}},
    "optimizer": {"algorithm": "BOBYQA", "maxeval": 40}
  })");
  const std::string url = submit_study_until(http, doc, 3);
  ASSERT_FALSE(url.empty());

  // Every process's connections cut, mid-evaluation, while the database
  // stays up: the next statement of each fails once.
  int killed = 0;
  for (int cut = 0; cut < 6; ++cut) {
    killed += std::stoi(query(
        "SELECT COUNT(pg_terminate_backend(pid)) FROM pg_stat_activity "
        "WHERE datname = current_database() AND pid <> pg_backend_pid()"));
    std::this_thread::sleep_for(150ms);
  }
  EXPECT_GT(killed, 6) << "connections cut";
  own_pg_->crash();  // pg_ctl stop -m immediate, mid-evaluation
  std::this_thread::sleep_for(3s);  // three leases of 1 s pass meanwhile
  own_pg_->restart();
  const auto restarted_at = Clock::now();

  auto [study, final] = wait_for_state(http, url, 120s);
  ASSERT_TRUE(final) << study.dump();
  report_timing("restart to the study finished", seconds_since(restarted_at));
  EXPECT_EQ(study["state"], "succeeded") << study.dump();
  const Json all = http.get(url + "/evaluations").json();
  const Json& items = all["items"];
  ASSERT_TRUE(items.is_array()) << all.dump();
  for (std::size_t i = 0; i < items.size(); ++i) {
    EXPECT_EQ(items[i]["index"], i);
    EXPECT_EQ(items[i]["failed"], false) << "evaluation " << i << ": " << items[i].dump();
  }
  expect_an_uninterrupted_runs(doc, study, items);
}

// A study's driving worker killed with kill -9 after `kill_after`
// evaluations of at most `at_most`: another worker process takes it once the
// lease passed, replays what was recorded and ends as an uninterrupted run.
class PostgresStudyKill : public PostgresScaleTest {
 protected:
  void kill_the_driver_and_resume(const Json& doc, std::size_t at_most, std::size_t kill_after) {
    ServerProcess& front = start_front(uri_);
    WorkerProcess& first = start_worker(uri_);
    Api http = front.api();
    const std::string url = submit_study_until(http, doc, kill_after);
    ASSERT_FALSE(url.empty());
    const Json running = http.get(url).json();
    EXPECT_TRUE(running["worker"].is_string() && first.owns(running["worker"].get<std::string>()))
        << "the first worker drives the study: " << running.dump();
    first.kill9();
    const auto killed_at = Clock::now();
    std::this_thread::sleep_for(100ms);  // a last evaluation in flight commits, or not
    const Json early = http.get(url + "/evaluations").json();
    ASSERT_LT(early["items"].size(), at_most) << "the study finished before the kill";

    WorkerProcess& second = start_worker(uri_);
    auto [study, final] = wait_for_state(http, url, 120s);
    ASSERT_TRUE(final) << study.dump();
    report_timing("kill -9 to the study finished by another worker", seconds_since(killed_at));
    EXPECT_EQ(study["state"], "succeeded") << study.dump();
    EXPECT_EQ(study["attempts"], 2) << study.dump();
    EXPECT_TRUE(study["worker"].is_string() && second.owns(study["worker"].get<std::string>())) << study.dump();
    const Json all = http.get(url + "/evaluations").json();
    const Json& items = all["items"];
    ASSERT_TRUE(items.is_array()) << all.dump();
    EXPECT_EQ(study["evaluations"], items.size());
    for (std::size_t i = 0; i < items.size(); ++i) EXPECT_EQ(items[i]["index"], i);
    // What was recorded before the kill is kept as it was (replayed, not recomputed).
    ASSERT_GE(items.size(), early["items"].size());
    for (std::size_t i = 0; i < early["items"].size(); ++i) EXPECT_EQ(items[i], early["items"][i]) << "evaluation " << i;
    ASSERT_TRUE(study["result"].is_object()) << study.dump();
    EXPECT_GE(study["result"]["replayed"].get<std::size_t>(), early["items"].size()) << study["result"].dump();
    EXPECT_EQ(study["result"]["discarded"], 0) << study["result"].dump();

    // The same evaluations and the same answer as an uninterrupted run.
    expect_an_uninterrupted_runs(doc, study, items);
  }
};

// About 45 ms an evaluation: the kill comes after a few of the 24.
TEST_F(PostgresStudyKill, AStudyWhoseWorkerIsKilledIsResumedByAnotherWithTheSameEvaluations) {
  const Json doc = Json::parse(R"({
    "training": {
      "base": {"movement_time_s": 30, "servoing": {"max_servos": 0}},
      "axes": {"targets": [[1, 1], [-1, 2], [0.5, 1.5], [-0.5, 1]]}
    },
    "coefficients": {"a0": {"lower": 40, "upper": 70}, "a1": {}},
    "optimizer": {"algorithm": "BOBYQA", "maxeval": 24}
  })");
  kill_the_driver_and_resume(doc, 24, 3);
  if (HasFatalFailure()) return;
  const Json cli = Json::parse(read_file(dir_ / "cli.json"));
  EXPECT_TRUE(cli["best"].is_object());
}

// A Pareto scan (issue 14 §9) with constraints, killed in its second weight.
TEST_F(PostgresStudyKill, AParetoScanWhoseWorkerIsKilledEndsWithTheFrontOfAnUninterruptedOne) {
  const Json doc = Json::parse(R"({
    "training": {
      "base": {"movement_time_s": 30, "servoing": {"max_servos": 0}},
      "axes": {"targets": [[1, 1], [-1, 2], [0.5, 1.5], [-0.5, 1]]}
    },
    "coefficients": {"a0": {"lower": 40, "upper": 70}, "a1": {}},
    "optimizer": {"algorithm": "COBYLA", "maxeval": 8},
    "constraints": [{"metric": "max_num_updates", "at_most": 30}],
    "pareto": {"objectives": ["first_error_mean_m", "mean_energy_J"], "divisions": 2}
  })");
  kill_the_driver_and_resume(doc, 24, 10);
}

// The ids of every sweep, users' and studies' (GET /sweeps lists users'
// only): ids from 1, with gaps where an insert lost a race (PostgreSQL
// identities), up to the first run of 20 missing ones.
std::vector<long long> sweep_ids(Api& http) {
  std::vector<long long> ids;
  for (long long id = 1, missing = 0; missing < 20; ++id) {
    const Reply reply = http.get("/api/v1/sweeps/" + std::to_string(id));
    if (reply.status == 200) {
      ids.push_back(id);
      missing = 0;
    } else {
      ++missing;
    }
  }
  return ids;
}

// Issue 13 §4: one process drives the optimiser, every process runs the
// points of each grid it asks for (the study's sweeps), and a cancel through
// the front end stops the grid in flight within about a second everywhere.
TEST_F(PostgresScaleTest, AStudysGridsAreRunByEveryWorkerProcessAndItsCancelReachesThem) {
  ServerProcess& front = start_front(uri_);
  for (int i = 0; i < 3; ++i) start_worker(uri_);
  Api http = front.api();
  Json targets = Json::array();
  for (int i = 0; i < 24; ++i) targets.push_back({-1.2 + 0.1 * i, 1.2 + 0.03 * i});
  Json doc = {{"training", {{"base", {{"movement_time_s", 30}, {"servoing", {{"max_servos", 0}}}}},
                            {"axes", {{"targets", targets}}}}},
              {"coefficients", {{"a0", {{"lower", 40}, {"upper", 70}}}, {"a1", Json::object()}}},
              {"optimizer", {{"algorithm", "BOBYQA"}, {"maxeval", 6}}}};
  const Json accepted = submit(http, "/api/v1/studies", doc.dump());
  ASSERT_TRUE(accepted.contains("id")) << accepted.dump();
  const long long study_id = accepted["id"].get<long long>();
  auto [study, final] = wait_for_state(http, url_of("studies", accepted["id"]), 120s);
  ASSERT_TRUE(final) << study.dump();
  EXPECT_EQ(study["state"], "succeeded") << study.dump();

  // Its grids are sweeps of the study (not in the users' list), each point
  // run once, by several of the processes between them.
  EXPECT_EQ(http.get("/api/v1/sweeps").json()["total"], 0);
  std::map<std::string, int> per_process;
  int grids = 0;
  long long last_id = 0;
  for (const long long id : sweep_ids(http)) {
    const std::string url = "/api/v1/sweeps/" + std::to_string(id);
    const Json sweep = http.get(url).json();
    last_id = id;
    EXPECT_EQ(sweep["study"], study_id) << sweep.dump();
    EXPECT_EQ(sweep["state"], "succeeded") << sweep.dump();
    const FinishedSweep grid = read_finished(http, url, 24);
    for (int attempts : grid.attempts) EXPECT_EQ(attempts, 1) << "sweep " << id;
    for (const auto& [process, points] : points_per_process(grid)) per_process[process] += points;
    ++grids;
  }
  EXPECT_GE(grids, 6);
  EXPECT_GE(per_process.size(), 2u) << "one process ran every grid";
  for (const auto& [process, points] : per_process) {
    EXPECT_EQ(process.rfind("(not", 0), std::string::npos) << process << ": " << points << " points";
    std::printf("[   points ] %s: %d\n", process.c_str(), points);
  }

  // A longer study, cancelled while a grid is in flight.
  for (Json& t : targets) t[1] = t[1].get<double>() + 0.01;
  doc["optimizer"]["maxeval"] = 200;
  doc["training"]["axes"]["targets"] = Json::array();
  for (int k = 0; k < 10; ++k) {
    for (const Json& t : targets) doc["training"]["axes"]["targets"].push_back({t[0].get<double>() + 0.001 * k, t[1]});
  }
  const Json second = submit(http, "/api/v1/studies", doc.dump());
  ASSERT_TRUE(second.contains("id")) << second.dump();
  auto [later, appeared] = poll_until(
      [&] { return Json(sweep_ids(http)); },
      [&](const Json& ids) { return !ids.empty() && ids.back().get<long long>() > last_id; }, 60s, 5ms);
  ASSERT_TRUE(appeared) << "the second study's first grid never came";
  const std::string grid_url = "/api/v1/sweeps/" + std::to_string(later.back().get<long long>());
  const Json running = wait_until_done(http, grid_url, 10);
  ASSERT_EQ(running["state"], "running") << running.dump();
  const auto asked = Clock::now();
  ASSERT_EQ(http.post(url_of("studies", second["id"]) + "/cancel", "").status / 100, 2);
  auto [cancelled, ended] = poll_until(
      [&] { return http.get(grid_url).json(); },
      [](const Json& g) { return g["state"] == "cancelled"; }, 10s, 5ms);
  ASSERT_TRUE(ended) << cancelled.dump();
  report_timing("a study's cancel to its grid stopped in every process", seconds_since(asked));
  EXPECT_LT(seconds_since(asked), 1.5);
  EXPECT_EQ(cancelled["counts"]["running"], 0) << cancelled.dump();
  EXPECT_EQ(cancelled["counts"]["queued"], 0) << cancelled.dump();
  auto [stopped, stopped_final] = wait_for_state(http, url_of("studies", second["id"]), 10s);
  EXPECT_EQ(stopped["state"], "cancelled") << stopped.dump();
  for (const Json& evaluation : http.get(url_of("studies", second["id"]) + "/evaluations").json()["items"]) {
    EXPECT_EQ(evaluation["failed"], false) << "the cancel recorded as a failed evaluation: " << evaluation.dump();
  }
}

TEST_F(PostgresScaleTest, AFrontEndAndFourWorkersStartedAtOnceOnAnEmptyDatabaseAllComeUp) {
  // Each process migrates the empty database as it opens it: they race.
  std::vector<WorkerProcess*> launched;
  for (int i = 0; i < 4; ++i) launched.push_back(&launch_worker(uri_));
  ServerProcess& front = start_front(uri_);
  for (WorkerProcess* worker : launched) ASSERT_NO_THROW(worker->wait_ready());
  Api http = front.api();
  const std::string url = submit_sweep(http, small_sweep(), kSmallPoints);
  ASSERT_FALSE(url.empty());
  auto [sweep, final] = wait_for_state(http, url, 60s);
  ASSERT_TRUE(final) << sweep.dump();
  EXPECT_EQ(count_of(sweep, "succeeded"), kSmallPoints) << sweep.dump();
  const FinishedSweep finished = read_finished(http, url, kSmallPoints);
  for (int i = 0; i < kSmallPoints; ++i) {
    EXPECT_EQ(finished.attempts[static_cast<std::size_t>(i)], 1) << finished.items[static_cast<std::size_t>(i)].dump();
  }
  const Json listed = http.get("/api/v1/workers").json();
  int running_workers = 0;
  for (const Json& item : listed["items"]) {
    if (item["role"] == "worker" && item["status"] == "running") ++running_workers;
  }
  EXPECT_EQ(running_workers, 4) << listed.dump();
}

TEST_F(PostgresScaleTest, AWorkerStoppedWithSigtermGivesItsPointBackWithoutCountingTheAttempt) {
  ServerProcess& front = start_front(uri_);
  for (int i = 0; i < 3; ++i) start_worker(uri_);
  Api http = front.api();
  const std::string url = submit_sweep(http, scale_sweep(), kScalePoints);
  ASSERT_FALSE(url.empty());
  const long long id = id_from_url(url);
  wait_until_done(http, url, kScalePoints / 20);
  ASSERT_FALSE(HasFailure());

  WorkerProcess& leaving = *workers_[0];
  const std::set<int> held = pause_while_holding(leaving, id);
  ASSERT_FALSE(held.empty());
  ASSERT_LE(held.size(), kClaimBatch) << "a worker of one thread holds one batch of points at a time";
  const int point = *held.begin();
  const auto t0 = Clock::now();
  const int status = leaving.stop();  // SIGTERM, then SIGCONT
  EXPECT_TRUE(ServerProcess::exited_with(status, 0))
      << ServerProcess::describe_status(status) << "; stderr: " << leaving.stderr_text();
  report_timing("SIGTERM to the worker's exit", seconds_since(t0));
  EXPECT_LT(seconds_since(t0), 5.0);
  // It ran to its end or was given back at once (not after a lease) and
  // redone; either way its attempt counts once.
  auto [row, done] = poll_until([&] { return point_row(id, point); },
                                [](const std::string& r) { return r.rfind("succeeded ", 0) == 0; }, 30s, 10ms);
  EXPECT_EQ(row.rfind("succeeded 1 ", 0), 0u) << "point " << point << ": " << row;
  const Json listed = http.get("/api/v1/workers").json();
  for (const Json& item : listed["items"]) {
    if (item["id"] == leaving.id()) {
      EXPECT_EQ(item["status"], "stopped") << item.dump();
    }
  }

  auto [sweep, final] = wait_for_state(http, url, 120s);
  ASSERT_TRUE(final) << sweep.dump();
  EXPECT_EQ(count_of(sweep, "succeeded"), kScalePoints) << sweep.dump();
  EXPECT_EQ(counted_of(sweep), kScalePoints) << sweep.dump();
  const FinishedSweep finished = read_finished(http, url, kScalePoints);
  FailureBudget budget(5);
  for (int i = 0; i < kScalePoints; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (finished.attempts[k] != 1 && budget.take()) ADD_FAILURE() << finished.items[k].dump();
  }
}

}  // namespace
}  // namespace floatarm::apitest
