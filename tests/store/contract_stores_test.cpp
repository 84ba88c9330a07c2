// Many store objects on one database, as many processes share one store
// (store.hpp: "Processes"), on every backend: each sees the others' work, none
// takes a unit another holds under a live lease, and the queue limit and
// idempotency keys hold across them under concurrent submissions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "store_contract.hpp"

namespace floatarm::server::store {
namespace {

using testing::grid_points;
using testing::succeeded_outcome;

class StoreProcesses : public testing::StoreContract {};

TEST_P(StoreProcesses, ASecondStoreSeesTheFirstsWorkAndNeverTakesALiveLease) {
  Store& a = store();
  const auto b = open();
  const auto job = a.insert_job("{\"n\":1}");
  const auto sweep = a.insert_sweep("{}", grid_points(2));
  const auto study = a.insert_study("{}", 4);
  EXPECT_EQ(b->queued_units(), 4u) << "1 job + 2 points + 1 study";

  const auto held_job = a.claim_job("a#0");
  ASSERT_EQ(a.claim_points(sweep, "a#0", 2).size(), 2u);
  const auto held_study = a.claim_study("a#0");
  ASSERT_TRUE(held_job && held_study);

  // The other process finds nothing to take, and expiring moves nothing:
  // every lease is live (the default lease is 30 s).
  EXPECT_FALSE(b->claim_job("b#0"));
  EXPECT_TRUE(b->claim_points(sweep, "b#0", 10).empty());
  EXPECT_FALSE(b->claim_study("b#0"));
  const RecoveryReport report = b->expire_leases(3);
  EXPECT_EQ(report.jobs_requeued + report.points_requeued + report.studies_requeued, 0u);
  EXPECT_EQ(b->running_units(), 4u);
  const auto seen = b->job(job);
  ASSERT_TRUE(seen);
  EXPECT_EQ(seen->state, State::Running);
  EXPECT_EQ(seen->worker, "a#0");
  EXPECT_EQ(seen->spec_json, "{\"n\":1}");

  // The other process cannot end what it does not hold, even by naming
  // the holder's worker with a wrong attempt.
  EXPECT_FALSE(b->finish_job(job, Claim{"b#0", 1}, JobOutcome{}));
  EXPECT_FALSE(b->finish_job(job, Claim{"a#0", held_job->attempts + 1}, JobOutcome{}));
  EXPECT_EQ(b->job(job)->state, State::Running);

  // The holder's outcome is seen at once by the other.
  JobOutcome outcome;
  outcome.state = State::Succeeded;
  outcome.result_json = "{\"done\":true}";
  ASSERT_TRUE(a.finish_job(job, claim_of(*held_job), outcome));
  EXPECT_EQ(b->job(job)->state, State::Succeeded);
  EXPECT_EQ(b->job(job)->result_json, "{\"done\":true}");
  EXPECT_EQ(b->study(study)->worker, "a#0");
  EXPECT_TRUE(counters_match_rows(*b, sweep));
}

// A unit whose holder stopped renewing is taken back by the other process
// and finished there; the first holder's late finish is refused.
TEST_P(StoreProcesses, AnotherProcessTakesOverAUnitWhoseLeasePassed) {
  StoreOptions options;
  options.lease_ms = 60;
  Store& a = store(options);
  const auto b = open(options);
  const auto job = a.insert_job("{}");
  const auto first = a.claim_job("a#0");
  ASSERT_TRUE(first);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  EXPECT_EQ(b->expire_leases(3).jobs_requeued, 1u);
  const auto second = b->claim_job("b#0");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->id, job);
  JobOutcome late;
  late.state = State::Failed;
  late.error = "late";
  EXPECT_FALSE(a.finish_job(job, claim_of(*first), late));
  JobOutcome outcome;
  outcome.state = State::Succeeded;
  outcome.result_json = "{}";
  EXPECT_TRUE(b->finish_job(job, claim_of(*second), outcome));
  EXPECT_EQ(a.job(job)->state, State::Succeeded);
  EXPECT_EQ(a.job(job)->error, "");
}

// Concurrent submissions from four store objects never pass the queue limit
// together: exactly `limit` are admitted.
TEST_P(StoreProcesses, TheQueueLimitHoldsExactlyAcrossStores) {
  constexpr std::uint64_t kLimit = 10;
  constexpr int kThreads = 4, kEach = 6;
  std::vector<std::unique_ptr<Store>> stores;
  for (int t = 0; t < kThreads; ++t) stores.push_back(open());
  std::atomic<int> admitted{0}, refused{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        const Admission a = stores[t]->admit_job("{}", kLimit);
        if (a.id) {
          ++admitted;
          if (a.queued > kLimit) ++refused;  // counted as a violation below
        } else {
          ++refused;
        }
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(admitted.load(), static_cast<int>(kLimit));
  EXPECT_EQ(admitted.load() + refused.load(), kThreads * kEach);
  EXPECT_EQ(query_int("SELECT COUNT(*) FROM jobs"), static_cast<std::int64_t>(kLimit));
  EXPECT_EQ(store().queued_units(), kLimit);
}

// A sweep counts all its points against the limit, in the same transaction.
TEST_P(StoreProcesses, ASweepAndJobsRacingForTheLastPlacesNeverOverfill) {
  constexpr std::uint64_t kLimit = 20;
  Store& a = store();
  const auto b = open();
  a.admit_job("{}", kLimit);  // 1 queued
  std::atomic<std::uint64_t> sweep_points{0};
  std::thread sweeper([&] {
    for (int i = 0; i < 4; ++i) {
      if (b->admit_sweep("{}", grid_points(5), kLimit).id) sweep_points += 5;
    }
  });
  std::uint64_t jobs = 1;
  for (int i = 0; i < 25; ++i) {
    if (a.admit_job("{}", kLimit).id) ++jobs;
  }
  sweeper.join();
  EXPECT_LE(jobs + sweep_points.load(), kLimit);
  EXPECT_EQ(a.queued_units(), jobs + sweep_points.load());
  EXPECT_EQ(query_int("SELECT COUNT(*) FROM sweep_points"),
            static_cast<std::int64_t>(sweep_points.load()));
}

// Of concurrent submissions under one key from several stores, exactly one
// inserts; every other one is answered with that unit's id.
TEST_P(StoreProcesses, ConcurrentSubmissionsUnderOneKeyAcrossStoresInsertOnce) {
  constexpr int kThreads = 6;
  std::vector<std::unique_ptr<Store>> stores;
  for (int t = 0; t < kThreads; ++t) stores.push_back(open());
  IdempotencyKey key;
  key.key = "k-shared";
  key.kind = "jobs";
  key.request_hash = "h1";
  key.ttl_ms = 60000;
  std::mutex mutex;
  std::vector<Admission> answers;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      const Admission a = stores[t]->admit_job("{}", 1000, key);
      std::lock_guard lock(mutex);
      answers.push_back(a);
    });
  }
  for (auto& thread : threads) thread.join();
  int inserted = 0;
  std::set<std::int64_t> ids;
  for (const Admission& a : answers) {
    EXPECT_FALSE(a.id && a.key_used) << "both inserted and answered from the key";
    if (a.id) {
      ++inserted;
      ids.insert(*a.id);
    } else {
      ASSERT_TRUE(a.key_used) << "neither inserted nor answered from the key";
      EXPECT_EQ(a.key_used->kind, "jobs");
      EXPECT_EQ(a.key_used->request_hash, "h1");
      ids.insert(a.key_used->id);
    }
  }
  EXPECT_EQ(inserted, 1);
  EXPECT_EQ(ids.size(), 1u) << "every answer names the one unit";
  EXPECT_EQ(query_int("SELECT COUNT(*) FROM jobs"), 1);
  const auto use = store().key_use("k-shared", 60000);
  ASSERT_TRUE(use);
  EXPECT_EQ(use->id, *ids.begin());
}

// Workers in two stores run a whole sweep to its end together; the counters
// match the rows and the sweep ends once.
TEST_P(StoreProcesses, TwoStoresFinishASweepTogether) {
  constexpr std::uint64_t kPoints = 300;
  Store& a = store();
  const auto b = open();
  const auto sweep = a.insert_sweep("{}", grid_points(kPoints));
  std::atomic<std::uint64_t> changed{0};
  auto work = [&](Store& s, const std::string& worker) {
    for (;;) {
      const auto batch = s.claim_points(sweep, worker, 16);
      if (batch.empty()) return;
      std::vector<PointOutcome> outcomes;
      for (const PointRow& p : batch) {
        PointOutcome o = succeeded_outcome(p.index, 0.1);
        o.attempt = p.attempts;
        outcomes.push_back(o);
      }
      changed += s.finish_points(sweep, worker, outcomes);
    }
  };
  std::thread t1(work, std::ref(a), "a#0"), t2(work, std::ref(*b), "b#0"),
      t3(work, std::ref(*b), "b#1");
  work(a, "a#1");
  t1.join();
  t2.join();
  t3.join();
  EXPECT_EQ(changed.load(), kPoints);
  const auto row = b->sweep(sweep);
  EXPECT_EQ(row->state, State::Succeeded);
  EXPECT_EQ(row->counts.succeeded, kPoints);
  EXPECT_GT(row->finished_ms, 0);
  EXPECT_TRUE(counters_match_rows(sweep));
  EXPECT_EQ(a.queued_units() + a.running_units(), 0u);
}

FLOATARM_STORE_BACKENDS(StoreProcesses);

}  // namespace
}  // namespace floatarm::server::store
