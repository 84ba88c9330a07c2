#pragma once
// Time integration of the free-floating dynamics with Boost.Odeint. The joint
// torques are held constant over each control period (a zero-order hold, as a
// digital joint controller applies them); the state x = [q (nq), v (nv)].

#include <memory>
#include <string>

#include "floatarm/core/robot_model.hpp"
#include "floatarm/core/workspace.hpp"

namespace floatarm::core {

enum class IntegratorKind {
  RungeKutta4,     // classical fixed-step RK4, `substeps` steps per control period (default)
  DormandPrince5,  // adaptive RK45 (Dormand–Prince) with error control, for reference runs
};

struct IntegratorOptions {
  IntegratorKind kind = IntegratorKind::RungeKutta4;
  int substeps = 1;               // RK4 steps per control period, >= 1
  double absolute_tolerance = 1e-10;  // DormandPrince5 only
  double relative_tolerance = 1e-10;  // DormandPrince5 only
};

// Throws SpecError naming the field (`substeps`, `absolute_tolerance`, ...).
void validate_integrator_options(const IntegratorOptions& options);
std::string to_string(IntegratorKind kind);

class Integrator {
 public:
  Integrator(const RobotModel& model, IntegratorOptions options = {});
  ~Integrator();
  Integrator(Integrator&&) noexcept;
  Integrator& operator=(Integrator&&) noexcept;

  // Advances (q, v) over `dt_s` with `joint_torque` held constant. Returns false,
  // leaving the state as it was, when the step produced a non-finite value
  // (a numerical failure the caller reports). Throws SpecError for q (nq), v (nv)
  // or joint_torque (n) of another size.
  bool step(VecX& q, VecX& v, const VecX& joint_torque, double dt_s);

  const IntegratorOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace floatarm::core
