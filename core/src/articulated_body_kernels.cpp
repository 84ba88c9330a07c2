// The forward-dynamics (ABA) kernels, instantiated once for each model shape
// (planar: 1-4 links fixed at compile time, all-revolute or mixed; more links
// and spatial bases at run time) and chosen per workspace (workspace_data.hpp),
// so a call pays one indirect jump and no dispatch.
//
// (AVX copies of these kernels, target("avx") without FMA and so bit-identical,
// were tried: 15-20% fewer instructions, but the planar kernel ran 12% slower
// and the spatial one at most 6% faster on this project's machine. Not kept.)

#include "workspace_data.hpp"

namespace floatarm::core::detail {
namespace {

// Planar ABA with the number of links fixed at compile time where it is small
// (the loops unroll and the scratch stays on the stack, mostly in registers),
// at run time otherwise (kLinks = 0).
template <int kLinks, bool kAllRevolute = false>
bool planar(WorkspaceData& w, const double* q, const double* v, const double* tau, double* vdot) {
  if constexpr (kLinks > 0) {
    PlanarArticulatedBodies<kLinks> bodies;
    return planar_articulated_body_forward_dynamics<kLinks, kAllRevolute>(
        w.planar, kLinks, bodies.data(), q, v, tau, vdot);
  } else {
    return planar_articulated_body_forward_dynamics<0>(w.planar, w.num_links,
                                                       w.planar_bodies.data(), q, v, tau, vdot);
  }
}

bool spatial(WorkspaceData& w, const double* q, const double* v, const double* tau, double* vdot) {
  return articulated_body_forward_dynamics<SpatialAlgebra, 0>(w.spatial, w.num_links,
                                                              w.spatial_bodies, q, v, tau, vdot);
}

template <int kLinks>
ArticulatedBodyKernel planar_kernel(bool all_revolute) {
  if (all_revolute) return planar<kLinks, true>;
  return planar<kLinks, false>;
}

}  // namespace

ArticulatedBodyKernel articulated_body_kernel(const RobotModel& model, Algebra algebra) {
  if (model.planar() && algebra == Algebra::Automatic) {
    bool all_revolute = true;  // the paper's arms: no joint-type branches at all
    for (int i = 0; i < model.num_links(); ++i) {
      all_revolute = all_revolute && model.link(i).joint == JointType::Revolute;
    }
    switch (model.num_links()) {
      case 1:
        return planar_kernel<1>(all_revolute);
      case 2:
        return planar_kernel<2>(all_revolute);
      case 3:
        return planar_kernel<3>(all_revolute);
      case 4:
        return planar_kernel<4>(all_revolute);
      default:
        return planar_kernel<0>(false);
    }
  }
  return spatial;
}

}  // namespace floatarm::core::detail
