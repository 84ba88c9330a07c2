#pragma once
// What a Workspace holds besides its public results (workspace.hpp): the
// per-model constants and scratch of the recursive algorithms, and the
// forward-dynamics kernels chosen for the model when the workspace is made.

#include "articulated_body.hpp"
#include "articulated_body_planar.hpp"
#include "dynamics_internal.hpp"
#include "floatarm/core/dynamics.hpp"
#include "planar_algebra.hpp"
#include "rigid_body_algorithms.hpp"
#include "spatial_algebra.hpp"

namespace floatarm::core::detail {

struct WorkspaceData;

// An ABA kernel: v̇ (nv) from q (nq), v (nv) and the joint torques (n), no size
// checks. Returns false, with NaN accelerations, for a corrupted state.
using ArticulatedBodyKernel = bool (*)(WorkspaceData& data, const double* q, const double* v,
                                       const double* tau, double* vdot);

// The kernel for `model` in `algebra` (planar: 1-4 links fixed at compile
// time, all-revolute or mixed, more at run time; spatial: run time).
ArticulatedBodyKernel articulated_body_kernel(const RobotModel& model, Algebra algebra);

struct WorkspaceData {
  explicit WorkspaceData(const RobotModel& model)
      : spatial(model),
        planar(model),
        num_links(model.num_links()),
        automatic_kernel(articulated_body_kernel(model, Algebra::Automatic)),
        spatial_kernel(articulated_body_kernel(model, Algebra::Spatial)) {}

  AlgorithmData<SpatialAlgebra> spatial;
  AlgorithmData<PlanarAlgebra> planar;
  int num_links;
  // ABA scratch for any number of links (kMaxLinks): no allocation per call.
  ArticulatedBodies<SpatialAlgebra, kMaxLinks> spatial_bodies;
  PlanarArticulatedBodies<kMaxLinks> planar_bodies;
  ArticulatedBodyKernel automatic_kernel;  // Algebra::Automatic
  ArticulatedBodyKernel spatial_kernel;    // Algebra::Spatial
};

}  // namespace floatarm::core::detail
