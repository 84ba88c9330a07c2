// The service over a real SQLite file: fairness between a sweep and a job,
// cancels, a shutdown in the middle of a study and its resume, and the
// refusals a submission can meet.

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <thread>

#include "floatarm/server/codec/api_documents.hpp"
#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/service/service.hpp"
#include "floatarm/server/service/service_error.hpp"
#include "floatarm/server/store/sqlite_store.hpp"
#include "temp_folder.hpp"

namespace floatarm::server::service {
namespace {

using codec::Json;
using namespace std::chrono_literals;

// Polls `done` for at most `timeout`; false when it never held.
bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout = 60s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return done();
}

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

}  // namespace
}  // namespace floatarm::server::service
