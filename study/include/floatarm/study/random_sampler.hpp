#pragma once
// The random axis of a sweep (issue 14 §4, "honest generalisation"): `count`
// points that do not sit on a grid, for validating on scenarios no training
// grid had. Point i draws its mass ratio, target and joint offsets from
// point_random(seed, i, ·) only (point_random.hpp), so it is the same point
// whatever the count, the thread or the order, and on every machine.
//
// Each draw is optional; what is not drawn stays as the base scenario (or
// another axis) has it. docs/study.md, "Random points", has the rules.

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "floatarm/core/robot_model.hpp"
#include "floatarm/core/scenario.hpp"

namespace floatarm::study {

// Uniform in [from, to]; log-uniform (uniform in ln x) when `log` (then from > 0).
// JSON: {"from": .., "to": .., "log": false}.
struct RandomRange {
  double from = 0.0;
  double to = 1.0;  // >= from
  bool log = false;
};

// The reachable annulus of the paper's planar two-link arm, |l1 − l2| <= r <= l1 + l2
// (eq 21 as corrected, docs/paper-reading.md §4), around its first joint at the start
// configuration, with margin_fraction × (l1 + l2) kept clear of both edges (the
// singular boundary). JSON: "workspace" (the default margin) or {"margin_fraction": ..}.
struct WorkspaceTargets {
  double margin_fraction = 0.05;  // of the reach l1 + l2; in [0, 0.5)
};

// r_min_m <= r <= r_max_m around the arm's first joint at the start configuration:
// an annulus in the plane for a planar base (uniform by area), a spherical shell
// for a spatial one (uniform by volume). JSON: {"r_min_m": .., "r_max_m": ..}.
struct ShellTargets {
  double r_min_m = 0.0;  // >= 0
  double r_max_m = 1.0;  // > 0, >= r_min_m
};

using RandomTargets = std::variant<WorkspaceTargets, ShellTargets>;

// JSON: {"count": N, "seed": 1, "mass_ratios": <range>, "targets": <targets>,
//        "joint_offsets": {"from": .., "to": ..}}.
struct RandomSampler {
  std::uint64_t count = 1;                   // points, >= 1
  std::uint64_t seed = 1;                    // any; the same seed gives the same points
  std::optional<RandomRange> mass_ratios;    // R_M; absent: the base model's own (or axes.mass_ratios)
  std::optional<RandomTargets> targets;      // absent: base.target_m (or axes.targets)
  // Added to each joint coordinate of the start configuration (base.q0, or the default
  // start when it is empty), each joint drawing its own: rad for a revolute joint, m for
  // a prismatic one. Uniform only (log must be false). Absent: the start as it is.
  std::optional<RandomRange> joint_offsets;
};

// What point i draws: each member set exactly when the sampler draws it.
struct RandomDraw {
  std::optional<double> mass_ratio;
  std::optional<core::Vec3> target_m;           // inertial frame, m
  std::vector<double> joint_offsets;            // one per joint, or empty
};

// A validated sampler with what its draws need worked out once (the start
// configuration, the first joint's position, the radii).
class RandomSampling {
 public:
  // Validates `sampler` against the (valid) base scenario; throws SpecError naming
  // the field below `path` (`axes.random.mass_ratios.from: must be > 0 with log`).
  RandomSampling(const RandomSampler& sampler, const core::ScenarioSpec& base,
                 const std::string& path = "axes.random");

  const RandomSampler& sampler() const { return sampler_; }
  // The centre of the targets: the arm's first joint at the start, inertial frame, m.
  const core::Vec3& centre_m() const { return centre_m_; }
  double r_min_m() const { return r_min_m_; }  // the targets' radii (0 when none are drawn)
  double r_max_m() const { return r_max_m_; }
  // The start configuration the joint offsets are added to (nq).
  const core::VecX& start_configuration() const { return start_q_; }

  RandomDraw draw(std::uint64_t index) const;

 private:
  RandomSampler sampler_;
  bool planar_ = true;
  int num_links_ = 0;
  core::Vec3 centre_m_ = core::Vec3::Zero();
  double r_min_m_ = 0.0;
  double r_max_m_ = 0.0;
  core::VecX start_q_;
};

}  // namespace floatarm::study
