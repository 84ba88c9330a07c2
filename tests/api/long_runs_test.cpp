// Long runs through a real `floatarm serve` (issue 12): a spec longer than the
// server's budget of simulated time is refused naming its field, a running job
// stops within milliseconds of its cancel, and SIGTERM with a long job running
// exits promptly and the next start runs the job again.

#include <signal.h>

#include "api_fixture.hpp"

namespace floatarm::apitest {
namespace {

// 550 000 s of simulated movement (a movement and 10 servos of 50 000 s, the
// longest a movement may be): about a minute and a half of CPU in a release build.
constexpr const char* kLongScenario =
    R"({"movement_time_s": 50000, "servoing": {"max_servos": 10, "movement_time_s": 50000, "tolerance_m": 0}})";

ServerOptions long_runs_allowed() {
  return ServerOptions::with({"--max-simulated-time-s", "1000000"}, 1);
}

class LongRuns : public ApiTest {};

TEST_F(LongRuns, TheIssuesJobIsRefusedUnderTheDefaultBudgetNamingItsField) {
  start_server();
  Api http = api();
  // The body of the issue, byte for byte: about 2.4 h of one worker.
  const Reply r = http.post(
      "/api/v1/jobs",
      R"({"movement_time_s":50000,"servoing":{"max_servos":1000,"movement_time_s":50000,"tolerance_m":1e-12},"record":{"sample_period_s":1000}})");
  ASSERT_TRUE(is_error(r, 422, std::string("movement_time_s")));
  const std::string message = r.json()["error"].get<std::string>();
  EXPECT_NE(message.find("5.005e+07 s"), std::string::npos) << message;  // the worst case
  EXPECT_NE(message.find("3600 s"), std::string::npos) << message;         // the budget
  // Nothing was queued.
  EXPECT_EQ(http.get("/api/v1/jobs").json()["total"], 0);
  // A sweep whose servos make it too long names the base's field.
  Json sweep;
  sweep["base"]["servoing"]["max_servos"] = 1000;
  sweep["axes"]["targets"] = {{0, 1.5}};
  EXPECT_TRUE(is_error(http.post("/api/v1/sweeps", sweep), 422,
                       std::string("base.servoing.max_servos")));
}

TEST_F(LongRuns, ACancelledRunningJobIsCancelledWithinASecond) {
  start_server(long_runs_allowed());
  Api http = api();
  const Json job = submit(http, "/api/v1/jobs", kLongScenario);
  ASSERT_TRUE(job.contains("id"));
  const std::string url = url_of("jobs", job["id"]);
  auto [running, started] = wait_for_state(http, url, 30s, "running");
  ASSERT_TRUE(started) << running.dump();
  std::this_thread::sleep_for(300ms);  // inside its run

  const auto requested = Clock::now();
  const Reply cancel = http.post(url + "/cancel", "");
  ASSERT_EQ(cancel.status, 200) << cancel.describe();
  auto [after, final] = wait_for_state(http, url, 1000ms);
  const double seconds = std::chrono::duration<double>(Clock::now() - requested).count();
  ASSERT_TRUE(final) << "still " << after.dump() << " " << seconds << " s after the cancel";
  EXPECT_EQ(after["state"], "cancelled") << after.dump();
  EXPECT_LT(seconds, 1.0);
  EXPECT_TRUE(after["result"].is_null()) << after.dump();
}

TEST_F(LongRuns, SigtermWithALongJobRunningExitsPromptlyAndTheJobRunsAgainAfterARestart) {
  start_server(long_runs_allowed());
  Api http = api();
  const Json job = submit(http, "/api/v1/jobs", kLongScenario);
  ASSERT_TRUE(job.contains("id"));
  const std::string url = url_of("jobs", job["id"]);
  auto [running, started] = wait_for_state(http, url, 30s, "running");
  ASSERT_TRUE(started) << running.dump();
  std::this_thread::sleep_for(300ms);

  const auto t0 = Clock::now();
  server().send_signal(SIGTERM);
  const int status = server().wait_exit(10000ms);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_TRUE(ServerProcess::exited_with(status, 0))
      << ServerProcess::describe_status(status) << "; stderr: " << server().stderr_text();
  EXPECT_LT(seconds, 5.0) << "SIGTERM took " << seconds << " s";

  start_server(long_runs_allowed());
  Api again = api();
  // Queued again by the shutdown itself (not by crash recovery), its attempt
  // given back: the new start claims it as its first attempt.
  EXPECT_EQ(server().stderr_text().find("recovered after an interrupted run"), std::string::npos)
      << server().stderr_text();
  auto [rerun, claimed] = wait_for_state(again, url, 30s, "running");
  ASSERT_TRUE(claimed) << rerun.dump();
  EXPECT_EQ(rerun["attempts"], 1) << rerun.dump();
  EXPECT_EQ(again.get("/api/v1/jobs").json()["total"], 1);  // not duplicated
  ASSERT_EQ(again.post(url + "/cancel", "").status, 200);
  auto [after, final] = wait_for_state(again, url, 1000ms);
  EXPECT_TRUE(final && after["state"] == "cancelled") << after.dump();
}

}  // namespace
}  // namespace floatarm::apitest
