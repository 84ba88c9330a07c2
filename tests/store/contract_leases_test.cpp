// Leases and fencing, on every backend (store.hpp: "Fencing", "Leases"): a
// claim whose lease passed is taken back by expire_leases with its attempt
// counted, and from then on its old Claim can neither finish nor release the
// unit, whichever worker holds it next; past max_attempts the unit fails with
// a reason naming the attempts; renewing keeps a unit past many lease
// lengths; concurrent expiries move each row once.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "store_contract.hpp"

namespace floatarm::server::store {
namespace {

using ::testing::HasSubstr;
using testing::grid_points;
using testing::succeeded_outcome;

constexpr TimeMs kLeaseMs = 50;

StoreOptions short_lease(TimeMs lease_ms = kLeaseMs) {
  StoreOptions options;
  options.lease_ms = lease_ms;
  return options;
}

// Long enough for a lease of `lease_ms` taken now to have passed by any clock here.
void sleep_past_lease(TimeMs lease_ms = kLeaseMs) {
  std::this_thread::sleep_for(std::chrono::milliseconds(2 * lease_ms + 30));
}

JobOutcome job_outcome(const std::string& marker) {
  JobOutcome outcome;
  outcome.state = State::Succeeded;
  outcome.summary_json = "{\"by\":\"" + marker + "\"}";
  outcome.result_json = "{\"by\":\"" + marker + "\"}";
  return outcome;
}

StudyOutcome study_outcome(const std::string& marker) {
  StudyOutcome outcome;
  outcome.state = State::Succeeded;
  outcome.result_json = "{\"by\":\"" + marker + "\"}";
  return outcome;
}

bool no_moves(const RecoveryReport& r) {
  return r.jobs_requeued + r.jobs_abandoned + r.points_requeued + r.points_abandoned +
             r.studies_requeued + r.studies_abandoned ==
         0;
}

class StoreFencing : public testing::StoreContract {};

TEST_P(StoreFencing, AClaimTakesALeaseByTheDatabaseClock) {
  Store& s = store(short_lease(5000));
  EXPECT_EQ(s.lease_ms(), 5000);
  s.insert_job("{}");
  const TimeMs before = now_ms();
  const auto job = s.claim_job("w1");
  ASSERT_TRUE(job);
  // The database's clock is this machine's here: the lease ends about
  // lease_ms after the claim (a second of slack either side).
  EXPECT_GT(job->lease_expires_ms, before + 5000 - 1000);
  EXPECT_LT(job->lease_expires_ms, now_ms() + 5000 + 1000);
  EXPECT_EQ(s.job(job->id)->lease_expires_ms, job->lease_expires_ms);
  // A live lease is not expired.
  EXPECT_TRUE(no_moves(s.expire_leases(3)));
  EXPECT_EQ(s.job(job->id)->state, State::Running);
}

// The heart of fencing: after its lease was taken back, the first claim's
// finish and release change nothing, and the second claim's outcome stands.
TEST_P(StoreFencing, AnExpiredJobClaimCannotFinishOrReleaseTheNextAttempt) {
  Store& s = store(short_lease());
  const auto id = s.insert_job("{}");
  const auto first = s.claim_job("w1");
  ASSERT_TRUE(first);
  ASSERT_EQ(first->attempts, 1);
  sleep_past_lease();
  const RecoveryReport report = s.expire_leases(3);
  EXPECT_EQ(report.jobs_requeued, 1u);
  EXPECT_EQ(report.jobs_abandoned, 0u);
  auto row = s.job(id);
  EXPECT_EQ(row->state, State::Queued);
  EXPECT_EQ(row->attempts, 1) << "the expired attempt is counted";
  EXPECT_EQ(row->lease_expires_ms, 0);

  // Not yet claimed again: the old claim still holds nothing.
  EXPECT_FALSE(s.finish_job(id, claim_of(*first), job_outcome("w1")));
  EXPECT_EQ(s.job(id)->state, State::Queued);

  const auto second = s.claim_job("w2");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->id, id);
  EXPECT_EQ(second->attempts, 2);
  EXPECT_EQ(second->worker, "w2");

  EXPECT_FALSE(s.finish_job(id, claim_of(*first), job_outcome("w1")));
  EXPECT_FALSE(s.release_job(id, claim_of(*first)));
  row = s.job(id);
  EXPECT_EQ(row->state, State::Running);
  EXPECT_EQ(row->worker, "w2");
  EXPECT_EQ(row->attempts, 2);
  EXPECT_EQ(s.queued_units(), 0u);

  ASSERT_TRUE(s.finish_job(id, claim_of(*second), job_outcome("w2")));
  row = s.job(id);
  EXPECT_EQ(row->state, State::Succeeded);
  EXPECT_THAT(row->result_json, HasSubstr("w2"));
  // A unit never ends twice, not even by the claim that ended it.
  EXPECT_FALSE(s.finish_job(id, claim_of(*second), job_outcome("again")));
  EXPECT_FALSE(s.finish_job(id, claim_of(*first), job_outcome("w1")));
  EXPECT_THAT(s.job(id)->result_json, HasSubstr("w2"));
}

// Fencing is on the attempt too: the same worker name claiming again does
// not make its old claim valid.
TEST_P(StoreFencing, TheSameWorkersEarlierAttemptIsFencedToo) {
  Store& s = store(short_lease());
  const auto id = s.insert_job("{}");
  const auto first = s.claim_job("w");
  ASSERT_TRUE(first);
  sleep_past_lease();
  ASSERT_EQ(s.expire_leases(3).jobs_requeued, 1u);
  const auto second = s.claim_job("w");
  ASSERT_TRUE(second);
  ASSERT_EQ(second->attempts, first->attempts + 1);
  EXPECT_FALSE(s.release_job(id, claim_of(*first)));
  EXPECT_FALSE(s.finish_job(id, claim_of(*first), job_outcome("old")));
  EXPECT_EQ(s.job(id)->state, State::Running);
  EXPECT_TRUE(s.release_job(id, claim_of(*second)));
  const auto row = s.job(id);
  EXPECT_EQ(row->state, State::Queued);
  EXPECT_EQ(row->attempts, first->attempts) << "a release gives its attempt back";
}

TEST_P(StoreFencing, AnExpiredPointClaimCannotFinishOrReleaseTheNextAttempt) {
  Store& s = store(short_lease());
  const auto sweep = s.insert_sweep("{}", grid_points(4));
  const auto first = s.claim_points(sweep, "w1", 2);
  ASSERT_EQ(first.size(), 2u);
  sleep_past_lease();
  EXPECT_EQ(s.expire_leases(3).points_requeued, 2u);
  EXPECT_TRUE(counters_match_rows(sweep));
  EXPECT_EQ(count_points(sweep, State::Queued), 4u);

  const auto second = s.claim_points(sweep, "w2", 2);
  ASSERT_EQ(second.size(), 2u);
  EXPECT_EQ(second[0].index, first[0].index) << "the requeued points are the lowest again";
  EXPECT_EQ(second[0].attempts, 2);

  std::vector<PointOutcome> stale;
  for (const PointRow& p : first) {
    PointOutcome o = succeeded_outcome(p.index, 0.5);
    o.attempt = p.attempts;
    stale.push_back(o);
  }
  EXPECT_EQ(s.finish_points(sweep, "w1", stale), 0u);
  // The right worker name with the old attempt is stale too.
  EXPECT_EQ(s.finish_points(sweep, "w2", stale), 0u);
  EXPECT_FALSE(s.release_point(sweep, first[0].index, claim_of(first[0])));
  EXPECT_EQ(count_points(sweep, State::Running), 2u);
  EXPECT_TRUE(counters_match_rows(sweep));

  std::vector<PointOutcome> current;
  for (const PointRow& p : second) {
    PointOutcome o = succeeded_outcome(p.index, 0.25);
    o.attempt = p.attempts;
    current.push_back(o);
  }
  EXPECT_EQ(s.finish_points(sweep, "w2", current), 2u);
  EXPECT_EQ(s.finish_points(sweep, "w2", current), 0u) << "a point never ends twice";
  EXPECT_EQ(count_points(sweep, State::Succeeded), 2u);
  EXPECT_TRUE(counters_match_rows(sweep));
  for (const PointRow& p : s.finished_points(sweep)) {
    EXPECT_THAT(p.result_json, HasSubstr("0.25")) << "point " << p.index;
    EXPECT_EQ(p.worker, "w2");
  }
}

TEST_P(StoreFencing, AnExpiredStudyClaimCannotFinishOrReleaseTheNextAttempt) {
  Store& s = store(short_lease());
  const auto id = s.insert_study("{}", 10);
  const auto first = s.claim_study("w1");
  ASSERT_TRUE(first);
  sleep_past_lease();
  EXPECT_EQ(s.expire_leases(3).studies_requeued, 1u);
  EXPECT_EQ(s.study(id)->state, State::Queued);
  const auto second = s.claim_study("w2");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->attempts, 2);
  EXPECT_FALSE(s.finish_study(id, claim_of(*first), study_outcome("w1")));
  EXPECT_FALSE(s.release_study(id, claim_of(*first)));
  EXPECT_EQ(s.study(id)->state, State::Running);
  EXPECT_EQ(s.study(id)->worker, "w2");
  ASSERT_TRUE(s.finish_study(id, claim_of(*second), study_outcome("w2")));
  const auto row = s.study(id);
  EXPECT_EQ(row->state, State::Succeeded);
  EXPECT_THAT(row->result_json, HasSubstr("w2"));
  EXPECT_FALSE(s.finish_study(id, claim_of(*second), study_outcome("again")));
}

// Each expiry counts an attempt; at max_attempts the unit fails with a
// reason naming the attempts and the last holder, and its sweep ends.
TEST_P(StoreFencing, PastMaxAttemptsAUnitFailsWithTheReason) {
  constexpr int kMaxAttempts = 3;
  Store& s = store(short_lease());
  const auto job = s.insert_job("{}");
  const auto sweep = s.insert_sweep("{}", grid_points(1));
  const auto study = s.insert_study("{}", 10);
  for (int attempt = 1; attempt <= kMaxAttempts; ++attempt) {
    SCOPED_TRACE(::testing::Message() << "attempt " << attempt);
    const std::string worker = "w" + std::to_string(attempt);
    ASSERT_TRUE(s.claim_job(worker));
    ASSERT_EQ(s.claim_points(sweep, worker, 1).size(), 1u);
    ASSERT_TRUE(s.claim_study(worker));
    sleep_past_lease();
    const RecoveryReport report = s.expire_leases(kMaxAttempts);
    const bool last = attempt == kMaxAttempts;
    EXPECT_EQ(report.jobs_requeued, last ? 0u : 1u);
    EXPECT_EQ(report.jobs_abandoned, last ? 1u : 0u);
    EXPECT_EQ(report.points_requeued, last ? 0u : 1u);
    EXPECT_EQ(report.points_abandoned, last ? 1u : 0u);
    EXPECT_EQ(report.studies_requeued, last ? 0u : 1u);
    EXPECT_EQ(report.studies_abandoned, last ? 1u : 0u);
    EXPECT_EQ(s.job(job)->attempts, attempt);
    EXPECT_TRUE(counters_match_rows(sweep));
  }
  const std::string attempts = std::to_string(kMaxAttempts) + " attempts";
  const auto job_row = s.job(job);
  EXPECT_EQ(job_row->state, State::Failed);
  EXPECT_THAT(job_row->error, HasSubstr(attempts));
  EXPECT_THAT(job_row->error, HasSubstr("w3")) << "names the last holder";
  const auto point = s.points(sweep, PointFilter{}, Page{}).items.at(0);
  EXPECT_EQ(point.state, State::Failed);
  EXPECT_THAT(point.error, HasSubstr(attempts));
  EXPECT_TRUE(is_final(s.sweep(sweep)->state)) << "nothing is left of the sweep";
  const auto study_row = s.study(study);
  EXPECT_EQ(study_row->state, State::Failed);
  EXPECT_THAT(study_row->error, HasSubstr(attempts));
  EXPECT_EQ(s.queued_units(), 0u);
  EXPECT_EQ(s.running_units(), 0u);
  // Final rows are never changed again.
  EXPECT_TRUE(no_moves(s.expire_leases(kMaxAttempts)));
}

// A unit whose cancel was requested and whose lease then passed ends
// cancelled, not queued for another attempt.
TEST_P(StoreFencing, AnExpiredUnitWhoseCancelWasRequestedEndsCancelled) {
  Store& s = store(short_lease());
  const auto job = s.insert_job("{}");
  const auto sweep = s.insert_sweep("{}", grid_points(3));
  ASSERT_TRUE(s.claim_job("w"));
  ASSERT_EQ(s.claim_points(sweep, "w", 1).size(), 1u);
  EXPECT_EQ(s.cancel_job(job).state, State::Running);
  EXPECT_TRUE(s.cancel_sweep(sweep).found);
  sleep_past_lease();
  s.expire_leases(3);
  EXPECT_EQ(s.job(job)->state, State::Cancelled);
  EXPECT_EQ(count_points(sweep, State::Cancelled), 3u);
  EXPECT_EQ(s.sweep(sweep)->state, State::Cancelled);
  EXPECT_TRUE(counters_match_rows(sweep));
  EXPECT_EQ(s.queued_units(), 0u);
}

// renew_leases keeps units alive over many lease lengths; once a unit is
// taken back it reports held=false, and it reports a cancel request.
TEST_P(StoreFencing, RenewingKeepsUnitsPastManyLeaseLengths) {
  constexpr TimeMs kLease = 100;
  Store& s = store(short_lease(kLease));
  ProcessInfo process;
  process.id = "host/1/1";
  process.host = "host";
  process.pid = 1;
  process.started_ms = now_ms();
  process.role = "worker";
  process.threads = 2;
  s.register_process(process);
  const std::string worker = process.id + "#0";

  const auto job = s.insert_job("{}");
  const auto sweep = s.insert_sweep("{}", grid_points(2));
  const auto study = s.insert_study("{}", 5);
  const auto job_row = s.claim_job(worker);
  const auto points = s.claim_points(sweep, worker, 1);
  const auto study_row = s.claim_study(worker);
  ASSERT_TRUE(job_row && study_row);
  ASSERT_EQ(points.size(), 1u);
  const std::vector<HeldUnit> held = {
      {UnitKind::Job, job, 0, claim_of(*job_row)},
      {UnitKind::Point, sweep, points[0].index, claim_of(points[0])},
      {UnitKind::Study, study, 0, claim_of(*study_row)}};

  const auto start = std::chrono::steady_clock::now();
  for (int beat = 0; beat < 8; ++beat) {  // 8 x 40 ms: over 3 lease lengths
    std::this_thread::sleep_for(std::chrono::milliseconds(kLease * 2 / 5));
    const auto status = s.renew_leases(process.id, held);
    ASSERT_EQ(status.size(), held.size());
    for (std::size_t i = 0; i < held.size(); ++i) {
      EXPECT_TRUE(status[i].held) << "beat " << beat << ", unit " << i;
      EXPECT_FALSE(status[i].cancel_requested);
    }
    EXPECT_TRUE(no_moves(s.expire_leases(3))) << "beat " << beat;
  }
  ASSERT_GT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(3 * kLease));
  EXPECT_EQ(s.job(job)->state, State::Running);
  EXPECT_EQ(s.study(study)->state, State::Running);

  // A cancel is seen by the holder's next renewal.
  s.cancel_job(job);
  s.cancel_sweep(sweep);
  auto status = s.renew_leases(process.id, held);
  ASSERT_EQ(status.size(), 3u);
  EXPECT_TRUE(status[0].held && status[0].cancel_requested);
  EXPECT_TRUE(status[1].held && status[1].cancel_requested) << "a point: its sweep's cancel";
  EXPECT_TRUE(status[2].held);
  EXPECT_FALSE(status[2].cancel_requested);

  // Renewals stop: the units are taken back and are no longer held.
  sleep_past_lease(kLease);
  s.expire_leases(3);
  status = s.renew_leases(process.id, held);
  ASSERT_EQ(status.size(), 3u);
  for (std::size_t i = 0; i < held.size(); ++i) EXPECT_FALSE(status[i].held) << "unit " << i;
  EXPECT_EQ(s.study(study)->state, State::Queued);
  // A renewal of a unit not held renews nothing: the requeued study stays queued.
  EXPECT_EQ(s.study(study)->lease_expires_ms, 0);
}

// Four processes expiring at once: each row moves exactly once.
TEST_P(StoreFencing, ConcurrentExpiriesMoveEachRowOnce) {
  constexpr int kJobs = 30, kPoints = 200, kStudies = 5, kThreads = 4;
  Store& s = store(short_lease());
  for (int i = 0; i < kJobs; ++i) s.insert_job("{}");
  const auto sweep = s.insert_sweep("{}", grid_points(kPoints));
  for (int i = 0; i < kStudies; ++i) s.insert_study("{}", 3);
  for (int i = 0; i < kJobs; ++i) ASSERT_TRUE(s.claim_job("w"));
  ASSERT_EQ(s.claim_points(sweep, "w", kPoints).size(), static_cast<std::size_t>(kPoints));
  for (int i = 0; i < kStudies; ++i) ASSERT_TRUE(s.claim_study("w"));
  sleep_past_lease();

  std::vector<std::unique_ptr<Store>> stores;
  for (int t = 0; t < kThreads; ++t) stores.push_back(open(short_lease()));
  std::vector<RecoveryReport> reports(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] { reports[t] = stores[t]->expire_leases(3); });
  }
  for (auto& thread : threads) thread.join();
  RecoveryReport sum;
  for (const auto& r : reports) {
    sum.jobs_requeued += r.jobs_requeued;
    sum.points_requeued += r.points_requeued;
    sum.studies_requeued += r.studies_requeued;
    sum.jobs_abandoned += r.jobs_abandoned;
    sum.points_abandoned += r.points_abandoned;
    sum.studies_abandoned += r.studies_abandoned;
  }
  EXPECT_EQ(sum.jobs_requeued, static_cast<std::uint64_t>(kJobs));
  EXPECT_EQ(sum.points_requeued, static_cast<std::uint64_t>(kPoints));
  EXPECT_EQ(sum.studies_requeued, static_cast<std::uint64_t>(kStudies));
  EXPECT_EQ(sum.jobs_abandoned + sum.points_abandoned + sum.studies_abandoned, 0u);
  // Each row's attempt was counted once: all still at 1 (a second move would
  // have made it 2, or abandoned it).
  EXPECT_EQ(query_int("SELECT COUNT(*) FROM jobs WHERE state = 'queued' AND attempts = 1"), kJobs);
  EXPECT_EQ(query_int("SELECT COUNT(*) FROM sweep_points WHERE state = 'queued' AND attempts = 1"),
            kPoints);
  EXPECT_EQ(query_int("SELECT COUNT(*) FROM studies WHERE state = 'queued' AND attempts = 1"),
            kStudies);
  EXPECT_TRUE(counters_match_rows(sweep));
  EXPECT_EQ(s.queued_units(), static_cast<std::uint64_t>(kJobs + kPoints + kStudies));
  EXPECT_EQ(s.running_units(), 0u);
}

FLOATARM_STORE_BACKENDS(StoreFencing);

}  // namespace
}  // namespace floatarm::server::store
