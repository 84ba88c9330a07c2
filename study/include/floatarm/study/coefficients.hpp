#pragma once
// The coefficients of the §9.1 heuristic a study may fit (eqs 43–50), by name,
// with the paper's values and default bounds, and how a set of values is put
// into the scenarios of a sweep.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "floatarm/core/update_schedule.hpp"
#include "floatarm/study/sweep_spec.hpp"

namespace floatarm::study {

enum class Coefficient { A0, A1, A2, K0, K1, C0, C1, Divisor, TLast };

inline constexpr std::array<Coefficient, 9> kAllCoefficients = {
    Coefficient::A0, Coefficient::A1, Coefficient::A2,      Coefficient::K0,   Coefficient::K1,
    Coefficient::C0, Coefficient::C1, Coefficient::Divisor, Coefficient::TLast};

// "a0", "a1", "a2", "k0", "k1", "c0", "c1", "divisor", "t_last" (the
// HeuristicCoefficients member names).
std::string_view to_string(Coefficient coefficient);
std::optional<Coefficient> coefficient_from_name(std::string_view name);

double get(const core::HeuristicCoefficients& coefficients, Coefficient which);
void set(core::HeuristicCoefficients& coefficients, Coefficient which, double value);

// The paper's value (core::HeuristicCoefficients{}).
double paper_value(Coefficient which);

struct Bounds {
  double lower = 0.0;
  double upper = 0.0;
};

// Default search box per coefficient (docs/study.md): wide around the paper's
// value, inside what core's validate() accepts one coefficient at a time.
Bounds default_bounds(Coefficient which);

// A coefficient to fit. Absent fields take the defaults: bounds from
// default_bounds, start = the paper's value.
struct CoefficientSpec {
  Coefficient name = Coefficient::A0;
  std::optional<double> lower;
  std::optional<double> upper;
  std::optional<double> start;
};

struct CoefficientValue {
  Coefficient name = Coefficient::A0;
  double value = 0.0;
};
using CoefficientValues = std::vector<CoefficientValue>;

// Sets the listed coefficients, leaving the others as they are.
void apply_coefficients(core::HeuristicCoefficients& coefficients, const CoefficientValues& values);

// Sets the listed coefficients on every heuristic schedule of a sweep: the base
// schedule, each heuristic entry of axes.schedules, and base.servoing.schedule
// when base.servoing.own_schedule. Other schedules are left alone.
void apply_coefficients(SweepSpec& sweep, const CoefficientValues& values);

// True when some scenario of the sweep runs the heuristic schedule.
bool uses_heuristic(const SweepSpec& sweep);

}  // namespace floatarm::study
