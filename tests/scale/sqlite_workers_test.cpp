// The SQLite store shared by several processes on one machine: a front end
// (`floatarm serve --workers 0`) and two `floatarm worker` processes on one
// file run every point of a 2000-point sweep exactly once, and a worker killed
// (-9) has its point taken back by the others once its lease passed.

#include <cstdio>

#include "scale_fixture.hpp"

namespace floatarm::apitest {
namespace {

TEST_F(ScaleTest, TwoWorkerProcessesOnOneSqliteFileRunEveryPointOnce) {
  const std::string db = (dir_ / "floatarm.db").string();
  ServerProcess& front = start_front(db);
  for (int i = 0; i < 2; ++i) start_worker(db);
  EXPECT_NE(workers_[0]->ready_line().find("(sqlite)"), std::string::npos) << workers_[0]->ready_line();
  Api http = front.api();

  const auto t0 = Clock::now();
  const std::string url = submit_sweep(http, scale_sweep(), kScalePoints);
  ASSERT_FALSE(url.empty());
  auto [sweep, final] = wait_for_state(http, url, 120s);
  ASSERT_TRUE(final) << sweep.dump();
  std::printf("[   timing ] two worker processes on SQLite, 2000 points: %.2f s\n",
              std::chrono::duration<double>(Clock::now() - t0).count());
  EXPECT_EQ(sweep["state"], "succeeded") << sweep.dump();
  EXPECT_EQ(count_of(sweep, "succeeded"), kScalePoints) << sweep.dump();
  EXPECT_EQ(counted_of(sweep), kScalePoints) << sweep.dump();

  const FinishedSweep finished = read_finished(http, url, kScalePoints);
  int retried = 0;
  for (int i = 0; i < kScalePoints; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (finished.attempts[k] != 1 && ++retried <= 5) ADD_FAILURE() << finished.items[k].dump();
  }
  EXPECT_EQ(retried, 0) << "points claimed more than once";
  const std::map<std::string, int> per_process = points_per_process(finished);
  EXPECT_EQ(per_process.size(), 2u) << "both worker processes did points";
  for (const auto& [process, points] : per_process) {
    EXPECT_EQ(process.rfind("(not", 0), std::string::npos) << process << ": " << points << " points";
    std::printf("[   points ] %s: %d\n", process.c_str(), points);
  }
}

TEST_F(ScaleTest, AWorkerKilledOnTheSqliteFileHasItsPointRedoneOnceAfterItsLease) {
  const std::string db = (dir_ / "floatarm.db").string();
  ServerProcess& front = start_front(db);
  for (int i = 0; i < 2; ++i) start_worker(db);
  Api http = front.api();
  const std::string url = submit_sweep(http, scale_sweep(), kScalePoints);
  ASSERT_FALSE(url.empty());
  wait_until_done(http, url, kScalePoints / 20);
  ASSERT_FALSE(HasFailure());

  // What it holds, as the front end reads it from the file (GET results?state=running).
  WorkerProcess& victim = *workers_[0];
  const auto running_under_victim = [&] {
    std::set<int> held;
    const Reply r = http.get(url + "/results?state=running&limit=100");
    if (r.status != 200 || !r.is_json()) return held;
    const Json page = r.json();  // named: a temporary's ["items"] would dangle in the loop
    for (const Json& item : page.at("items")) {
      if (item["worker"].is_string() && victim.owns(item["worker"].get<std::string>())) held.insert(item["index"].get<int>());
    }
    return held;
  };
  const std::set<int> held = pause_while_holding(victim, running_under_victim);
  ASSERT_FALSE(held.empty());
  ASSERT_LE(held.size(), kClaimBatch) << "a worker of one thread holds one batch of points at a time";
  victim.kill9();
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(running_under_victim(), held) << "read while it was stopped, and after the kill";
  ASSERT_LT(done_of(http.get(url).json()), kScalePoints) << "the sweep finished before the kill";

  auto [sweep, final] = wait_for_state(http, url, 120s);
  ASSERT_TRUE(final) << sweep.dump();
  EXPECT_EQ(count_of(sweep, "succeeded"), kScalePoints) << sweep.dump();
  EXPECT_EQ(counted_of(sweep), kScalePoints) << sweep.dump();
  const FinishedSweep finished = read_finished(http, url, kScalePoints);
  int wrong = 0;
  for (int i = 0; i < kScalePoints; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const int expected = held.count(i) != 0 ? 2 : 1;
    if (finished.attempts[k] != expected && ++wrong <= 5) {
      ADD_FAILURE() << "expected " << expected << " attempts: " << finished.items[k].dump();
    }
  }
  const std::size_t p = static_cast<std::size_t>(*held.begin());
  EXPECT_FALSE(victim.owns(finished.workers[p])) << finished.items[p].dump();
}

}  // namespace
}  // namespace floatarm::apitest
