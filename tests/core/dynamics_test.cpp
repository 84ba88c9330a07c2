// Properties of M(q) v̇ + N(q, v) = τ that any correct free-floating model
// obeys, checked on random models and states, and the planar algebra checked
// against the general spatial one.

#include "floatarm/core/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "floatarm/core/kinematics.hpp"
#include "floatarm/core/paper_system.hpp"
#include "random_models.hpp"

namespace floatarm::core {
namespace {

using testing::random_configuration;
using testing::random_planar_spec;
using testing::random_spatial_spec;
using testing::random_vector;
using testing::uniform;

std::vector<ModelSpec> assorted_specs(std::mt19937_64& rng) {
  std::vector<ModelSpec> specs;
  specs.push_back(paper_model_spec(3.0));
  specs.push_back(paper_model_spec(100.0));
  for (int links : {1, 2, 3, 5}) specs.push_back(random_planar_spec(rng, links, uniform(rng, 0.5, 50)));
  for (int links : {1, 3, 6}) specs.push_back(random_spatial_spec(rng, links, uniform(rng, 0.5, 50)));
  return specs;
}

double relative_difference(const MatX& a, const MatX& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937_64 rng(1);
  for (const ModelSpec& spec : assorted_specs(rng)) {
    const RobotModel model(spec);
    Workspace ws(model);
    for (int trial = 0; trial < 50; ++trial) {
      const VecX q = random_configuration(rng, model);
      const MatX M = mass_matrix(model, ws, q);
      EXPECT_LE((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * M.cwiseAbs().maxCoeff());
      const Eigen::SelfAdjointEigenSolver<MatX> eigen(M);
      EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0) << "nv=" << model.nv();
    }
  }
}

TEST(Dynamics, KineticEnergyIsHalfVMV) {
  std::mt19937_64 rng(2);
  for (const ModelSpec& spec : assorted_specs(rng)) {
    const RobotModel model(spec);
    Workspace ws(model);
    for (int trial = 0; trial < 20; ++trial) {
      const VecX q = random_configuration(rng, model);
      const VecX v = random_vector(rng, model.nv(), 2.0);
      const MatX M = mass_matrix(model, ws, q);
      const double quadratic = 0.5 * v.dot(M * v);
      EXPECT_NEAR(kinetic_energy(model, ws, q, v), quadratic, 1e-11 * std::max(1.0, quadratic));
    }
  }
}

TEST(Dynamics, ForwardOfInverseReturnsTheAccelerations) {
  std::mt19937_64 rng(3);
  for (const ModelSpec& spec : assorted_specs(rng)) {
    const RobotModel model(spec);
    Workspace ws(model);
    const int nb = model.base_dofs();
    for (int trial = 0; trial < 30; ++trial) {
      const VecX q = random_configuration(rng, model);
      const VecX v = random_vector(rng, model.nv(), 1.5);
      const VecX torque = random_vector(rng, model.num_links(), 300.0);
      const VecX vdot = forward_dynamics(model, ws, q, v, torque);
      const VecX tau = inverse_dynamics(model, ws, q, v, vdot);
      // Free floating: no generalised force on the base, the joint torques come back.
      EXPECT_LE(tau.head(nb).cwiseAbs().maxCoeff(), 1e-8 * std::max(1.0, torque.cwiseAbs().maxCoeff()));
      EXPECT_LE((tau.tail(model.num_links()) - torque).cwiseAbs().maxCoeff(),
                1e-8 * std::max(1.0, torque.cwiseAbs().maxCoeff()));
      // And the other way round: inverse of an arbitrary v̇ is M v̇ + N.
      const VecX any_vdot = random_vector(rng, model.nv(), 1.0);
      const VecX tau_any = inverse_dynamics(model, ws, q, v, any_vdot);
      const VecX N = bias_forces(model, ws, q, v);
      const MatX M = mass_matrix(model, ws, q);
      EXPECT_LE(relative_difference(tau_any, M * any_vdot + N), 1e-10);
    }
  }
}

TEST(Dynamics, PlanarAlgebraAgreesWithSpatialAlgebra) {
  std::mt19937_64 rng(4);
  std::vector<ModelSpec> specs = {paper_model_spec(3.0), paper_model_spec(25.0)};
  for (int links : {1, 2, 4, 7}) specs.push_back(random_planar_spec(rng, links, uniform(rng, 0.5, 30)));
  for (const ModelSpec& spec : specs) {
    const RobotModel model(spec);
    Workspace ws(model);
    for (int trial = 0; trial < 50; ++trial) {
      const VecX q = random_configuration(rng, model);
      const VecX v = random_vector(rng, model.nv(), 2.0);
      const VecX torque = random_vector(rng, model.num_links(), 500.0);
      const MatX M_planar = mass_matrix(model, ws, q, Algebra::Automatic);
      const MatX M_spatial = mass_matrix(model, ws, q, Algebra::Spatial);
      EXPECT_LE(relative_difference(M_planar, M_spatial), 1e-12);
      const VecX N_planar = bias_forces(model, ws, q, v, Algebra::Automatic);
      const VecX N_spatial = bias_forces(model, ws, q, v, Algebra::Spatial);
      EXPECT_LE(relative_difference(N_planar, N_spatial), 1e-12);
      const VecX a_planar = forward_dynamics(model, ws, q, v, torque, Algebra::Automatic);
      const VecX a_spatial = forward_dynamics(model, ws, q, v, torque, Algebra::Spatial);
      EXPECT_LE(relative_difference(a_planar, a_spatial), 1e-11);
    }
  }
}

// Lagrange's equations (paper eq 9) evaluated numerically from the kinetic
// energy alone: N_i = Σ_j Ṁ_ij v_j − ½ vᵀ (∂M/∂q_i) v. Independent of RNEA.
TEST(Dynamics, BiasForcesSatisfyLagrangesEquations) {
  std::mt19937_64 rng(5);
  std::vector<ModelSpec> specs = {paper_model_spec(3.0)};
  for (int links : {2, 3}) specs.push_back(random_planar_spec(rng, links, uniform(rng, 1, 10)));
  for (const ModelSpec& spec : specs) {
    const RobotModel model(spec);
    Workspace ws(model);
    const int nv = model.nv();
    for (int trial = 0; trial < 10; ++trial) {
      const VecX q = random_configuration(rng, model);
      const VecX v = random_vector(rng, nv, 1.0);
      const double h = 1e-5;
      std::vector<MatX> dM(static_cast<std::size_t>(nv));  // ∂M/∂q_i by central differences
      for (int i = 0; i < nv; ++i) {
        VecX qp = q, qm = q;
        qp(i) += h;
        qm(i) -= h;
        const MatX M_plus = mass_matrix(model, ws, qp);  // copies: the result lives in ws
        const MatX M_minus = mass_matrix(model, ws, qm);
        dM[static_cast<std::size_t>(i)] = (M_plus - M_minus) / (2 * h);
      }
      VecX lagrange = VecX::Zero(nv);
      MatX Mdot = MatX::Zero(nv, nv);
      for (int k = 0; k < nv; ++k) Mdot += dM[static_cast<std::size_t>(k)] * v(k);
      lagrange = Mdot * v;
      for (int i = 0; i < nv; ++i) lagrange(i) -= 0.5 * v.dot(dM[static_cast<std::size_t>(i)] * v);
      const VecX N = bias_forces(model, ws, q, v);
      EXPECT_LE((N - lagrange).cwiseAbs().maxCoeff(), 1e-5 * std::max(1.0, N.cwiseAbs().maxCoeff()));
    }
  }
}

// The textbook fixed-base two-link arm (Craig 1986, ch. 6; Spong et al.) as an
// independent reference: with the base mass scaled by 1e9 the free-floating
// arm must move as if its base were fixed.
TEST(Dynamics, HeavyBaseBehavesAsFixedBase) {
  const RobotModel model(paper_model_spec(3.0e9));
  Workspace ws(model);
  std::mt19937_64 rng(6);
  const double l1 = kPaperLinkLength_m, lc1 = l1 / 2, lc2 = kPaperLinkLength_m / 2, m = kPaperLinkMass_kg;
  const double I = m * l1 * l1 / 12;
  for (int trial = 0; trial < 50; ++trial) {
    const VecX q = random_configuration(rng, model);
    VecX v = random_vector(rng, model.nv(), 1.0);
    v.head(3).setZero();
    const VecX torque = random_vector(rng, 2, 500.0);
    const VecX a = forward_dynamics(model, ws, q, v, torque);
    const double c2 = std::cos(q(4)), s2 = std::sin(q(4));
    Eigen::Matrix2d M;
    M(0, 0) = 2 * I + m * lc1 * lc1 + m * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2);
    M(0, 1) = M(1, 0) = I + m * (lc2 * lc2 + l1 * lc2 * c2);
    M(1, 1) = I + m * lc2 * lc2;
    const double hh = m * l1 * lc2 * s2;
    const Eigen::Vector2d N(-hh * (2 * v(3) * v(4) + v(4) * v(4)), hh * v(3) * v(3));
    const Eigen::Vector2d expected = M.ldlt().solve(torque - N);
    // The base feels the arm's reaction (≤ ~1e3 N) through 6e11 kg: ~1e-9 m/s².
    EXPECT_LE(a.head(3).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LE((a.tail(2) - expected).cwiseAbs().maxCoeff(), 1e-6 * expected.cwiseAbs().maxCoeff() + 1e-9);
  }
}

TEST(Dynamics, MomentumOfARestingSystemIsZeroAndLinearMomentumMovesTheCenterOfMass) {
  std::mt19937_64 rng(7);
  for (const ModelSpec& spec : assorted_specs(rng)) {
    const RobotModel model(spec);
    Workspace ws(model);
    const VecX q = random_configuration(rng, model);
    EXPECT_LE(momentum(model, ws, q, VecX::Zero(model.nv())).linear.norm(), 1e-14);
    // P = m_total · d(CoM)/dt, with d(CoM)/dt by central differences along q̇(v).
    const VecX v = random_vector(rng, model.nv(), 1.0);
    VecX qdot(model.nq());
    configuration_derivative(model, q, v, qdot);
    const double h = 1e-6;
    const Vec3 com_rate = (center_of_mass(model, q + h * qdot) - center_of_mass(model, q - h * qdot)) / (2 * h);
    const Vec3 P = momentum(model, ws, q, v).linear;
    EXPECT_LE((P - model.total_mass_kg() * com_rate).norm(), 1e-6 * std::max(1.0, P.norm()));
  }
}

TEST(Dynamics, WrongSizesAreRejected) {
  const RobotModel model(paper_model_spec());
  Workspace ws(model);
  EXPECT_THROW(mass_matrix(model, ws, VecX::Zero(3)), std::invalid_argument);
  EXPECT_THROW(forward_dynamics(model, ws, VecX::Zero(5), VecX::Zero(5), VecX::Zero(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace floatarm::core
