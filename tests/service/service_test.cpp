// The service over a real SQLite file: fairness between a sweep and a job,
// cancels, a shutdown in the middle of a study and its resume, the refusals a
// submission can meet, and the stops and budgets of long runs (issue 12).

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <thread>
#include <vector>

#include "floatarm/server/codec/api_documents.hpp"
#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/service/service.hpp"
#include "floatarm/server/service/service_error.hpp"
#include "floatarm/server/store/sqlite_store.hpp"
#include "eventually.hpp"
#include "temp_folder.hpp"

namespace floatarm::server::service {
namespace {

using codec::Json;
using namespace std::chrono_literals;

using floatarm::testing::eventually;

// n targets on a line in front of the paper's arm, short movements.
std::string line_sweep(int n) {
  Json targets = Json::array();
  for (int i = 0; i < n; ++i) targets.push_back({-1.0 + 2.0 * i / n, 1.5});
  return Json({{"base", {{"movement_time_s", 4}}}, {"axes", {{"targets", targets}}}}).dump();
}

std::string small_study(int maxeval) {
  return Json({{"training", {{"base", {{"movement_time_s", 4}, {"servoing", {{"max_servos", 0}}}}},
                             {"axes", {{"targets", {{1, 1}, {-1, 2}, {0.5, 1.5}}}}}}},
               {"coefficients", {{"a0", {{"lower", 40}, {"upper", 70}}}, {"a1", Json::object()}}},
               {"optimizer", {{"algorithm", "BOBYQA"}, {"maxeval", maxeval}}}})
      .dump();
}

// The service's results as the API's documents (what the assertions read).
Json document(const store::JobRow& row) { return Json::parse(codec::job_document(row, true)); }
Json document(const store::StudyRow& row) { return Json::parse(codec::study_document(row, true)); }
Json document(const codec::SweepDetail& sweep) { return Json::parse(codec::sweep_document(sweep)); }
Json document(const codec::StudyEvaluations& evaluations) {
  return Json::parse(codec::study_evaluations_document(evaluations));
}
Json document(const store::PageOf<store::StudyRow>& studies) {
  return Json::parse(codec::studies_document(studies, {}));
}
Json document(const codec::Submitted& submitted) {
  return Json::parse(codec::submitted_document(submitted));
}

std::string state_of(const Json& resource) { return resource["state"].get<std::string>(); }

template <class Resource>
std::string state_of(const Resource& resource) {
  return state_of(document(resource));
}

ErrorKind refusal(const std::function<void()>& submit, std::string* field = nullptr) {
  try {
    submit();
  } catch (const ServiceError& e) {
    if (field) *field = e.field();
    return e.kind();
  }
  ADD_FAILURE() << "the submission was accepted";
  return ErrorKind::Unavailable;
}

class ServiceTest : public ::testing::Test {
 protected:
  floatarm::testing::TempFolder folder{"floatarm-service-test"};
  store::SqliteStore store{folder.file("floatarm.db")};
};

TEST_F(ServiceTest, AJobIsNotStarvedByALargeSweep) {
  ServiceLimits limits;
  limits.workers = 1;  // one worker: the rotation alone decides
  Service service(store, limits);
  service.start();
  const codec::Submitted sweep = service.submit_sweep(line_sweep(60));
  const codec::Submitted job = service.submit_job(R"({"movement_time_s": 4, "target_m": [0, 1.5]})");
  ASSERT_TRUE(eventually([&] { return state_of(service.job(job.id)) == "succeeded"; }));
  // Served in turn with the sweep's points, so most of the sweep still waits.
  EXPECT_GT(document(service.sweep(sweep.id))["counts"]["queued"].get<int>(), 30);
  ASSERT_TRUE(eventually([&] { return state_of(service.sweep(sweep.id)) == "succeeded"; }));
  EXPECT_EQ(document(service.sweep(sweep.id))["counts"]["succeeded"], 60);
}

TEST_F(ServiceTest, CancellingARunningSweepCancelsWhatIsQueued) {
  ServiceLimits limits;
  limits.workers = 1;
  Service service(store, limits);
  service.start();
  const codec::Submitted sweep = service.submit_sweep(line_sweep(200));
  ASSERT_TRUE(eventually([&] { return document(service.sweep(sweep.id))["counts"]["succeeded"].get<int>() >= 3; }));
  service.cancel_sweep(sweep.id);
  ASSERT_TRUE(eventually([&] { return state_of(service.sweep(sweep.id)) == "cancelled"; }));
  const Json counts = document(service.sweep(sweep.id))["counts"];
  EXPECT_GT(counts["cancelled"].get<int>(), 100);
  EXPECT_EQ(counts["queued"], 0);
  EXPECT_EQ(counts["running"], 0);
  EXPECT_EQ(counts["succeeded"].get<int>() + counts["failed"].get<int>() + counts["cancelled"].get<int>(), 200);
  // Cancelling again is a conflict, and names the state.
  std::string field;
  EXPECT_EQ(refusal([&] { service.cancel_sweep(sweep.id); }, &field), ErrorKind::Conflict);
  EXPECT_EQ(field, "state");
}

TEST_F(ServiceTest, AStudyStoppedByAShutdownResumesFromItsRecordedEvaluations) {
  std::int64_t id = 0;
  std::uint64_t recorded_before = 0;
  {
    Service service(store, {});
    service.start();
    id = service.submit_study(small_study(80)).id;
    ASSERT_TRUE(eventually([&] { return document(service.study(id))["evaluations"].get<int>() >= 3; }));
    service.stop();
    const Json stopped = document(service.study(id));
    EXPECT_EQ(state_of(stopped), "queued");  // released, not failed and not abandoned
    EXPECT_EQ(stopped["attempts"], 0);       // a clean shutdown is not a failed attempt
    recorded_before = stopped["evaluations"].get<std::uint64_t>();
  }
  Service service(store, {});
  service.start();
  ASSERT_TRUE(eventually([&] { return state_of(service.study(id)) == "succeeded"; }));
  const Json study = document(service.study(id));
  EXPECT_GE(study["evaluations"].get<std::uint64_t>(), recorded_before);
  EXPECT_EQ(study["result"]["replayed"].get<std::uint64_t>(), recorded_before);
  // The evaluations are one contiguous history, whatever the interruption.
  const Json evaluations = document(service.study_evaluations(id, -1, 1000))["items"];
  for (std::size_t i = 0; i < evaluations.size(); ++i) EXPECT_EQ(evaluations[i]["index"], i);
}

TEST_F(ServiceTest, StudiesLeaveOneWorkerForJobsAndPoints) {
  ServiceLimits limits;
  limits.workers = 2;
  Service service(store, limits);
  service.start();
  const std::int64_t first = service.submit_study(small_study(200)).id;
  const std::int64_t second = service.submit_study(small_study(200)).id;
  ASSERT_TRUE(eventually([&] { return state_of(service.study(first)) == "running"; }));
  const codec::Submitted job = service.submit_job(R"({"movement_time_s": 4, "target_m": [0, 1.5]})");
  ASSERT_TRUE(eventually([&] {
    EXPECT_LE(document(service.studies(store::State::Running, {}))["total"].get<int>(), 1);
    return state_of(service.job(job.id)) == "succeeded";
  }));
  EXPECT_EQ(state_of(service.study(second)), "queued");
  service.cancel_study(first);
  service.cancel_study(second);
  ASSERT_TRUE(eventually([&] { return state_of(service.study(first)) == "cancelled"; }));
}

TEST_F(ServiceTest, SubmissionsAreRefusedWithTheFieldAndTheRightKind) {
  ServiceLimits limits;
  limits.queue_limit = 10;
  limits.max_sweep_points = 50;
  Service service(store, limits);  // not started: everything stays queued
  std::string field;
  EXPECT_EQ(refusal([&] { service.submit_job("{\"target_m\": [0, 1"); }), ErrorKind::Malformed);
  EXPECT_EQ(refusal([&] { service.submit_job(R"({"target_m": [0, 1], "colour": "red"})"); }, &field),
            ErrorKind::Invalid);
  EXPECT_EQ(field, "colour");
  EXPECT_EQ(refusal([&] { service.submit_job(R"({"controller": {"omega_n": -1}})"); }, &field), ErrorKind::Invalid);
  EXPECT_EQ(field, "controller.omega_n");
  // A list longer than the limit is refused while parsing, naming it (issue 12, item 4).
  EXPECT_EQ(refusal([&] { service.submit_sweep(line_sweep(51)); }, &field), ErrorKind::TooLarge);
  EXPECT_EQ(field, "axes.targets");
  // Axes within the limit whose product is not: the service counts them (field axes).
  EXPECT_EQ(refusal([&] {
              service.submit_sweep(R"({"axes": {"mass_ratios": [3, 5, 10, 25, 50, 100, 3.5, 4],
                                                 "targets": {"x_m": [0, 0.5, 1, 1.5, 2, 2.5, 3], "y_m": [1]}}})");
            }, &field),
            ErrorKind::TooLarge);
  EXPECT_EQ(field, "axes");
  EXPECT_EQ(document(service.submit_sweep(line_sweep(9)))["total_points"], 9);
  service.submit_job("{}");
  EXPECT_EQ(refusal([&] { service.submit_job("{}"); }), ErrorKind::QueueFull);
  EXPECT_EQ(refusal([&] { service.job(999); }, &field), ErrorKind::NotFound);
}

// ------------------------------------------- stops and the simulated-time budget (issue 12)

// A job of one 50 000 s movement: seconds of computation if it ran out.
constexpr const char* kLongJob = R"({"movement_time_s": 50000, "servoing": {"max_servos": 0}})";

ServiceLimits long_runs_allowed(unsigned workers) {
  ServiceLimits limits;
  limits.workers = workers;
  limits.max_simulated_time_s = 1e6;
  return limits;
}

std::string long_sweep(int points) {
  Json targets = Json::array();
  for (int i = 0; i < points; ++i) targets.push_back({-1.0 + 0.5 * i, 1.5});
  return Json({{"base", {{"movement_time_s", 50000}, {"servoing", {{"max_servos", 0}}}}},
               {"axes", {{"targets", targets}}}})
      .dump();
}

std::vector<store::PointRow> points_of(Service& service, std::int64_t sweep) {
  return service.sweep_results(sweep, {}, {}).points.items;
}

TEST_F(ServiceTest, ACancelStopsARunningJobWithinMilliseconds) {
  Service service(store, long_runs_allowed(1));
  service.start();
  const std::int64_t id = service.submit_job(kLongJob).id;
  ASSERT_TRUE(eventually([&] { return state_of(service.job(id)) == "running"; }));
  std::this_thread::sleep_for(200ms);  // well inside its run
  const auto requested = std::chrono::steady_clock::now();
  service.cancel_job(id);
  ASSERT_TRUE(eventually([&] { return state_of(service.job(id)) == "cancelled"; }, 1s));
  EXPECT_LT(std::chrono::steady_clock::now() - requested, 500ms);
  const Json job = document(service.job(id));
  EXPECT_TRUE(job["result"].is_null());  // nothing of a stopped run is kept
  // The worker is free again: the next job runs.
  const std::int64_t next = service.submit_job(R"({"movement_time_s": 4, "target_m": [0, 1.5]})").id;
  EXPECT_TRUE(eventually([&] { return state_of(service.job(next)) == "succeeded"; }));
}

TEST_F(ServiceTest, AShutdownStopsARunningJobAndQueuesItAgainForTheNextStart) {
  std::int64_t id = 0;
  {
    Service service(store, long_runs_allowed(1));
    service.start();
    id = service.submit_job(kLongJob).id;
    ASSERT_TRUE(eventually([&] { return state_of(service.job(id)) == "running"; }));
    const auto requested = std::chrono::steady_clock::now();
    service.stop();
    EXPECT_LT(std::chrono::steady_clock::now() - requested, 1s);
    const Json stopped = document(service.job(id));
    EXPECT_EQ(state_of(stopped), "queued");  // not failed, not lost
    EXPECT_EQ(stopped["attempts"], 0);       // a clean shutdown is not a failed attempt
  }
  Service service(store, long_runs_allowed(1));
  const store::RecoveryReport recovered = service.start();
  EXPECT_EQ(recovered.jobs_requeued, 0u);  // nothing was left running
  ASSERT_TRUE(eventually([&] { return state_of(service.job(id)) == "running"; }));
  EXPECT_EQ(document(service.job(id))["attempts"], 1);  // claimed once more, not twice
  service.cancel_job(id);
  EXPECT_TRUE(eventually([&] { return state_of(service.job(id)) == "cancelled"; }, 1s));
}

TEST_F(ServiceTest, ASweepsCancelStopsItsRunningPoints) {
  Service service(store, long_runs_allowed(2));
  service.start();
  const std::int64_t id = service.submit_sweep(long_sweep(3)).id;
  ASSERT_TRUE(eventually([&] { return document(service.sweep(id))["counts"]["running"] == 2; }));
  service.cancel_sweep(id);
  ASSERT_TRUE(eventually([&] { return state_of(service.sweep(id)) == "cancelled"; }, 1s));
  const Json counts = document(service.sweep(id))["counts"];
  EXPECT_EQ(counts["cancelled"], 3);
  EXPECT_EQ(counts["running"], 0);
  for (const store::PointRow& p : points_of(service, id)) EXPECT_EQ(p.state, store::State::Cancelled);
}

TEST_F(ServiceTest, AShutdownQueuesRunningPointsAgainWithTheirAttemptGivenBack) {
  std::int64_t id = 0;
  {
    Service service(store, long_runs_allowed(2));
    service.start();
    id = service.submit_sweep(long_sweep(2)).id;
    ASSERT_TRUE(eventually([&] { return document(service.sweep(id))["counts"]["running"] == 2; }));
    const auto requested = std::chrono::steady_clock::now();
    service.stop();
    EXPECT_LT(std::chrono::steady_clock::now() - requested, 1s);
    const Json counts = document(service.sweep(id))["counts"];
    EXPECT_EQ(counts["queued"], 2);
    EXPECT_EQ(counts["running"], 0);
    for (const store::PointRow& p : points_of(service, id)) {
      EXPECT_EQ(p.state, store::State::Queued);
      EXPECT_EQ(p.attempts, 0);
    }
  }
  Service service(store, long_runs_allowed(2));
  service.start();
  ASSERT_TRUE(eventually([&] { return document(service.sweep(id))["counts"]["running"] == 2; }));
  service.cancel_sweep(id);
  EXPECT_TRUE(eventually([&] { return state_of(service.sweep(id)) == "cancelled"; }, 1s));
}

TEST_F(ServiceTest, AShutdownStopsARunningStudysEvaluationPromptly) {
  ServiceLimits limits = long_runs_allowed(1);
  Service service(store, limits);
  service.start();
  // Every scenario of an evaluation takes seconds of computation.
  const std::string study =
      Json({{"training", {{"base", {{"movement_time_s", 50000}, {"servoing", {{"max_servos", 0}}}}},
                          {"axes", {{"targets", {{1, 1}, {-1, 2}}}}}}},
            {"coefficients", {{"a0", {{"lower", 40}, {"upper", 70}}}, {"a1", Json::object()}}},
            {"optimizer", {{"algorithm", "BOBYQA"}, {"maxeval", 5}}}})
          .dump();
  const std::int64_t id = service.submit_study(study).id;
  ASSERT_TRUE(eventually([&] { return state_of(service.study(id)) == "running"; }));
  std::this_thread::sleep_for(200ms);
  const auto requested = std::chrono::steady_clock::now();
  service.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - requested, 1s);
  const Json stopped = document(service.study(id));
  EXPECT_EQ(state_of(stopped), "queued");  // left to resume
  EXPECT_EQ(stopped["evaluations"], 0);    // the interrupted evaluation is not recorded
}

TEST_F(ServiceTest, ASpecLongerThanTheBudgetIsRefusedNamingTheFieldThatMakesItSo) {
  Service service(store, {});  // the default budget; not started
  std::string field;
  // The issue's job: about 2.4 h of one worker before the budget.
  const char* issue =
      R"({"movement_time_s":50000,"servoing":{"max_servos":1000,"movement_time_s":50000,"tolerance_m":1e-12},"record":{"sample_period_s":1000}})";
  try {
    service.submit_job(issue);
    ADD_FAILURE() << "accepted";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Invalid);
    EXPECT_EQ(e.field(), "movement_time_s");
    const std::string message = e.what();
    EXPECT_NE(message.find("5.005e+07 s"), std::string::npos) << message;  // 50000 + 1000 × 50000
    EXPECT_NE(message.find("3600 s"), std::string::npos) << message;
  }
  EXPECT_EQ(refusal([&] { service.submit_job(R"({"servoing": {"max_servos": 1000}})"); }, &field),
            ErrorKind::Invalid);
  EXPECT_EQ(field, "servoing.max_servos");
  EXPECT_EQ(refusal([&] { service.submit_job(R"({"servoing": {"max_servos": 1, "movement_time_s": 4000}})"); },
                    &field),
            ErrorKind::Invalid);
  EXPECT_EQ(field, "servoing.movement_time_s");
  // Sweeps: the base's field, or the axis that sets it.
  EXPECT_EQ(refusal([&] { service.submit_sweep(long_sweep(2)); }, &field), ErrorKind::Invalid);
  EXPECT_EQ(field, "base.movement_time_s");
  const std::string axis_sweep =
      Json({{"axes", {{"targets", {{0, 1.5}}},
                      {"fields", {{{"path", "eoc.gain"}, {"values", {1.0, 0.5}}},
                                  {{"path", "servoing.max_servos"}, {"values", {5, 1000}}}}}}}})
          .dump();
  EXPECT_EQ(refusal([&] { service.submit_sweep(axis_sweep); }, &field), ErrorKind::Invalid);
  EXPECT_EQ(field, "axes.fields[1]");
  // A study's sweeps, under their place in the document.
  std::string study = small_study(10);
  Json long_study = Json::parse(study);
  long_study["training"]["base"]["movement_time_s"] = 50000;
  EXPECT_EQ(refusal([&] { service.submit_study(long_study.dump()); }, &field), ErrorKind::Invalid);
  EXPECT_EQ(field, "training.base.movement_time_s");
  // The paper's case and a study's default fit with a wide margin.
  EXPECT_NO_THROW(service.submit_job("{}"));
  EXPECT_NO_THROW(service.submit_study(study));
  EXPECT_NO_THROW(service.submit_sweep(line_sweep(5)));
}

TEST_F(ServiceTest, AJobsTrajectoryIsBoundedWhileItRuns) {
  ServiceLimits limits;
  limits.workers = 1;
  limits.max_trajectory_samples = 500;
  Service service(store, limits);
  service.start();
  // 300 s sampled every control period: 60 001 samples at the requested spacing.
  const std::int64_t id = service.submit_job(
      R"({"movement_time_s": 300, "servoing": {"max_servos": 0}, "record": {"sample_period_s": 0.005}})").id;
  ASSERT_TRUE(eventually([&] { return state_of(service.job(id)) == "succeeded"; }));
  const Json trajectory = Json::parse(service.job_trajectory(id));
  const Json& rows = trajectory["rows"];
  EXPECT_LE(rows.size(), 500u);
  EXPECT_EQ(trajectory["stored_samples"], rows.size());
  EXPECT_EQ(trajectory["recorded_samples"], 60001);
  EXPECT_EQ(rows.front()[0].get<double>(), 0.0);  // time_s
  EXPECT_NEAR(rows.back()[0].get<double>(), 300.0, 1e-9);
  const double spacing = rows[1][0].get<double>() - rows[0][0].get<double>();
  for (std::size_t i = 1; i + 1 < rows.size(); ++i) {
    EXPECT_NEAR(rows[i][0].get<double>() - rows[i - 1][0].get<double>(), spacing, 1e-6) << i;
  }
}

}  // namespace
}  // namespace floatarm::server::service
