#include "floatarm/core/integrator.hpp"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <cmath>

#include "dynamics_internal.hpp"
#include "floatarm/core/dynamics.hpp"
#include "floatarm/core/kinematics.hpp"

namespace floatarm::core {

namespace odeint = boost::numeric::odeint;

namespace {

// The state x = [q (nq), v (nv)]: an Eigen vector of fixed capacity, so the
// steppers' buffers never touch the heap; odeint's Eigen support
// (vector_space_algebra) does each RK stage as one vectorised expression.
constexpr int kMaxState = 2 * (7 + kMaxLinks);
using State = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxState, 1>;
using Rk4 =
    odeint::runge_kutta4_classic<State, double, State, double, odeint::vector_space_algebra>;
using Dopri5 =
    odeint::runge_kutta_dopri5<State, double, State, double, odeint::vector_space_algebra>;

}  // namespace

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
      : model(m),
        options(o),
        planar(m.planar()),
        nq(m.nq()),
        nv(m.nv()),
        workspace(m),
        state(State::Zero(nq + nv)),
        torque(VecX::Zero(m.num_links())) {}

  // dx/dt = [q̇(q, v), v̇ = FD(q, v, τ)]. Sizes were checked once in step().
  void derivative(const State& x, State& dxdt, double /*t*/) {
    if (planar) {
      std::copy_n(x.data() + nq, nv, dxdt.data());  // q̇ = v (a plain loop: 5 values)
    } else {
      configuration_derivative(model, x.head(nq), x.tail(nv), dxdt.head(nq));
    }
    detail::forward_dynamics_unchecked(workspace, x.data(), x.data() + nq, torque.data(),
                                       dxdt.data() + nq);
  }

  const RobotModel& model;
  IntegratorOptions options;
  bool planar;
  int nq, nv;
  Workspace workspace;
  State state;
  VecX torque;
  Rk4 rk4;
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
  const int nq = s.nq, nv = s.nv;
  if (q.size() != nq) detail::size_error("q", nq, q.size());
  if (v.size() != nv) detail::size_error("v", nv, v.size());
  if (joint_torque.size() != s.model.num_links()) {
    detail::size_error("joint_torque", s.model.num_links(), joint_torque.size());
  }
  s.state.head(nq) = q;
  s.state.tail(nv) = v;
  s.torque = joint_torque;
  auto system = [&s](const State& x, State& dxdt, double t) { s.derivative(x, dxdt, t); };
  if (s.options.kind == IntegratorKind::RungeKutta4) {
    const double h = dt_s / s.options.substeps;
    for (int k = 0; k < s.options.substeps; ++k) s.rk4.do_step(system, s.state, k * h, h);
  } else {
    auto stepper = odeint::make_controlled(s.options.absolute_tolerance, s.options.relative_tolerance,
                                           Dopri5());
    odeint::integrate_adaptive(stepper, system, s.state, 0.0, dt_s, dt_s);
  }
  if (!s.state.allFinite()) return false;
  q = s.state.head(nq);
  v = s.state.tail(nv);
  normalize_configuration(s.model, q);
  return true;
}

}  // namespace floatarm::core
