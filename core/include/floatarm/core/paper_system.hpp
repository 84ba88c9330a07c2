#pragma once
// The system of the paper's experiments (§8.1) with the project's default
// geometry (docs/paper-reading.md §2):
//   two revolute links, 2 m and 100 kg each, solid bars;
//   a 2 m x 2 m square base of mass R_M·(m1 + m2), frame at its centre;
//   the arm mounted at the middle of the base's top edge, (0, 1 m) in the base frame;
//   at t = 0 the base centre at (0, −1 m), Φ = 0, θ1 = +45°, θ2 = −90° (elbow up),
//   so the shoulder is the inertial origin and the end-effector is at (2√2 m, 0).

#include "floatarm/core/robot_model.hpp"

namespace floatarm::core {

inline constexpr double kPaperLinkLength_m = 2.0;
inline constexpr double kPaperLinkMass_kg = 100.0;
inline constexpr double kPaperBaseSide_m = 2.0;
inline constexpr double kPaperMassRatio = 3.0;  // M_B = 600 kg, "most of the simulations"

ModelSpec paper_model_spec(double mass_ratio = kPaperMassRatio);

// q0 of the default set-up for a model built from paper_model_spec.
VecX paper_initial_configuration(const RobotModel& model);

}  // namespace floatarm::core
