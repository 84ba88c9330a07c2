// Idempotency keys: stored with the unit they created in its transaction,
// returned instead of a second insert, exactly one unit under concurrency, no
// room taken in the queue by a repeat, and forgotten after their time to live.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <limits>
#include <set>
#include <thread>
#include <vector>

#include "store_contract.hpp"

namespace floatarm::server::store {
namespace {

using testing::TempFolder;

constexpr TimeMs kDay = 24 * 3600 * 1000;
constexpr std::uint64_t kNoLimit = std::numeric_limits<std::uint64_t>::max();

IdempotencyKey key(const std::string& name, const std::string& kind, const std::string& hash = "h1",
                   TimeMs ttl_ms = kDay) {
  return IdempotencyKey{name, kind, hash, ttl_ms};
}

class StoreIdempotencyKeys : public testing::StoreContract {};

TEST_P(StoreIdempotencyKeys, AJobIsStoredWithItsKeyAndASecondUseReturnsIt) {
  Store& store = this->store();
  EXPECT_FALSE(store.key_use("k-1", kDay));
  const Admission first = store.admit_job("{\"a\":1}", kNoLimit, key("k-1", "jobs"));
  ASSERT_TRUE(first.id);
  EXPECT_FALSE(first.key_used);

  const auto use = store.key_use("k-1", kDay);
  ASSERT_TRUE(use);
  EXPECT_EQ(use->id, *first.id);
  EXPECT_EQ(use->kind, "jobs");
  EXPECT_EQ(use->request_hash, "h1");
  EXPECT_GT(use->created_ms, 0);

  // The same key again (whatever the request): nothing inserted, its use returned.
  const Admission second = store.admit_job("{\"a\":2}", kNoLimit, key("k-1", "jobs", "h2"));
  EXPECT_FALSE(second.id);
  ASSERT_TRUE(second.key_used);
  EXPECT_EQ(second.key_used->id, *first.id);
  EXPECT_EQ(second.key_used->request_hash, "h1");
  EXPECT_EQ(count_rows("jobs"), 1);
  EXPECT_EQ(count_rows("idempotency_keys"), 1);
  // Without a key nothing changes.
  EXPECT_TRUE(store.admit_job("{\"a\":1}", kNoLimit).id);
  EXPECT_EQ(count_rows("idempotency_keys"), 1);
}

TEST_P(StoreIdempotencyKeys, OneKeyServesOneUnitWhateverItsKind) {
  Store& store = this->store();
  const Admission sweep =
      store.admit_sweep("{}", testing::grid_points(4), kNoLimit, key("shared", "sweeps"));
  ASSERT_TRUE(sweep.id);
  const Admission job = store.admit_job("{}", kNoLimit, key("shared", "jobs"));
  ASSERT_TRUE(job.key_used);
  EXPECT_EQ(job.key_used->kind, "sweeps");
  EXPECT_EQ(job.key_used->id, *sweep.id);
  const Admission study = store.admit_study("{}", 5, kNoLimit, key("shared", "studies"));
  ASSERT_TRUE(study.key_used);
  EXPECT_EQ(study.key_used->kind, "sweeps");
  const Admission again =
      store.admit_sweep("{}", testing::grid_points(4), kNoLimit, key("shared", "sweeps"));
  ASSERT_TRUE(again.key_used);
  EXPECT_FALSE(again.id);
  EXPECT_EQ(count_rows("jobs"), 0);
  EXPECT_EQ(count_rows("studies"), 0);
  EXPECT_EQ(count_rows("sweeps"), 1);
  EXPECT_EQ(count_rows("sweep_points"), 4);
  EXPECT_TRUE(counters_match_rows(store, *sweep.id));

  const Admission own = store.admit_study("{}", 5, kNoLimit, key("study-key", "studies"));
  ASSERT_TRUE(own.id);
  EXPECT_EQ(store.key_use("study-key", kDay)->id, *own.id);
}

// A key is written in the transaction of its unit: a refused submission
// stores neither, and a unit without its key cannot exist.
TEST_P(StoreIdempotencyKeys, ARefusedSubmissionStoresNoKey) {
  Store& store = this->store();
  ASSERT_TRUE(store.admit_job("{}", 1).id);
  const Admission job = store.admit_job("{}", 1, key("job", "jobs"));
  EXPECT_FALSE(job.id);
  EXPECT_FALSE(job.key_used);
  EXPECT_EQ(job.queued, 1u);
  const Admission sweep =
      store.admit_sweep("{}", testing::grid_points(3), 3, key("sweep", "sweeps"));
  EXPECT_FALSE(sweep.id);
  EXPECT_FALSE(sweep.key_used);
  EXPECT_FALSE(store.admit_study("{}", 5, 1, key("study", "studies")).id);
  EXPECT_EQ(count_rows("idempotency_keys"), 0);
  EXPECT_EQ(count_rows("sweeps"), 0);
  EXPECT_EQ(count_rows("studies"), 0);
  EXPECT_FALSE(store.key_use("job", kDay));
}

// Sweeps and studies count the queue in their own transaction now, as jobs:
// a sweep is admitted only when all its points fit.
TEST_P(StoreIdempotencyKeys, ASweepIsAdmittedOnlyWhenAllItsPointsFit) {
  Store& store = this->store();
  ASSERT_TRUE(store.admit_sweep("{}", testing::grid_points(3), 5).id);
  const Admission over = store.admit_sweep("{}", testing::grid_points(3), 5);
  EXPECT_FALSE(over.id);
  EXPECT_EQ(over.queued, 3u);
  EXPECT_TRUE(store.admit_sweep("{}", testing::grid_points(2), 5).id);
  EXPECT_FALSE(store.admit_study("{}", 5, 5).id);
  EXPECT_EQ(store.queued_units(), 5u);
}

// A repeat takes no room in the queue: it is answered before the queue is counted.
TEST_P(StoreIdempotencyKeys, ARepeatIsAnsweredWhenTheQueueIsFull) {
  Store& store = this->store();
  const Admission job = store.admit_job("{}", 2, key("job", "jobs"));
  const Admission sweep =
      store.admit_sweep("{}", testing::grid_points(1), 2, key("sweep", "sweeps"));
  ASSERT_TRUE(job.id);
  ASSERT_TRUE(sweep.id);
  ASSERT_EQ(store.queued_units(), 2u);
  EXPECT_FALSE(store.admit_job("{}", 2).id) << "the queue is full";
  EXPECT_EQ(store.admit_job("{}", 2, key("job", "jobs")).key_used->id, *job.id);
  EXPECT_EQ(
      store.admit_sweep("{}", testing::grid_points(1), 2, key("sweep", "sweeps")).key_used->id,
      *sweep.id);
  EXPECT_EQ(store.queued_units(), 2u);
}

TEST_P(StoreIdempotencyKeys, ConcurrentSubmissionsUnderOneKeyInsertExactlyOneUnit) {
  Store& store = this->store();
  constexpr int kClients = 32;
  for (const char* kind_name : {"jobs", "sweeps", "studies"}) {
    const std::string kind = kind_name;
    std::atomic<int> inserted{0};
    std::vector<std::int64_t> ids(kClients, 0);
    std::vector<std::thread> clients;
    for (int c = 0; c < kClients; ++c) {
      clients.emplace_back([&, c] {
        const IdempotencyKey k = key("race-" + kind, kind);
        const Admission a = kind == "jobs" ? store.admit_job("{}", kNoLimit, k)
                            : kind == "sweeps"
                                ? store.admit_sweep("{}", testing::grid_points(2), kNoLimit, k)
                                : store.admit_study("{}", 5, kNoLimit, k);
        EXPECT_NE(a.id.has_value(), a.key_used.has_value());
        if (a.id) inserted.fetch_add(1);
        ids[static_cast<std::size_t>(c)] = a.id ? *a.id : a.key_used->id;
      });
    }
    for (std::thread& t : clients) t.join();
    EXPECT_EQ(inserted.load(), 1) << kind;
    EXPECT_EQ(std::set<std::int64_t>(ids.begin(), ids.end()).size(), 1u) << kind;
  }
  EXPECT_EQ(count_rows("jobs"), 1);
  EXPECT_EQ(count_rows("sweeps"), 1);
  EXPECT_EQ(count_rows("sweep_points"), 2);
  EXPECT_EQ(count_rows("studies"), 1);
  EXPECT_EQ(count_rows("idempotency_keys"), 3);
}

TEST_P(StoreIdempotencyKeys, AKeyOlderThanItsTimeToLiveIsForgottenAndPurged) {
  Store& store = this->store();
  const Admission first = store.admit_job("{}", kNoLimit, key("old", "jobs"));
  ASSERT_TRUE(store.admit_job("{}", kNoLimit, key("other", "jobs")).id);
  ASSERT_TRUE(first.id);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_TRUE(store.key_use("old", kDay));
  EXPECT_FALSE(store.key_use("old", 10)) << "older than a 10 ms time to live";
  // The next submission under a key purges every expired key, then inserts.
  const Admission second = store.admit_job("{}", kNoLimit, key("old", "jobs", "h1", 10));
  ASSERT_TRUE(second.id);
  EXPECT_NE(*second.id, *first.id);
  EXPECT_EQ(store.key_use("old", kDay)->id, *second.id);
  EXPECT_EQ(count_rows("idempotency_keys"), 1) << "\"other\" was purged too";
}

FLOATARM_STORE_BACKENDS(StoreIdempotencyKeys);

}  // namespace
}  // namespace floatarm::server::store
