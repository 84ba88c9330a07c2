// The grid objective on a tiny grid, checked against the scenarios run one by
// one: the statistic, the weights, and the errors of points that did not give one.

#include "floatarm/study/grid_objective.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/metrics.hpp"
#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

const CancellationToken kNever;

// The tiny sweep's scenarios with these coefficients, run directly.
std::vector<core::ScenarioResult> run_directly(const CoefficientValues& coefficients) {
  SweepSpec sweep = testing::tiny_sweep();
  apply_coefficients(sweep, coefficients);
  const SweepGrid grid(sweep);
  std::vector<core::ScenarioResult> results;
  for (std::uint64_t i = 0; i < grid.size(); ++i)
    results.push_back(core::run_scenario(grid.scenario(i)));
  return results;
}

TEST(GridObjective, TheMeanFirstMovementErrorOfTheGrid) {
  const CoefficientValues c = {{Coefficient::A0, 50.0}};
  const std::vector<core::ScenarioResult> direct = run_directly(c);
  GridObjective objective(testing::tiny_sweep(), ObjectiveSpec{});
  const ObjectiveValue v = objective.evaluate(c, kNever);
  const double e0 = direct[0].movements[0].error_m, e1 = direct[1].movements[0].error_m;
  EXPECT_DOUBLE_EQ(v.value, (e0 + e1) / 2.0);
  EXPECT_DOUBLE_EQ(v.components.error_m, v.value);
  EXPECT_EQ(v.components.points, 2u);
  EXPECT_EQ(v.components.failed_points, 0u);
  EXPECT_DOUBLE_EQ(v.components.mean_num_updates,
                   (direct[0].num_updates + direct[1].num_updates) / 2.0);

  // Another coefficient value is another grid: the objective moves.
  EXPECT_NE(objective.evaluate({{Coefficient::A0, 30.0}}, kNever).value, v.value);
}

TEST(GridObjective, MaxOfTheFinalErrorPlusWeights) {
  const std::vector<core::ScenarioResult> direct = run_directly({});
  ObjectiveSpec spec;
  spec.error = ErrorMeasure::Final;
  spec.statistic = Statistic::Max;
  spec.num_updates_weight_m = 0.01;
  spec.energy_weight_m_per_J = 1e-6;
  spec.servos_weight_m = 0.1;
  GridObjective objective(testing::tiny_sweep(), spec);
  const ObjectiveValue v = objective.evaluate({}, kNever);
  const double worst = std::max(direct[0].final_error_m, direct[1].final_error_m);
  EXPECT_DOUBLE_EQ(v.components.error_m, worst);
  const double updates = (direct[0].num_updates + direct[1].num_updates) / 2.0;
  const double energy = (direct[0].energy_J + direct[1].energy_J) / 2.0;
  const double servos = (direct[0].servos() + direct[1].servos()) / 2.0;
  EXPECT_NEAR(v.value, worst + 0.01 * updates + 1e-6 * energy + 0.1 * servos, 1e-12);
}

TEST(GridObjective, AFailedPointCountsWithThePenaltyError) {
  SweepSpec sweep = testing::tiny_sweep();
  sweep.axes.targets = TargetList{core::Vec3(0.0, 1.0, 0.0)};
  sweep.axes.fields.push_back({"servoing.tolerance_m", ValueList{0.01, -1.0}});  // the 2nd throws
  ObjectiveSpec spec;
  spec.failed_point_error_m = 5.0;
  GridObjective objective(sweep, spec);
  const ObjectiveValue v = objective.evaluate({}, kNever);
  EXPECT_EQ(v.components.failed_points, 1u);
  const double good = run_directly({})[0].movements[0].error_m;
  EXPECT_DOUBLE_EQ(v.value, (good + 5.0) / 2.0);
}

TEST(GridObjective, AnUnfinishedFirstMovementCountsWhereTheRunStopped) {
  SweepSpec sweep = testing::tiny_sweep();
  sweep.axes.targets = TargetList{core::Vec3(6.0, 0.0, 0.0)};  // beyond the 4 m arm
  GridObjective objective(sweep, ObjectiveSpec{});
  const ObjectiveValue v = objective.evaluate({}, kNever);
  SweepGrid grid(sweep);
  const core::ScenarioResult direct = core::run_scenario(grid.scenario(0));
  ASSERT_FALSE(direct.movements[0].completed);
  EXPECT_EQ(v.components.unfinished_points, 1u);
  EXPECT_DOUBLE_EQ(v.value, direct.final_error_m);
  EXPECT_GT(v.value, 1.0);
}

TEST(GridObjective, InvalidCoefficientsOrAllPointsFailingThrow) {
  GridObjective objective(testing::tiny_sweep(), ObjectiveSpec{});
  // a0 + a1 > 100 %: core refuses the heuristic, so every scenario is invalid.
  EXPECT_THROW(objective.evaluate({{Coefficient::A0, 90.0}}, kNever), core::SpecError);
  SweepSpec sweep = testing::tiny_sweep();
  sweep.axes.fields.push_back({"eoc.gain", ValueList{2.0}});
  GridObjective failing(sweep, ObjectiveSpec{});
  EXPECT_THROW(failing.evaluate({}, kNever), std::runtime_error);
}

TEST(GridObjective, BadSpecsNameTheField) {
  ObjectiveSpec spec;
  spec.servos_weight_m = -1.0;
  try {
    validate(spec);
    FAIL();
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "objective.servos_weight_m");
  }
}

}  // namespace
}  // namespace floatarm::study

namespace floatarm::study {
namespace {

// c_f by hand from eqs 43–47 (docs/update-schedule.md): T_u = k_T · T_u,base,
// clamped to T_last, and c_f = c0 + (T_u − c1).
double c_f_by_hand(const core::HeuristicCoefficients& c, double mass_ratio, double delta_e_percent) {
  const double t_u_base = c.a0 + c.a1 * (1.0 - std::pow(2.0, -mass_ratio / c.a2));  // eq 43
  const double k_t = c.k0 - c.k1 * delta_e_percent;                                 // eq 44
  const double t_u = std::min(k_t * t_u_base, c.t_last);                            // eq 45
  return c.c0 + (t_u - c.c1);                                                       // eq 47
}

// Every metric of the evaluation vector against the scenarios run one by one.
TEST(GridObjective, TheEvaluationVectorIsEveryMetricOfTheGrid) {
  const CoefficientValues c = {{Coefficient::C0, 1.0}, {Coefficient::C1, 85.0}};  // c_f < 0: eq 46's fallback
  const std::vector<core::ScenarioResult> direct = run_directly(c);
  GridObjective objective(testing::tiny_sweep(), ObjectiveSpec{});
  const ObjectiveComponents v = objective.evaluate(c, kNever).components;
  ASSERT_EQ(direct.size(), 2u);
  const double e0 = direct[0].movements[0].error_m, e1 = direct[1].movements[0].error_m;
  EXPECT_DOUBLE_EQ(v.first_error_mean_m, (e0 + e1) / 2.0);
  EXPECT_DOUBLE_EQ(v.first_error_max_m, std::max(e0, e1));
  EXPECT_DOUBLE_EQ(v.first_error_p90_m, std::min(e0, e1) + 0.9 * std::abs(e1 - e0));  // h = 0.9
  EXPECT_DOUBLE_EQ(v.final_error_mean_m, (direct[0].final_error_m + direct[1].final_error_m) / 2.0);
  EXPECT_EQ(v.max_num_updates, std::max(direct[0].num_updates, direct[1].num_updates));
  EXPECT_DOUBLE_EQ(v.mean_base_displacement_m,
                   (direct[0].base.final_displacement_m + direct[1].base.final_displacement_m) / 2.0);
  EXPECT_DOUBLE_EQ(v.mean_base_rotation_rad,
                   (direct[0].base.final_rotation_rad + direct[1].base.final_rotation_rad) / 2.0);
  EXPECT_GT(v.mean_base_displacement_m, 0.0);  // the base moves when the arm does

  core::HeuristicCoefficients coefficients;
  coefficients.c0 = 1.0;
  coefficients.c1 = 85.0;
  const double cf0 = c_f_by_hand(coefficients, 3.0, direct[0].movements[0].delta_e_percent);
  const double cf1 = c_f_by_hand(coefficients, 3.0, direct[1].movements[0].delta_e_percent);
  EXPECT_NEAR(v.min_c_f_percent, std::min(cf0, cf1), 1e-9);
  EXPECT_DOUBLE_EQ(v.linear_fallback_share, ((cf0 <= 0.0) + (cf1 <= 0.0)) / 2.0);
  EXPECT_GT(v.linear_fallback_share, 0.0);
  // The paper's coefficients keep c_f > 0 on this grid.
  const ObjectiveComponents paper = objective.evaluate({}, kNever).components;
  EXPECT_GT(paper.min_c_f_percent, 0.0);
  EXPECT_EQ(paper.linear_fallback_share, 0.0);
}

// A grid without the heuristic schedule has no c_f.
TEST(GridObjective, NoHeuristicScheduleNoCf) {
  SweepSpec sweep = testing::tiny_sweep();
  sweep.base.schedule = core::FixedUpdates{};
  const ObjectiveComponents v = GridObjective(sweep, ObjectiveSpec{}).evaluate({}, kNever).components;
  EXPECT_TRUE(std::isnan(v.min_c_f_percent));
  EXPECT_EQ(v.linear_fallback_share, 0.0);
  EXPECT_FALSE(std::isnan(v.first_error_mean_m));
}

}  // namespace
}  // namespace floatarm::study

namespace floatarm::study {
namespace {

// Per mass ratio: each group's metrics are those of a grid of its points alone.
TEST(GridObjective, TheMetricsPerMassRatioAreThoseOfEachMassRatiosGrid) {
  SweepSpec both = testing::tiny_sweep();
  both.axes.mass_ratios = ValueList{3.0, 25.0};
  const ObjectiveComponents v = GridObjective(both, ObjectiveSpec{}).evaluate({}, kNever).components;
  ASSERT_EQ(v.by_mass_ratio.size(), 2u);
  for (std::size_t g = 0; g < 2; ++g) {
    SweepSpec alone = testing::tiny_sweep();
    alone.axes.mass_ratios = ValueList{g == 0 ? 3.0 : 25.0};
    const ObjectiveComponents a = GridObjective(alone, ObjectiveSpec{}).evaluate({}, kNever).components;
    EXPECT_TRUE(a.by_mass_ratio.empty());  // one mass ratio: no groups
    EXPECT_EQ(v.by_mass_ratio[g].mass_ratio, g == 0 ? 3.0 : 25.0);
    EXPECT_EQ(v.by_mass_ratio[g].points, 2u);
    ASSERT_EQ(v.by_mass_ratio[g].metrics.size(), kMetricTable.size());
    for (std::size_t i = 0; i < kMetricTable.size(); ++i) {
      const double expected = a.*kMetricTable[i].member;
      if (std::isnan(expected)) {
        EXPECT_TRUE(std::isnan(v.by_mass_ratio[g].metrics[i])) << kMetricTable[i].name;
      } else {
        EXPECT_DOUBLE_EQ(v.by_mass_ratio[g].metrics[i], expected) << kMetricTable[i].name;
      }
    }
  }
}

}  // namespace
}  // namespace floatarm::study
