#include "floatarm/study/coefficients.hpp"

#include <variant>

namespace floatarm::study {
namespace {

void apply_to(core::UpdateSchedule& schedule, const CoefficientValues& values) {
  if (auto* h = std::get_if<core::HeuristicUpdates>(&schedule))
    apply_coefficients(h->coefficients, values);
}

bool heuristic(const core::UpdateSchedule& schedule) {
  return std::holds_alternative<core::HeuristicUpdates>(schedule);
}

}  // namespace

std::string_view to_string(Coefficient coefficient) { return info(coefficient).name; }

std::optional<Coefficient> coefficient_from_name(std::string_view name) {
  for (const CoefficientInfo& c : kCoefficientTable) {
    if (c.name == name) return c.coefficient;
  }
  return std::nullopt;
}

double get(const core::HeuristicCoefficients& coefficients, Coefficient which) {
  return coefficients.*info(which).member;
}

void set(core::HeuristicCoefficients& coefficients, Coefficient which, double value) {
  coefficients.*info(which).member = value;
}

double paper_value(Coefficient which) { return get(core::HeuristicCoefficients{}, which); }

Bounds default_bounds(Coefficient which) { return info(which).default_bounds; }

void apply_coefficients(core::HeuristicCoefficients& coefficients,
                        const CoefficientValues& values) {
  for (const CoefficientValue& v : values) set(coefficients, v.name, v.value);
}

void apply_coefficients(SweepSpec& sweep, const CoefficientValues& values) {
  apply_to(sweep.base.schedule, values);
  if (sweep.axes.schedules) {
    for (core::UpdateSchedule& schedule : *sweep.axes.schedules) apply_to(schedule, values);
  }
  if (sweep.base.servoing.own_schedule) apply_to(sweep.base.servoing.schedule, values);
}

bool uses_heuristic(const SweepSpec& sweep) {
  bool main = false;
  if (sweep.axes.schedules) {
    for (const core::UpdateSchedule& schedule : *sweep.axes.schedules)
      main = main || heuristic(schedule);
  } else {
    main = heuristic(sweep.base.schedule);
  }
  return main || (sweep.base.servoing.own_schedule && heuristic(sweep.base.servoing.schedule));
}

}  // namespace floatarm::study
