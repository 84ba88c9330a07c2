// A sweep point stored as its result document and read back must give the study
// layer's aggregates exactly as the in-memory results do: the API's
// aggregates are then the CLI's.

#include <gtest/gtest.h>

#include <cmath>

#include "floatarm/server/codec/sweep_documents.hpp"
#include "floatarm/study/aggregates.hpp"
#include "floatarm/study/sweep_runner.hpp"

namespace floatarm::server::codec {
namespace {

study::SweepSpec small_sweep() {
  study::SweepSpec spec;
  spec.base.movement_time_s = 5.0;
  spec.axes.mass_ratios = study::Values{std::vector<double>{3.0, 25.0}};
  study::TargetGrid targets;
  targets.x_m = study::Values{std::vector<double>{-1.0, 0.0, 5.0}};  // 5 m: beyond the 4 m arm
  targets.y_m = study::Values{std::vector<double>{1.0}};
  spec.axes.targets = targets;
  return spec;
}

// What the store would hand back for an outcome.
store::PointRow stored_row(const store::PointOutcome& outcome) {
  store::PointRow row;
  row.index = outcome.index;
  row.state = outcome.state;
  row.error = outcome.error;
  row.error_field = outcome.error_field;
  row.result_json = outcome.result_json;
  row.wall_time_s = outcome.wall_time_s;
  row.cached = outcome.cached;
  return row;
}

void expect_same(const study::Summary& a, const study::Summary& b) {
  EXPECT_EQ(a.count, b.count);
  for (const auto& [x, y] : {std::pair{a.mean, b.mean}, {a.median, b.median}, {a.p90, b.p90}, {a.max, b.max}}) {
    if (std::isnan(x)) {
      EXPECT_TRUE(std::isnan(y));
    } else {
      EXPECT_EQ(x, y);
    }
  }
}

void expect_same(const study::GroupAggregate& a, const study::GroupAggregate& b) {
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.failed, b.failed);
  EXPECT_EQ(a.reached, b.reached);
  expect_same(a.first_error_m, b.first_error_m);
  expect_same(a.final_error_m, b.final_error_m);
  EXPECT_DOUBLE_EQ(a.mean_servos, b.mean_servos);
  EXPECT_DOUBLE_EQ(a.mean_num_updates, b.mean_num_updates);
  EXPECT_DOUBLE_EQ(a.mean_energy_J, b.mean_energy_J);
}

TEST(PointSummary, StoredPointsAggregateExactlyAsTheRunsDid) {
  const study::SweepGrid grid(small_sweep());
  study::SweepOptions options;
  options.threads = 2;
  study::SweepResult run = study::run_sweep(grid, options);
  ASSERT_EQ(run.points.size(), 6u);
  // A point whose run threw: stored with its error, counted as failed.
  run.points[1].failed = true;
  run.points[1].error = "controller.omega_n: must be > 0";
  run.points[1].error_field = "controller.omega_n";
  run.points[1].result = {};

  std::vector<study::PointResult> rebuilt;
  for (const study::PointResult& p : run.points) {
    const store::PointOutcome outcome = point_outcome(p);
    EXPECT_EQ(outcome.state, p.failed ? store::State::Failed : store::State::Succeeded);
    rebuilt.push_back(point_result(grid, stored_row(outcome)));
  }
  const study::SweepAggregates direct = study::aggregate(grid, run.points);
  const study::SweepAggregates stored = study::aggregate(grid, rebuilt);
  expect_same(direct.overall, stored.overall);
  ASSERT_EQ(direct.axes.size(), stored.axes.size());
  for (std::size_t a = 0; a < direct.axes.size(); ++a) {
    ASSERT_EQ(direct.axes[a].values.size(), stored.axes[a].values.size());
    for (std::size_t v = 0; v < direct.axes[a].values.size(); ++v) {
      expect_same(direct.axes[a].values[v].aggregate, stored.axes[a].values[v].aggregate);
    }
  }
  ASSERT_EQ(direct.tables.size(), stored.tables.size());
  for (std::size_t t = 0; t < direct.tables.size(); ++t) {
    ASSERT_EQ(direct.tables[t].cells.size(), stored.tables[t].cells.size());
    for (std::size_t c = 0; c < direct.tables[t].cells.size(); ++c) {
      EXPECT_EQ(direct.tables[t].cells[c].failed, stored.tables[t].cells[c].failed);
      EXPECT_EQ(direct.tables[t].cells[c].termination, stored.tables[t].cells[c].termination);
      EXPECT_EQ(direct.tables[t].cells[c].errors_cm, stored.tables[t].cells[c].errors_cm);
    }
  }
  // The sweep has a point outside the workspace and a failed one, so the
  // comparison covered more than the easy case.
  EXPECT_EQ(direct.overall.failed, 1u);
  EXPECT_LT(direct.overall.reached, direct.overall.points - 1);
}

TEST(PointSummary, NewPointCarriesTheFilterColumns) {
  const study::SweepGrid grid(small_sweep());
  const study::SweepPoint p = grid.point(5);
  const store::NewPoint row = new_point(p);
  EXPECT_EQ(row.index, 5u);
  EXPECT_EQ(row.mass_ratio, p.mass_ratio);
  EXPECT_EQ(row.target_x_m, p.target_m.x());
  EXPECT_EQ(row.target_y_m, p.target_m.y());
  EXPECT_EQ(row.schedule_index, p.schedule_index);
}

}  // namespace
}  // namespace floatarm::server::codec
