// Releasing a unit whose run was stopped (a cancel or a clean shutdown): a job
// or a sweep point goes back to the queue with its attempt given back, or ends
// cancelled when its cancel was requested; only its worker can release it.
#include <gtest/gtest.h>

#include "store_contract.hpp"

namespace floatarm::server::store {
namespace {

using testing::counters_match_rows;
using testing::grid_points;
using testing::TempFolder;

class StoreRelease : public testing::StoreContract {};

TEST_P(StoreRelease, AReleasedJobIsQueuedAgainWithItsAttemptGivenBack) {
  Store& store = this->store();
  const auto id = store.insert_job("{}");
  ASSERT_TRUE(store.claim_job("w1"));
  EXPECT_FALSE(store.release_job(id, Claim{"w2", 1}));  // not its worker: nothing changes
  EXPECT_EQ(store.job(id)->state, State::Running);
  EXPECT_TRUE(store.release_job(id, Claim{"w1", 1}));
  const auto row = store.job(id);
  EXPECT_EQ(row->state, State::Queued);
  EXPECT_EQ(row->attempts, 0);
  EXPECT_EQ(row->worker, "");
  EXPECT_FALSE(store.release_job(id, Claim{"w1", 1}));  // no longer running
  // Claimed again, it is its first attempt.
  const auto again = store.claim_job("w3");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->id, id);
  EXPECT_EQ(again->attempts, 1);
}

TEST_P(StoreRelease, AReleasedJobWhoseCancelWasRequestedEndsCancelled) {
  Store& store = this->store();
  const auto id = store.insert_job("{}");
  ASSERT_TRUE(store.claim_job("w1"));
  EXPECT_EQ(store.cancel_job(id).state, State::Running);  // requested
  EXPECT_TRUE(store.release_job(id, Claim{"w1", 1}));
  const auto row = store.job(id);
  EXPECT_EQ(row->state, State::Cancelled);
  EXPECT_GT(row->finished_ms, 0);
  EXPECT_EQ(store.queued_units(), 0u);
}

TEST_P(StoreRelease, AReleasedPointIsQueuedAgainAndACancelledSweepsPointEndsIt) {
  Store& store = this->store();
  const auto id = store.insert_sweep("{}", grid_points(3));
  const auto first = store.claim_point(id, "w1");
  const auto second = store.claim_point(id, "w2");
  ASSERT_TRUE(first && second);
  EXPECT_FALSE(store.release_point(id, first->index, Claim{"w2", 1}));
  EXPECT_TRUE(store.release_point(id, first->index, Claim{"w1", 1}));
  EXPECT_TRUE(counters_match_rows(store, id));
  EXPECT_EQ(store.sweep(id)->counts.queued, 2u);
  EXPECT_EQ(store.sweep(id)->counts.running, 1u);
  const auto again = store.claim_point(id, "w3");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->index, first->index);  // the lowest queued index
  EXPECT_EQ(again->attempts, 1);

  // A cancel while two run: both released points end cancelled, then the sweep.
  store.cancel_sweep(id);
  EXPECT_EQ(store.sweep(id)->state, State::Running);
  EXPECT_TRUE(store.release_point(id, again->index, Claim{"w3", 1}));
  EXPECT_TRUE(store.release_point(id, second->index, Claim{"w2", 1}));
  const auto sweep = store.sweep(id);
  EXPECT_EQ(sweep->state, State::Cancelled);
  EXPECT_EQ(sweep->counts.cancelled, 3u);
  EXPECT_EQ(sweep->counts.running, 0u);
  EXPECT_TRUE(counters_match_rows(store, id));
}

FLOATARM_STORE_BACKENDS(StoreRelease);

}  // namespace
}  // namespace floatarm::server::store
