#pragma once
// One joint's quintic trajectory segment (paper §5, eqs 22–27) and its exact peak speed.
//
// Units: a joint coordinate is rad (revolute) or m (prismatic); velocities are
// per s, accelerations per s²; times are s.

#include <array>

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
  // Throws SpecError (std::invalid_argument) for non-finite values or tf_s <= t0_s.
  QuinticSegment(double t0_s, const QuinticState& start, double tf_s, const QuinticState& end);

  QuinticState evaluate(double t_s) const;  // eqs 22–24, held outside [t0, tf]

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
  friend class JointTrajectory;
  struct Unchecked {};
  // The constructor without its checks, for a replan that checked its inputs once for all
  // joints (JointTrajectory); assert()ed in debug builds.
  QuinticSegment(Unchecked, double t0_s, const QuinticState& start, double tf_s,
                 const QuinticState& end);
  void fit();  // b_ and r_ from the boundary states (eqs 25–27)

  double t0_s_ = 0.0;
  double tf_s_ = 1.0;
  QuinticState start_;
  QuinticState end_;
  std::array<double, 6> b_{};  // q(s) = Σ b_i s^i, s = τ / T (units of q)
  std::array<double, 6> r_{};  // the same polynomial as Σ r_i (1 − s)^i
};

}  // namespace floatarm::core
