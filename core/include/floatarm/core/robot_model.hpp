#pragma once
// RobotModel: a free-floating base with a serial arm, validated once from a
// ModelSpec and immutable afterwards (like MuJoCo's mjModel). Everything a
// computation writes lives in a Workspace (workspace.hpp), so one model can
// serve many simulations on many threads.
//
// Generalised coordinates (dimensions with n = number of links):
//   planar  q = [R_x, R_y, Φ, q_1..q_n]            (nq = 3 + n)   paper eq 15
//           v = dq/dt                              (nv = 3 + n)
//   spatial q = [R_x, R_y, R_z, w, x, y, z, q_1..q_n]  (nq = 7 + n), unit quaternion
//           v = [Ṙ (inertial frame), ω (base frame), q̇_1..q̇_n]  (nv = 6 + n)
// (R_x, R_y, R_z) is the base frame origin in the inertial frame, which is the
// base centre of mass when base.body.com_m is zero (the paper's F_B). The
// spatial velocity convention is MuJoCo's free joint, so results compare directly.

#include <cstddef>
#include <vector>

#include "floatarm/core/model_spec.hpp"
#include "floatarm/core/spec_error.hpp"

namespace floatarm::core {

// Links beyond this are refused: workspaces use fixed-capacity storage sized by it,
// so the hot loop never allocates.
inline constexpr int kMaxLinks = 16;

class RobotModel {
 public:
  // Validates `spec` and builds the model; throws SpecError naming the field.
  explicit RobotModel(const ModelSpec& spec);

  const ModelSpec& spec() const { return spec_; }
  BaseType base_type() const { return spec_.base.type; }
  bool planar() const { return spec_.base.type == BaseType::Planar; }

  int num_links() const { return static_cast<int>(spec_.links.size()); }
  int base_dofs() const { return planar() ? 3 : 6; }       // velocity coordinates of the base
  int base_coords() const { return planar() ? 3 : 7; }     // position coordinates of the base
  int nq() const { return base_coords() + num_links(); }
  int nv() const { return base_dofs() + num_links(); }

  const LinkSpec& link(int i) const { return spec_.links[static_cast<std::size_t>(i)]; }
  const BodySpec& base_body() const { return spec_.base.body; }

  double total_mass_kg() const { return total_mass_kg_; }
  double arm_mass_kg() const { return arm_mass_kg_; }
  // Sum of link lengths (m): the reach used for Δe percentages and the EOC rule.
  double arm_length_m() const { return arm_length_m_; }
  // Base mass over arm mass, R_M of §8.1.
  double mass_ratio() const { return spec_.base.body.mass_kg / arm_mass_kg_; }

  // Inertia each joint moves with the arm straight (all q_i = 0) and the base
  // fixed: kg·m² about a revolute axis, kg along a prismatic one. The joint
  // servo scales its per-unit-inertia gains by these (paper eqs 35–36,
  // docs/paper-reading.md §6).
  const std::vector<double>& nominal_joint_inertia() const { return nominal_joint_inertia_; }

  // A configuration with the base at the origin (identity orientation) and
  // all joints at zero; for spatial bases the quaternion is (1, 0, 0, 0).
  VecX neutral_configuration() const;

 private:
  ModelSpec spec_;
  double total_mass_kg_ = 0.0;
  double arm_mass_kg_ = 0.0;
  double arm_length_m_ = 0.0;
  std::vector<double> nominal_joint_inertia_;
};

// Throws SpecError for the first invalid field of `spec` (the RobotModel constructor calls it).
void validate_model_spec(const ModelSpec& spec);

}  // namespace floatarm::core
