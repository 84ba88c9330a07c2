// forward_dynamics() runs the articulated-body algorithm (ABA, O(n)); checked
// here against the composite-rigid-body method it replaced (M by CRBA, N by
// RNEA, v̇ = M⁻¹ (τ − N) by Cholesky), in both algebras, on random planar and
// spatial models with revolute and prismatic joints. The link counts cover the
// compile-time specialisations (planar 1–4 links) and the run-time path.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "../../core/src/dynamics_internal.hpp"
#include "../../core/src/sincos.hpp"
#include "floatarm/core/dynamics.hpp"
#include "floatarm/core/integrator.hpp"
#include "floatarm/core/paper_system.hpp"
#include "random_models.hpp"

namespace floatarm::core {
namespace {

using detail::ForwardDynamicsMethod;
using testing::random_configuration;
using testing::random_planar_spec;
using testing::random_spatial_spec;
using testing::random_vector;
using testing::uniform;

// max |a − b| / max(1, max |b|): relative for large accelerations, absolute for small ones.
double relative_difference(const VecX& a, const VecX& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

struct Worst {
  double aba_vs_crba = 0.0;
  int states = 0;
};

// ABA against CRBA + RNEA + Cholesky in the same algebra, and ABA in the planar
// algebra against ABA in the spatial one, on `states` random states of `spec`.
void compare_methods(const ModelSpec& spec, int states, std::mt19937_64& rng, Worst& worst) {
  const RobotModel model(spec);
  Workspace ws(model);
  std::vector<Algebra> algebras{Algebra::Automatic};
  if (model.planar()) algebras.push_back(Algebra::Spatial);  // Automatic is Spatial otherwise
  for (int trial = 0; trial < states; ++trial) {
    const VecX q = random_configuration(rng, model);
    const VecX v = random_vector(rng, model.nv(), 2.0);
    VecX torque(model.num_links());
    for (int i = 0; i < model.num_links(); ++i) {
      torque(i) =
          uniform(rng, -3.0, 3.0) * model.nominal_joint_inertia()[static_cast<std::size_t>(i)];
    }
    for (Algebra algebra : algebras) {
      const VecX aba = detail::forward_dynamics(model, ws, q, v, torque, algebra,
                                                ForwardDynamicsMethod::ArticulatedBody);
      const VecX crba = detail::forward_dynamics(model, ws, q, v, torque, algebra,
                                                 ForwardDynamicsMethod::CompositeRigidBody);
      const double difference = relative_difference(aba, crba);
      EXPECT_LE(difference, 1e-10) << "nv = " << model.nv() << ", algebra "
                                   << (algebra == Algebra::Spatial ? "spatial" : "automatic");
      worst.aba_vs_crba = std::max(worst.aba_vs_crba, difference);
      // The public entry point is the ABA.
      EXPECT_EQ(forward_dynamics(model, ws, q, v, torque, algebra), aba);
    }
    ++worst.states;
  }
}

TEST(ArticulatedBody, AgreesWithCompositeRigidBodyOnRandomPlanarModels) {
  std::mt19937_64 rng(21);
  Worst worst;
  for (double ratio : {0.5, 3.0, 100.0}) {
    compare_methods(paper_model_spec(ratio), 50, rng, worst);
  }
  for (int links = 1; links <= 7; ++links) {
    for (int model_index = 0; model_index < 4; ++model_index) {
      const double ratio = std::exp(uniform(rng, std::log(0.2), std::log(100.0)));
      const ModelSpec spec = random_planar_spec(rng, links, ratio);
      if (links >= 3) {
        ASSERT_EQ(spec.links[2].joint, JointType::Prismatic);
      }
      compare_methods(spec, 50, rng, worst);
    }
  }
  std::printf("  [ABA vs CRBA, planar] %d states, worst relative difference %.3e\n", worst.states,
              worst.aba_vs_crba);
}

TEST(ArticulatedBody, AgreesWithCompositeRigidBodyOnRandomSpatialModels) {
  std::mt19937_64 rng(22);
  Worst worst;
  for (int links : {1, 2, 3, 4, 6, 9, 16}) {
    for (int model_index = 0; model_index < 4; ++model_index) {
      const double ratio = std::exp(uniform(rng, std::log(0.2), std::log(100.0)));
      const ModelSpec spec = random_spatial_spec(rng, links, ratio);
      if (links >= 2) {
        ASSERT_EQ(spec.links[1].joint, JointType::Prismatic);
      }
      compare_methods(spec, 50, rng, worst);
    }
  }
  std::printf("  [ABA vs CRBA, spatial] %d states, worst relative difference %.3e\n", worst.states,
              worst.aba_vs_crba);
}

// Inverse of forward with no mass matrix in between: RNEA(ABA(τ)) = [0, τ].
TEST(ArticulatedBody, InverseDynamicsOfTheAbaAccelerationsGivesBackTheTorques) {
  std::mt19937_64 rng(23);
  std::vector<ModelSpec> specs{paper_model_spec(3.0), random_planar_spec(rng, 5, 2.0),
                               random_spatial_spec(rng, 6, 3.0), random_spatial_spec(rng, 2, 0.3)};
  for (const ModelSpec& spec : specs) {
    const RobotModel model(spec);
    Workspace ws(model);
    for (int trial = 0; trial < 30; ++trial) {
      const VecX q = random_configuration(rng, model);
      const VecX v = random_vector(rng, model.nv(), 1.5);
      const VecX torque = random_vector(rng, model.num_links(), 300.0);
      const VecX vdot = forward_dynamics(model, ws, q, v, torque);
      const VecX tau = inverse_dynamics(model, ws, q, v, vdot);
      const double scale = std::max(1.0, torque.cwiseAbs().maxCoeff());
      EXPECT_LE(tau.head(model.base_dofs()).cwiseAbs().maxCoeff(), 1e-10 * scale);
      EXPECT_LE((tau.tail(model.num_links()) - torque).cwiseAbs().maxCoeff(), 1e-10 * scale);
    }
  }
}

TEST(ArticulatedBody, CorruptedStatesGiveNanAccelerations) {
  for (const ModelSpec& spec : {paper_model_spec(3.0), [] {
                                  std::mt19937_64 rng(24);
                                  return random_spatial_spec(rng, 3, 2.0);
                                }()}) {
    const RobotModel model(spec);
    Workspace ws(model);
    VecX q = model.neutral_configuration();
    q(q.size() - 1) = std::numeric_limits<double>::quiet_NaN();
    const VecX vdot =
        forward_dynamics(model, ws, q, VecX::Zero(model.nv()), VecX::Ones(model.num_links()));
    EXPECT_EQ(vdot.size(), model.nv());
    EXPECT_FALSE(vdot.allFinite());
  }
}

// The integrator's state type and unchecked derivative: a wrong-sized state is
// refused at the step, not read out of bounds.
TEST(ArticulatedBody, IntegratorStepChecksSizesOnce) {
  const RobotModel model(paper_model_spec(3.0));
  Integrator integrator(model);
  VecX q = paper_initial_configuration(model), v = VecX::Zero(model.nv());
  VecX wrong = VecX::Zero(model.nv() + 1);
  EXPECT_THROW(integrator.step(q, wrong, VecX::Zero(2), 0.01), std::invalid_argument);
  EXPECT_THROW(integrator.step(q, v, VecX::Zero(3), 0.01), std::invalid_argument);
  EXPECT_TRUE(integrator.step(q, v, VecX::Ones(2), 0.01));
}

// Distance in units in the last place between two finite doubles.
std::int64_t ulps(double a, double b) {
  auto ordered = [](double x) {
    const auto bits = std::bit_cast<std::int64_t>(x);
    return bits < 0 ? std::numeric_limits<std::int64_t>::min() - bits : bits;
  };
  const std::int64_t d = ordered(a) - ordered(b);
  return d < 0 ? -d : d;
}

// The joint transforms use detail::sincos (fdlibm's reduction and kernels,
// inline) instead of libm: it must agree with libm to 1 ulp, exactly at the
// quadrant boundaries, and defer to libm where its reduction does not apply.
TEST(ArticulatedBody, InlineSincosAgreesWithLibmToOneUlp) {
  std::mt19937_64 rng(25);
  for (double range : {1e-9, 0.7, 3.2, 40.0, 1e3, 5e5}) {
    std::int64_t worst = 0;
    for (int k = 0; k < 200000; ++k) {
      const double x = uniform(rng, -range, range);
      const detail::SinCos r = detail::sincos(x);
      worst = std::max({worst, ulps(r.sin, std::sin(x)), ulps(r.cos, std::cos(x))});
    }
    EXPECT_LE(worst, 1) << "|x| < " << range;
  }
  for (int k = -2000; k <= 2000; ++k) {  // multiples of π/2 and their neighbours
    double x = k * (std::numbers::pi / 2);
    for (int step = 0; step < 3; ++step, x = std::nextafter(x, 1e300)) {
      const detail::SinCos r = detail::sincos(x);
      EXPECT_LE(ulps(r.sin, std::sin(x)), 1) << x;  // also where the result is ~1e-16
      EXPECT_LE(ulps(r.cos, std::cos(x)), 1) << x;
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isnan(detail::sincos(inf).sin));
  EXPECT_TRUE(std::isnan(detail::sincos(std::nan("")).cos));
  EXPECT_EQ(detail::sincos(1e300).sin, std::sin(1e300));
  EXPECT_EQ(detail::sincos(-0.0).sin, 0.0);
  EXPECT_TRUE(std::signbit(detail::sincos(-0.0).sin));
  EXPECT_EQ(detail::sincos(0.0).cos, 1.0);
}

}  // namespace
}  // namespace floatarm::core
