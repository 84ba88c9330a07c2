// The path → field table: every path sets the field it names (read back, and
// seen by the canonical serialisation), and unknown paths are refused.

#include "floatarm/study/field_registry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/canonical_spec.hpp"
#include "floatarm/study/coefficients.hpp"

namespace floatarm::study {
namespace {

// A scenario whose schedules are of the kind the field needs.
core::ScenarioSpec scenario_for(const FieldInfo& info) {
  core::ScenarioSpec s;
  core::UpdateSchedule schedule;
  switch (info.schedule_kind) {
    case 1:
      schedule = core::SingleUpdate{};
      break;
    case 2:
      schedule = core::FixedUpdates{};
      break;
    default:
      schedule = core::HeuristicUpdates{};
      break;
  }
  if (info.slot == ScheduleSlot::Main) s.schedule = schedule;
  if (info.slot == ScheduleSlot::Servoing) {
    s.servoing.own_schedule = true;
    s.servoing.schedule = schedule;
  }
  return s;
}

TEST(FieldRegistry, EveryPathSetsItsOwnFieldAndNoOther) {
  std::set<std::string> keys;
  for (const FieldInfo& info : scenario_fields()) {
    const std::string path(info.path);
    core::ScenarioSpec s = scenario_for(info);
    const std::string before = canonical_bytes(s);
    const double original = get_field(s, path);
    // + 3: integral, so integer fields take it too; limits that are off (infinite) become 3.
    const double value = std::isfinite(original) ? original + 3.0 : 3.0;
    set_field(s, path, value);
    EXPECT_EQ(get_field(s, path), value) << path;
    EXPECT_NE(canonical_bytes(s), before) << path << " did not change the scenario";
    // Setting it back restores the scenario exactly: the setter touched nothing else.
    set_field(s, path, original);
    EXPECT_EQ(canonical_bytes(s), before) << path;
    EXPECT_TRUE(keys.insert(path).second) << path << " is listed twice";
  }
  EXPECT_GE(keys.size(), 40u);
}

TEST(FieldRegistry, PathsAreTheMemberNames) {
  core::ScenarioSpec s;
  set_field(s, "controller.omega_n", 7.5);
  set_field(s, "servoing.tolerance_m", 0.02);
  set_field(s, "eoc.gain", 0.5);
  set_field(s, "movement_time_s", 12.0);
  set_field(s, "mass_ratio_estimate", 4.0);
  set_field(s, "schedule.coefficients.divisor", 10.0);
  set_field(s, "integrator.substeps", 2.0);
  EXPECT_EQ(s.controller.omega_n, 7.5);
  EXPECT_EQ(s.servoing.tolerance_m, 0.02);
  EXPECT_EQ(s.eoc.gain, 0.5);
  EXPECT_EQ(s.movement_time_s, 12.0);
  EXPECT_EQ(s.mass_ratio_estimate, 4.0);
  EXPECT_EQ(std::get<core::HeuristicUpdates>(s.schedule).coefficients.divisor, 10.0);
  EXPECT_EQ(s.integrator.substeps, 2);
}

// The registry spells its schedule paths from the members (field_registry.cpp):
// each coefficient of the table is there, in both schedules, and sets its member.
TEST(FieldRegistry, EveryCoefficientOfTheTableIsAField) {
  for (const CoefficientInfo& c : kCoefficientTable) {
    for (const std::string slot : {"schedule", "servoing.schedule"}) {
      const std::string path = slot + ".coefficients." + std::string(c.name);
      const FieldInfo* field = find_field(path);
      ASSERT_NE(field, nullptr) << path;
      core::ScenarioSpec s = scenario_for(*field);
      set_field(s, path, 42.5);
      const core::UpdateSchedule& schedule = slot == "schedule" ? s.schedule : s.servoing.schedule;
      EXPECT_EQ(get(std::get<core::HeuristicUpdates>(schedule).coefficients, c.coefficient), 42.5)
          << path;
    }
  }
}

TEST(FieldRegistry, BadUseNamesThePath) {
  core::ScenarioSpec s;
  try {
    set_field(s, "controller.gain", 1.0);
    FAIL();
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "controller.gain");
  }
  s.schedule = core::FixedUpdates{};
  try {
    set_field(s, "schedule.coefficients.a0", 50.0);
    FAIL();
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "schedule.coefficients.a0");
    EXPECT_NE(std::string(e.what()).find("fixed"), std::string::npos);
  }
  EXPECT_THROW(set_field(s, "servoing.max_servos", 1.5), core::SpecError);
  EXPECT_EQ(find_field("nope"), nullptr);
  ASSERT_NE(find_field("ik.max_iterations"), nullptr);
  EXPECT_EQ(find_field("ik.max_iterations")->type, FieldType::Integer);
}

}  // namespace
}  // namespace floatarm::study
