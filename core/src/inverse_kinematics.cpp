#include "floatarm/core/inverse_kinematics.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/two_link_ik.hpp"

namespace floatarm::core {
namespace {

bool is_identity(const Mat3& R) { return (R - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-12; }

// The arm's own frame: the first joint frame at q_1 = 0, with the base at `base`.
Pose arm_frame(const RobotModel& model, const Pose& base) { return base.compose(model.link(0).origin); }

// Returns the first joint outside its limits, or −1.
int joint_beyond_limits(const RobotModel& model, const VecX& q) {
  for (int i = 0; i < model.num_links(); ++i) {
    const JointLimits& limits = model.link(i).limits;
    if (q(i) < limits.position_min || q(i) > limits.position_max) return i;
  }
  return -1;
}

IkResult closed_form(const RobotModel& model, const Pose& base, const Vec3& target_world_m,
                     const VecX& current, const IkOptions& options) {
  const Pose frame = arm_frame(model, base);
  const Vec3 target_arm = frame.rotation.transpose() * (target_world_m - frame.position);
  TwoLinkIkOptions two_link;
  if (options.enforce_joint_limits) {
    for (int i = 0; i < 2; ++i) {
      two_link.joint_limits[static_cast<std::size_t>(i)] = {model.link(i).limits.position_min,
                                                            model.link(i).limits.position_max};
    }
  }
  const TwoLinkIkResult solution = solve_two_link_ik(
      TwoLinkArm{model.link(0).length_m, model.link(1).length_m}, target_arm.head<2>(), current(0),
      current(1), two_link);
  IkResult result;
  result.joint_positions = Eigen::Vector2d(solution.theta1_rad, solution.theta2_rad);
  result.message = solution.message;
  switch (solution.status) {
    case TwoLinkIkStatus::Solved: result.status = IkStatus::Solved; break;
    case TwoLinkIkStatus::OutsideWorkspace: result.status = IkStatus::OutsideWorkspace; break;
    case TwoLinkIkStatus::JointLimit: result.status = IkStatus::JointLimit; break;
  }
  return result;
}

// End-effector position and its positional Jacobian (3 x n) with the base fixed.
void tip_and_jacobian(const RobotModel& model, const Pose& base, const VecX& joints, Vec3& tip,
                      MatX& jacobian) {
  const int n = model.num_links();
  Pose frame = base;
  Eigen::Matrix<Vec3, Eigen::Dynamic, 1> axes(n), origins(n);
  for (int i = 0; i < n; ++i) {
    const LinkSpec& link = model.link(i);
    const Pose joint_frame = frame.compose(link.origin);
    axes(i) = joint_frame.rotation * link.axis;
    origins(i) = joint_frame.position;
    frame = frame.compose(joint_child_pose(link, joints(i)));
  }
  tip = frame.transform_point(Vec3(model.link(n - 1).length_m, 0, 0));
  for (int i = 0; i < n; ++i) {
    jacobian.col(i) = model.link(i).joint == JointType::Revolute ? Vec3(axes(i).cross(tip - origins(i)))
                                                                 : axes(i);
  }
}

IkResult damped_least_squares(const RobotModel& model, const Pose& base, const Vec3& target_world_m,
                              const VecX& current, const IkOptions& options) {
  const int n = model.num_links();
  VecX q = current;
  MatX J(3, n);
  Vec3 tip;
  tip_and_jacobian(model, base, q, tip, J);
  Vec3 error = target_world_m - tip;
  if (model.planar()) error.z() = 0.0;  // a planar arm only reaches in its plane
  double lambda = options.initial_damping;
  IkResult result;
  int iteration = 0;
  for (; iteration < options.max_iterations && error.norm() > options.position_tolerance_m; ++iteration) {
    // Δq = Jᵀ (J Jᵀ + λ² 1)⁻¹ e, accepted only if it lowers the error (LM damping update).
    const Mat3 JJt = J * J.transpose() + lambda * lambda * Mat3::Identity();
    const VecX step = J.transpose() * JJt.ldlt().solve(error);
    const VecX trial = q + step;
    Vec3 trial_tip;
    MatX trial_J(3, n);
    tip_and_jacobian(model, base, trial, trial_tip, trial_J);
    Vec3 trial_error = target_world_m - trial_tip;
    if (model.planar()) trial_error.z() = 0.0;
    if (trial_error.norm() < error.norm()) {
      q = trial;
      J = trial_J;
      error = trial_error;
      lambda = std::max(lambda * 0.3, 1e-9);
    } else {
      lambda *= 4.0;
      if (lambda > 1e6) break;  // no step lowers the error: a local minimum short of the target
    }
  }
  result.joint_positions = q;
  result.residual_m = error.norm();
  result.iterations = iteration;
  // A target the iteration cannot close is taken as outside the workspace; the
  // residual tells by how much. 1e-6 m is far above round-off, far below any tolerance.
  if (result.residual_m > std::max(1e-6, options.position_tolerance_m)) {
    result.status = IkStatus::OutsideWorkspace;
    result.joint_positions = current;
    result.message = "target not reached by damped least squares (residual " +
                     std::to_string(result.residual_m) + " m): outside the workspace";
  }
  return result;
}

}  // namespace

bool closed_form_two_link_applies(const RobotModel& model) {
  if (!model.planar() || model.num_links() != 2) return false;
  for (int i = 0; i < 2; ++i) {
    const LinkSpec& link = model.link(i);
    if (link.joint != JointType::Revolute || link.axis.z() < 0.5) return false;
  }
  const LinkSpec& second = model.link(1);
  return is_identity(second.origin.rotation) &&
         (second.origin.position - Vec3(model.link(0).length_m, 0, 0)).norm() < 1e-12 &&
         model.link(0).length_m > 0 && model.link(1).length_m > 0;
}

IkResult solve_inverse_kinematics(const RobotModel& model, const Pose& base,
                                  const Vec3& target_world_m, const VecX& current_joints,
                                  const IkOptions& options) {
  if (current_joints.size() != model.num_links() || !current_joints.allFinite()) {
    throw SpecError("current_joints", "expected " + std::to_string(model.num_links()) + " finite values");
  }
  if (!target_world_m.allFinite()) throw SpecError("target", "must be finite");
  const bool closed = options.method == IkMethod::ClosedFormTwoLink ||
                      (options.method == IkMethod::Automatic && closed_form_two_link_applies(model));
  if (closed && !closed_form_two_link_applies(model)) {
    throw SpecError("ik.method", "the closed-form solution needs a planar arm of two revolute links");
  }
  IkResult result = closed ? closed_form(model, base, target_world_m, current_joints, options)
                           : damped_least_squares(model, base, target_world_m, current_joints, options);
  if (result.solved() && options.enforce_joint_limits) {
    const int joint = joint_beyond_limits(model, result.joint_positions);
    if (joint >= 0) {
      result.status = IkStatus::JointLimit;
      result.message = "joint " + std::to_string(joint) + " would need " +
                       std::to_string(result.joint_positions(joint)) + ", beyond its limits";
    }
  }
  return result;
}

}  // namespace floatarm::core
