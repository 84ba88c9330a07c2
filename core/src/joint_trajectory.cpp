#include "floatarm/core/joint_trajectory.hpp"

#include <cassert>
#include <string>
#include <utility>

#include "field_checks.hpp"
#include "floatarm/core/spec_error.hpp"

namespace floatarm::core {

using detail::indexed;
using detail::require_finite;

JointTrajectory::JointTrajectory(std::vector<QuinticSegment> segments)
    : segments_(std::move(segments)) {
  if (segments_.empty()) throw SpecError("segments", "must not be empty");
  for (std::size_t j = 1; j < segments_.size(); ++j) {
    if (segments_[j].t0_s() != segments_[0].t0_s() || segments_[j].tf_s() != segments_[0].tf_s()) {
      throw SpecError(indexed("segments", static_cast<Eigen::Index>(j)),
                      "must share t0_s and tf_s with segments[0]");
    }
  }
}

double JointTrajectory::t0_s() const { return segments_.empty() ? 0.0 : segments_[0].t0_s(); }

double JointTrajectory::tf_s() const { return segments_.empty() ? 0.0 : segments_[0].tf_s(); }

void JointTrajectory::evaluate(double t_s, Eigen::Ref<VecX> q, Eigen::Ref<VecX> qd,
                               Eigen::Ref<VecX> qdd) const {
  const auto n = static_cast<Eigen::Index>(segments_.size());
  if (q.size() != n || qd.size() != n || qdd.size() != n) {
    throw SpecError("q", "q, qd and qdd must have one entry per joint (" + std::to_string(n) + ")");
  }
  evaluate_unchecked(t_s, q, qd, qdd);
}

void JointTrajectory::evaluate_unchecked(double t_s, Eigen::Ref<VecX> q, Eigen::Ref<VecX> qd,
                                         Eigen::Ref<VecX> qdd) const {
  const auto n = static_cast<Eigen::Index>(segments_.size());
  assert(q.size() == n && qd.size() == n && qdd.size() == n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const QuinticState s = segments_[static_cast<std::size_t>(j)].evaluate(t_s);
    q[j] = s.q;
    qd[j] = s.qd;
    qdd[j] = s.qdd;
  }
}

ReplanStatus JointTrajectory::replan_at(double t_s, const Eigen::Ref<const VecX>& q_start,
                                        const Eigen::Ref<const VecX>& qd_start,
                                        const Eigen::Ref<const VecX>& qdd_start,
                                        const Eigen::Ref<const VecX>& qf_new) {
  const auto n = static_cast<Eigen::Index>(segments_.size());
  auto check = [n](const Eigen::Ref<const VecX>& v, const char* field) {
    if (v.size() != n) {
      throw SpecError(field, "must have one entry per joint (" + std::to_string(n) + ")");
    }
    if (!v.allFinite()) throw SpecError(field, "must be finite");
  };
  check(q_start, "q_start");
  check(qd_start, "qd_start");
  check(qdd_start, "qdd_start");
  check(qf_new, "qf_new");
  require_finite(t_s, "t_s");
  if (t_s < t0_s()) throw SpecError("t_s", "must not be before the current segments' start");
  if (t_s >= tf_s()) return ReplanStatus::TooLate;

  const double tf = tf_s();
  for (Eigen::Index j = 0; j < n; ++j) {
    // docs/paper-reading.md §5: start from the given state, end at rest at the unchanged
    // final time.
    segments_[static_cast<std::size_t>(j)] = QuinticSegment(
        QuinticSegment::Unchecked{}, t_s, QuinticState{q_start[j], qd_start[j], qdd_start[j]}, tf,
        QuinticState{qf_new[j], 0.0, 0.0});
  }
  ++num_replans_;
  return ReplanStatus::Replanned;
}

ReplanStatus JointTrajectory::replan_from_desired_at(double t_s,
                                                     const Eigen::Ref<const VecX>& qf_new) {
  const auto n = static_cast<Eigen::Index>(segments_.size());
  if (qf_new.size() != n) {
    throw SpecError("qf_new", "must have one entry per joint (" + std::to_string(n) + ")");
  }
  if (!qf_new.allFinite()) throw SpecError("qf_new", "must be finite");
  require_finite(t_s, "t_s");
  if (t_s < t0_s()) throw SpecError("t_s", "must not be before the current segments' start");
  if (t_s >= tf_s()) return ReplanStatus::TooLate;

  const double tf = tf_s();
  for (Eigen::Index j = 0; j < n; ++j) {
    auto& segment = segments_[static_cast<std::size_t>(j)];
    segment = QuinticSegment(QuinticSegment::Unchecked{}, t_s, segment.evaluate(t_s), tf,
                             QuinticState{qf_new[j], 0.0, 0.0});
  }
  ++num_replans_;
  return ReplanStatus::Replanned;
}

}  // namespace floatarm::core
