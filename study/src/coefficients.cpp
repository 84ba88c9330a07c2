#include "floatarm/study/coefficients.hpp"

#include <variant>

namespace floatarm::study {
namespace {

double& member(core::HeuristicCoefficients& c, Coefficient which) {
  switch (which) {
    case Coefficient::A0:
      return c.a0;
    case Coefficient::A1:
      return c.a1;
    case Coefficient::A2:
      return c.a2;
    case Coefficient::K0:
      return c.k0;
    case Coefficient::K1:
      return c.k1;
    case Coefficient::C0:
      return c.c0;
    case Coefficient::C1:
      return c.c1;
    case Coefficient::Divisor:
      return c.divisor;
    case Coefficient::TLast:
      return c.t_last;
  }
  return c.a0;
}

void apply_to(core::UpdateSchedule& schedule, const CoefficientValues& values) {
  if (auto* h = std::get_if<core::HeuristicUpdates>(&schedule))
    apply_coefficients(h->coefficients, values);
}

bool heuristic(const core::UpdateSchedule& schedule) {
  return std::holds_alternative<core::HeuristicUpdates>(schedule);
}

}  // namespace

std::string_view to_string(Coefficient coefficient) {
  switch (coefficient) {
    case Coefficient::A0:
      return "a0";
    case Coefficient::A1:
      return "a1";
    case Coefficient::A2:
      return "a2";
    case Coefficient::K0:
      return "k0";
    case Coefficient::K1:
      return "k1";
    case Coefficient::C0:
      return "c0";
    case Coefficient::C1:
      return "c1";
    case Coefficient::Divisor:
      return "divisor";
    case Coefficient::TLast:
      return "t_last";
  }
  return "?";
}

std::optional<Coefficient> coefficient_from_name(std::string_view name) {
  for (Coefficient c : kAllCoefficients) {
    if (to_string(c) == name) return c;
  }
  return std::nullopt;
}

double get(const core::HeuristicCoefficients& coefficients, Coefficient which) {
  core::HeuristicCoefficients copy = coefficients;
  return member(copy, which);
}

void set(core::HeuristicCoefficients& coefficients, Coefficient which, double value) {
  member(coefficients, which) = value;
}

double paper_value(Coefficient which) { return get(core::HeuristicCoefficients{}, which); }

// Jointly valid: every corner of the default box passes core's validate()
// (a0 + a1 <= 100, k0 − 200 k1 > 0), so a study over the defaults never asks
// for coefficients the heuristic refuses (coefficients_test checks the corners).
Bounds default_bounds(Coefficient which) {
  switch (which) {
    case Coefficient::A0:
      return {20.0, 65.0};  // eq 43, % (paper 55)
    case Coefficient::A1:
      return {0.0, 35.0};  // eq 43, % (paper 35)
    case Coefficient::A2:
      return {1.0, 100.0};  // eq 43 (paper 15)
    case Coefficient::K0:
      return {0.5, 2.0};  // eq 44 (paper 1.2)
    case Coefficient::K1:
      return {-0.002, 0.002};  // eq 44, 1/% (paper 0.002)
    case Coefficient::C0:
      return {1.0, 60.0};  // eq 47, % (paper 25)
    case Coefficient::C1:
      return {20.0, 90.0};  // eq 47, % (paper 60)
    case Coefficient::Divisor:
      return {5.0, 60.0};  // eq 48 (paper 20)
    case Coefficient::TLast:
      return {80.0, 100.0};  // eqs 49–50, % (paper 96)
  }
  return {0.0, 1.0};
}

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
