#pragma once
// Quintic joint trajectories (paper §5, eqs 22–27), velocity time scaling (§5)
// and a multi-joint trajectory that is replanned at inverse-kinematics updates
// (paper §4, docs/paper-reading.md §5).
//
// Units: a joint coordinate is rad (revolute) or m (prismatic); velocities are
// per s, accelerations per s²; times are s.

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "floatarm/core/types.hpp"

namespace floatarm::core {

// Position, velocity and acceleration of one joint at one instant.
struct QuinticState {
  double q = 0.0;    // rad or m
  double qd = 0.0;   // rad/s or m/s
  double qdd = 0.0;  // rad/s² or m/s²
};

// The largest |velocity| of a segment over [t0, tf] and when it occurs.
struct PeakSpeed {
  double speed = 0.0;  // rad/s or m/s, >= 0
  double t_s = 0.0;    // s, in [t0, tf]
};

// One joint's quintic c(t) = a0 + a1 τ + ... + a5 τ⁵ with τ = t − t0 (eq 22 written in
// the local time τ, which is the same polynomial shifted and better conditioned), built
// from position, velocity and acceleration at t0 and tf (eqs 25–27).
//
// Outside [t0, tf] the segment holds still: before t0 it returns the start position,
// after tf the final position, both with zero velocity and acceleration. For a
// rest-to-rest segment this is continuous; for a segment that starts or ends moving it
// is deliberately not (a held joint does not move). At t0 and tf exactly the polynomial's
// own boundary values are returned.
class QuinticSegment {
 public:
  // A segment that holds q = 0 on [0, 1] s.
  QuinticSegment();

  // Throws SpecError (std::invalid_argument) for non-finite values or tf_s <= t0_s.
  QuinticSegment(double t0_s, const QuinticState& start, double tf_s, const QuinticState& end);

  // From q0 at rest at t0 to qf at rest at tf.
  static QuinticSegment rest_to_rest(double t0_s, double q0, double tf_s, double qf);

  QuinticState evaluate(double t_s) const;  // eqs 22–24, held outside [t0, tf]
  double position(double t_s) const { return evaluate(t_s).q; }
  double velocity(double t_s) const { return evaluate(t_s).qd; }
  double acceleration(double t_s) const { return evaluate(t_s).qdd; }

  double t0_s() const { return t0_s_; }
  double tf_s() const { return tf_s_; }
  double duration_s() const { return tf_s_ - t0_s_; }
  const QuinticState& start() const { return start_; }
  const QuinticState& end() const { return end_; }

  // a0..a5 of eq 22 in the local time τ = t − t0 (units: q / s^i).
  std::array<double, 6> coefficients() const;

  // max |q̇| over [t0, tf]. Exact up to round-off: q̇ is a quartic, its interior extrema
  // are the real roots of the cubic q̈ (eq 24), found by bisection on the intervals where
  // the cubic is monotone (split at the roots of the quadratic jerk), plus both ends.
  PeakSpeed peak_speed() const;

 private:
  double t0_s_ = 0.0;
  double tf_s_ = 1.0;
  QuinticState start_;
  QuinticState end_;
  std::array<double, 6> b_{};  // q(s) = Σ b_i s^i, s = τ / T (units of q)
  std::array<double, 6> r_{};  // the same polynomial as Σ r_i (1 − s)^i
};

// ---------------------------------------------------------------------------------------
// Velocity time scaling (§5)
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

// ---------------------------------------------------------------------------------------
// Multi-joint trajectory with inverse-kinematics updates

enum class ReplanStatus {
  Replanned,  // every joint has a new segment from t to the unchanged final time
  TooLate,    // t >= tf: nothing is left to replan; the trajectory is unchanged
};

// One quintic per joint, all on the same [t0, tf]. At an update (replan_at) each joint
// gets a new segment on [t, tf] that starts from the given state and ends at the new
// final position at rest, keeping the final time (docs/paper-reading.md §5). Only the
// current segments are kept: evaluate() before the last replan time returns the held
// start state.
// evaluate() and the replans allocate nothing when given vectors or contiguous blocks (an
// Eigen expression bound to Eigen::Ref<const VecX> becomes a heap temporary).
class JointTrajectory {
 public:
  JointTrajectory() = default;

  // All segments must share t0 and tf; throws SpecError otherwise.
  explicit JointTrajectory(std::vector<QuinticSegment> segments);

  // Each joint from q0 at rest at t0 to qf at rest at tf (q0, qf: one entry per joint).
  static JointTrajectory rest_to_rest(double t0_s, double tf_s, const Eigen::Ref<const VecX>& q0,
                                      const Eigen::Ref<const VecX>& qf);

  std::size_t num_joints() const { return segments_.size(); }
  double t0_s() const;  // start of the current segments (the last replan time)
  double tf_s() const;
  const QuinticSegment& segment(std::size_t joint) const { return segments_.at(joint); }
  int num_replans() const { return num_replans_; }

  // Desired q, q̇, q̈ at t (each num_joints). Does not allocate.
  void evaluate(double t_s, Eigen::Ref<VecX> q, Eigen::Ref<VecX> qd, Eigen::Ref<VecX> qdd) const;

  // Replans every joint on [t_s, tf] from (q_start, qd_start, qdd_start) to qf_new at rest.
  // The update of docs/paper-reading.md §5 uses the measured position and velocity and the
  // previous desired acceleration (so the tracking error is zero right after it; the servo's
  // τ_update compensates); UpdateOffsetMode::None replans from the previous desired state instead
  // (replan_from_desired_at). Throws SpecError for a size mismatch, non-finite values or
  // t_s before the current segments' start. Does not allocate.
  ReplanStatus replan_at(double t_s, const Eigen::Ref<const VecX>& q_start,
                         const Eigen::Ref<const VecX>& qd_start,
                         const Eigen::Ref<const VecX>& qdd_start,
                         const Eigen::Ref<const VecX>& qf_new);

  // replan_at with this trajectory's own desired state at t_s as the start state.
  ReplanStatus replan_from_desired_at(double t_s, const Eigen::Ref<const VecX>& qf_new);

 private:
  std::vector<QuinticSegment> segments_;
  int num_replans_ = 0;
};

}  // namespace floatarm::core
