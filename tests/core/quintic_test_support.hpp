#pragma once
// Shorthands the quintic tests use: a rest-to-rest segment and trajectory, and one
// component of a segment's state (the library's interface is the constructor and
// evaluate(); these only spell common cases of them).

#include <gtest/gtest.h>

#include <vector>

#include "floatarm/core/joint_trajectory.hpp"
#include "floatarm/core/quintic_segment.hpp"

namespace floatarm::core {

// From q0 at rest at t0 to qf at rest at tf.
inline QuinticSegment rest_to_rest_segment(double t0_s, double q0, double tf_s, double qf) {
  return QuinticSegment(t0_s, QuinticState{q0, 0.0, 0.0}, tf_s, QuinticState{qf, 0.0, 0.0});
}

// Each joint from q0 at rest at t0 to qf at rest at tf (q0, qf: one entry per joint).
inline JointTrajectory rest_to_rest_trajectory(double t0_s, double tf_s, const VecX& q0,
                                               const VecX& qf) {
  std::vector<QuinticSegment> segments;
  for (Eigen::Index j = 0; j < q0.size(); ++j) {
    segments.push_back(rest_to_rest_segment(t0_s, q0[j], tf_s, qf[j]));
  }
  return JointTrajectory(std::move(segments));
}

inline double position(const QuinticSegment& seg, double t_s) { return seg.evaluate(t_s).q; }
inline double velocity(const QuinticSegment& seg, double t_s) { return seg.evaluate(t_s).qd; }
inline double acceleration(const QuinticSegment& seg, double t_s) { return seg.evaluate(t_s).qdd; }

inline void expect_state_near(const QuinticState& actual, const QuinticState& expected,
                              double tol) {
  EXPECT_NEAR(actual.q, expected.q, tol);
  EXPECT_NEAR(actual.qd, expected.qd, tol);
  EXPECT_NEAR(actual.qdd, expected.qdd, tol);
}

}  // namespace floatarm::core
