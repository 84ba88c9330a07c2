#pragma once
// Closed-form inverse kinematics of a planar two-link arm on a fixed base (paper §3,
// eqs 16–21 as corrected in docs/paper-reading.md §4), with the branch and representative
// chosen to stay near the current configuration.
//
// Frame: the arm frame, origin at joint 1, angles counter-clockwise; θ1 is link 1's
// angle from the frame's x axis, θ2 link 2's angle relative to link 1.

#include <array>
#include <limits>
#include <string>

#include "floatarm/core/types.hpp"

namespace floatarm::core {

struct TwoLinkArm {
  double l1_m = 2.0;  // link 1 length, > 0
  double l2_m = 2.0;  // link 2 length, > 0
};

// A closed joint position range, rad. Infinite bounds (the default) mean no limit.
struct AngleRange {
  double min_rad = -std::numeric_limits<double>::infinity();
  double max_rad = std::numeric_limits<double>::infinity();
};

struct TwoLinkIkOptions {
  // Joint position limits, off by default (§10's ±180° is {-π, π} for both joints).
  std::array<AngleRange, 2> joint_limits{};
  // Reachability tolerance on r², relative to (l1 + l2)²: targets this far outside the
  // annulus (l1 − l2)² <= r² <= (l1 + l2)² are projected onto its boundary.
  double workspace_tolerance = 1e-9;
};

enum class TwoLinkIkStatus {
  Solved,
  OutsideWorkspace,  // eq 21 fails: a kinematic singularity, the movement ends
  JointLimit,        // a required angle is outside options.joint_limits
};

struct TwoLinkIkResult {
  TwoLinkIkStatus status = TwoLinkIkStatus::Solved;
  // Solved, JointLimit: the required angles (for JointLimit, the ones that broke a limit).
  // OutsideWorkspace: the current angles, unchanged.
  double theta1_rad = 0.0;
  double theta2_rad = 0.0;
  std::string message;

  bool solved() const { return status == TwoLinkIkStatus::Solved; }
};

// End-effector position in the arm frame, m.
Vec2 two_link_forward(const TwoLinkArm& arm, double theta1_rad, double theta2_rad);

// Joint angles that put the end-effector at target_m (arm frame), near the current angles:
//  - the elbow branch (sign of sin θ2) of the current configuration is kept; when the
//    current arm is straight or folded (|sin θ2| <= 1e-12) the branch nearer the current
//    angles (Euclidean distance in joint space) is taken, ties going to θ2 <= 0 (the
//    project's default "elbow up" start);
//  - each angle is the representative θ + 2πk nearest its current value;
//  - a target at the shoulder (r <= 1e-12 (l1 + l2), reachable only when l1 = l2) leaves θ1
//    undefined: the current θ1 is kept and the arm folds (θ2 = ±π).
// Throws SpecError for non-positive or non-finite lengths, non-finite target or current
// angles, NaN limits or min_rad > max_rad, or a negative tolerance.
TwoLinkIkResult solve_two_link_ik(const TwoLinkArm& arm, const Vec2& target_m,
                                  double theta1_current_rad, double theta2_current_rad,
                                  const TwoLinkIkOptions& options = {});

}  // namespace floatarm::core
