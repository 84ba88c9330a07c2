// Recovery after a crash: a Store destroyed with rows still running, then a
// new Store on the same file.
#include <gtest/gtest.h>

#include "store_test_support.hpp"

namespace floatarm::server::store {
namespace {

using testing::counters_match_rows;
using testing::grid_points;
using testing::TempFolder;

constexpr int kMaxAttempts = 3;

TEST(StoreRecovery, RunningRowsAreRequeuedThenAbandoned) {
  TempFolder folder;
  const std::string path = folder.file("recovery.db");
  std::int64_t job = 0, sweep = 0, study = 0;
  {
    SqliteStore store(path);
    job = store.insert_job("{}");
    sweep = store.insert_sweep("{}", grid_points(5));
    study = store.insert_study("{}", 10);
  }
  for (int attempt = 1; attempt <= kMaxAttempts; ++attempt) {
    SCOPED_TRACE(::testing::Message() << "attempt " << attempt);
    {
      // Claim, then "crash": the Store goes away without finishing anything.
      SqliteStore store(path);
      ASSERT_TRUE(store.claim_job("w"));
      ASSERT_TRUE(store.claim_point(sweep, "w"));
      ASSERT_TRUE(store.claim_point(sweep, "w"));
      ASSERT_TRUE(store.claim_study("w"));
      EvaluationRow evaluation;
      evaluation.index = static_cast<std::uint64_t>(attempt - 1);
      evaluation.coefficients_json = "[1]";
      evaluation.components_json = "{}";
      store.append_evaluation(study, evaluation, 1.0, "{}");
    }
    SqliteStore store(path);
    const auto report = store.recover(kMaxAttempts);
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
      EXPECT_EQ(job_row->error, "abandoned after 3 attempts (the server stopped while it ran)");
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
  SqliteStore store(path);
  const auto quiet = store.recover(kMaxAttempts);
  EXPECT_EQ(quiet.jobs_requeued + quiet.points_requeued + quiet.studies_requeued, 0u);
}

TEST(StoreRecovery, ASweepWhoseLastPointsAreAbandonedEnds) {
  TempFolder folder;
  const std::string path = folder.file("recovery.db");
  std::int64_t sweep = 0;
  {
    SqliteStore store(path);
    sweep = store.insert_sweep("{}", grid_points(2));
    ASSERT_TRUE(store.claim_point(sweep, "w"));
    ASSERT_TRUE(store.claim_point(sweep, "w"));
  }
  SqliteStore store(path);
  const auto report = store.recover(1);
  EXPECT_EQ(report.points_abandoned, 2u);
  const auto row = store.sweep(sweep);
  EXPECT_EQ(row->state, State::Succeeded) << "every point ended, some failed";
  EXPECT_EQ(row->counts.failed, 2u);
  EXPECT_GT(row->finished_ms, 0);
  EXPECT_TRUE(counters_match_rows(store, sweep));
  EXPECT_EQ(store.running_units(), 0u);
}

TEST(StoreRecovery, ACancelledSweepInterruptedEndsCancelled) {
  TempFolder folder;
  const std::string path = folder.file("recovery.db");
  std::int64_t sweep = 0;
  {
    SqliteStore store(path);
    sweep = store.insert_sweep("{}", grid_points(4));
    ASSERT_TRUE(store.claim_point(sweep, "w"));
    ASSERT_EQ(store.cancel_sweep(sweep).state, State::Running);
  }
  SqliteStore store(path);
  store.recover(kMaxAttempts);
  const auto row = store.sweep(sweep);
  EXPECT_EQ(row->state, State::Cancelled);
  EXPECT_EQ(row->counts.cancelled, 4u);
  EXPECT_TRUE(counters_match_rows(store, sweep));
}

}  // namespace
}  // namespace floatarm::server::store
