#pragma once
// Fixed-base inverse kinematics for the updating algorithm (paper §3–4): at an
// update the controller measures the base pose, treats the base as fixed there
// and asks for the joint positions that put the end-effector on the target.
//
// Two solvers behind one call:
//   - the closed-form two-link solution (two_link_ik.hpp) when the arm is the
//     paper's kind: planar, two revolute joints about +z, link 2 at the tip of
//     link 1 along its x axis;
//   - damped least squares with adaptive damping (Levenberg–Marquardt) on the
//     end-effector position for any other arm, planar or spatial.
// Both report "outside the workspace" (§7, §10: the kinematic singularity that
// ends a movement) and joint-limit violations as statuses, not exceptions.

#include <string>

#include "floatarm/core/robot_model.hpp"
#include "floatarm/core/types.hpp"

namespace floatarm::core {

enum class IkStatus {
  Solved,
  OutsideWorkspace,  // the target cannot be reached with the base where it is
  JointLimit,        // the solution needs a joint beyond its position limits
};

enum class IkMethod { Automatic, ClosedFormTwoLink, DampedLeastSquares };

struct IkOptions {
  IkMethod method = IkMethod::Automatic;
  bool enforce_joint_limits = false;  // off by default: docs/paper-reading.md §4
  double position_tolerance_m = 1e-9; // DLS convergence on |target − end-effector|
  int max_iterations = 200;           // DLS
  double initial_damping = 1e-3;      // DLS λ (m), adapted up and down
};

struct IkResult {
  IkStatus status = IkStatus::Solved;
  VecX joint_positions;   // n; on failure the closest configuration found (DLS) or the current one
  double residual_m = 0.0;
  int iterations = 0;
  std::string message;
  bool solved() const { return status == IkStatus::Solved; }
};

// True when the closed-form two-link solution applies to `model`.
bool closed_form_two_link_applies(const RobotModel& model);

// Joint positions that put the end-effector at `target_world_m`, with the base
// held at `base` and starting from (and staying near) `current_joints` (n).
IkResult solve_inverse_kinematics(const RobotModel& model, const Pose& base,
                                  const Vec3& target_world_m, const VecX& current_joints,
                                  const IkOptions& options = {});

}  // namespace floatarm::core
