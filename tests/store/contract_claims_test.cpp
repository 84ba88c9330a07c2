// Batched point claims and the process registry, on every backend:
// claim_points hands out the lowest queued indexes in order and never the same
// point twice, even to 8 threads over two store objects at once; processes()
// shows each registered process with its heartbeat and the units its workers
// hold, and a clean stop.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "store_contract.hpp"

namespace floatarm::server::store {
namespace {

using testing::grid_points;

class StoreClaims : public testing::StoreContract {};

TEST_P(StoreClaims, ClaimPointsTakesUpToTheLimitInIndexOrder) {
  Store& s = store();
  const auto sweep = s.insert_sweep("{}", grid_points(10));
  EXPECT_EQ(s.sweep(sweep)->state, State::Queued);
  std::vector<std::uint64_t> expected_next = {0, 3, 6};
  const std::uint64_t limits[] = {3, 3, 100};
  const std::size_t sizes[] = {3, 3, 4};
  for (int batch = 0; batch < 3; ++batch) {
    SCOPED_TRACE(::testing::Message() << "batch " << batch);
    const auto points = s.claim_points(sweep, "w", limits[batch]);
    ASSERT_EQ(points.size(), sizes[batch]);
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_EQ(points[i].index, expected_next[batch] + i);
      EXPECT_EQ(points[i].state, State::Running);
      EXPECT_EQ(points[i].worker, "w");
      EXPECT_EQ(points[i].attempts, 1);
      EXPECT_EQ(points[i].sweep_id, sweep);
      EXPECT_GT(points[i].lease_expires_ms, 0);
      EXPECT_DOUBLE_EQ(points[i].point.mass_ratio, grid_points(10)[points[i].index].mass_ratio);
    }
    EXPECT_EQ(s.sweep(sweep)->state, State::Running) << "a claim starts the sweep";
    EXPECT_TRUE(counters_match_rows(sweep));
  }
  EXPECT_TRUE(s.claim_points(sweep, "w", 5).empty());
  EXPECT_FALSE(s.claim_point(sweep, "w"));
  EXPECT_EQ(count_points(sweep, State::Running), 10u);
}

TEST_P(StoreClaims, ALimitOfZeroClaimsNothing) {
  Store& s = store();
  const auto sweep = s.insert_sweep("{}", grid_points(3));
  EXPECT_TRUE(s.claim_points(sweep, "w", 0).empty());
  EXPECT_EQ(count_points(sweep, State::Queued), 3u);
  EXPECT_EQ(s.queued_units(), 3u);
}

TEST_P(StoreClaims, EightThreadsOverTwoStoresClaimEveryPointOnce) {
  constexpr std::uint64_t kPoints = 2000;
  constexpr int kThreads = 8;
  Store& first = store();
  const auto second = open();
  const auto sweep = first.insert_sweep("{}", grid_points(kPoints));
  std::mutex mutex;
  std::vector<std::uint64_t> all;
  std::vector<std::thread> threads;
  std::vector<std::string> problems;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      Store& s = (t % 2 == 0) ? first : *second;
      const std::string worker = "w" + std::to_string(t);
      std::vector<std::uint64_t> mine;
      for (;;) {
        const auto batch = s.claim_points(sweep, worker, 7 + static_cast<std::uint64_t>(t));
        if (batch.empty()) break;
        for (std::size_t i = 0; i < batch.size(); ++i) {
          if (i > 0 && batch[i].index <= batch[i - 1].index) {
            std::lock_guard lock(mutex);
            problems.push_back(worker + ": a batch out of index order");
          }
          if (batch[i].worker != worker) {
            std::lock_guard lock(mutex);
            problems.push_back(worker + ": a point claimed for " + batch[i].worker);
          }
          mine.push_back(batch[i].index);
        }
      }
      std::lock_guard lock(mutex);
      all.insert(all.end(), mine.begin(), mine.end());
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_THAT(problems, ::testing::IsEmpty());
  EXPECT_EQ(all.size(), kPoints) << "a point was claimed twice or not at all";
  const std::set<std::uint64_t> distinct(all.begin(), all.end());
  EXPECT_EQ(distinct.size(), kPoints);
  EXPECT_EQ(*distinct.rbegin(), kPoints - 1);
  EXPECT_EQ(count_points(sweep, State::Running), kPoints);
  EXPECT_EQ(query_int("SELECT COUNT(*) FROM sweep_points WHERE sweep_id = " +
                      std::to_string(sweep) + " AND attempts <> 1"),
            0);
  EXPECT_TRUE(counters_match_rows(sweep));
}

ProcessInfo process_info(const std::string& id, TimeMs started_ms, const std::string& role) {
  ProcessInfo info;
  info.id = id;
  info.host = "host-" + id;
  info.pid = 4242;
  info.started_ms = started_ms;
  info.role = role;
  info.threads = 2;
  info.version = "test";
  return info;
}

const ProcessRow* find_process(const std::vector<ProcessRow>& rows, const std::string& id) {
  const auto it =
      std::find_if(rows.begin(), rows.end(), [&](const ProcessRow& r) { return r.id == id; });
  return it == rows.end() ? nullptr : &*it;
}

TEST_P(StoreClaims, TheRegistryShowsProcessesTheirHeartbeatAndWhatTheyHold) {
  Store& s = store();
  const TimeMs t0 = now_ms();
  const ProcessInfo older = process_info("a/1/1", t0 - 1000, "worker");
  const ProcessInfo newer = process_info("b/2/2", t0, "serve");
  s.register_process(older);
  s.register_process(newer);
  auto rows = s.processes(false);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].id, newer.id) << "newest first";
  EXPECT_EQ(rows[1].id, older.id);
  EXPECT_EQ(rows[1].host, older.host);
  EXPECT_EQ(rows[1].pid, older.pid);
  EXPECT_EQ(rows[1].role, "worker");
  EXPECT_EQ(rows[1].threads, 2u);
  EXPECT_EQ(rows[1].version, "test");
  EXPECT_GT(rows[1].heartbeat_ms, 0);
  EXPECT_EQ(rows[1].stopped_ms, 0);

  // Units held by the older process's worker threads ("<id>#<k>").
  s.insert_job("{}");
  const auto sweep = s.insert_sweep("{}", grid_points(5));
  s.insert_study("{}", 3);
  ASSERT_TRUE(s.claim_job(older.id + "#0"));
  ASSERT_EQ(s.claim_points(sweep, older.id + "#1", 3).size(), 3u);
  ASSERT_TRUE(s.claim_study(newer.id + "#0"));
  rows = s.processes(false);
  const ProcessRow* a = find_process(rows, older.id);
  const ProcessRow* b = find_process(rows, newer.id);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->jobs_held, 1u);
  EXPECT_EQ(a->points_held, 3u);
  EXPECT_EQ(a->studies_held, 0u);
  EXPECT_EQ(b->jobs_held, 0u);
  EXPECT_EQ(b->points_held, 0u);
  EXPECT_EQ(b->studies_held, 1u);

  // A heartbeat moves forward with the database's clock.
  const TimeMs before = a->heartbeat_ms;
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  s.renew_leases(older.id, {});
  rows = s.processes(false);
  a = find_process(rows, older.id);
  ASSERT_TRUE(a);
  EXPECT_GT(a->heartbeat_ms, before);

  // A clean stop keeps the row, for the API, with stopped_ms.
  s.unregister_process(newer.id);
  rows = s.processes(false);
  EXPECT_EQ(find_process(rows, newer.id), nullptr);
  EXPECT_NE(find_process(rows, older.id), nullptr);
  rows = s.processes(true);
  b = find_process(rows, newer.id);
  ASSERT_TRUE(b);
  EXPECT_GT(b->stopped_ms, 0);
}

TEST_P(StoreClaims, AProcessRegisteredAgainKeepsOneRow) {
  Store& s = store();
  const ProcessInfo info = process_info("c/3/3", now_ms(), "worker");
  s.register_process(info);
  s.register_process(info);  // again, as after a reconnect
  const auto rows = s.processes(true);
  EXPECT_EQ(std::count_if(rows.begin(), rows.end(),
                          [&](const ProcessRow& r) { return r.id == info.id; }),
            1);
}

// The registry is shared: a process registered through one store object is
// seen through another.
TEST_P(StoreClaims, AnotherStoreSeesTheRegistry) {
  Store& s = store();
  s.register_process(process_info("d/4/4", now_ms(), "worker"));
  const auto other = open();
  EXPECT_NE(find_process(other->processes(false), "d/4/4"), nullptr);
}

FLOATARM_STORE_BACKENDS(StoreClaims);

}  // namespace
}  // namespace floatarm::server::store
