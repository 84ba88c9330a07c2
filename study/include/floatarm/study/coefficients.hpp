#pragma once
// The coefficients of the §9.1 heuristic a study may fit (eqs 43–50): the one
// table of their names, the paper's values, default bounds, units and
// meanings, which the codec, the OpenAPI document, the CLI help and the
// dashboard (GET /api/v1/coefficients) take them from; and how a set of values
// is put into the scenarios of a sweep.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "floatarm/core/update_schedule.hpp"
#include "floatarm/study/sweep_spec.hpp"

namespace floatarm::study {

enum class Coefficient { A0, A1, A2, K0, K1, C0, C1, Divisor, TLast };

struct Bounds {
  double lower = 0.0;
  double upper = 0.0;
};

// One row of kCoefficientTable.
struct CoefficientInfo {
  Coefficient coefficient;
  std::string_view name;    // the HeuristicCoefficients member, and its JSON name
  std::string_view symbol;  // as the paper writes it ("T_last")
  double core::HeuristicCoefficients::*member;
  // Default search box (docs/study.md): wide around the paper's value, inside
  // what core's validate() accepts one coefficient at a time.
  Bounds default_bounds;
  std::string_view unit;  // "%" of the movement time, "1/%" of Δe, or "–" (none)
  std::string_view equation;
  std::string_view meaning;
};

// In the order of core::HeuristicCoefficients, which every document keeps. The
// paper's values are not here: they are core::HeuristicCoefficients{}'s
// (paper_value). The default box is jointly valid: every corner passes core's
// validate() (a0 + a1 <= 100, k0 − 200 k1 > 0), so a study over the defaults
// never asks for coefficients the heuristic refuses (coefficients_test checks
// the corners).
// One row per line, as the table it is.
// clang-format off
inline constexpr std::array<CoefficientInfo, 9> kCoefficientTable = {{
    {Coefficient::A0, "a0", "a0", &core::HeuristicCoefficients::a0, {20.0, 65.0}, "%", "eq 43",
     "update start T_u at R_M = 0"},
    {Coefficient::A1, "a1", "a1", &core::HeuristicCoefficients::a1, {0.0, 35.0}, "%", "eq 43",
     "rise of T_u from R_M = 0 to R_M → ∞"},
    {Coefficient::A2, "a2", "a2", &core::HeuristicCoefficients::a2, {1.0, 100.0}, "–", "eq 43",
     "mass-ratio scale of the rise of T_u"},
    {Coefficient::K0, "k0", "k0", &core::HeuristicCoefficients::k0, {0.5, 2.0}, "–", "eq 44",
     "distance factor k_T at Δe = 0"},
    {Coefficient::K1, "k1", "k1", &core::HeuristicCoefficients::k1, {-0.002, 0.002}, "1/%", "eq 44",
     "fall of k_T per % of Δe"},
    {Coefficient::C0, "c0", "c0", &core::HeuristicCoefficients::c0, {1.0, 60.0}, "%", "eq 47",
     "curvature c_f of the update sequence at T_u = c1"},
    {Coefficient::C1, "c1", "c1", &core::HeuristicCoefficients::c1, {20.0, 90.0}, "%", "eq 47",
     "the T_u at which c_f = c0"},
    {Coefficient::Divisor, "divisor", "divisor", &core::HeuristicCoefficients::divisor, {5.0, 60.0},
     "–", "eq 48", "reference step Δk = T_u / divisor"},
    {Coefficient::TLast, "t_last", "T_last", &core::HeuristicCoefficients::t_last, {80.0, 100.0},
     "%", "eqs 49–50", "time of the last update"},
}};
// clang-format on

// The rows are in the enum's order, and there is one per member of
// HeuristicCoefficients (a member added there needs its row here).
static_assert([] {
  for (std::size_t i = 0; i < kCoefficientTable.size(); ++i) {
    if (kCoefficientTable[i].coefficient != static_cast<Coefficient>(i)) return false;
  }
  return true;
}());
static_assert(sizeof(core::HeuristicCoefficients) == kCoefficientTable.size() * sizeof(double));

// The table's row of `which`.
constexpr const CoefficientInfo& info(Coefficient which) {
  return kCoefficientTable[static_cast<std::size_t>(which)];
}

// Every coefficient, in table order.
inline constexpr std::array<Coefficient, kCoefficientTable.size()> kAllCoefficients = [] {
  std::array<Coefficient, kCoefficientTable.size()> all{};
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = kCoefficientTable[i].coefficient;
  return all;
}();

// "a0", "a1", "a2", "k0", "k1", "c0", "c1", "divisor", "t_last" (the
// HeuristicCoefficients member names).
std::string_view to_string(Coefficient coefficient);
std::optional<Coefficient> coefficient_from_name(std::string_view name);

double get(const core::HeuristicCoefficients& coefficients, Coefficient which);
void set(core::HeuristicCoefficients& coefficients, Coefficient which, double value);

// The paper's value (core::HeuristicCoefficients{}).
double paper_value(Coefficient which);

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
