// Sweeps: submission, concurrent claims, batched results, cancellation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <set>
#include <thread>

#include "store_contract.hpp"

namespace floatarm::server::store {
namespace {

using testing::counters_match_rows;
using testing::failed_outcome;
using testing::grid_points;
using testing::succeeded_outcome;
using testing::TempFolder;

class StoreSweeps : public testing::StoreContract {};

TEST_P(StoreSweeps, InsertKeepsEveryPointQueued) {
  Store& store = this->store();
  const auto id = store.insert_sweep("{\"axes\":{}}", grid_points(30));
  const auto sweep = store.sweep(id);
  ASSERT_TRUE(sweep);
  EXPECT_EQ(sweep->state, State::Queued);
  EXPECT_EQ(sweep->total_points, 30u);
  EXPECT_EQ(sweep->counts.queued, 30u);
  EXPECT_EQ(sweep->spec_json, "{\"axes\":{}}");
  EXPECT_EQ(sweep->started_ms, 0);
  EXPECT_TRUE(counters_match_rows(store, id));
  EXPECT_EQ(store.queued_units(), 30u);
  EXPECT_EQ(store.sweeps_with_queued_points(), std::vector<std::int64_t>{id});
}

TEST_P(StoreSweeps, ClaimTakesTheLowestIndexAndStartsTheSweep) {
  Store& store = this->store();
  const auto points = grid_points(4);
  const auto id = store.insert_sweep("{}", points);
  const auto first = store.claim_point(id, "w1");
  ASSERT_TRUE(first);
  EXPECT_EQ(first->index, 0u);
  EXPECT_EQ(first->state, State::Running);
  EXPECT_EQ(first->attempts, 1);
  EXPECT_EQ(first->worker, "w1");
  EXPECT_EQ(first->point.mass_ratio, points[0].mass_ratio);
  EXPECT_EQ(first->point.schedule_index, points[0].schedule_index);
  EXPECT_EQ(store.claim_point(id, "w2")->index, 1u);
  const auto sweep = store.sweep(id);
  EXPECT_EQ(sweep->state, State::Running);
  EXPECT_GT(sweep->started_ms, 0);
  EXPECT_EQ(sweep->counts.running, 2u);
  EXPECT_TRUE(counters_match_rows(store, id));
  EXPECT_FALSE(store.claim_point(id + 1, "w1"));
}

TEST_P(StoreSweeps, EightThreadsClaimEveryPointExactlyOnce) {
  Store& store = this->store();
  constexpr std::uint64_t kPoints = 400;
  const auto id = store.insert_sweep("{}", grid_points(kPoints));
  std::mutex mutex;
  std::vector<std::uint64_t> claimed;
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      const std::string worker = "w" + std::to_string(t);
      std::vector<PointOutcome> batch;
      while (const auto point = store.claim_point(id, worker)) {
        {
          std::lock_guard lock(mutex);
          claimed.push_back(point->index);
        }
        batch.push_back(succeeded_outcome(point->index, 0.001));
        if (batch.size() == 7) {
          store.finish_points(id, worker, batch);
          batch.clear();
        }
      }
      store.finish_points(id, worker, batch);
    });
  }
  for (auto& thread : threads) thread.join();
  ASSERT_EQ(claimed.size(), kPoints);
  const std::set<std::uint64_t> unique(claimed.begin(), claimed.end());
  EXPECT_EQ(unique.size(), kPoints);
  EXPECT_EQ(*unique.rbegin(), kPoints - 1);
  const auto sweep = store.sweep(id);
  EXPECT_EQ(sweep->counts.succeeded, kPoints);
  EXPECT_EQ(sweep->state, State::Succeeded);
  EXPECT_GT(sweep->finished_ms, 0);
  EXPECT_TRUE(counters_match_rows(store, id));
  EXPECT_EQ(
      query_int("SELECT MAX(attempts) FROM sweep_points WHERE sweep_id = " +
                                           std::to_string(id)),
      1);
}

TEST_P(StoreSweeps, BatchesOfMixedOutcomesRoundTripNonFiniteNumbers) {
  Store& store = this->store();
  const auto id = store.insert_sweep("{}", grid_points(6));
  for (int i = 0; i < 6; ++i) ASSERT_TRUE(store.claim_point(id, "w"));
  std::vector<PointOutcome> batch = {
      succeeded_outcome(0, 0.002),
      succeeded_outcome(1, std::numeric_limits<double>::quiet_NaN()),
      failed_outcome(2),
      succeeded_outcome(3, std::numeric_limits<double>::infinity()),
  };
  batch[1].wall_time_s = -std::numeric_limits<double>::infinity();
  batch[1].cached = false;
  EXPECT_EQ(store.finish_points(id, "w", batch), 4u);
  EXPECT_TRUE(counters_match_rows(store, id));
  EXPECT_EQ(store.sweep(id)->state, State::Running);

  const auto page = store.points(id, PointFilter{}, Page{10, 0});
  ASSERT_EQ(page.items.size(), 6u);
  const PointRow& p0 = page.items[0];
  EXPECT_EQ(p0.state, State::Succeeded);
  // The result is the document given, byte for byte; the columns beside it round-trip.
  EXPECT_EQ(p0.result_json, batch[0].result_json);
  EXPECT_DOUBLE_EQ(p0.wall_time_s, 0.01);
  EXPECT_TRUE(p0.cached);
  EXPECT_GE(p0.finished_ms, p0.started_ms);
  EXPECT_EQ(page.items[1].result_json, batch[1].result_json);
  EXPECT_TRUE(std::isnan(page.items[1].wall_time_s));
  EXPECT_FALSE(page.items[1].cached);
  EXPECT_EQ(page.items[2].state, State::Failed);
  EXPECT_EQ(page.items[2].error, "ik failed");
  EXPECT_EQ(page.items[2].error_field, "target");
  EXPECT_EQ(page.items[2].result_json, "");
  EXPECT_EQ(page.items[3].result_json, batch[3].result_json);
  EXPECT_EQ(page.items[4].state, State::Running);

  EXPECT_EQ(store.finish_points(id, "w", {failed_outcome(4), succeeded_outcome(5, 0.0)}), 2u);
  const auto sweep = store.sweep(id);
  EXPECT_EQ(sweep->state, State::Succeeded);
  EXPECT_EQ(sweep->counts.succeeded, 4u);
  EXPECT_EQ(sweep->counts.failed, 2u);
  EXPECT_TRUE(counters_match_rows(store, id));
  const auto finished = store.finished_points(id);
  ASSERT_EQ(finished.size(), 6u);
  EXPECT_EQ(finished[5].index, 5u);
}

TEST_P(StoreSweeps, FinishingAgainOrFromAnotherWorkerChangesNothing) {
  Store& store = this->store();
  const auto id = store.insert_sweep("{}", grid_points(3));
  ASSERT_TRUE(store.claim_point(id, "w1"));
  ASSERT_TRUE(store.claim_point(id, "w2"));
  EXPECT_EQ(store.finish_points(id, "w2", {succeeded_outcome(0, 1.0)}), 0u);
  EXPECT_EQ(store.finish_points(id, "w1", {succeeded_outcome(0, 0.5), failed_outcome(1)}), 1u);
  EXPECT_EQ(store.finish_points(id, "w1", {failed_outcome(0)}), 0u);
  EXPECT_EQ(store.finish_points(id, "w1", {succeeded_outcome(2, 0.5)}), 0u) << "still queued";
  const auto page = store.points(id, PointFilter{}, Page{10, 0});
  EXPECT_EQ(page.items[0].state, State::Succeeded);
  EXPECT_EQ(page.items[0].result_json, succeeded_outcome(0, 0.5).result_json);
  EXPECT_EQ(page.items[1].state, State::Running);
  EXPECT_EQ(page.items[2].state, State::Queued);
  EXPECT_TRUE(counters_match_rows(store, id));
}

TEST_P(StoreSweeps, CancelAQueuedSweepEndsItAtOnce) {
  Store& store = this->store();
  EXPECT_FALSE(store.cancel_sweep(9).found);
  const auto id = store.insert_sweep("{}", grid_points(10));
  const auto result = store.cancel_sweep(id);
  EXPECT_TRUE(result.found);
  EXPECT_FALSE(result.conflict);
  EXPECT_EQ(result.state, State::Cancelled);
  const auto sweep = store.sweep(id);
  EXPECT_EQ(sweep->state, State::Cancelled);
  EXPECT_EQ(sweep->counts.cancelled, 10u);
  EXPECT_GT(sweep->finished_ms, 0);
  EXPECT_TRUE(counters_match_rows(store, id));
  EXPECT_EQ(store.queued_units(), 0u);
  EXPECT_FALSE(store.claim_point(id, "w"));
  EXPECT_TRUE(store.sweeps_with_queued_points().empty());

  const auto again = store.cancel_sweep(id);
  EXPECT_TRUE(again.conflict);
  EXPECT_EQ(again.state, State::Cancelled);
}

TEST_P(StoreSweeps, CancelARunningSweepWaitsForItsRunningPoints) {
  Store& store = this->store();
  const auto id = store.insert_sweep("{}", grid_points(10));
  ASSERT_TRUE(store.claim_point(id, "w"));
  ASSERT_TRUE(store.claim_point(id, "w"));
  const auto result = store.cancel_sweep(id);
  EXPECT_FALSE(result.conflict);
  EXPECT_EQ(result.state, State::Running);
  auto sweep = store.sweep(id);
  EXPECT_TRUE(sweep->cancel_requested);
  EXPECT_EQ(sweep->counts.cancelled, 8u);
  EXPECT_EQ(sweep->counts.running, 2u);
  EXPECT_TRUE(counters_match_rows(store, id));
  EXPECT_TRUE(store.sweeps_with_queued_points().empty());

  EXPECT_EQ(store.finish_points(id, "w", {succeeded_outcome(0, 0.1)}), 1u);
  EXPECT_EQ(store.sweep(id)->state, State::Running);
  EXPECT_EQ(store.finish_points(id, "w", {failed_outcome(1)}), 1u);
  sweep = store.sweep(id);
  EXPECT_EQ(sweep->state, State::Cancelled);
  EXPECT_EQ(sweep->counts.succeeded, 1u);
  EXPECT_EQ(sweep->counts.failed, 1u);
  EXPECT_TRUE(counters_match_rows(store, id));
}

TEST_P(StoreSweeps, CancelAFinishedSweepIsAConflict) {
  Store& store = this->store();
  const auto id = store.insert_sweep("{}", grid_points(1));
  ASSERT_TRUE(store.claim_point(id, "w"));
  ASSERT_EQ(store.finish_points(id, "w", {succeeded_outcome(0, 0.1)}), 1u);
  const auto result = store.cancel_sweep(id);
  EXPECT_TRUE(result.found);
  EXPECT_TRUE(result.conflict);
  EXPECT_EQ(result.state, State::Succeeded);
  EXPECT_EQ(store.sweep(id)->state, State::Succeeded);
  EXPECT_FALSE(store.sweep(id)->cancel_requested);
}

TEST_P(StoreSweeps, ListsAreNewestFirst) {
  Store& store = this->store();
  const auto a = store.insert_sweep("{}", grid_points(2));
  const auto b = store.insert_sweep("{}", grid_points(3));
  const auto c = store.insert_sweep("{}", grid_points(1));
  ASSERT_TRUE(store.cancel_sweep(b).found);
  auto page = store.sweeps(std::nullopt, Page{2, 0});
  EXPECT_EQ(page.total, 3u);
  ASSERT_EQ(page.items.size(), 2u);
  EXPECT_EQ(page.items[0].id, c);
  EXPECT_EQ(page.items[1].id, b);
  page = store.sweeps(State::Queued, Page{10, 0});
  EXPECT_EQ(page.total, 2u);
  EXPECT_EQ(page.items[1].id, a);
  EXPECT_EQ(store.sweeps_with_queued_points(), (std::vector<std::int64_t>{a, c}));
}

FLOATARM_STORE_BACKENDS(StoreSweeps);

}  // namespace
}  // namespace floatarm::server::store
