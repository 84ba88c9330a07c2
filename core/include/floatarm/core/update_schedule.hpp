#pragma once
// Inverse-kinematics update schedules as plain data (paper §8.2, §9.1) and the instants
// they produce, in percent of the movement time (0 % = start, 100 % = end).
// docs/update-schedule.md states every formula, unit and edge case.

#include <cstddef>
#include <string>
#include <variant>
#include <vector>

namespace floatarm::core {

// The coefficients of the §9.1 heuristic, paper defaults. Times are percent of the
// movement time; Δe is percent of the total arm length (0–200 %).
struct HeuristicCoefficients {
  double a0 = 55.0;       // eq 43: T_u at R_M = 0, %
  double a1 = 35.0;       // eq 43: rise of T_u from R_M = 0 to R_M → ∞, %
  double a2 = 15.0;       // eq 43: R_M scale of the rise, > 0
  double k0 = 1.2;        // eq 44: k_T at Δe = 0
  double k1 = 0.002;      // eq 44: slope of k_T, 1/%
  double c0 = 25.0;       // eq 47: c_f at T_u = c1, %
  double c1 = 60.0;       // eq 47, %
  double divisor = 20.0;  // eq 48: Δk = T_u / divisor, > 0
  double t_last = 96.0;   // eqs 49–50: time of the last update, %
};

// What eq 50 does when the unshifted sequence ends before T_last (shift < 0).
enum class NegativeShift {
  Stretch,     // keep the first update at T_u and stretch the sequence to end at T_last
  ShiftLater,  // eq 50 as printed: move every update later by |shift|
};

struct NoUpdates {};

struct SingleUpdate {
  double at_percent = 80.0;  // [0, 100]
};

// Updates at start, start + every, ... while <= until (1e-9 % tolerance).
struct FixedUpdates {
  double start_percent = 80.0;  // [0, 100]
  double every_percent = 2.5;   // > 0
  double until_percent = 96.0;  // [start_percent, 100]
};

struct HeuristicUpdates {
  HeuristicCoefficients coefficients;
  NegativeShift negative_shift = NegativeShift::Stretch;
};

// Updates at the instants given, in any order (sorted and merged like every
// schedule's). The bound on what any schedule can reach optimises these
// (study/schedule_bound.hpp). At most kMaxExplicitUpdates instants.
struct ExplicitUpdates {
  std::vector<double> at_percent;  // each in [0, 100]
};

inline constexpr std::size_t kMaxExplicitUpdates = 10000;

// New kinds go at the end: the variant's index is part of cached specs' keys.
using UpdateSchedule =
    std::variant<NoUpdates, SingleUpdate, FixedUpdates, HeuristicUpdates, ExplicitUpdates>;

// Everything the heuristic computes for one (R_M, Δe), for reports and the paper's
// Fig. 14 (T_u vs R_M), Fig. 15 (k_T vs Δe) and Fig. 16 (sequence vs reference k).
struct HeuristicSequence {
  double t_u_base_percent = 0.0;            // eq 43
  double k_t = 0.0;                         // eq 44
  double t_u_percent = 0.0;                 // eq 45, after the clamp to [0, T_last]
  double c_f_percent = 0.0;                 // eq 47
  double delta_k_percent = 0.0;             // eq 48
  int n_k = 0;                              // eq 49 (after the cap)
  double shift_percent = 0.0;               // eq 50: S_u(last) − T_last before any policy
  std::vector<double> reference_k_percent;  // k = T_u + i Δk, i = 0..N_k
  std::vector<double> unshifted_percent;    // eq 46 at each k
  std::vector<double> times_percent;        // the update instants, sorted, in [0, 100]

  bool t_u_clamped = false;         // eq 45 gave T_u > T_last
  bool linear_fallback = false;     // c_f <= 0: S_u(k) = k instead of eq 46
  bool stretched = false;           // shift < 0 handled by NegativeShift::Stretch
  bool steps_capped = false;        // N_k limited to kMaxHeuristicSteps
  bool clipped_below_zero = false;  // some instants were below 0 % and were set to 0 %
};

inline constexpr int kMaxHeuristicSteps = 10000;

// Tolerance (percent) for "<= until" in fixed schedules and for merging equal instants.
inline constexpr double kScheduleTolerancePercent = 1e-9;

// Throw SpecError (std::invalid_argument) naming the field below `path`, e.g.
// "schedule.coefficients.divisor: must be > 0".
void validate(const HeuristicCoefficients& coefficients, const std::string& path = "coefficients");
void validate(const UpdateSchedule& schedule, const std::string& path = "schedule");

// Eq 43: T_u = a0 + a1 (1 − 2^(−R_M / a2)), percent. mass_ratio = R_M >= 0 (+inf allowed).
double update_start_percent(double mass_ratio, const HeuristicCoefficients& coefficients = {});

// Eq 44 (as corrected in docs/paper-reading.md §8): k_T = k0 − k1 Δe, Δe in [0, 200] percent.
double distance_factor(double delta_e_percent, const HeuristicCoefficients& coefficients = {});

// Eqs 43–50 and the edge cases of docs/update-schedule.md.
HeuristicSequence heuristic_sequence(double mass_ratio, double delta_e_percent,
                                     const HeuristicCoefficients& coefficients = {},
                                     NegativeShift negative_shift = NegativeShift::Stretch);

// The sorted update instants of any schedule, percent of the movement time, in [0, 100].
// mass_ratio and delta_e_percent are used (and validated) by HeuristicUpdates only.
std::vector<double> update_times_percent(const UpdateSchedule& schedule, double mass_ratio,
                                         double delta_e_percent);

}  // namespace floatarm::core
