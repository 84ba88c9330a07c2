// Leases after a crash: a Store destroyed with rows still running (its
// process "died"), then a new Store on the same file takes them back once
// their leases have passed, and not before.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "store_contract.hpp"

namespace floatarm::server::store {
namespace {

using testing::counters_match_rows;
using testing::grid_points;
using testing::TempFolder;

constexpr int kMaxAttempts = 3;

// A lease that passes at once, and a wait past it.
const StoreOptions kShortLease{1};
void wait_past_lease() { std::this_thread::sleep_for(std::chrono::milliseconds(5)); }

class StoreLeases : public testing::StoreContract {};

TEST_P(StoreLeases, ALiveLeaseIsNotTakenBack) {
  const auto holder_owner = open();
  Store& holder = *holder_owner;  // lease 30 s
  const auto job = holder.insert_job("{}");
  ASSERT_TRUE(holder.claim_job("w"));
  const auto other_owner = open(kShortLease);
  Store& other = *other_owner;  // another process on the same file
  const auto report = other.expire_leases(kMaxAttempts);
  EXPECT_EQ(report.jobs_requeued + report.jobs_abandoned, 0u);
  EXPECT_EQ(other.job(job)->state, State::Running);
}

TEST_P(StoreLeases, ExpiredRowsAreRequeuedThenFailed) {
  std::int64_t job = 0, sweep = 0, study = 0;
  {
    const auto store_owner = open();
    Store& store = *store_owner;
    job = store.insert_job("{}");
    sweep = store.insert_sweep("{}", grid_points(5));
    study = store.insert_study("{}", 10);
  }
  for (int attempt = 1; attempt <= kMaxAttempts; ++attempt) {
    SCOPED_TRACE(::testing::Message() << "attempt " << attempt);
    {
      // Claim, then "crash": the Store goes away without finishing anything.
      const auto store_owner = open(kShortLease);
      Store& store = *store_owner;
      ASSERT_TRUE(store.claim_job("w"));
      ASSERT_TRUE(store.claim_point(sweep, "w"));
      ASSERT_TRUE(store.claim_point(sweep, "w"));
      const auto claimed_study = store.claim_study("w");
      ASSERT_TRUE(claimed_study);
      EvaluationRow evaluation;
      evaluation.index = static_cast<std::uint64_t>(attempt - 1);
      evaluation.coefficients_json = "[1]";
      evaluation.components_json = "{}";
      ASSERT_TRUE(store.append_evaluation(study, claim_of(*claimed_study), evaluation, 1.0, "{}"));
    }
    wait_past_lease();
    const auto store_owner = open();
    Store& store = *store_owner;
    const auto report = store.expire_leases(kMaxAttempts);
    const bool abandoned = attempt == kMaxAttempts;
    EXPECT_EQ(report.jobs_requeued, abandoned ? 0u : 1u);
    EXPECT_EQ(report.jobs_abandoned, abandoned ? 1u : 0u);
    EXPECT_EQ(report.points_requeued, abandoned ? 0u : 2u);
    EXPECT_EQ(report.points_abandoned, abandoned ? 2u : 0u);
    EXPECT_EQ(report.studies_requeued, abandoned ? 0u : 1u);
    EXPECT_EQ(report.studies_abandoned, abandoned ? 1u : 0u);

    const auto job_row = store.job(job);
    EXPECT_EQ(job_row->attempts, attempt);
    EXPECT_EQ(job_row->state, abandoned ? State::Failed : State::Queued);
    const auto points = store.points(sweep, PointFilter{}, Page{10, 0}).items;
    EXPECT_EQ(points[0].attempts, attempt);
    EXPECT_EQ(points[1].attempts, attempt);
    EXPECT_EQ(points[2].attempts, 0);
    EXPECT_TRUE(counters_match_rows(store, sweep));
    const auto study_row = store.study(study);
    EXPECT_EQ(study_row->attempts, attempt);
    EXPECT_EQ(study_row->evaluations, static_cast<std::uint64_t>(attempt)) << "kept";
    if (abandoned) {
      EXPECT_EQ(job_row->error, "lease expired after 3 attempts (last held by w)");
      EXPECT_EQ(points[0].state, State::Failed);
      EXPECT_EQ(points[0].error, job_row->error);
      EXPECT_EQ(study_row->state, State::Failed);
      EXPECT_EQ(store.sweep(sweep)->counts.failed, 2u);
      EXPECT_EQ(store.sweep(sweep)->state, State::Running) << "points 2..4 are still queued";
    } else {
      EXPECT_EQ(job_row->worker, "");
      EXPECT_EQ(points[0].state, State::Queued);
      EXPECT_EQ(study_row->state, State::Queued);
    }
  }
  const auto store_owner = open();
  Store& store = *store_owner;
  const auto quiet = store.expire_leases(kMaxAttempts);
  EXPECT_EQ(quiet.jobs_requeued + quiet.points_requeued + quiet.studies_requeued, 0u);
}

TEST_P(StoreLeases, ASweepWhoseLastPointsFailEnds) {
  std::int64_t sweep = 0;
  {
    const auto store_owner = open(kShortLease);
    Store& store = *store_owner;
    sweep = store.insert_sweep("{}", grid_points(2));
    ASSERT_TRUE(store.claim_point(sweep, "w"));
    ASSERT_TRUE(store.claim_point(sweep, "w"));
  }
  wait_past_lease();
  const auto store_owner = open();
  Store& store = *store_owner;
  const auto report = store.expire_leases(1);
  EXPECT_EQ(report.points_abandoned, 2u);
  const auto row = store.sweep(sweep);
  EXPECT_EQ(row->state, State::Succeeded) << "every point ended, some failed";
  EXPECT_EQ(row->counts.failed, 2u);
  EXPECT_GT(row->finished_ms, 0);
  EXPECT_TRUE(counters_match_rows(store, sweep));
  EXPECT_EQ(store.running_units(), 0u);
}

TEST_P(StoreLeases, ACancelledSweepInterruptedEndsCancelled) {
  std::int64_t sweep = 0;
  {
    const auto store_owner = open(kShortLease);
    Store& store = *store_owner;
    sweep = store.insert_sweep("{}", grid_points(4));
    ASSERT_TRUE(store.claim_point(sweep, "w"));
    ASSERT_EQ(store.cancel_sweep(sweep).state, State::Running);
  }
  wait_past_lease();
  const auto store_owner = open();
  Store& store = *store_owner;
  store.expire_leases(kMaxAttempts);
  const auto row = store.sweep(sweep);
  EXPECT_EQ(row->state, State::Cancelled);
  EXPECT_EQ(row->counts.cancelled, 4u);
  EXPECT_TRUE(counters_match_rows(store, sweep));
}

FLOATARM_STORE_BACKENDS(StoreLeases);

}  // namespace
}  // namespace floatarm::server::store
