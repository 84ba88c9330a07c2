#pragma once
// Velocity time scaling of quintic joint moves (paper §5).
//
// A maximum joint speed V_max (the paper's V_j) stretches the movement until the peak
// speed does not exceed it. The paper's "minimum velocity so that the movement is
// completed in a specified time" is a required completion time: pass it as
// max_duration_s (for a rest-to-rest move whose peak speed must be at least V_min,
// max_duration_s = rest_to_rest_duration_for_peak_speed_s(Δ, V_min)).
// The duration chosen is
//   T = max(T_speed, min(T_nominal, max_duration_s)),
// with T_speed the smallest duration whose peak speed is <= V_max. The speed limit is a
// physical limit and wins over the completion time: if T_speed > max_duration_s the
// status says so and the duration is T_speed.
//
// Units: a joint coordinate is rad (revolute) or m (prismatic); speeds are per s; times s.

#include <limits>
#include <string>

#include "floatarm/core/quintic_segment.hpp"
#include "floatarm/core/types.hpp"

namespace floatarm::core {

inline constexpr double kNoLimit = std::numeric_limits<double>::infinity();

enum class TimeScalingStatus {
  Nominal,                 // T = T_nominal
  Stretched,               // T > T_nominal, set by the speed limit
  Shortened,               // T = max_duration_s < T_nominal, set by the completion time
  CompletionTimeExceeded,  // the speed limit needs T_speed > max_duration_s; T = T_speed
  SpeedLimitInfeasible,    // no duration satisfies the speed limit (general segments only)
};

struct TimeScalingResult {
  TimeScalingStatus status = TimeScalingStatus::Nominal;
  double duration_s = 0.0;
  double peak_speed = 0.0;  // of the limiting joint at duration_s, rad/s or m/s
  int limiting_joint = -1;  // multi-joint moves: the joint that set T_speed, -1 if none
  std::string message;
};

// The duration of a rest-to-rest quintic of displacement delta whose peak speed is
// peak_speed: the peak is (15/8)|Δ|/T at mid-move, so T = 15|Δ| / (8 peak_speed).
double rest_to_rest_duration_for_peak_speed_s(double delta, double peak_speed);

// One rest-to-rest joint move of displacement delta (closed form).
// max_speed > 0 (kNoLimit = none), nominal_duration_s > 0, max_duration_s > 0.
TimeScalingResult scale_rest_to_rest(double delta, double nominal_duration_s, double max_speed,
                                     double max_duration_s = kNoLimit);

// A multi-joint rest-to-rest move sharing t0 and tf: T_speed is the largest over joints.
// delta and max_speed have one entry per joint.
TimeScalingResult scale_rest_to_rest(const Eigen::Ref<const VecX>& delta, double nominal_duration_s,
                                     const Eigen::Ref<const VecX>& max_speed,
                                     double max_duration_s = kNoLimit);

// A general segment (any start and end velocity and acceleration). Its peak speed is not
// monotone in T (a start acceleration makes long segments fast), so T_speed is the
// smallest feasible duration on a geometric grid from the lower bound upward (ratio
// 1.05, up to 10⁶ times the lower bound), refined by bisection to 1e-12 relative.
// If |start.qd| or |end.qd| exceeds max_speed, no duration helps: SpeedLimitInfeasible.
TimeScalingResult scale_segment(const QuinticState& start, const QuinticState& end,
                                double nominal_duration_s, double max_speed,
                                double max_duration_s = kNoLimit);

}  // namespace floatarm::core
