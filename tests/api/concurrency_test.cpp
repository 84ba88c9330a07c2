// Many clients at once: 16 threads submitting jobs and polling them to the
// end; every id distinct, every job succeeded, nothing lost, and identical
// scenarios give identical results. And a single job is not starved by a
// large sweep (the pool serves them fairly).

#include <atomic>
#include <map>
#include <mutex>
#include <set>

#include "api_fixture.hpp"

namespace floatarm::apitest {
namespace {

class Concurrency : public ApiTest {};

TEST_F(Concurrency, SixteenClientsSubmitAndPoll) {
  start_server();
  constexpr int kThreads = 16;
  constexpr int kJobsPerThread = 4;
  // Two scenarios, alternating, so results can be compared within each group.
  const std::string scenarios[2] = {
      R"({"movement_time_s": 5, "servoing": {"max_servos": 0}})",
      R"({"movement_time_s": 8, "target_m": [1, 1], "servoing": {"max_servos": 1}})"};

  struct Outcome {
    long long id = -1;
    int scenario = 0;
    std::string state;
    Json final_error;
    std::string problem;
  };
  std::mutex mutex;
  std::vector<Outcome> outcomes;
  std::vector<std::thread> threads;
  std::atomic<int> ready{0};
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      Api http = api();
      ready.fetch_add(1);
      while (ready.load() < kThreads) std::this_thread::yield();  // start together
      std::vector<Outcome> mine;
      for (int j = 0; j < kJobsPerThread; ++j) {
        Outcome o;
        o.scenario = (t + j) % 2;
        const Reply r = http.post("/api/v1/jobs", scenarios[o.scenario]);
        if (r.status != 202 || !r.is_json()) {
          o.problem = "submit: " + r.describe();
        } else {
          o.id = r.json()["id"].get<long long>();
        }
        mine.push_back(o);
      }
      for (Outcome& o : mine) {
        if (o.id < 0) continue;
        auto [job, final] = wait_for_state(http, "/api/v1/jobs/" + std::to_string(o.id), 120s);
        if (!final) {
          o.problem = "never finished: " + job.dump();
          continue;
        }
        o.state = job["state"].get<std::string>();
        o.final_error = job["result"]["final_error_m"];
      }
      std::lock_guard lock(mutex);
      outcomes.insert(outcomes.end(), mine.begin(), mine.end());
    });
  }
  for (std::thread& thread : threads) thread.join();

  ASSERT_EQ(outcomes.size(), static_cast<std::size_t>(kThreads * kJobsPerThread));
  std::set<long long> ids;
  std::map<int, std::set<std::string>> results;
  for (const Outcome& o : outcomes) {
    EXPECT_TRUE(o.problem.empty()) << o.problem;
    EXPECT_EQ(o.state, "succeeded") << "job " << o.id;
    if (o.id >= 0) {
      EXPECT_TRUE(ids.insert(o.id).second) << "id " << o.id << " given twice";
    }
    if (o.state == "succeeded") results[o.scenario].insert(o.final_error.dump());
  }
  EXPECT_EQ(ids.size(), outcomes.size());
  // Deterministic: one result per scenario, whichever worker ran it.
  ASSERT_EQ(results[0].size(), 1u);
  ASSERT_EQ(results[1].size(), 1u);
  EXPECT_NE(*results[0].begin(), *results[1].begin());

  // The store holds exactly these jobs.
  Api http = api();
  Json list = http.get("/api/v1/jobs?limit=1000").json();
  EXPECT_EQ(list["total"], outcomes.size());
  std::set<long long> listed;
  for (Json& item : list["items"]) listed.insert(item["id"].get<long long>());
  EXPECT_EQ(listed, ids);
  EXPECT_EQ(http.get("/api/v1/jobs?state=succeeded").json()["total"], outcomes.size());
  Json health = http.get("/api/v1/health").json();
  EXPECT_EQ(health["queue"]["queued"], 0);
  EXPECT_EQ(health["queue"]["running"], 0);
}

TEST_F(Concurrency, AJobIsNotStarvedByALargeSweep) {
  start_server();
  Api http = api();
  Json sweep;
  sweep["base"]["movement_time_s"] = 120;
  sweep["axes"]["mass_ratios"] = {3, 10, 25};
  sweep["axes"]["targets"] = {{"x_m", {{"from", -2}, {"to", 2}, {"step", 0.5}}},
                              {"y_m", {{"from", -2}, {"to", 2}, {"step", 0.5}}}};  // 243 points
  Json s = submit(http, "/api/v1/sweeps", sweep.dump());
  ASSERT_TRUE(s.contains("id"));
  const std::string sweep_url = url_of("sweeps", s["id"]);
  // Let the sweep fill the workers first.
  auto [started, running] = poll_until([&] { return http.get(sweep_url).json(); },
                                       [](Json& j) { return j["counts"]["running"].get<int>() > 0; },
                                       30s, 5ms);
  ASSERT_TRUE(running) << started.dump();
  Json job = submit(http, "/api/v1/jobs", kQuickScenario);
  ASSERT_TRUE(job.contains("id"));
  auto [done, final] = wait_for_state(http, url_of("jobs", job["id"]), 120s);
  ASSERT_TRUE(final && done["state"] == "succeeded") << done.dump();
  Json at_job_end = http.get(sweep_url).json();
  EXPECT_FALSE(is_final_state(at_job_end["state"].get<std::string>()))
      << "the job waited for the whole sweep: " << at_job_end.dump();
  EXPECT_LT(at_job_end["counts"]["succeeded"].get<int>(), 200) << at_job_end["counts"].dump();
  http.post(sweep_url + "/cancel", "");
  wait_for_state(http, sweep_url, 60s);
}

}  // namespace
}  // namespace floatarm::apitest
