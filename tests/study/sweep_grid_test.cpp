// Sweep expansion: product and zip order, targets, schedules, field paths,
// mass ratios, the point limit (refused before anything is built) and the
// errors naming the field path.

#include "floatarm/study/sweep_grid.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/field_registry.hpp"
#include "floatarm/study/mass_ratio.hpp"
#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

using core::SpecError;
using core::Vec3;

std::string field_of(const SweepSpec& spec) {
  try {
    SweepGrid grid(spec);
  } catch (const SpecError& e) {
    return e.field();
  }
  return "";
}

SpecError::Kind kind_of(const SweepSpec& spec) {
  try {
    SweepGrid grid(spec);
  } catch (const SpecError& e) {
    return e.kind();
  }
  ADD_FAILURE() << "the sweep was accepted";
  return SpecError::Kind::Invalid;
}

std::string message_of(const SweepSpec& spec) {
  try {
    SweepGrid grid(spec);
  } catch (const SpecError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepGrid, NoAxesIsTheBaseScenarioAlone) {
  SweepSpec spec;
  spec.base.target_m = Vec3(1.0, -1.0, 0.0);
  const SweepGrid grid(spec);
  ASSERT_EQ(grid.size(), 1u);
  EXPECT_TRUE(grid.axes().empty());
  EXPECT_EQ(grid.point(0).target_m, Vec3(1.0, -1.0, 0.0));
  EXPECT_DOUBLE_EQ(grid.point(0).mass_ratio, core::kPaperMassRatio);
  EXPECT_EQ(grid.point(0).schedule_index, -1);
}

TEST(SweepGrid, TheProductVariesTheLastAxisFastest) {
  SweepSpec spec;
  spec.axes.mass_ratios = ValueList{3.0, 25.0};
  spec.axes.targets = TargetGrid{ValueList{-1.0, 1.0}, ValueList{0.0, 2.0, 4.0}, 0.0};
  spec.axes.fields.push_back({"controller.omega_n", ValueList{8.0, 9.0}});
  const SweepGrid grid(spec);
  ASSERT_EQ(grid.size(), 2u * 6u * 2u);
  ASSERT_EQ(grid.axes().size(), 3u);
  EXPECT_EQ(grid.axes()[0].name, "mass_ratios");
  EXPECT_EQ(grid.axes()[1].name, "targets");
  EXPECT_EQ(grid.axes()[2].name, "controller.omega_n");

  const std::vector<SweepPoint> points = grid.points();
  for (std::uint64_t i = 0; i < points.size(); ++i) {
    const SweepPoint& p = points[i];
    EXPECT_EQ(p.index, i);
    EXPECT_EQ(p.coordinates[2], i % 2);
    EXPECT_EQ(p.coordinates[1], (i / 2) % 6);
    EXPECT_EQ(p.coordinates[0], i / 12);
  }
  // Target grid: x outer, y inner.
  EXPECT_EQ(points[0].target_m, Vec3(-1.0, 0.0, 0.0));
  EXPECT_EQ(points[2].target_m, Vec3(-1.0, 2.0, 0.0));
  EXPECT_EQ(points[6].target_m, Vec3(1.0, 0.0, 0.0));
  EXPECT_EQ(points[13].mass_ratio, 25.0);
  EXPECT_EQ(points[13].field_values, std::vector<double>{9.0});

  const core::ScenarioSpec s = grid.scenario(13);
  EXPECT_EQ(s.controller.omega_n, 9.0);
  EXPECT_EQ(s.target_m, Vec3(-1.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(mass_ratio_of(s.model), 25.0);
}

TEST(SweepGrid, ThePapersTargetGridIsTheDefault) {
  SweepSpec spec;
  spec.axes.targets = TargetGrid{};
  const SweepGrid grid(spec);
  ASSERT_EQ(grid.size(), 25u);
  EXPECT_EQ(grid.targets().front(), Vec3(-2.0, -2.0, 0.0));
  EXPECT_EQ(grid.targets().back(), Vec3(2.0, 2.0, 0.0));
}

TEST(SweepGrid, ZipTakesTheIthValueOfEveryAxis) {
  SweepSpec spec;
  spec.combination = Combination::Zip;
  spec.axes.mass_ratios = ValueList{3.0, 5.0, 10.0};
  spec.axes.targets = TargetList{Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(2, 0, 0)};
  spec.axes.fields.push_back({"movement_time_s", StepRange{10.0, 30.0, 10.0}});
  const SweepGrid grid(spec);
  ASSERT_EQ(grid.size(), 3u);
  const SweepPoint p = grid.point(2);
  EXPECT_EQ(p.mass_ratio, 10.0);
  EXPECT_EQ(p.target_m, Vec3(2, 0, 0));
  EXPECT_EQ(p.field_values, std::vector<double>{30.0});
  EXPECT_EQ(grid.scenario(1).movement_time_s, 20.0);
}

TEST(SweepGrid, ZipRefusesAxesOfDifferentLengths) {
  SweepSpec spec;
  spec.combination = Combination::Zip;
  spec.axes.mass_ratios = ValueList{3.0, 5.0};
  spec.axes.targets = TargetGrid{};
  EXPECT_EQ(field_of(spec), "axes");
  EXPECT_NE(message_of(spec).find("mass_ratios has 2"), std::string::npos);
  EXPECT_NE(message_of(spec).find("targets has 25"), std::string::npos);
}

TEST(SweepGrid, SchedulesReplaceTheBaseSchedule) {
  SweepSpec spec;
  spec.axes.schedules =
      std::vector<core::UpdateSchedule>{core::NoUpdates{}, core::SingleUpdate{70.0}};
  const SweepGrid grid(spec);
  ASSERT_EQ(grid.size(), 2u);
  EXPECT_EQ(grid.point(1).schedule_index, 1);
  const core::ScenarioSpec s = grid.scenario(1);
  ASSERT_TRUE(std::holds_alternative<core::SingleUpdate>(s.schedule));
  EXPECT_EQ(std::get<core::SingleUpdate>(s.schedule).at_percent, 70.0);
}

TEST(SweepGrid, AMassRatioSetsTheBaseMassAndScalesItsInertia) {
  SweepSpec spec;
  spec.axes.mass_ratios = ValueList{12.0};
  const SweepGrid grid(spec);
  const core::ScenarioSpec s = grid.scenario(0);
  const core::ModelSpec original = core::paper_model_spec();
  const double arm = original.links[0].body.mass_kg + original.links[1].body.mass_kg;
  EXPECT_DOUBLE_EQ(s.model.base.body.mass_kg, 12.0 * arm);
  const double factor = s.model.base.body.mass_kg / original.base.body.mass_kg;
  EXPECT_TRUE(s.model.base.body.inertia_kgm2.isApprox(factor * original.base.body.inertia_kgm2));
  // A heavier base of the same shape: the paper's plate at 12 × arm mass.
  EXPECT_TRUE(s.model.base.body.inertia_kgm2.isApprox(
      core::paper_model_spec(12.0).base.body.inertia_kgm2, 1e-12));
}

TEST(SweepGrid, ScheduleFieldsSetTheHeuristicCoefficients) {
  SweepSpec spec;
  spec.axes.fields.push_back({"schedule.coefficients.a0", ValueList{50.0, 60.0}});
  spec.axes.fields.push_back({"schedule.coefficients.t_last", ValueList{97.0}});
  const SweepGrid grid(spec);
  const core::ScenarioSpec s = grid.scenario(1);
  const auto& h = std::get<core::HeuristicUpdates>(s.schedule);
  EXPECT_EQ(h.coefficients.a0, 60.0);
  EXPECT_EQ(h.coefficients.t_last, 97.0);
  EXPECT_EQ(h.coefficients.a1, core::HeuristicCoefficients{}.a1);
}

TEST(SweepGrid, AHeuristicFieldOnAnotherKindOfScheduleIsRefused) {
  SweepSpec spec;
  spec.axes.schedules =
      std::vector<core::UpdateSchedule>{core::HeuristicUpdates{}, core::FixedUpdates{}};
  spec.axes.fields.push_back({"schedule.coefficients.a0", ValueList{50.0}});
  EXPECT_EQ(field_of(spec), "axes.fields[0].path");
  EXPECT_NE(message_of(spec).find("axes.schedules[1] is fixed"), std::string::npos);

  SweepSpec servo;
  servo.axes.fields.push_back({"servoing.schedule.coefficients.a0", ValueList{50.0}});
  EXPECT_EQ(field_of(servo), "axes.fields[0].path");  // own_schedule is false
  servo.base.servoing.own_schedule = true;
  EXPECT_EQ(field_of(servo), "");
}

TEST(SweepGrid, FieldAxisErrorsNameTheirPath) {
  SweepSpec unknown;
  unknown.axes.fields.push_back({"controller.omega", ValueList{1.0}});
  EXPECT_EQ(field_of(unknown), "axes.fields[0].path");

  SweepSpec integer;
  integer.axes.fields.push_back({"servoing.max_servos", ValueList{1.0, 2.5}});
  EXPECT_EQ(field_of(integer), "axes.fields[0].values[1]");

  SweepSpec twice;
  twice.axes.fields.push_back({"eoc.gain", ValueList{0.5}});
  twice.axes.fields.push_back({"eoc.gain", ValueList{0.7}});
  EXPECT_EQ(field_of(twice), "axes.fields[1].path");

  SweepSpec bad_range;
  bad_range.axes.fields.push_back({"eoc.gain", StepRange{0.1, 1.0, 0.0}});
  EXPECT_EQ(field_of(bad_range), "axes.fields[0].values.step");
}

TEST(SweepGrid, OtherErrorsNameTheirPath) {
  SweepSpec mass;
  mass.axes.mass_ratios = ValueList{3.0, 0.0};
  EXPECT_EQ(field_of(mass), "axes.mass_ratios[1]");

  SweepSpec step;
  step.axes.mass_ratios = StepRange{1.0, 10.0, -1.0};
  EXPECT_EQ(field_of(step), "axes.mass_ratios.step");

  SweepSpec target;
  target.axes.targets = TargetList{Vec3(0, 1, 0), Vec3(0, 1, 0.5)};
  EXPECT_EQ(field_of(target), "axes.targets[1]");

  SweepSpec grid_z;
  grid_z.axes.targets = TargetGrid{StepRange{0, 1, 1}, StepRange{0, 1, 1}, 1.0};
  EXPECT_EQ(field_of(grid_z), "axes.targets.z_m");

  SweepSpec schedule;
  schedule.axes.schedules = std::vector<core::UpdateSchedule>{core::SingleUpdate{120.0}};
  EXPECT_EQ(field_of(schedule), "axes.schedules[0].at_percent");

  SweepSpec base;
  base.base.controller.omega_n = -1.0;
  EXPECT_EQ(field_of(base), "base.controller.omega_n");

  SweepSpec limit;
  limit.max_points = 0;
  EXPECT_EQ(field_of(limit), "max_points");
}

TEST(SweepGrid, AnOversizedSweepIsRefusedBeforeAnythingIsBuilt) {
  SweepSpec spec;
  spec.axes.mass_ratios = StepRange{1.0, 1e6, 1.0};                               // 10^6 values
  spec.axes.targets = TargetGrid{StepRange{0.0, 1e6, 1.0}, ValueList{0.0}, 0.0};  // 10^6 + 1
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(field_of(spec), "axes");
  EXPECT_EQ(message_of(spec), "axes: 1000001000000 points exceed the limit of 100000 (max_points)");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.5);

  SweepSpec small;
  small.axes.targets = TargetGrid{};
  small.max_points = 24;
  EXPECT_EQ(message_of(small), "axes: 25 points exceed the limit of 24 (max_points)");
  small.max_points = 25;
  EXPECT_EQ(point_count(small), 25u);
}

TEST(SweepGrid, APointLimitRefusalIsTypedAndKeepsItsKindWhenPrefixed) {
  SweepSpec over;
  over.axes.targets = TargetGrid{};
  over.max_points = 24;
  EXPECT_EQ(kind_of(over), SpecError::Kind::OverLimit);
  try {
    point_count(over);
    ADD_FAILURE() << "the sweep was accepted";
  } catch (const SpecError& e) {
    const SpecError prefixed = e.prefixed("training");
    EXPECT_EQ(prefixed.field(), "training.axes");
    EXPECT_EQ(prefixed.kind(), SpecError::Kind::OverLimit);
  }
  SweepSpec invalid;
  invalid.max_points = 0;
  EXPECT_EQ(kind_of(invalid), SpecError::Kind::Invalid);
}

TEST(SweepGrid, ExpansionIsDeterministic) {
  SweepSpec spec = testing::tiny_sweep();
  spec.axes.fields.push_back({"eoc.gain", CountRange{0.5, 1.0, 3, false}});
  const SweepGrid a(spec), b(spec);
  ASSERT_EQ(a.size(), b.size());
  for (std::uint64_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.point(i).coordinates, b.point(i).coordinates);
    EXPECT_EQ(a.point(i).field_values, b.point(i).field_values);
  }
  EXPECT_THROW(a.point(a.size()), SpecError);
}

}  // namespace
}  // namespace floatarm::study
