// The stored trajectory of a job: decimated under its cap with the first and
// last samples kept, and an arm polyline that is the rigid arm (each link's
// length constant over the whole run, ending at the recorded end-effector).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/server/codec/json_trajectory.hpp"
#include "floatarm/server/codec/scenario_documents.hpp"

namespace floatarm::server::codec {
namespace {

struct RecordedRun {
  core::ScenarioSpec spec;
  core::ScenarioResult result;
};

const RecordedRun& paper_run() {
  static const RecordedRun run = [] {
    RecordedRun r;
    r.spec.record.trajectory = true;
    r.spec.record.sample_period_s = 0.01;  // ~3 000 samples: more than the cap below
    r.result = core::run_scenario(r.spec);
    return r;
  }();
  return run;
}

std::size_t column(const Json& document, const std::string& name) {
  const Json& columns = document["columns"];
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

double distance(const Json& a, const Json& b) {
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) sum += std::pow(a[k].get<double>() - b[k].get<double>(), 2);
  return std::sqrt(sum);
}

TEST(JobTrajectory, DecimatedUnderTheCapKeepingBothEnds) {
  const RecordedRun& run = paper_run();
  ASSERT_GT(run.result.trajectory.size(), 500u);
  const Json document = trajectory_to_json(run.spec, run.result, 500);
  const Json& rows = document["rows"];
  EXPECT_LE(rows.size(), 500u);
  EXPECT_GE(rows.size(), 250u);  // not thinned more than the cap needs
  EXPECT_EQ(document["stored_samples"], rows.size());
  EXPECT_EQ(document["recorded_samples"], run.result.trajectory.size());
  const std::size_t time = column(document, "time_s");
  EXPECT_EQ(rows.front()[time].get<double>(), run.result.trajectory.front().time_s);
  EXPECT_EQ(rows.back()[time].get<double>(), run.result.trajectory.back().time_s);
  for (std::size_t k = 1; k < rows.size(); ++k) EXPECT_LT(rows[k - 1][time], rows[k][time]);
}

TEST(JobTrajectory, ShortRunsAreKeptWhole) {
  const RecordedRun& run = paper_run();
  const Json document = trajectory_to_json(run.spec, run.result, 100000);
  EXPECT_EQ(document["rows"].size(), run.result.trajectory.size());
}

TEST(JobTrajectory, ArmPolylineIsTheRigidArmAtTheRecordedPositions) {
  const RecordedRun& run = paper_run();
  const Json document = trajectory_to_json(run.spec, run.result, 400);
  const Json& rows = document["rows"];
  const Json& chains = document["chain_m"];
  ASSERT_EQ(chains.size(), rows.size());
  const std::size_t base_x = column(document, "base_x_m"), base_y = column(document, "base_y_m");
  const std::size_t ee_x = column(document, "end_effector_x_m"), ee_y = column(document, "end_effector_y_m");
  const Json& first = chains[0];
  ASSERT_GE(first.size(), 3u);  // base, joints..., end-effector
  for (std::size_t k = 0; k < chains.size(); ++k) {
    const Json& chain = chains[k];
    ASSERT_EQ(chain.size(), first.size());
    EXPECT_NEAR(chain.front()[0].get<double>(), rows[k][base_x].get<double>(), 1e-12);
    EXPECT_NEAR(chain.front()[1].get<double>(), rows[k][base_y].get<double>(), 1e-12);
    EXPECT_NEAR(chain.back()[0].get<double>(), rows[k][ee_x].get<double>(), 1e-9);
    EXPECT_NEAR(chain.back()[1].get<double>(), rows[k][ee_y].get<double>(), 1e-9);
    // Rigid links: every segment keeps its length while the arm and base move.
    for (std::size_t s = 1; s < chain.size(); ++s) {
      EXPECT_NEAR(distance(chain[s - 1], chain[s]), distance(first[s - 1], first[s]), 1e-9);
    }
  }
  // The paper's links are 2 m each (§8.1; docs/paper-reading.md §2).
  EXPECT_NEAR(distance(first[first.size() - 2], first.back()), 2.0, 1e-12);
}

TEST(JobTrajectory, CsvHasTheColumnsAndOneLinePerRow) {
  const RecordedRun& run = paper_run();
  const Json document = trajectory_to_json(run.spec, run.result, 50);
  // As the service stores it (text) and the API turns it into CSV.
  const std::string csv = trajectory_csv(encode_trajectory(run.spec, run.result, 50));
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), document["rows"].size() + 1);
  EXPECT_TRUE(csv.starts_with("time_s,movement,base_x_m,"));
}

}  // namespace
}  // namespace floatarm::server::codec
