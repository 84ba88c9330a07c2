// Group commit (server/store/src/group_commit.hpp): concurrent writes share
// transactions, each committed exactly once; an operation that throws is
// undone alone; a failed COMMIT fails its whole batch; and the job queue limit
// holds exactly under concurrent submissions.
#include "group_commit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <future>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "connection_pool.hpp"
#include "store_test_support.hpp"

namespace floatarm::server::store {
namespace {

using namespace std::chrono_literals;
using testing::TempFolder;

// A file with a table of its own, outside the Store's schema.
struct Fixture {
  TempFolder folder;
  std::string path = folder.file("group.db");
  ConnectionPool pool{path};
  Fixture() {
    testing::exec_sql(path,
                      "PRAGMA journal_mode=WAL;"
                      "CREATE TABLE parent (id INTEGER PRIMARY KEY);"
                      "CREATE TABLE item (id INTEGER PRIMARY KEY, label TEXT NOT NULL);"
                      // Checked at COMMIT, not at the INSERT: a way to make a COMMIT fail.
                      "CREATE TABLE child (parent_id INTEGER REFERENCES parent (id) "
                      "DEFERRABLE INITIALLY DEFERRED);");
  }
  std::int64_t count(const std::string& table) {
    return testing::query_int(path, "SELECT COUNT(*) FROM " + table);
  }
};

std::int64_t insert_item(sqlite::Connection& connection, const std::string& label) {
  auto insert = connection.prepare("INSERT INTO item (label) VALUES (?1) RETURNING id");
  insert->bind(1, label);
  insert->step();
  return insert->column_int64(0);
}

// Holds the writer inside a first batch until `count` operations wait behind
// it, so that they form the second batch together.
class HeldBatch {
 public:
  explicit HeldBatch(GroupCommit& writes) : writes_(writes) {
    first_ = std::async(std::launch::async, [this] {
      writes_.run([this](sqlite::Connection&) {
        entered_.set_value();
        release_.get_future().wait();
      });
    });
    entered_.get_future().wait();
  }
  // Waits (bounded) until `count` operations are queued, then lets the first batch end.
  ::testing::AssertionResult release_when_waiting(std::size_t count) {
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (writes_.waiting() < count) {
      if (std::chrono::steady_clock::now() > deadline) {
        release_.set_value();
        return ::testing::AssertionFailure()
               << writes_.waiting() << " of " << count << " queued after 30 s";
      }
      std::this_thread::sleep_for(1ms);
    }
    release_.set_value();
    first_.get();
    return ::testing::AssertionSuccess();
  }

 private:
  GroupCommit& writes_;
  std::promise<void> entered_, release_;
  std::future<void> first_;
};

TEST(GroupCommit, ConcurrentWritesEachCommitOnceWithTheirOwnResult) {
  Fixture f;
  GroupCommit writes(f.pool);
  constexpr int kThreads = 16, kEach = 40;
  std::vector<std::vector<std::pair<std::int64_t, std::string>>> written(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        const std::string label = std::to_string(t) + ":" + std::to_string(i);
        const std::int64_t id =
            writes.run([&](sqlite::Connection& c) { return insert_item(c, label); });
        written[static_cast<std::size_t>(t)].emplace_back(id, label);
      }
    });
  }
  for (std::thread& t : threads) t.join();
  // Each id returned is the row its caller wrote.
  std::set<std::int64_t> distinct;
  for (const auto& v : written) {
    for (const auto& [id, label] : v) {
      distinct.insert(id);
      EXPECT_EQ(testing::query_int(f.path, "SELECT COUNT(*) FROM item WHERE id = " +
                                               std::to_string(id) + " AND label = '" + label + "'"),
                1);
    }
  }
  EXPECT_EQ(distinct.size(), static_cast<std::size_t>(kThreads * kEach));
  EXPECT_EQ(f.count("item"), kThreads * kEach);
  const GroupCommit::Totals totals = writes.totals();
  EXPECT_EQ(totals.operations, static_cast<std::uint64_t>(kThreads * kEach));
  EXPECT_LE(totals.batches, totals.operations);
}

TEST(GroupCommit, WritesQueuedMeanwhileShareOneTransaction) {
  Fixture f;
  GroupCommit writes(f.pool);
  HeldBatch held(writes);
  constexpr int kWriters = 8;
  std::vector<std::future<std::int64_t>> results;
  for (int i = 0; i < kWriters; ++i) {
    results.push_back(std::async(std::launch::async, [&, i] {
      return writes.run(
          [&](sqlite::Connection& c) { return insert_item(c, "w" + std::to_string(i)); });
    }));
  }
  ASSERT_TRUE(held.release_when_waiting(kWriters));
  std::set<std::int64_t> ids;
  for (auto& r : results) ids.insert(r.get());
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(kWriters));
  EXPECT_EQ(f.count("item"), kWriters);
  // The held operation alone, then the eight in one transaction.
  const GroupCommit::Totals totals = writes.totals();
  EXPECT_EQ(totals.batches, 2u);
  EXPECT_EQ(totals.operations, static_cast<std::uint64_t>(kWriters + 1));
}

TEST(GroupCommit, AnOperationThatThrowsIsUndoneAloneInItsBatch) {
  Fixture f;
  GroupCommit writes(f.pool);
  HeldBatch held(writes);
  auto before = std::async(std::launch::async, [&] {
    return writes.run([](sqlite::Connection& c) { return insert_item(c, "before"); });
  });
  auto failing = std::async(std::launch::async, [&] {
    writes.run([](sqlite::Connection& c) {
      insert_item(c, "half-done");
      throw std::runtime_error("no: this operation fails after writing");
    });
  });
  auto after = std::async(std::launch::async, [&] {
    return writes.run([](sqlite::Connection& c) { return insert_item(c, "after"); });
  });
  ASSERT_TRUE(held.release_when_waiting(3));
  EXPECT_GT(before.get(), 0);
  EXPECT_GT(after.get(), 0);
  EXPECT_THROW(failing.get(), std::runtime_error);
  EXPECT_EQ(f.count("item"), 2);
  EXPECT_EQ(testing::query_int(f.path, "SELECT COUNT(*) FROM item WHERE label = 'half-done'"), 0);
  EXPECT_EQ(writes.totals().batches, 2u);
}

TEST(GroupCommit, AFailedCommitFailsEveryOperationOfItsBatch) {
  Fixture f;
  GroupCommit writes(f.pool);
  HeldBatch held(writes);
  auto innocent = std::async(std::launch::async, [&] {
    return writes.run([](sqlite::Connection& c) { return insert_item(c, "innocent"); });
  });
  auto orphan = std::async(std::launch::async, [&] {
    // Valid until COMMIT, where the deferred foreign key fails the transaction.
    writes.run([](sqlite::Connection& c) { c.exec("INSERT INTO child (parent_id) VALUES (42)"); });
  });
  ASSERT_TRUE(held.release_when_waiting(2));
  EXPECT_THROW(innocent.get(), std::runtime_error);
  EXPECT_THROW(orphan.get(), std::runtime_error);
  EXPECT_EQ(f.count("item"), 0);
  EXPECT_EQ(f.count("child"), 0);
  // The writer goes on after a failed batch.
  EXPECT_GT(writes.run([](sqlite::Connection& c) { return insert_item(c, "later"); }), 0);
  EXPECT_EQ(f.count("item"), 1);
}

TEST(GroupCommit, ALoneOperationThatThrowsLeavesNothingWritten) {
  Fixture f;
  GroupCommit writes(f.pool);
  EXPECT_THROW(writes.run([](sqlite::Connection& c) {
    insert_item(c, "alone");
    throw std::logic_error("refused");
  }),
               std::logic_error);
  EXPECT_EQ(f.count("item"), 0);
  writes.run([](sqlite::Connection& c) { insert_item(c, "next"); });
  EXPECT_EQ(f.count("item"), 1);
}

// The queue limit is decided in the transaction that inserts the job, so 32
// concurrent submissions against room for 10 admit exactly 10.
TEST(GroupCommit, TheJobQueueLimitHoldsExactlyUnderConcurrentSubmissions) {
  TempFolder folder;
  SqliteStore store(folder.file("jobs.db"));
  constexpr std::uint64_t kLimit = 10;
  constexpr int kClients = 32;
  std::atomic<int> admitted{0}, refused{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c) {
    clients.emplace_back([&] {
      const Admission a = store.admit_job("{}", kLimit);
      if (a.id) {
        admitted.fetch_add(1);
        EXPECT_LT(a.queued, kLimit);
      } else {
        refused.fetch_add(1);
        EXPECT_GE(a.queued, kLimit);
      }
    });
  }
  for (std::thread& t : clients) t.join();
  EXPECT_EQ(admitted.load(), static_cast<int>(kLimit));
  EXPECT_EQ(refused.load(), kClients - static_cast<int>(kLimit));
  EXPECT_EQ(testing::query_int(store.path(), "SELECT COUNT(*) FROM jobs"),
            static_cast<std::int64_t>(kLimit));
  EXPECT_EQ(store.queued_units(), kLimit);
  // Room again once one is claimed.
  ASSERT_TRUE(store.claim_job("w"));
  EXPECT_TRUE(store.admit_job("{}", kLimit).id);
  EXPECT_FALSE(store.admit_job("{}", kLimit).id);
}

}  // namespace
}  // namespace floatarm::server::store
