// A study's evaluation grids as sweeps (store.hpp, study_sweep), on every
// backend: one sweep per (study, grid key), found again by a resumed study
// without its points inserted twice; its points queued for any worker like a
// user's sweep's; left out of the users' sweep list and of the queue limit;
// and cancelled when its study stops (finish_study with any outcome,
// cancel_study, expire_leases failing the study), leaving sweeps that have
// finished and other studies' sweeps as they were.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "store_contract.hpp"

namespace floatarm::server::store {
namespace {

using testing::grid_points;
using testing::succeeded_outcome;

constexpr TimeMs kShortLeaseMs = 50;

StoreOptions short_lease() {
  StoreOptions options;
  options.lease_ms = kShortLeaseMs;
  return options;
}

// Long enough for a lease of kShortLeaseMs taken now to have passed by any
// clock here (as contract_leases_test.cpp waits).
void sleep_past_lease() {
  std::this_thread::sleep_for(std::chrono::milliseconds(2 * kShortLeaseMs + 30));
}

StudyOutcome study_outcome(State state) {
  StudyOutcome outcome;
  outcome.state = state;
  outcome.result_json = "{\"best\":[1]}";
  if (state == State::Failed) outcome.error = "the optimiser gave up";
  return outcome;
}

// The outcome of every point in `claimed`, succeeded, under its claim's attempt.
std::vector<PointOutcome> succeeded_outcomes(const std::vector<PointRow>& claimed) {
  std::vector<PointOutcome> outcomes;
  for (const PointRow& point : claimed) {
    outcomes.push_back(succeeded_outcome(point.index, 0.01, point.attempts));
  }
  return outcomes;
}

class StoreStudySweeps : public testing::StoreContract {
 protected:
  // A study claimed by `worker`, as the run that makes its grids holds it.
  std::int64_t running_study(Store& s, const std::string& worker = "study-runner") {
    const std::int64_t id = s.insert_study("{\"study\":1}", 10);
    const auto claimed = s.claim_study(worker);
    EXPECT_TRUE(claimed && claimed->id == id) << "the test's study is the oldest queued";
    return id;
  }

  // A sweep that finished: both of its points claimed and succeeded.
  std::int64_t finished_sweep(Store& s, std::int64_t study, const std::string& key) {
    const std::int64_t id = s.study_sweep(study, key, "{\"grid\":\"done\"}", grid_points(2));
    const auto claimed = s.claim_points(id, "w-done", 2);
    EXPECT_EQ(s.finish_points(id, "w-done", succeeded_outcomes(claimed)), 2u);
    EXPECT_EQ(s.sweep(id)->state, State::Succeeded);
    return id;
  }

  // The sweep's state, whether its cancel was requested and when it finished,
  // to show that a call left it alone.
  struct Snapshot {
    State state = State::Queued;
    bool cancel_requested = false;
    TimeMs finished_ms = 0;
    std::uint64_t queued = 0;
    bool operator==(const Snapshot&) const = default;
  };
  Snapshot snapshot(Store& s, std::int64_t sweep) {
    const auto row = s.sweep(sweep);
    EXPECT_TRUE(row) << "no sweep " << sweep;
    if (!row) return {};
    return Snapshot{row->state, row->cancel_requested, row->finished_ms, row->counts.queued};
  }

  // A sweep whose study stopped: its queued points were cancelled at once and
  // `running` of them still run, so it ends when they do.
  void expect_cancelling(Store& s, std::int64_t sweep, std::uint64_t running) {
    const auto row = s.sweep(sweep);
    ASSERT_TRUE(row);
    EXPECT_TRUE(row->cancel_requested);
    EXPECT_EQ(row->counts.queued, 0u);
    EXPECT_EQ(row->counts.running, running);
    EXPECT_EQ(row->state, running > 0 ? State::Running : State::Cancelled);
    EXPECT_TRUE(counters_match_rows(s, sweep));
  }
};

TEST_P(StoreStudySweeps, TheSameStudyAndKeyFindTheSweepWithoutInsertingItsPointsAgain) {
  Store& s = store();
  const std::int64_t study = s.insert_study("{}", 10);
  const std::int64_t first = s.study_sweep(study, "grid-a", "{\"grid\":\"a\"}", grid_points(5));
  // A resumed run asks again (with the same grid, here told differently to
  // show that what is stored stands).
  const std::int64_t again = s.study_sweep(study, "grid-a", "{\"grid\":\"other\"}", grid_points(9));
  EXPECT_EQ(again, first);
  EXPECT_EQ(count_rows("sweeps"), 1);
  EXPECT_EQ(count_rows("sweep_points"), 5);
  const auto sweep = s.sweep(first);
  ASSERT_TRUE(sweep);
  EXPECT_EQ(sweep->spec_json, "{\"grid\":\"a\"}");
  EXPECT_EQ(sweep->total_points, 5u);
  EXPECT_EQ(sweep->counts.queued, 5u);
  EXPECT_TRUE(counters_match_rows(first));

  // Points done before the resume stay done: the sweep is found as it is.
  const auto claimed = s.claim_points(first, "w", 2);
  ASSERT_EQ(s.finish_points(first, "w", succeeded_outcomes(claimed)), 2u);
  EXPECT_EQ(s.study_sweep(study, "grid-a", "{\"grid\":\"a\"}", grid_points(5)), first);
  EXPECT_EQ(s.sweep(first)->counts.succeeded, 2u);
  EXPECT_EQ(s.sweep(first)->counts.queued, 3u);
  EXPECT_EQ(count_rows("sweep_points"), 5);
}

// Runs of one study in several processes asking for the same grid at once
// get one sweep, its points inserted once.
TEST_P(StoreStudySweeps, ConcurrentCallsUnderOneKeyMakeOneSweep) {
  constexpr int kProcesses = 4;
  const std::int64_t study = store().insert_study("{}", 10);
  std::vector<std::unique_ptr<Store>> stores;
  for (int p = 0; p < kProcesses; ++p) stores.push_back(open());
  std::vector<std::int64_t> ids(kProcesses, 0);
  std::vector<std::thread> threads;
  for (int p = 0; p < kProcesses; ++p) {
    threads.emplace_back(
        [&, p] { ids[p] = stores[p]->study_sweep(study, "grid", "{}", grid_points(200)); });
  }
  for (auto& thread : threads) thread.join();
  for (int p = 1; p < kProcesses; ++p) EXPECT_EQ(ids[p], ids[0]) << "process " << p;
  EXPECT_EQ(count_rows("sweeps"), 1);
  EXPECT_EQ(count_rows("sweep_points"), 200);
  EXPECT_TRUE(counters_match_rows(ids[0]));
}

TEST_P(StoreStudySweeps, AnotherStudyOrAnotherKeyIsAnotherSweep) {
  Store& s = store();
  const std::int64_t study = s.insert_study("{}", 10);
  const std::int64_t other_study = s.insert_study("{}", 10);
  const std::int64_t a = s.study_sweep(study, "grid-a", "{}", grid_points(3));
  const std::int64_t b = s.study_sweep(study, "grid-b", "{}", grid_points(4));
  const std::int64_t other = s.study_sweep(other_study, "grid-a", "{}", grid_points(2));
  EXPECT_NE(a, b);
  EXPECT_NE(a, other);
  EXPECT_NE(b, other);
  EXPECT_EQ(count_rows("sweeps"), 3);
  EXPECT_EQ(count_rows("sweep_points"), 3 + 4 + 2);
  // A user's sweep is never one of a study's, whatever it holds.
  const std::int64_t users = s.insert_sweep("{}", grid_points(3));
  EXPECT_NE(users, a);
  EXPECT_EQ(s.study_sweep(study, "grid-a", "{}", grid_points(3)), a);
  EXPECT_EQ(s.study_sweep(other_study, "grid-a", "{}", grid_points(2)), other);
}

TEST_P(StoreStudySweeps, ItsPointsAreQueuedForAnyWorkerAndEndTheSweep) {
  Store& s = store();
  const std::int64_t study = running_study(s);
  const std::int64_t sweep = s.study_sweep(study, "grid", "{}", grid_points(4));
  const auto queued = s.queued_sweeps();
  ASSERT_EQ(queued.size(), 1u);
  EXPECT_EQ(queued[0].id, sweep);
  EXPECT_EQ(queued[0].queued, 4u);

  // Two workers share it as they share a user's sweep.
  const auto first = s.claim_points(sweep, "w1", 3);
  const auto second = s.claim_points(sweep, "w2", 3);
  ASSERT_EQ(first.size(), 3u);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(first[0].index, 0u);
  EXPECT_EQ(second[0].index, 3u);
  EXPECT_EQ(s.sweep(sweep)->state, State::Running);
  EXPECT_TRUE(s.queued_sweeps().empty());
  EXPECT_EQ(s.finish_points(sweep, "w1", succeeded_outcomes(first)), 3u);
  EXPECT_EQ(s.finish_points(sweep, "w2", succeeded_outcomes(second)), 1u);
  const auto done = s.sweep(sweep);
  EXPECT_EQ(done->state, State::Succeeded);
  EXPECT_FALSE(done->cancel_requested);
  EXPECT_EQ(done->counts.succeeded, 4u);
  EXPECT_TRUE(counters_match_rows(sweep));
  EXPECT_EQ(s.finished_points(sweep).size(), 4u);
  EXPECT_EQ(s.study(study)->state, State::Running) << "the study's run goes on";
}

TEST_P(StoreStudySweeps, ASweepReadsBackItsStudyAndAUsersSweepNone) {
  Store& s = store();
  const std::int64_t study = s.insert_study("{}", 10);
  const std::int64_t users = s.insert_sweep("{}", grid_points(2));
  const std::int64_t grid = s.study_sweep(study, "grid", "{}", grid_points(2));
  EXPECT_EQ(s.sweep(users)->study_id, 0);
  EXPECT_EQ(s.sweep(grid)->study_id, study);
  // Through every read of a sweep row.
  s.claim_points(grid, "w", 1);
  EXPECT_EQ(s.sweep(grid)->study_id, study);
  EXPECT_EQ(s.points(grid, PointFilter{}, Page{}).total, 2u);
  for (const SweepRow& row : s.sweeps(std::nullopt, Page{}).items) EXPECT_EQ(row.study_id, 0);
}

TEST_P(StoreStudySweeps, TheUsersSweepListAndItsTotalLeaveStudySweepsOut) {
  Store& s = store();
  const std::int64_t study = s.insert_study("{}", 10);
  const std::int64_t first = s.insert_sweep("{}", grid_points(2));
  s.study_sweep(study, "grid-a", "{}", grid_points(2));
  const std::int64_t second = s.insert_sweep("{}", grid_points(2));
  s.study_sweep(study, "grid-b", "{}", grid_points(2));

  const PageOf<SweepRow> all = s.sweeps(std::nullopt, Page{});
  EXPECT_EQ(all.total, 2u);
  ASSERT_EQ(all.items.size(), 2u);
  EXPECT_EQ(all.items[0].id, second) << "newest first";
  EXPECT_EQ(all.items[1].id, first);
  const PageOf<SweepRow> queued = s.sweeps(State::Queued, Page{});
  EXPECT_EQ(queued.total, 2u);
  EXPECT_EQ(queued.items.size(), 2u);
  // A page past the users' sweeps is empty, its total still theirs.
  const PageOf<SweepRow> past = s.sweeps(std::nullopt, Page{10, 2});
  EXPECT_TRUE(past.items.empty());
  EXPECT_EQ(past.total, 2u);
}

TEST_P(StoreStudySweeps, AStudysListHoldsItsGridsOnlyNewestFirstWithItsTotal) {
  Store& s = store();
  const std::int64_t study = s.insert_study("{}", 10);
  const std::int64_t other = s.insert_study("{}", 10);
  s.insert_sweep("{}", grid_points(2));
  const std::int64_t a = s.study_sweep(study, "grid-a", "{}", grid_points(2));
  s.study_sweep(other, "grid-x", "{}", grid_points(2));
  const std::int64_t b = s.study_sweep(study, "grid-b", "{}", grid_points(2));
  s.claim_points(b, "w", 1);

  const PageOf<SweepRow> grids = s.sweeps(std::nullopt, Page{}, study);
  EXPECT_EQ(grids.total, 2u);
  ASSERT_EQ(grids.items.size(), 2u);
  EXPECT_EQ(grids.items[0].id, b) << "newest first";
  EXPECT_EQ(grids.items[1].id, a);
  for (const SweepRow& row : grids.items) EXPECT_EQ(row.study_id, study);
  // With a state, and paged: the total stays the filtered one.
  const PageOf<SweepRow> running = s.sweeps(State::Running, Page{}, study);
  EXPECT_EQ(running.total, 1u);
  ASSERT_EQ(running.items.size(), 1u);
  EXPECT_EQ(running.items[0].id, b);
  const PageOf<SweepRow> second = s.sweeps(std::nullopt, Page{1, 1}, study);
  ASSERT_EQ(second.items.size(), 1u);
  EXPECT_EQ(second.items[0].id, a);
  EXPECT_EQ(second.total, 2u);
  EXPECT_EQ(s.sweeps(std::nullopt, Page{}, 999).total, 0u) << "no such study: nothing";
}

TEST_P(StoreStudySweeps, AQueueLimitDoesNotRefuseItAndItsPointsCountInTheQueue) {
  Store& s = store();
  constexpr std::uint64_t kLimit = 3;
  const std::int64_t study = s.insert_study("{}", 10);  // 1 unit
  ASSERT_TRUE(s.admit_job("{}", kLimit).id);             // 2
  ASSERT_TRUE(s.admit_job("{}", kLimit).id);             // 3: the queue is full
  EXPECT_FALSE(s.admit_job("{}", kLimit).id);
  // The study's grid is part of a unit already admitted, so it is not refused.
  const std::int64_t sweep = s.study_sweep(study, "grid", "{}", grid_points(5));
  EXPECT_EQ(s.sweep(sweep)->counts.queued, 5u);
  EXPECT_EQ(s.queued_units(), 3u + 5u);
  const Admission refused = s.admit_sweep("{}", grid_points(1), kLimit + 5);
  EXPECT_FALSE(refused.id) << "its points take room in the queue";
  EXPECT_EQ(refused.queued, 3u + 5u);
  s.claim_points(sweep, "w", 2);
  EXPECT_EQ(s.queued_units(), 3u + 3u);
  EXPECT_EQ(s.running_units(), 2u);
}

TEST_P(StoreStudySweeps, ASweepWithoutPointsIsDoneAtOnce) {
  Store& s = store();
  const std::int64_t study = s.insert_study("{}", 10);
  const std::int64_t sweep = s.study_sweep(study, "empty", "{}", {});
  const auto row = s.sweep(sweep);
  EXPECT_EQ(row->state, State::Succeeded);
  EXPECT_GT(row->finished_ms, 0);
  EXPECT_EQ(row->total_points, 0u);
  EXPECT_TRUE(s.queued_sweeps().empty());
  EXPECT_EQ(s.study_sweep(study, "empty", "{}", {}), sweep);
}

// A running study asked to cancel: its grids stop with the request (their
// queued points at once; a running point's holder sees the cancel at its next
// renewal and its finish ends the sweep cancelled). A grid that finished,
// another study's grid and a user's sweep stay as they were.
TEST_P(StoreStudySweeps, CancellingAStudyCancelsItsOpenSweepsAndNothingElse) {
  Store& s = store();
  const std::int64_t study = running_study(s);
  const std::int64_t other_study = s.insert_study("{}", 10);
  const std::int64_t done = finished_sweep(s, study, "grid-done");
  const std::int64_t open = s.study_sweep(study, "grid-open", "{}", grid_points(4));
  const std::int64_t others = s.study_sweep(other_study, "grid-open", "{}", grid_points(3));
  const std::int64_t users = s.insert_sweep("{}", grid_points(3));
  const auto running = s.claim_points(open, "w1", 1);
  ASSERT_EQ(running.size(), 1u);
  const Snapshot done_before = snapshot(s, done);
  const Snapshot others_before = snapshot(s, others);
  const Snapshot users_before = snapshot(s, users);

  const CancelResult cancel = s.cancel_study(study);
  EXPECT_TRUE(cancel.found);
  EXPECT_FALSE(cancel.conflict);
  expect_cancelling(s, open, 1);
  EXPECT_EQ(count_points(open, State::Cancelled), 3u);
  EXPECT_EQ(snapshot(s, done), done_before);
  EXPECT_EQ(snapshot(s, others), others_before);
  EXPECT_EQ(snapshot(s, users), users_before);
  EXPECT_EQ(s.queued_units(), 1u + 3u + 3u) << "the other study and its grid, the user's sweep";

  const std::vector<HeldUnit> held = {
      {UnitKind::Point, open, running[0].index, claim_of(running[0])}};
  const auto status = s.renew_leases("process-w1", held);
  ASSERT_EQ(status.size(), 1u);
  EXPECT_TRUE(status[0].held);
  EXPECT_TRUE(status[0].cancel_requested) << "the holder learns of it";
  EXPECT_EQ(s.finish_points(open, "w1", succeeded_outcomes(running)), 1u);
  const auto ended = s.sweep(open);
  EXPECT_EQ(ended->state, State::Cancelled);
  EXPECT_EQ(ended->counts.succeeded, 1u);
  EXPECT_TRUE(counters_match_rows(open));
  EXPECT_EQ(snapshot(s, others), others_before);
}

TEST_P(StoreStudySweeps, CancellingAQueuedStudyCancelsItsSweepsAtOnce) {
  Store& s = store();
  const std::int64_t study = s.insert_study("{}", 10);
  const std::int64_t sweep = s.study_sweep(study, "grid", "{}", grid_points(3));
  const CancelResult cancel = s.cancel_study(study);
  EXPECT_EQ(cancel.state, State::Cancelled);
  expect_cancelling(s, sweep, 0);
  EXPECT_GT(s.sweep(sweep)->finished_ms, 0);
  EXPECT_EQ(count_points(sweep, State::Cancelled), 3u);
  EXPECT_EQ(s.queued_units(), 0u);
  EXPECT_TRUE(s.queued_sweeps().empty());
  // Cancelling the final study again changes nothing.
  EXPECT_TRUE(s.cancel_study(study).conflict);
  EXPECT_EQ(s.sweep(sweep)->state, State::Cancelled);
}

TEST_P(StoreStudySweeps, FinishingAStudyCancelsItsOpenSweepsWhateverTheOutcome) {
  for (const State outcome : {State::Succeeded, State::Failed, State::Cancelled}) {
    SCOPED_TRACE(to_string(outcome));
    Store& s = store();
    const std::string worker = "runner-" + std::string(to_string(outcome));
    const std::int64_t study = running_study(s, worker);
    const std::int64_t other_study = s.insert_study("{}", 10);
    const std::int64_t done = finished_sweep(s, study, "grid-done");
    const std::int64_t open = s.study_sweep(study, "grid-open", "{}", grid_points(4));
    const std::int64_t others = s.study_sweep(other_study, "grid", "{}", grid_points(2));
    const auto running = s.claim_points(open, "w1", 1);
    ASSERT_EQ(running.size(), 1u);
    const Snapshot done_before = snapshot(s, done);
    const Snapshot others_before = snapshot(s, others);

    ASSERT_TRUE(s.finish_study(study, Claim{worker, 1}, study_outcome(outcome)));
    EXPECT_EQ(s.study(study)->state, outcome);
    expect_cancelling(s, open, 1);
    EXPECT_EQ(snapshot(s, done), done_before);
    EXPECT_EQ(snapshot(s, others), others_before);
    EXPECT_EQ(s.finish_points(open, "w1", succeeded_outcomes(running)), 1u);
    EXPECT_EQ(s.sweep(open)->state, State::Cancelled);
    EXPECT_TRUE(counters_match_rows(open));

    // The other study is left queued: cancel it so the next round's study is
    // the oldest queued one.
    s.cancel_study(other_study);
  }
}

// A finish that does not hold the study changes nothing, its grids included.
TEST_P(StoreStudySweeps, AFencedOutFinishLeavesTheSweepsAlone) {
  Store& s = store();
  const std::int64_t study = running_study(s, "runner");
  const std::int64_t sweep = s.study_sweep(study, "grid", "{}", grid_points(3));
  EXPECT_FALSE(s.finish_study(study, Claim{"someone-else", 1}, study_outcome(State::Failed)));
  EXPECT_FALSE(s.finish_study(study, Claim{"runner", 2}, study_outcome(State::Failed)));
  const auto row = s.sweep(sweep);
  EXPECT_EQ(row->state, State::Queued);
  EXPECT_FALSE(row->cancel_requested);
  EXPECT_EQ(row->counts.queued, 3u);
}

// expire_leases failing a study past max_attempts ends its grids with it: the
// queued points at once, and a point whose lease passed in the same call ends
// cancelled (its sweep's cancel was requested) rather than failed.
TEST_P(StoreStudySweeps, AStudyFailedByExpiredLeasesCancelsItsSweeps) {
  Store& s = store(short_lease());
  const std::int64_t study = running_study(s);
  const std::int64_t done = finished_sweep(s, study, "grid-done");
  const std::int64_t open = s.study_sweep(study, "grid-open", "{}", grid_points(3));
  ASSERT_EQ(s.claim_points(open, "w1", 1).size(), 1u);
  const Snapshot done_before = snapshot(s, done);
  sleep_past_lease();

  const RecoveryReport report = s.expire_leases(1);
  EXPECT_EQ(report.studies_abandoned, 1u);
  EXPECT_EQ(report.points_requeued, 0u);
  EXPECT_EQ(s.study(study)->state, State::Failed);
  expect_cancelling(s, open, 0);
  EXPECT_EQ(count_points(open, State::Cancelled), 3u)
      << "the expired point too: its sweep's cancel was requested";
  EXPECT_EQ(snapshot(s, done), done_before);
  EXPECT_EQ(s.queued_units(), 0u);
  EXPECT_EQ(s.running_units(), 0u);
}

// The case where reading the sweep's cancel flag before the study's cascade
// shows: the point has attempts left when its study runs out of them, so it
// would be queued again into a sweep whose cancel was requested, which no
// worker claims (queued_sweeps leaves it out) and which then never ends.
TEST_P(StoreStudySweeps, APointExpiringWithItsFailedStudyIsNotQueuedAgain) {
  constexpr int kMaxAttempts = 2;
  Store& s = store(short_lease());
  const std::int64_t study = running_study(s, "runner-1");
  sleep_past_lease();
  ASSERT_EQ(s.expire_leases(kMaxAttempts).studies_requeued, 1u);
  ASSERT_TRUE(s.claim_study("runner-2"));  // its last attempt
  const std::int64_t sweep = s.study_sweep(study, "grid", "{}", grid_points(2));
  ASSERT_EQ(s.claim_points(sweep, "w1", 1).size(), 1u);  // its first attempt
  sleep_past_lease();

  const RecoveryReport report = s.expire_leases(kMaxAttempts);
  EXPECT_EQ(report.studies_abandoned, 1u);
  EXPECT_EQ(report.points_requeued, 0u);
  expect_cancelling(s, sweep, 0);
  EXPECT_EQ(count_points(sweep, State::Cancelled), 2u);
  EXPECT_EQ(s.queued_units(), 0u);
}

// A late run (its study failed meanwhile) asking for a new grid gets one that
// is cancelled at once, so no grid of a stopped study waits for workers.
TEST_P(StoreStudySweeps, AGridOfAStudyThatHasStoppedIsCancelledAtOnce) {
  Store& s = store();
  const std::int64_t cancelled = s.insert_study("{}", 10);
  s.cancel_study(cancelled);
  const std::int64_t sweep = s.study_sweep(cancelled, "late", "{}", grid_points(3));
  expect_cancelling(s, sweep, 0);
  EXPECT_EQ(s.sweep(sweep)->study_id, cancelled);
  EXPECT_TRUE(s.queued_sweeps().empty());
  EXPECT_EQ(s.queued_units(), 0u);
  EXPECT_EQ(s.study_sweep(cancelled, "late", "{}", grid_points(3)), sweep);

  // Asked to cancel while running is a stop too.
  const std::int64_t cancelling = running_study(s);
  EXPECT_EQ(s.cancel_study(cancelling).state, State::Running);
  expect_cancelling(s, s.study_sweep(cancelling, "late", "{}", grid_points(2)), 0);
  EXPECT_EQ(s.queued_units(), 0u);
}

FLOATARM_STORE_BACKENDS(StoreStudySweeps);

}  // namespace
}  // namespace floatarm::server::store
