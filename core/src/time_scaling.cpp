#include "floatarm/core/time_scaling.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "field_checks.hpp"
#include "floatarm/core/spec_error.hpp"

namespace floatarm::core {
namespace {

using detail::indexed;
using detail::require_finite;
using detail::require_positive;

std::string format_seconds(double t_s) {
  std::ostringstream out;
  out << t_s << " s";
  return out.str();
}

void validate_durations(double nominal_duration_s, double max_duration_s) {
  require_finite(nominal_duration_s, "nominal_duration_s");
  require_positive(nominal_duration_s, "nominal_duration_s");
  require_positive(max_duration_s, "max_duration_s");
}

// Combines the speed-limited duration with the nominal and required completion times.
TimeScalingResult combine(double t_speed_s, double nominal_duration_s, double max_duration_s) {
  TimeScalingResult result;
  const double lower = std::min(nominal_duration_s, max_duration_s);
  if (t_speed_s > max_duration_s) {
    result.status = TimeScalingStatus::CompletionTimeExceeded;
    result.duration_s = t_speed_s;
    result.message = "the speed limit needs " + format_seconds(t_speed_s) +
                     ", longer than the required completion time " + format_seconds(max_duration_s);
  } else if (t_speed_s > lower) {
    result.status = TimeScalingStatus::Stretched;
    result.duration_s = t_speed_s;
    result.message = "stretched from " + format_seconds(nominal_duration_s) + " to " +
                     format_seconds(t_speed_s) + " by the speed limit";
  } else if (lower < nominal_duration_s) {
    result.status = TimeScalingStatus::Shortened;
    result.duration_s = lower;
    result.message = "shortened to the required completion time " + format_seconds(lower);
  } else {
    result.status = TimeScalingStatus::Nominal;
    result.duration_s = nominal_duration_s;
    result.message = "nominal duration";
  }
  return result;
}

}  // namespace

double rest_to_rest_duration_for_peak_speed_s(double delta, double peak_speed) {
  require_finite(delta, "delta");
  require_positive(peak_speed, "peak_speed");
  // Rest-to-rest: q̇(s) = 30 Δ s²(1 − s)²/T, largest at s = 1/2: 15 Δ / (8 T).
  return 15.0 * std::abs(delta) / (8.0 * peak_speed);
}

TimeScalingResult scale_rest_to_rest(double delta, double nominal_duration_s, double max_speed,
                                     double max_duration_s) {
  require_finite(delta, "delta");
  require_positive(max_speed, "max_speed");
  validate_durations(nominal_duration_s, max_duration_s);
  const double t_speed =
      std::isinf(max_speed) ? 0.0 : rest_to_rest_duration_for_peak_speed_s(delta, max_speed);
  TimeScalingResult result = combine(t_speed, nominal_duration_s, max_duration_s);
  result.peak_speed = 15.0 * std::abs(delta) / (8.0 * result.duration_s);
  result.limiting_joint = t_speed > 0.0 ? 0 : -1;
  return result;
}

TimeScalingResult scale_rest_to_rest(const Eigen::Ref<const VecX>& delta, double nominal_duration_s,
                                     const Eigen::Ref<const VecX>& max_speed,
                                     double max_duration_s) {
  if (max_speed.size() != delta.size()) {
    throw SpecError("max_speed",
                    "must have one entry per joint (" + std::to_string(delta.size()) + ")");
  }
  validate_durations(nominal_duration_s, max_duration_s);
  double t_speed = 0.0;
  int limiting = -1;
  for (Eigen::Index j = 0; j < delta.size(); ++j) {
    if (!std::isfinite(delta[j])) throw SpecError(indexed("delta", j), "must be finite");
    if (!(max_speed[j] > 0.0)) throw SpecError(indexed("max_speed", j), "must be > 0");
    if (std::isinf(max_speed[j])) continue;
    const double t_j = 15.0 * std::abs(delta[j]) / (8.0 * max_speed[j]);
    if (t_j > t_speed) {
      t_speed = t_j;
      limiting = static_cast<int>(j);
    }
  }
  TimeScalingResult result = combine(t_speed, nominal_duration_s, max_duration_s);
  result.limiting_joint = limiting;
  if (limiting >= 0) {
    result.peak_speed = 15.0 * std::abs(delta[limiting]) / (8.0 * result.duration_s);
  }
  return result;
}

TimeScalingResult scale_segment(const QuinticState& start, const QuinticState& end,
                                double nominal_duration_s, double max_speed,
                                double max_duration_s) {
  require_positive(max_speed, "max_speed");
  validate_durations(nominal_duration_s, max_duration_s);
  auto peak_at = [&](double T) { return QuinticSegment(0.0, start, T, end).peak_speed().speed; };
  const double lower = std::min(nominal_duration_s, max_duration_s);

  // No duration meets the limit: the nominal one is kept, with why.
  const auto infeasible_result = [&](const char* message) {
    TimeScalingResult result;
    result.status = TimeScalingStatus::SpeedLimitInfeasible;
    result.duration_s = lower;
    result.peak_speed = peak_at(lower);
    result.limiting_joint = 0;
    result.message = message;
    return result;
  };
  if (std::abs(start.qd) > max_speed || std::abs(end.qd) > max_speed) {
    return infeasible_result("a boundary speed exceeds the speed limit; no duration satisfies it");
  }

  double t_speed = 0.0;
  if (peak_at(lower) > max_speed) {
    // Geometric search for the first feasible duration, then bisection on the crossing.
    double infeasible = lower;
    double feasible = -1.0;
    for (double T = lower * 1.05; T <= lower * 1e6; T *= 1.05) {
      if (peak_at(T) <= max_speed) {
        feasible = T;
        break;
      }
      infeasible = T;
    }
    if (feasible < 0.0) {
      return infeasible_result(
          "no duration up to 1e6 times the nominal one satisfies the speed limit");
    }
    while (feasible - infeasible > 1e-12 * feasible) {
      const double mid = 0.5 * (feasible + infeasible);
      if (mid <= infeasible || mid >= feasible) break;
      (peak_at(mid) <= max_speed ? feasible : infeasible) = mid;
    }
    t_speed = feasible;
  }
  TimeScalingResult result = combine(t_speed, nominal_duration_s, max_duration_s);
  result.peak_speed = peak_at(result.duration_s);
  result.limiting_joint = t_speed > 0.0 ? 0 : -1;
  return result;
}

}  // namespace floatarm::core
