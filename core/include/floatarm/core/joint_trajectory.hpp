#pragma once
// A multi-joint quintic trajectory that is replanned at inverse-kinematics updates
// (paper §4–5, eqs 22–27; docs/paper-reading.md §5).
//
// Units: a joint coordinate is rad (revolute) or m (prismatic); velocities are
// per s, accelerations per s²; times are s.

#include <cstddef>
#include <vector>

#include "floatarm/core/quintic_segment.hpp"
#include "floatarm/core/types.hpp"

namespace floatarm::core {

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

  std::size_t num_joints() const { return segments_.size(); }
  double t0_s() const;  // start of the current segments (the last replan time)
  double tf_s() const;
  const QuinticSegment& segment(std::size_t joint) const { return segments_.at(joint); }
  int num_replans() const { return num_replans_; }

  // Desired q, q̇, q̈ at t (each num_joints). Throws SpecError for a size mismatch. Does not
  // allocate.
  void evaluate(double t_s, Eigen::Ref<VecX> q, Eigen::Ref<VecX> qd, Eigen::Ref<VecX> qdd) const;

  // evaluate() without the size check, for a control loop that sized q, qd and qdd once when
  // it was set up (the scenario runner, every control period); assert()ed in debug builds.
  void evaluate_unchecked(double t_s, Eigen::Ref<VecX> q, Eigen::Ref<VecX> qd,
                          Eigen::Ref<VecX> qdd) const;

  // Replans every joint on [t_s, tf] from (q_start, qd_start, qdd_start) to qf_new at rest.
  // The update of docs/paper-reading.md §5 uses the measured position and velocity and the
  // previous desired acceleration (so the tracking error is zero right after it; the servo's τ_update
  // compensates); UpdateOffsetMode::None replans from the previous desired state instead
  // (replan_from_desired_at). Throws SpecError for a size mismatch, non-finite values or
  // t_s before the current segments' start, once for all joints. Does not allocate.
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
