// Statistics and aggregates on hand-made results: the percentile definition,
// failed points left out, per-axis groups and the table form.

#include "floatarm/study/aggregates.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

using core::Termination;
using core::Vec3;

TEST(Statistics, PercentilesInterpolateBetweenOrderStatistics) {
  // 1..10: h = 9 p; median between 5 and 6, p90 at 9 + 0.1 (10 − 9).
  const Summary s = summarize({10, 9, 8, 7, 6, 5, 4, 3, 2, 1});
  EXPECT_EQ(s.count, 10u);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  EXPECT_DOUBLE_EQ(s.p90, 9.1);
  EXPECT_EQ(s.max, 10.0);
  const Summary one = summarize({4.0});
  EXPECT_EQ(one.median, 4.0);
  EXPECT_EQ(one.p90, 4.0);
  EXPECT_TRUE(std::isnan(summarize({}).mean));
  EXPECT_DOUBLE_EQ(statistic({1, 2, 3, 4, 5}, Statistic::P90), 4.6);
  EXPECT_EQ(statistic({1, 2, 3, 4, 5}, Statistic::Max), 5.0);
}

// A result whose movements ended with these errors (m) and this termination.
core::ScenarioResult result(std::vector<double> errors_m, Termination termination, int updates = 0,
                            double energy = 0.0) {
  core::ScenarioResult r;
  for (std::size_t i = 0; i < errors_m.size(); ++i) {
    core::MovementResult m;
    m.index = static_cast<int>(i);
    m.error_m = errors_m[i];
    m.completed = std::isfinite(errors_m[i]);
    r.movements.push_back(m);
  }
  r.final_error_m = errors_m.back();
  r.termination = termination;
  r.num_updates = updates;
  r.energy_J = energy;
  return r;
}

TEST(Aggregates, GroupsByAxisValueAndLeavesFailedPointsOut) {
  SweepSpec spec;
  spec.axes.mass_ratios = ValueList{3.0, 25.0};
  spec.axes.targets = TargetList{Vec3(-1, 1, 0), Vec3(1, 1, 0), Vec3(1, -1, 0)};
  const SweepGrid grid(spec);
  ASSERT_EQ(grid.size(), 6u);
  std::vector<PointResult> points(6);
  for (std::uint64_t i = 0; i < 6; ++i) points[i].point = grid.point(i);
  // R_M = 3: two servos each; R_M = 25: reached after the first movement, one failure.
  points[0].result = result({0.5, 0.1, 0.02}, Termination::MaxServos, 10, 100.0);
  points[1].result = result({0.3, 0.05, 0.008}, Termination::Reached, 12, 200.0);
  points[2].result = result({NAN}, Termination::Unreachable, 2, 50.0);
  points[2].result.final_error_m = 2.0;
  points[3].result = result({0.009}, Termination::Reached, 6, 10.0);
  points[4].result = result({0.004}, Termination::Reached, 6, 30.0);
  points[5].failed = true;
  points[5].error = "boom";
  std::swap(points[1], points[4]);  // any order

  const SweepAggregates a = aggregate(grid, points);
  EXPECT_EQ(a.overall.points, 6u);
  EXPECT_EQ(a.overall.failed, 1u);
  EXPECT_EQ(a.overall.reached, 3u);
  EXPECT_DOUBLE_EQ(a.overall.share_reached, 0.5);
  EXPECT_EQ(a.overall.first_error_m.count, 4u);  // the unfinished and the failed ones left out
  EXPECT_DOUBLE_EQ(a.overall.first_error_m.max, 0.5);
  EXPECT_EQ(a.overall.final_error_m.count, 5u);
  EXPECT_DOUBLE_EQ(a.overall.final_error_m.max, 2.0);
  EXPECT_DOUBLE_EQ(a.overall.mean_num_updates, (10 + 12 + 2 + 6 + 6) / 5.0);
  EXPECT_DOUBLE_EQ(a.overall.mean_servos, (2 + 2 + 0 + 0 + 0) / 5.0);

  ASSERT_EQ(a.axes.size(), 2u);
  const AxisAggregate& mass = a.axes[0];
  EXPECT_EQ(mass.axis, "mass_ratios");
  ASSERT_EQ(mass.values.size(), 2u);
  EXPECT_EQ(mass.values[1].value, 25.0);
  EXPECT_EQ(mass.values[1].label, "25");
  EXPECT_EQ(mass.values[1].aggregate.points, 3u);
  EXPECT_EQ(mass.values[1].aggregate.failed, 1u);
  EXPECT_DOUBLE_EQ(mass.values[1].aggregate.share_reached, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(mass.values[1].aggregate.first_error_m.mean, (0.009 + 0.004) / 2);
  EXPECT_DOUBLE_EQ(mass.values[0].aggregate.first_error_m.median, 0.4);
  const AxisAggregate& targets = a.axes[1];
  ASSERT_EQ(targets.values.size(), 3u);
  EXPECT_EQ(targets.values[0].label, "(-1, 1) m");
  EXPECT_TRUE(std::isnan(targets.values[0].value));
  EXPECT_EQ(targets.values[2].aggregate.failed, 1u);
}

TEST(Aggregates, TablesHoldTheErrorsOfEachMovementPerMassRatio) {
  SweepSpec spec;
  spec.axes.mass_ratios = ValueList{3.0, 25.0};
  spec.axes.targets = TargetGrid{ValueList{1.0, -1.0}, ValueList{0.0, 2.0}, 0.0};
  const SweepGrid grid(spec);
  std::vector<PointResult> points;
  for (std::uint64_t i = 0; i < grid.size(); ++i) {
    PointResult p;
    p.point = grid.point(i);
    p.result = result({0.6 + static_cast<double>(i), 0.01}, Termination::Reached);
    points.push_back(p);
  }
  const SweepAggregates a = aggregate(grid, points);
  ASSERT_EQ(a.tables.size(), 2u);
  const TargetTable& t = a.tables[1];
  EXPECT_EQ(t.mass_ratio, 25.0);
  EXPECT_EQ(t.label, "mass_ratios = 25");
  EXPECT_EQ(t.x_m, (std::vector<double>{-1.0, 1.0}));  // ascending whatever the axis order
  EXPECT_EQ(t.y_m, (std::vector<double>{0.0, 2.0}));
  // Point 4 + k: x = 1 (k = 0, 1), then x = −1; y = 0, 2 inner.
  const TableCell& cell = t.cell(0, 1);  // x = −1, y = 2: point 7
  EXPECT_TRUE(cell.present);
  EXPECT_EQ(cell.point_index, 7u);
  ASSERT_EQ(cell.errors_cm.size(), 2u);
  EXPECT_DOUBLE_EQ(cell.errors_cm[0], 100.0 * 7.6);
  EXPECT_DOUBLE_EQ(cell.errors_cm[1], 1.0);
  EXPECT_EQ(cell.termination, Termination::Reached);
  EXPECT_EQ(t.cell(1, 0).point_index, 4u);  // x = 1, y = 0
}

TEST(Aggregates, ATargetListMakesASparseTable) {
  SweepSpec spec;
  spec.axes.targets = TargetList{Vec3(0, 1, 0), Vec3(2, 0, 0)};
  const SweepGrid grid(spec);
  std::vector<PointResult> points(2);
  for (std::uint64_t i = 0; i < 2; ++i) {
    points[i].point = grid.point(i);
    points[i].result = result({0.1}, Termination::MaxServos);
  }
  const SweepAggregates a = aggregate(grid, points);
  ASSERT_EQ(a.tables.size(), 1u);
  const TargetTable& t = a.tables[0];
  ASSERT_EQ(t.cells.size(), 4u);
  EXPECT_TRUE(t.cell(0, 1).present);   // (0, 1)
  EXPECT_TRUE(t.cell(1, 0).present);   // (2, 0)
  EXPECT_FALSE(t.cell(0, 0).present);  // (0, 0) is not a target
  EXPECT_FALSE(t.cell(1, 1).present);
}

}  // namespace
}  // namespace floatarm::study
