// Quick checks of the PostgreSQL backend against a real server, until the
// contract suite runs against every backend. Skipped unless
// FLOATARM_TEST_POSTGRES holds a libpq conninfo ("host=/tmp/pg port=55432
// user=postgres dbname=floatarm_test"). The tests share that database: each
// works on its own sweeps, ends the jobs it queues, and uses keys unique to
// the run, but the queue-limit test counts the whole queue, so run this
// program alone against its database.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "floatarm/server/store/store.hpp"
#include "migrations.hpp"
#include "postgres_server.hpp"

#ifdef FLOATARM_WITH_POSTGRESQL

namespace floatarm::server::store {
namespace {

// A database of this test process's own on the harness's shared server
// (tests/support/postgres_server.hpp: the one FLOATARM_TEST_POSTGRES names, as
// scripts/with-postgres.sh sets it, or a private one), so these tests never
// share a queue with another process's; "" when there is no server.
std::string configured_location() {
  static const std::string location = [] {
    floatarm::testing::PostgresServer* server = floatarm::testing::shared_postgres(nullptr);
    if (server == nullptr) return std::string();
    static floatarm::testing::TestDatabase database(*server, "smoke");
    return database.conninfo();
  }();
  return location;
}

// The schema this build migrates to: the numbering is shared with SQLite's
// (migrations.hpp here is the SQLite backend's).
const int kLatestSchemaVersion = latest_schema_version();

// Skipped without a server, or failed when FLOATARM_REQUIRE_POSTGRES=1.
#define SKIP_WITHOUT_POSTGRES()                                  \
  floatarm::testing::PostgresServer* smoke_server_ = nullptr;    \
  FLOATARM_POSTGRES_OR_SKIP(smoke_server_);                      \
  (void)smoke_server_

std::unique_ptr<Store> open(TimeMs lease_ms = 30000) {
  StoreOptions options;
  options.lease_ms = lease_ms;
  return open_store(configured_location(), options);
}

// Unique to this run, for keys and worker names.
std::string run_tag() {
  static const std::string tag = std::to_string(std::random_device{}()) + "-" +
                                 std::to_string(now_ms());
  return tag;
}

std::vector<NewPoint> points(std::size_t count) {
  std::vector<NewPoint> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    out[i].index = i;
    out[i].mass_ratio = 0.5 + static_cast<double>(i % 7);
    out[i].target_x_m = 0.1 * static_cast<double>(i % 3);
    out[i].target_y_m = 0.2;
    out[i].target_z_m = 0.0;
    out[i].schedule_index = static_cast<int>(i % 2) - 1;
  }
  return out;
}

PointOutcome succeeded(const PointRow& point) {
  PointOutcome outcome;
  outcome.index = point.index;
  outcome.attempt = point.attempts;
  outcome.state = State::Succeeded;
  outcome.result_json = "{\"i\":" + std::to_string(point.index) + ",\"q\":\"a\\\"b\"}";
  outcome.wall_time_s = 0.25;
  return outcome;
}

// Claims every queued job of the database and cancels it, so a test that
// claims "the oldest job" gets its own.
void drain_jobs(Store& store) {
  while (auto job = store.claim_job("drain")) {
    JobOutcome outcome;
    outcome.state = State::Failed;
    outcome.error = "drained by the smoke test";
    store.finish_job(job->id, claim_of(*job), outcome);
  }
}

TEST(PostgresSmoke, OpensMigratedAndSaysWhichBackend) {
  SKIP_WITHOUT_POSTGRES();
  // Several openers at once: one migrates under the advisory lock, the others
  // wait and find the schema current; opening again changes nothing.
  std::vector<std::thread> openers;
  std::atomic<int> at_latest{0};
  for (int i = 0; i < 4; ++i) {
    openers.emplace_back([&] {
      if (open()->schema_version() == kLatestSchemaVersion) ++at_latest;
    });
  }
  for (auto& opener : openers) opener.join();
  EXPECT_EQ(at_latest.load(), 4);
  auto store = open();
  EXPECT_EQ(store->schema_version(), kLatestSchemaVersion);
  EXPECT_EQ(store->backend(), "postgresql");
  EXPECT_EQ(store->lease_ms(), 30000);
}

TEST(PostgresSmoke, NoPasswordInLocationOrErrors) {
  SKIP_WITHOUT_POSTGRES();
  const std::string secret = "s3cret-" + run_tag();
  // Trust authentication ignores the password: the store opens, and says where without it.
  auto store = open_store(configured_location() + " password=" + secret);
  EXPECT_EQ(store->location().find(secret), std::string::npos) << store->location();
  EXPECT_NE(store->location().find("password=***"), std::string::npos) << store->location();
  // Nobody listens on port 1: the message names the location, without the password.
  for (const std::string& location :
       {"postgresql://floatarm:" + secret + "@127.0.0.1:1/floatarm?connect_timeout=2",
        "host=127.0.0.1 port=1 connect_timeout=2 password=" + secret}) {
    try {
      open_store(location);
      ADD_FAILURE() << "opened a store on port 1";
    } catch (const std::runtime_error& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.find(secret), std::string::npos) << message;
      EXPECT_NE(message.find("***"), std::string::npos) << message;
    }
  }
}

TEST(PostgresSmoke, FinishIsFencedOnTheClaim) {
  SKIP_WITHOUT_POSTGRES();
  auto store = open();
  drain_jobs(*store);
  const std::int64_t id = store->insert_job("{\"job\":1}");
  auto first = store->claim_job("w-" + run_tag() + "#0");
  ASSERT_TRUE(first);
  ASSERT_EQ(first->id, id);
  EXPECT_EQ(first->attempts, 1);
  EXPECT_GT(first->lease_expires_ms, first->started_ms);
  JobOutcome outcome;
  outcome.state = State::Succeeded;
  outcome.result_json = "{\"ok\":true}";
  outcome.summary_json = "{\"s\":1}";
  outcome.trajectory_json = "[1,2,3]";
  // Another worker, or this worker's earlier attempt, is refused.
  EXPECT_FALSE(store->finish_job(id, Claim{"someone-else", 1}, outcome));
  ASSERT_TRUE(store->release_job(id, claim_of(*first)));
  auto second = store->claim_job(first->worker);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->attempts, 1);  // the release gave the attempt back
  ASSERT_TRUE(store->release_job(id, claim_of(*second)));
  EXPECT_FALSE(store->release_job(id, claim_of(*second)));
  auto third = store->claim_job(first->worker);
  ASSERT_TRUE(third);
  // The same worker name and attempt number as the first claim: fencing is
  // on the attempt the claim counted, which the release gave back.
  EXPECT_TRUE(store->finish_job(id, claim_of(*third), outcome));
  EXPECT_FALSE(store->finish_job(id, claim_of(*third), outcome));  // a unit never ends twice
  const auto stored = store->job(id);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->state, State::Succeeded);
  EXPECT_EQ(stored->result_json, "{\"ok\":true}");
  EXPECT_EQ(stored->lease_expires_ms, 0);
  EXPECT_EQ(store->job_trajectory(id).value_or(""), "[1,2,3]");
  EXPECT_EQ(store->cancel_job(id).conflict, true);

  // Points: a stale attempt is skipped, the claim's own is written.
  const std::int64_t sweep = store->insert_sweep("{}", points(3));
  auto claimed = store->claim_points(sweep, "w#1", 2);
  ASSERT_EQ(claimed.size(), 2u);
  EXPECT_EQ(claimed[0].index, 0u);
  EXPECT_EQ(claimed[1].index, 1u);
  std::vector<PointOutcome> stale = {succeeded(claimed[0])};
  stale[0].attempt = 7;
  EXPECT_EQ(store->finish_points(sweep, "w#1", stale), 0u);
  EXPECT_EQ(store->finish_points(sweep, "w#2", {succeeded(claimed[0])}), 0u);
  EXPECT_EQ(store->finish_points(sweep, "w#1", {succeeded(claimed[0]), succeeded(claimed[1])}), 2u);
  auto row = store->sweep(sweep);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->state, State::Running);
  EXPECT_EQ(row->counts.succeeded, 2u);
  EXPECT_EQ(row->counts.queued, 1u);
  // A cancel ends the queued point at once and the sweep with it.
  const CancelResult cancel = store->cancel_sweep(sweep);
  EXPECT_TRUE(cancel.found);
  EXPECT_EQ(cancel.state, State::Cancelled);
  EXPECT_TRUE(store->cancel_sweep(sweep).conflict);
  const auto finished = store->finished_points(sweep);
  ASSERT_EQ(finished.size(), 2u);
  EXPECT_EQ(finished[1].result_json, succeeded(claimed[1]).result_json);
  EXPECT_DOUBLE_EQ(finished[1].wall_time_s, 0.25);
}

TEST(PostgresSmoke, ExpiredLeasesAreQueuedAgainThenFailed) {
  SKIP_WITHOUT_POSTGRES();
  auto store = open(50);
  const std::string worker = "lease-" + run_tag() + "#0";
  const std::int64_t sweep = store->insert_sweep("{}", points(4));
  auto first = store->claim_points(sweep, worker, 4);
  ASSERT_EQ(first.size(), 4u);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  RecoveryReport report = store->expire_leases(2);
  EXPECT_EQ(report.points_requeued, 4u);
  EXPECT_EQ(report.points_abandoned, 0u);
  // The claim that lost its lease writes nothing, and its renewal says so.
  EXPECT_EQ(store->finish_points(sweep, worker, {succeeded(first[0])}), 0u);
  HeldUnit held{UnitKind::Point, sweep, first[0].index, claim_of(first[0])};
  const auto statuses = store->renew_leases("lease-" + run_tag(), {held});
  ASSERT_EQ(statuses.size(), 1u);
  EXPECT_FALSE(statuses[0].held);

  auto second = store->claim_points(sweep, worker, 4);
  ASSERT_EQ(second.size(), 4u);
  EXPECT_EQ(second[0].attempts, 2);
  // A renewed lease survives; the others pass and fail at max_attempts.
  const auto renewed = store->renew_leases(
      "lease-" + run_tag(), {HeldUnit{UnitKind::Point, sweep, second[0].index, claim_of(second[0])}});
  ASSERT_EQ(renewed.size(), 1u);
  EXPECT_TRUE(renewed[0].held);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  report = store->expire_leases(2);
  EXPECT_EQ(report.points_abandoned, 4u);  // the renewal was for 50 ms too
  const auto failed = store->finished_points(sweep);
  ASSERT_EQ(failed.size(), 4u);
  EXPECT_EQ(failed[0].state, State::Failed);
  EXPECT_EQ(failed[0].error, "lease expired after 2 attempts (last held by " + worker + ")");
  const auto row = store->sweep(sweep);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->state, State::Succeeded);  // nothing left: final (its points failed)
  EXPECT_EQ(row->counts.failed, 4u);
  EXPECT_EQ(row->counts.running, 0u);
}

TEST(PostgresSmoke, EightThreadsClaimEachPointOnce) {
  SKIP_WITHOUT_POSTGRES();
  auto store = open();
  constexpr std::size_t kPoints = 2000;
  const std::int64_t sweep = store->insert_sweep("{}", points(kPoints));
  std::mutex mutex;
  std::vector<int> claims(kPoints, 0);
  std::atomic<std::uint64_t> finished{0};
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> workers;
  for (int k = 0; k < 8; ++k) {
    workers.emplace_back([&, k] {
      const std::string worker = "claims-" + run_tag() + "#" + std::to_string(k);
      for (;;) {
        auto batch = store->claim_points(sweep, worker, 8);
        if (batch.empty()) return;
        std::vector<PointOutcome> outcomes;
        {
          std::lock_guard lock(mutex);
          for (const auto& point : batch) ++claims[point.index];
        }
        for (const auto& point : batch) outcomes.push_back(succeeded(point));
        finished += store->finish_points(sweep, worker, outcomes);
      }
    });
  }
  for (auto& worker : workers) worker.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[ measured ] " << kPoints << " points claimed (batches of 8) and finished by 8 "
            << "threads in " << seconds << " s: " << static_cast<double>(kPoints) / seconds
            << " points/s\n";
  for (std::size_t i = 0; i < kPoints; ++i) ASSERT_EQ(claims[i], 1) << "point " << i;
  EXPECT_EQ(finished.load(), kPoints);
  const auto row = store->sweep(sweep);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->state, State::Succeeded);
  EXPECT_EQ(row->counts.succeeded, kPoints);
  // Visited in pages of 1000, in index order.
  std::uint64_t next = 0;
  store->visit_finished_points(sweep, [&](const PointRow& point) {
    EXPECT_EQ(point.index, next);
    ++next;
  });
  EXPECT_EQ(next, kPoints);
  // Filtered pages, with their totals.
  PointFilter filter;
  filter.mass_ratio = 0.5;
  const auto page = store->points(sweep, filter, Page{10, 5});
  EXPECT_EQ(page.total, (kPoints + 6) / 7);
  ASSERT_EQ(page.items.size(), 10u);
  EXPECT_EQ(page.items[0].index, 35u);
}

// The hot path one point at a time (claim_point, then finish_points of one):
// two round trips per point. Prints the rate; asserts only correctness.
TEST(PostgresSmoke, FourThreadsOnePointAtATime) {
  SKIP_WITHOUT_POSTGRES();
  auto store = open();
  constexpr std::size_t kPoints = 2000;
  const std::int64_t sweep = store->insert_sweep("{}", points(kPoints));
  std::atomic<std::uint64_t> finished{0};
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> workers;
  for (int k = 0; k < 4; ++k) {
    workers.emplace_back([&, k] {
      const std::string worker = "single-" + run_tag() + "#" + std::to_string(k);
      while (auto point = store->claim_point(sweep, worker)) {
        finished += store->finish_points(sweep, worker, {succeeded(*point)});
      }
    });
  }
  for (auto& worker : workers) worker.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[ measured ] " << kPoints << " points claimed and finished one at a time by 4 "
            << "threads in " << seconds << " s: " << static_cast<double>(kPoints) / seconds
            << " points/s\n";
  EXPECT_EQ(finished.load(), kPoints);
  EXPECT_EQ(store->sweep(sweep)->state, State::Succeeded);
}

TEST(PostgresSmoke, OneKeyOneInsertUnderConcurrency) {
  SKIP_WITHOUT_POSTGRES();
  auto store = open();
  const IdempotencyKey key{"key-" + run_tag(), "jobs", "hash-1", 60000};
  std::vector<Admission> admissions(8);
  std::vector<std::thread> clients;
  for (std::size_t i = 0; i < admissions.size(); ++i) {
    clients.emplace_back([&, i] {
      admissions[i] = store->admit_job("{\"keyed\":true}", i % 2 ? 1000000 : UINT64_MAX, key);
    });
  }
  for (auto& client : clients) client.join();
  std::set<std::int64_t> inserted, used;
  for (const Admission& admission : admissions) {
    if (admission.id) inserted.insert(*admission.id);
    if (admission.key_used) used.insert(admission.key_used->id);
  }
  ASSERT_EQ(inserted.size(), 1u);
  EXPECT_EQ(used, inserted);
  const auto use = store->key_use(key.key, 60000);
  ASSERT_TRUE(use);
  EXPECT_EQ(use->id, *inserted.begin());
  EXPECT_EQ(use->request_hash, "hash-1");
  EXPECT_EQ(store->cancel_job(*inserted.begin()).state, State::Cancelled);
}

TEST(PostgresSmoke, QueueLimitHoldsUnderConcurrency) {
  SKIP_WITHOUT_POSTGRES();
  auto store = open();
  const std::uint64_t limit = store->queued_units() + 5;
  std::vector<Admission> admissions(16);
  std::vector<std::thread> clients;
  for (std::size_t i = 0; i < admissions.size(); ++i) {
    clients.emplace_back([&, i] { admissions[i] = store->admit_job("{\"limited\":true}", limit); });
  }
  for (auto& client : clients) client.join();
  std::vector<std::int64_t> admitted;
  for (const Admission& admission : admissions) {
    if (admission.id) admitted.push_back(*admission.id);
  }
  EXPECT_EQ(admitted.size(), 5u);
  EXPECT_EQ(store->queued_units(), limit);
  // A sweep that does not fit is refused whole.
  EXPECT_FALSE(store->admit_sweep("{}", points(2), limit + 1).id);
  for (const std::int64_t id : admitted) store->cancel_job(id);
}

TEST(PostgresSmoke, ProcessesAndTheUnitsTheyHold) {
  SKIP_WITHOUT_POSTGRES();
  auto store = open();
  ProcessInfo process;
  process.id = "host_a/1/" + run_tag();
  process.host = "host_a";
  process.pid = 1;
  process.started_ms = now_ms();
  process.role = "worker";
  process.threads = 2;
  process.version = "test";
  store->register_process(process);
  const std::int64_t sweep = store->insert_sweep("{}", points(3));
  auto claimed = store->claim_points(sweep, process.id + "#0", 2);
  ASSERT_EQ(claimed.size(), 2u);
  store->cancel_sweep(sweep);
  const auto statuses =
      store->renew_leases(process.id, {HeldUnit{UnitKind::Point, sweep, 0, claim_of(claimed[0])},
                                       HeldUnit{UnitKind::Job, -1, 0, Claim{"nobody", 1}}});
  ASSERT_EQ(statuses.size(), 2u);
  EXPECT_TRUE(statuses[0].held);
  EXPECT_TRUE(statuses[0].cancel_requested);
  EXPECT_FALSE(statuses[1].held);
  bool found = false;
  for (const ProcessRow& row : store->processes(false)) {
    if (row.id != process.id) continue;
    found = true;
    EXPECT_EQ(row.points_held, 2u);
    EXPECT_GT(row.heartbeat_ms, 0);
  }
  EXPECT_TRUE(found);
  // Released after the cancel: cancelled, and the sweep ends with its last point.
  EXPECT_TRUE(store->release_point(sweep, 0, claim_of(claimed[0])));
  EXPECT_TRUE(store->release_point(sweep, 1, claim_of(claimed[1])));
  const auto row = store->sweep(sweep);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->state, State::Cancelled);
  EXPECT_EQ(row->counts.cancelled, 3u);
  store->unregister_process(process.id);
  for (const ProcessRow& listed : store->processes(false)) EXPECT_NE(listed.id, process.id);
}

TEST(PostgresSmoke, StudiesAppendAndFinish) {
  SKIP_WITHOUT_POSTGRES();
  auto store = open();
  drain_jobs(*store);
  const std::int64_t id = store->insert_study("{\"study\":1}", 10);
  std::optional<StudyRow> study;
  while ((study = store->claim_study("s#0")) && study->id != id) {
    store->finish_study(study->id, claim_of(*study), StudyOutcome{State::Failed, "drained", "", ""});
  }
  ASSERT_TRUE(study);
  EvaluationRow evaluation;
  evaluation.index = 0;
  evaluation.coefficients_json = "[1]";
  evaluation.objective = 2.5;
  evaluation.components_json = "{}";
  const Claim claim = claim_of(*study);
  EXPECT_TRUE(store->append_evaluation(id, claim, evaluation, 2.5, "{\"best\":0}"));
  EXPECT_TRUE(store->append_evaluation(id, claim, evaluation, 2.5, "{\"best\":0}"));  // a repeat is fine
  evaluation.index = 1;
  evaluation.objective = std::nan("");
  EXPECT_TRUE(store->append_evaluation(id, claim, evaluation, 2.5, "{\"best\":0}"));
  const auto evaluations = store->evaluations(id);
  ASSERT_EQ(evaluations.size(), 2u);
  EXPECT_TRUE(std::isnan(evaluations[1].objective));
  EXPECT_TRUE(store->discard_evaluations_from(id, claim, 1));
  EXPECT_EQ(store->study(id)->evaluations, 1u);
  EXPECT_EQ(store->cancel_study(id).state, State::Running);
  EXPECT_TRUE(store->study_cancel_requested(id));
  EXPECT_TRUE(store->finish_study(id, claim_of(*study), StudyOutcome{State::Cancelled, "", "", "{}"}));
  EXPECT_EQ(store->study(id)->state, State::Cancelled);
  EXPECT_EQ(store->study(id)->best_objective.value_or(0), 2.5);
}

}  // namespace
}  // namespace floatarm::server::store

#endif  // FLOATARM_WITH_POSTGRESQL
