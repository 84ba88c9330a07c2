// The one table of scenario fields a sweep's field axis may set. Each entry's
// path is the stringified member expression, so the path a user writes and the
// member it sets cannot drift apart.

#include "floatarm/study/field_registry.hpp"

#include <cmath>
#include <type_traits>
#include <variant>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::study {
namespace {

using core::ScenarioSpec;
using core::SpecError;
using core::UpdateSchedule;

struct Entry {
  FieldInfo info;
  double (*get)(const ScenarioSpec&);
  void (*set)(ScenarioSpec&, double);
};

constexpr int kSingle = 1;  // UpdateSchedule variant indices
constexpr int kFixed = 2;
constexpr int kHeuristic = 3;
constexpr int kExplicit = 4;

template <class Kind>
constexpr int kind_index() {
  if constexpr (std::is_same_v<Kind, core::SingleUpdate>) return kSingle;
  if constexpr (std::is_same_v<Kind, core::FixedUpdates>) return kFixed;
  return kHeuristic;
}

// The schedule alternative a schedule field needs, or a SpecError naming the path.
template <class Kind, class Schedule>
auto& as(Schedule& schedule, const char* path) {
  auto* alternative = std::get_if<Kind>(&schedule);
  if (alternative == nullptr) {
    throw SpecError(path, "applies only to a " + schedule_kind_name(kind_index<Kind>()) +
                              " schedule; this scenario's is " +
                              schedule_kind_name(static_cast<int>(schedule.index())));
  }
  return *alternative;
}

int to_int(double value) { return static_cast<int>(value); }  // integrality checked by set_field

#define FLOATARM_REAL(member)                                     \
  Entry {                                                         \
    {#member, FieldType::Real, ScheduleSlot::None, -1},           \
        [](const ScenarioSpec& s) -> double { return s.member; }, \
        [](ScenarioSpec& s, double v) { s.member = v; }           \
  }
#define FLOATARM_INTEGER(member)                                                       \
  Entry {                                                                              \
    {#member, FieldType::Integer, ScheduleSlot::None, -1},                             \
        [](const ScenarioSpec& s) -> double { return static_cast<double>(s.member); }, \
        [](ScenarioSpec& s, double v) { s.member = to_int(v); }                        \
  }
// A field of one schedule alternative: slot `schedule` or `servoing.schedule`.
#define FLOATARM_SCHEDULE(slot_enum, slot, Kind, member)                                  \
  Entry {                                                                                 \
    {#slot "." #member, FieldType::Real, ScheduleSlot::slot_enum, kind_index<Kind>()},    \
        [](const ScenarioSpec& s) -> double {                                             \
          return as<Kind>(s.slot, #slot "." #member).member;                              \
        },                                                                                \
        [](ScenarioSpec& s, double v) { as<Kind>(s.slot, #slot "." #member).member = v; } \
  }
#define FLOATARM_SCHEDULE_FIELDS(slot_enum, slot)                                       \
  FLOATARM_SCHEDULE(slot_enum, slot, core::SingleUpdate, at_percent),                   \
      FLOATARM_SCHEDULE(slot_enum, slot, core::FixedUpdates, start_percent),            \
      FLOATARM_SCHEDULE(slot_enum, slot, core::FixedUpdates, every_percent),            \
      FLOATARM_SCHEDULE(slot_enum, slot, core::FixedUpdates, until_percent),            \
      FLOATARM_SCHEDULE(slot_enum, slot, core::HeuristicUpdates, coefficients.a0),      \
      FLOATARM_SCHEDULE(slot_enum, slot, core::HeuristicUpdates, coefficients.a1),      \
      FLOATARM_SCHEDULE(slot_enum, slot, core::HeuristicUpdates, coefficients.a2),      \
      FLOATARM_SCHEDULE(slot_enum, slot, core::HeuristicUpdates, coefficients.k0),      \
      FLOATARM_SCHEDULE(slot_enum, slot, core::HeuristicUpdates, coefficients.k1),      \
      FLOATARM_SCHEDULE(slot_enum, slot, core::HeuristicUpdates, coefficients.c0),      \
      FLOATARM_SCHEDULE(slot_enum, slot, core::HeuristicUpdates, coefficients.c1),      \
      FLOATARM_SCHEDULE(slot_enum, slot, core::HeuristicUpdates, coefficients.divisor), \
      FLOATARM_SCHEDULE(slot_enum, slot, core::HeuristicUpdates, coefficients.t_last)

// Not here: the model (the mass_ratios axis scales the base; other model
// changes belong in the base scenario), target_m (the targets axis), the initial
// state, enums and flags. Each of these has its own axis or is not numeric.
const std::vector<Entry>& table() {
  static const std::vector<Entry> entries = {
      FLOATARM_REAL(movement_time_s),
      FLOATARM_REAL(mass_ratio_estimate),
      FLOATARM_REAL(control_period_s),
      FLOATARM_REAL(servoing.movement_time_s),
      FLOATARM_REAL(servoing.tolerance_m),
      FLOATARM_INTEGER(servoing.max_servos),
      FLOATARM_REAL(controller.omega_n),
      FLOATARM_REAL(controller.zeta),
      FLOATARM_REAL(controller.ki_per_unit),
      FLOATARM_REAL(trajectory.max_joint_velocity),
      FLOATARM_REAL(trajectory.max_movement_time_s),
      FLOATARM_REAL(eoc.gain),
      FLOATARM_REAL(eoc.threshold_fraction),
      FLOATARM_REAL(ik.position_tolerance_m),
      FLOATARM_INTEGER(ik.max_iterations),
      FLOATARM_REAL(ik.initial_damping),
      FLOATARM_INTEGER(integrator.substeps),
      FLOATARM_REAL(integrator.absolute_tolerance),
      FLOATARM_REAL(integrator.relative_tolerance),
      FLOATARM_REAL(record.sample_period_s),
      FLOATARM_SCHEDULE_FIELDS(Main, schedule),
      FLOATARM_SCHEDULE_FIELDS(Servoing, servoing.schedule),
  };
  return entries;
}

#undef FLOATARM_REAL
#undef FLOATARM_INTEGER
#undef FLOATARM_SCHEDULE
#undef FLOATARM_SCHEDULE_FIELDS

const Entry& entry(std::string_view path) {
  for (const Entry& e : table()) {
    if (e.info.path == path) return e;
  }
  throw SpecError(std::string(path),
                  "is not a numeric scenario field a sweep can set "
                  "(docs/study.md lists the paths)");
}

}  // namespace

const std::vector<FieldInfo>& scenario_fields() {
  static const std::vector<FieldInfo> fields = [] {
    std::vector<FieldInfo> out;
    for (const Entry& e : table()) out.push_back(e.info);
    return out;
  }();
  return fields;
}

const FieldInfo* find_field(std::string_view path) {
  for (const FieldInfo& info : scenario_fields()) {
    if (info.path == path) return &info;
  }
  return nullptr;
}

void set_field(ScenarioSpec& spec, std::string_view path, double value) {
  const Entry& e = entry(path);
  if (e.info.type == FieldType::Integer &&
      !(std::isfinite(value) && std::trunc(value) == value && std::abs(value) <= 2147483647.0)) {
    throw SpecError(std::string(path), "must be an integer");
  }
  e.set(spec, value);
}

double get_field(const ScenarioSpec& spec, std::string_view path) { return entry(path).get(spec); }

std::string schedule_kind_name(int variant_index) {
  switch (variant_index) {
    case 0:
      return "none";
    case kSingle:
      return "single";
    case kFixed:
      return "fixed";
    case kHeuristic:
      return "heuristic";
    case kExplicit:
      return "explicit";
  }
  return "?";
}

}  // namespace floatarm::study
