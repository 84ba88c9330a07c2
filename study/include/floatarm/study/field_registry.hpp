#pragma once
// Numeric scenario fields addressed by path, for sweep field axes. The paths
// are the scenario's JSON field names (the C++ member paths): one table in
// field_registry.cpp lists every field a field axis may set.

#include <string>
#include <string_view>
#include <vector>

#include "floatarm/core/scenario.hpp"

namespace floatarm::study {

enum class FieldType { Real, Integer };

// Which schedule a schedule field lives in, and which kind it must be.
enum class ScheduleSlot { None, Main, Servoing };  // Main: schedule, Servoing: servoing.schedule

struct FieldInfo {
  std::string_view path;
  FieldType type = FieldType::Real;
  ScheduleSlot slot = ScheduleSlot::None;
  int schedule_kind = -1;  // UpdateSchedule variant index the field needs; -1 = none
};

// Every settable path, in table order.
const std::vector<FieldInfo>& scenario_fields();

// nullptr when the path is unknown.
const FieldInfo* find_field(std::string_view path);

// Throws SpecError(path, ...) for an unknown path, a schedule of another kind
// (`schedule.coefficients.a0` on a fixed schedule) or a non-integral value for an
// integer field. Does not validate the value: the scenario's validation does.
void set_field(core::ScenarioSpec& spec, std::string_view path, double value);
double get_field(const core::ScenarioSpec& spec, std::string_view path);

// "none", "single", "fixed", "heuristic": the UpdateSchedule variant index as a word.
std::string schedule_kind_name(int variant_index);

}  // namespace floatarm::study
