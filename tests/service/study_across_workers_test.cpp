// A study's evaluations spread over every worker (issue 13 §4): each grid the
// optimiser asks for is a sweep of the study (Store::study_sweep) whose points
// any worker runs. Checked against study::run_study in this process, which
// computes every grid on its own threads: the same evaluations, bit for bit.

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "floatarm/server/codec/api_documents.hpp"
#include "floatarm/server/codec/json.hpp"
#include "floatarm/server/codec/study_documents.hpp"
#include "floatarm/server/service/service.hpp"
#include "floatarm/server/store/sqlite_store.hpp"
#include "floatarm/study/study.hpp"
#include "eventually.hpp"
#include "temp_folder.hpp"

namespace floatarm::server::service {
namespace {

using codec::Json;
using namespace std::chrono_literals;

// Polled every 5 ms: a cancel's timing is measured with it.
bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout = 60s) {
  return floatarm::testing::eventually(done, timeout, 5ms);
}

// A training grid of `targets` points in front of the paper's arm, two coefficients.
std::string study_text(int targets, int maxeval) {
  Json list = Json::array();
  for (int i = 0; i < targets; ++i) list.push_back({-1.2 + 2.4 * i / targets, 1.2 + 0.05 * i});
  return Json({{"training", {{"base", {{"movement_time_s", 4}, {"servoing", {{"max_servos", 0}}}}},
                             {"axes", {{"targets", list}}}}},
               {"coefficients", {{"a0", {{"lower", 40}, {"upper", 70}}}, {"a1", Json::object()}}},
               {"optimizer", {{"algorithm", "BOBYQA"}, {"maxeval", maxeval}}}})
      .dump();
}

// Every sweep of the store (ids from 1), users' and studies' alike.
std::vector<store::SweepRow> every_sweep(store::Store& store) {
  std::vector<store::SweepRow> sweeps;
  for (std::int64_t id = 1;; ++id) {
    const std::optional<store::SweepRow> row = store.sweep(id);
    if (!row) return sweeps;
    sweeps.push_back(*row);
  }
}

std::vector<store::PointRow> points_of(store::Store& store, std::int64_t sweep_id) {
  return store.points(sweep_id, {}, store::Page{1u << 20, 0}).items;
}

std::string state_of(const store::StudyRow& row) { return std::string(store::to_string(row.state)); }

class StudyAcrossWorkers : public ::testing::Test {
 protected:
  static ServiceLimits two_workers() {
    ServiceLimits limits;
    limits.workers = 2;
    return limits;
  }
  // Waits until the study's first grid has `points` points done.
  bool first_grid_has_run(std::uint64_t points) {
    return eventually([&] {
      const std::vector<store::SweepRow> sweeps = every_sweep(store);
      return !sweeps.empty() && sweeps.front().counts.succeeded >= points;
    });
  }

  floatarm::testing::TempFolder folder{"floatarm-study-across-workers"};
  store::SqliteStore store{folder.file("floatarm.db")};
};

TEST_F(StudyAcrossWorkers, EvaluationsAreSweepsEveryWorkerRunsAndEqualAnInProcessStudy) {
  const std::string text = study_text(8, 10);
  Service service(store, two_workers());
  service.start();
  const std::int64_t id = service.submit_study(text).id;
  ASSERT_TRUE(eventually([&] { return state_of(*store.study(id)) == "succeeded"; }, 120s));
  service.stop();

  // The reference: the same spec, every grid computed here by run_sweep.
  study::InMemoryEvaluationStore reference_records;
  study::StudyOptions options;
  options.threads = 2;
  options.store = &reference_records;
  const study::StudyResult reference = study::run_study(codec::decode_study(text), options);

  const std::vector<store::EvaluationRow> stored = store.evaluations(id);
  const std::vector<study::EvaluationRecord> expected = reference_records.load();
  ASSERT_EQ(stored.size(), expected.size());
  for (std::size_t i = 0; i < stored.size(); ++i) {
    SCOPED_TRACE("evaluation " + std::to_string(i));
    EXPECT_EQ(Json::parse(stored[i].coefficients_json).get<std::vector<double>>(), expected[i].coefficients);
    EXPECT_EQ(stored[i].objective, expected[i].objective);  // bit for bit: the same points
    EXPECT_EQ(stored[i].failed, expected[i].failed);
  }
  ASSERT_TRUE(reference.best.has_value());
  EXPECT_EQ(store.study(id)->best_objective, reference.best->objective);

  // Each distinct grid is one sweep of the study, every point run once, by
  // both workers between them; none is a user's sweep.
  const std::vector<store::SweepRow> sweeps = every_sweep(store);
  ASSERT_FALSE(sweeps.empty());
  std::set<std::string> workers;
  std::set<std::string> specs;
  for (const store::SweepRow& sweep : sweeps) {
    EXPECT_EQ(sweep.study_id, id);
    EXPECT_EQ(sweep.state, store::State::Succeeded);
    EXPECT_TRUE(specs.insert(sweep.spec_json).second) << "a grid run twice: sweep " << sweep.id;
    for (const store::PointRow& point : points_of(store, sweep.id)) {
      EXPECT_EQ(point.attempts, 1);
      workers.insert(point.worker);
    }
  }
  EXPECT_EQ(workers.size(), 2u) << "the points of the study's grids ran on one worker only";
  EXPECT_EQ(service.sweeps(std::nullopt, {}).total, 0u);
  EXPECT_EQ(service.sweeps(std::nullopt, {}, id).total, sweeps.size()) << "the study's list holds them";
}

TEST_F(StudyAcrossWorkers, CancellingAStudyStopsItsGridWithinASecond) {
  Service service(store, two_workers());
  service.start();
  const std::int64_t id = service.submit_study(study_text(400, 50)).id;
  ASSERT_TRUE(first_grid_has_run(4));
  const auto asked = std::chrono::steady_clock::now();
  service.cancel_study(id);
  ASSERT_TRUE(eventually([&] {
    const std::vector<store::SweepRow> sweeps = every_sweep(store);
    return state_of(*store.study(id)) == "cancelled" &&
           sweeps.front().state == store::State::Cancelled;
  }, 10s));
  EXPECT_LT(std::chrono::steady_clock::now() - asked, 1500ms);
  const store::SweepRow grid = every_sweep(store).front();
  EXPECT_EQ(grid.counts.queued, 0u);
  EXPECT_EQ(grid.counts.running, 0u);
  EXPECT_GT(grid.counts.cancelled, 0u) << "the queued points were cancelled, not run";
  EXPECT_EQ(grid.counts.succeeded + grid.counts.failed + grid.counts.cancelled, 400u);
}

// A cancel written by another process (here: straight into the store, which
// this process's heartbeat reads only once a second) cancels the grid in
// flight; the driver sees the grid end that way and stops the study then,
// instead of recording the cut-short grid as a failed evaluation and asking
// for the next one.
TEST_F(StudyAcrossWorkers, ACancelFromAnotherProcessStopsTheStudyWithoutAFailedEvaluation) {
  Service service(store, two_workers());
  service.start();
  const std::int64_t id = service.submit_study(study_text(400, 50)).id;
  ASSERT_TRUE(first_grid_has_run(4));
  store.cancel_study(id);  // as another process's front end would
  ASSERT_TRUE(eventually([&] { return state_of(*store.study(id)) == "cancelled"; }, 10s))
      << state_of(*store.study(id));
  for (const store::EvaluationRow& evaluation : store.evaluations(id)) {
    EXPECT_FALSE(evaluation.failed) << "evaluation " << evaluation.index << ": " << evaluation.message;
  }
  EXPECT_EQ(every_sweep(store).size(), 1u) << "no grid asked for after the cancel";
}

TEST_F(StudyAcrossWorkers, AStudyInterruptedMidGridResumesWithoutRunningAPointTwice) {
  const std::string text = study_text(60, 6);
  std::uint64_t done_before = 0;
  {
    Service service(store, two_workers());
    service.start();
    const std::int64_t id = service.submit_study(text).id;
    ASSERT_TRUE(first_grid_has_run(10));  // stopped in the middle of its first grid
    service.stop();
    ASSERT_EQ(state_of(*store.study(id)), "queued");
    done_before = every_sweep(store).front().counts.succeeded;
    ASSERT_LT(done_before, 60u);
  }
  // Another service (process) on the same store takes the study over.
  Service service(store, two_workers());
  service.start();
  ASSERT_TRUE(eventually([&] { return state_of(*store.study(1)) == "succeeded"; }, 120s));
  service.stop();
  const store::SweepRow first = every_sweep(store).front();
  EXPECT_EQ(first.counts.succeeded, 60u);
  for (const store::PointRow& point : points_of(store, first.id)) {
    EXPECT_EQ(point.attempts, 1) << "point " << point.index << " ran twice";
  }
  // The resumed study equals one run in this process.
  study::InMemoryEvaluationStore reference_records;
  study::StudyOptions options;
  options.store = &reference_records;
  study::run_study(codec::decode_study(text), options);
  const std::vector<store::EvaluationRow> stored = store.evaluations(1);
  const std::vector<study::EvaluationRecord> expected = reference_records.load();
  ASSERT_EQ(stored.size(), expected.size());
  for (std::size_t i = 0; i < stored.size(); ++i) EXPECT_EQ(stored[i].objective, expected[i].objective);
}

}  // namespace
}  // namespace floatarm::server::service
