// Jobs: lifecycle, FIFO claims, idempotent finishing, cancellation, lists.
#include <gtest/gtest.h>

#include "store_contract.hpp"

namespace floatarm::server::store {
namespace {

using testing::TempFolder;

JobOutcome succeeded_job() {
  JobOutcome outcome;
  outcome.state = State::Succeeded;
  outcome.summary_json = "{\"termination\":\"converged\"}";
  outcome.result_json = "{\"full\":true}";
  outcome.trajectory_json = "{\"rows\":[]}";
  return outcome;
}

class StoreJobs : public testing::StoreContract {};

TEST_P(StoreJobs, LifecycleFromQueuedToSucceeded) {
  Store& store = this->store();
  const auto id = store.insert_job("{\"spec\":1}");
  auto row = store.job(id);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->state, State::Queued);
  EXPECT_GT(row->created_ms, 0);
  EXPECT_EQ(row->attempts, 0);
  EXPECT_EQ(store.queued_units(), 1u);

  const auto claimed = store.claim_job("w1");
  ASSERT_TRUE(claimed);
  EXPECT_EQ(claimed->id, id);
  EXPECT_EQ(claimed->state, State::Running);
  EXPECT_EQ(claimed->attempts, 1);
  EXPECT_EQ(claimed->worker, "w1");
  EXPECT_EQ(claimed->spec_json, "{\"spec\":1}");
  EXPECT_GT(claimed->started_ms, 0);
  EXPECT_EQ(store.queued_units(), 0u);
  EXPECT_EQ(store.running_units(), 1u);
  EXPECT_FALSE(store.job_trajectory(id));

  ASSERT_TRUE(store.finish_job(id, Claim{"w1", 1}, succeeded_job()));
  row = store.job(id);
  EXPECT_EQ(row->state, State::Succeeded);
  EXPECT_GE(row->finished_ms, row->started_ms);
  EXPECT_EQ(row->summary_json, "{\"termination\":\"converged\"}");
  EXPECT_EQ(row->result_json, "{\"full\":true}");
  EXPECT_EQ(store.job_trajectory(id).value_or(""), "{\"rows\":[]}");
  EXPECT_EQ(store.running_units(), 0u);
  EXPECT_FALSE(store.claim_job("w1"));
}

TEST_P(StoreJobs, FailedJobKeepsItsErrorAndField) {
  Store& store = this->store();
  const auto id = store.insert_job("{}");
  ASSERT_TRUE(store.claim_job("w"));
  JobOutcome outcome;
  outcome.state = State::Failed;
  outcome.error = "bad mass";
  outcome.error_field = "base.mass_kg";
  ASSERT_TRUE(store.finish_job(id, Claim{"w", 1}, outcome));
  const auto row = store.job(id);
  EXPECT_EQ(row->state, State::Failed);
  EXPECT_EQ(row->error, "bad mass");
  EXPECT_EQ(row->error_field, "base.mass_kg");
  EXPECT_FALSE(store.job_trajectory(id));
}

TEST_P(StoreJobs, ClaimsAreFirstInFirstOut) {
  Store& store = this->store();
  std::vector<std::int64_t> ids;
  for (int i = 0; i < 5; ++i) ids.push_back(store.insert_job("{\"n\":" + std::to_string(i) + "}"));
  for (const auto id : ids) {
    const auto claimed = store.claim_job("w");
    ASSERT_TRUE(claimed);
    EXPECT_EQ(claimed->id, id);
  }
  EXPECT_FALSE(store.claim_job("w"));
}

TEST_P(StoreJobs, FinishingTwiceOrFromAnotherWorkerChangesNothing) {
  Store& store = this->store();
  const auto id = store.insert_job("{}");
  ASSERT_TRUE(store.claim_job("w1"));
  EXPECT_FALSE(store.finish_job(id, Claim{"w2", 1}, succeeded_job()));
  EXPECT_EQ(store.job(id)->state, State::Running);
  ASSERT_TRUE(store.finish_job(id, Claim{"w1", 1}, succeeded_job()));
  const auto first = *store.job(id);
  JobOutcome other;
  other.state = State::Failed;
  other.error = "late";
  EXPECT_FALSE(store.finish_job(id, Claim{"w1", 1}, other));
  const auto second = *store.job(id);
  EXPECT_EQ(second.state, State::Succeeded);
  EXPECT_EQ(second.error, "");
  EXPECT_EQ(second.finished_ms, first.finished_ms);
  EXPECT_FALSE(store.finish_job(id + 100, Claim{"w1", 1}, succeeded_job()));
}

TEST_P(StoreJobs, CancelInEachState) {
  Store& store = this->store();
  EXPECT_FALSE(store.cancel_job(42).found);

  const auto running = store.insert_job("{}");
  const auto queued = store.insert_job("{}");
  ASSERT_EQ(store.claim_job("w")->id, running);

  auto result = store.cancel_job(queued);
  EXPECT_TRUE(result.found);
  EXPECT_FALSE(result.conflict);
  EXPECT_EQ(result.state, State::Cancelled);
  EXPECT_EQ(store.job(queued)->state, State::Cancelled);
  EXPECT_EQ(store.queued_units(), 0u);
  EXPECT_FALSE(store.claim_job("w"));

  result = store.cancel_job(running);
  EXPECT_TRUE(result.found);
  EXPECT_FALSE(result.conflict);
  EXPECT_EQ(result.state, State::Running);
  EXPECT_TRUE(store.job(running)->cancel_requested);
  // The run returns: its outcome is dropped and the job ends cancelled.
  ASSERT_TRUE(store.finish_job(running, Claim{"w", 1}, succeeded_job()));
  const auto row = store.job(running);
  EXPECT_EQ(row->state, State::Cancelled);
  EXPECT_EQ(row->result_json, "");
  EXPECT_FALSE(store.job_trajectory(running));

  result = store.cancel_job(running);
  EXPECT_TRUE(result.found);
  EXPECT_TRUE(result.conflict);
  EXPECT_EQ(result.state, State::Cancelled);
}

TEST_P(StoreJobs, ListsAreNewestFirstWithTotals) {
  Store& store = this->store();
  std::vector<std::int64_t> ids;
  for (int i = 0; i < 7; ++i) ids.push_back(store.insert_job("{}"));
  ASSERT_TRUE(store.claim_job("w"));  // ids[0] runs
  ASSERT_TRUE(store.finish_job(ids[0], Claim{"w", 1}, succeeded_job()));

  auto page = store.jobs(std::nullopt, Page{3, 0});
  EXPECT_EQ(page.total, 7u);
  ASSERT_EQ(page.items.size(), 3u);
  EXPECT_EQ(page.items[0].id, ids[6]);
  EXPECT_EQ(page.items[2].id, ids[4]);
  page = store.jobs(std::nullopt, Page{3, 6});
  ASSERT_EQ(page.items.size(), 1u);
  EXPECT_EQ(page.items[0].id, ids[0]);
  EXPECT_EQ(page.items[0].result_json, "") << "lists do not carry results";
  EXPECT_EQ(page.items[0].summary_json, "{\"termination\":\"converged\"}");

  page = store.jobs(State::Queued, Page{100, 0});
  EXPECT_EQ(page.total, 6u);
  EXPECT_EQ(page.items.size(), 6u);
  page = store.jobs(State::Succeeded, Page{100, 0});
  EXPECT_EQ(page.total, 1u);
}

FLOATARM_STORE_BACKENDS(StoreJobs);

}  // namespace
}  // namespace floatarm::server::store
