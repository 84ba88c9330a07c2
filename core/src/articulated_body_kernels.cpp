// The forward-dynamics (ABA) kernels, instantiated once for each model shape
// and, on x86 with GCC or Clang, once more compiled for AVX. Chosen per
// workspace (workspace_data.hpp), so a call pays one indirect jump.
//
// Why an AVX copy: SSE2, the x86-64 baseline the project builds for (no
// -march), has two-operand arithmetic, and about a sixth of the kernels'
// instructions are register copies that only preserve an operand. The same
// source compiled with target("avx") uses three-operand VEX instructions. FMA
// is not enabled, and without -ffast-math the compiler may not reassociate, so
// each result is computed by the same IEEE operations in the same order: the
// AVX kernels give bit-identical results (tests/core/articulated_body_test.cpp
// checks it on the machines that have AVX). Define FLOATARM_NO_AVX_KERNELS to
// build without them.

#include <array>

#include "workspace_data.hpp"

#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__)) && \
    !defined(FLOATARM_NO_AVX_KERNELS)
#define FLOATARM_AVX_KERNELS 1
#endif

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

#ifdef FLOATARM_AVX_KERNELS
// flatten: everything the kernel calls is inlined, hence compiled for AVX too.
template <int kLinks, bool kAllRevolute>
[[gnu::target("avx"), gnu::flatten]] bool planar_avx(WorkspaceData& w, const double* q,
                                                     const double* v, const double* tau,
                                                     double* vdot) {
  return planar<kLinks, kAllRevolute>(w, q, v, tau, vdot);
}

[[gnu::target("avx"), gnu::flatten]] bool spatial_avx(WorkspaceData& w, const double* q,
                                                      const double* v, const double* tau,
                                                      double* vdot) {
  return spatial(w, q, v, tau, vdot);
}
#endif

template <int kLinks>
ArticulatedBodyKernel planar_kernel(bool avx, bool all_revolute) {
#ifdef FLOATARM_AVX_KERNELS
  if (avx && all_revolute) return planar_avx<kLinks, true>;
  if (avx) return planar_avx<kLinks, false>;
#endif
  (void)avx;
  if (all_revolute) return planar<kLinks, true>;
  return planar<kLinks, false>;
}

}  // namespace

bool avx_kernels_available() {
#ifdef FLOATARM_AVX_KERNELS
  static const bool available = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx") != 0;  // CPUID and the OS saving YMM state
  }();
  return available;
#else
  return false;
#endif
}

ArticulatedBodyKernel articulated_body_kernel(const RobotModel& model, Algebra algebra,
                                              KernelIsa isa) {
  const bool avx = isa != KernelIsa::Baseline && avx_kernels_available();
  if (model.planar() && algebra == Algebra::Automatic) {
    bool all_revolute = true;  // the paper's arms: no joint-type branches at all
    for (int i = 0; i < model.num_links(); ++i) {
      all_revolute = all_revolute && model.link(i).joint == JointType::Revolute;
    }
    switch (model.num_links()) {
      case 1:
        return planar_kernel<1>(avx, all_revolute);
      case 2:
        return planar_kernel<2>(avx, all_revolute);
      case 3:
        return planar_kernel<3>(avx, all_revolute);
      case 4:
        return planar_kernel<4>(avx, all_revolute);
      default:
        return planar_kernel<0>(avx, false);
    }
  }
#ifdef FLOATARM_AVX_KERNELS
  if (avx) return spatial_avx;
#endif
  return spatial;
}

}  // namespace floatarm::core::detail
