#include "floatarm/core/integrator.hpp"

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <vector>

#include "floatarm/core/dynamics.hpp"
#include "floatarm/core/kinematics.hpp"

namespace floatarm::core {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

void validate_integrator_options(const IntegratorOptions& options) {
  if (options.substeps < 1) throw SpecError("substeps", "must be >= 1");
  if (options.substeps > 10000) throw SpecError("substeps", "must be <= 10000");
  if (!(options.absolute_tolerance > 0.0) || !std::isfinite(options.absolute_tolerance)) {
    throw SpecError("absolute_tolerance", "must be a finite number > 0");
  }
  if (!(options.relative_tolerance > 0.0) || !std::isfinite(options.relative_tolerance)) {
    throw SpecError("relative_tolerance", "must be a finite number > 0");
  }
}

std::string to_string(IntegratorKind kind) {
  return kind == IntegratorKind::RungeKutta4 ? "rk4" : "dopri5";
}

struct Integrator::Impl {
  Impl(const RobotModel& m, IntegratorOptions o)
      : model(m), options(o), workspace(m), state(static_cast<std::size_t>(m.nq() + m.nv())),
        torque(VecX::Zero(m.num_links())) {}

  // dx/dt = [q̇(q, v), v̇ = FD(q, v, τ)]
  void derivative(const State& x, State& dxdt, double /*t*/) {
    const int nq = model.nq(), nv = model.nv();
    const Eigen::Map<const VecX> q(x.data(), nq);
    const Eigen::Map<const VecX> v(x.data() + nq, nv);
    Eigen::Map<VecX> qdot(dxdt.data(), nq);
    Eigen::Map<VecX> vdot(dxdt.data() + nq, nv);
    configuration_derivative(model, q, v, qdot);
    vdot = forward_dynamics(model, workspace, q, v, torque);
  }

  const RobotModel& model;
  IntegratorOptions options;
  Workspace workspace;
  State state;
  VecX torque;
  odeint::runge_kutta4<State> rk4;
};

Integrator::Integrator(const RobotModel& model, IntegratorOptions options) {
  validate_integrator_options(options);
  impl_ = std::make_unique<Impl>(model, options);
}

Integrator::~Integrator() = default;
Integrator::Integrator(Integrator&&) noexcept = default;
Integrator& Integrator::operator=(Integrator&&) noexcept = default;

const IntegratorOptions& Integrator::options() const { return impl_->options; }

bool Integrator::step(VecX& q, VecX& v, const VecX& joint_torque, double dt_s) {
  Impl& s = *impl_;
  const int nq = s.model.nq(), nv = s.model.nv();
  Eigen::Map<VecX>(s.state.data(), nq) = q;
  Eigen::Map<VecX>(s.state.data() + nq, nv) = v;
  s.torque = joint_torque;
  auto system = [&s](const State& x, State& dxdt, double t) { s.derivative(x, dxdt, t); };
  if (s.options.kind == IntegratorKind::RungeKutta4) {
    const double h = dt_s / s.options.substeps;
    for (int k = 0; k < s.options.substeps; ++k) s.rk4.do_step(system, s.state, k * h, h);
  } else {
    auto stepper = odeint::make_controlled(s.options.absolute_tolerance, s.options.relative_tolerance,
                                           odeint::runge_kutta_dopri5<State>());
    odeint::integrate_adaptive(stepper, system, s.state, 0.0, dt_s, dt_s);
  }
  for (double value : s.state) {
    if (!std::isfinite(value)) return false;
  }
  q = Eigen::Map<const VecX>(s.state.data(), nq);
  v = Eigen::Map<const VecX>(s.state.data() + nq, nv);
  normalize_configuration(s.model, q);
  return true;
}

}  // namespace floatarm::core
