#pragma once
// sin and cos of one angle, inline, for the joint transforms of the dynamics.
// A libm sincos call costs ~120 instructions on this project's machines, and
// the call itself forces every live SSE register to be spilled (all are
// caller-saved); for the planar system that was a third of forward dynamics.
//
// Method (FreeBSD/musl libm, from Sun's fdlibm): reduce x by π/2 in one or two
// Cody–Waite steps with a 33-bit split of π/2, keeping the remainder as a
// head y0 and tail y1, then evaluate fdlibm's minimax kernels __kernel_sin and
// __kernel_cos on [−π/4, π/4] (error < 1 ulp there) and pick the quadrant.
// For |x| > 2^19 (the reduction is exact only while n·(π/2)₃₃ is), infinities
// and NaN it defers to std::sin and std::cos. The tests compare it with libm.
//
// Kernel coefficients and reduction constants from fdlibm:
// ====================================================
// Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//
// Developed at SunSoft, a Sun Microsystems, Inc. business.
// Permission to use, copy, modify, and distribute this
// software is freely granted, provided that this notice
// is preserved.
// ====================================================

#include <bit>
#include <cmath>
#include <cstdint>

namespace floatarm::core::detail {

struct SinCos {
  double sin, cos;
};

// Inlined even where the compiler would not: a call would bring back the spills.
#if defined(__GNUC__)
#define FLOATARM_ALWAYS_INLINE [[gnu::always_inline]] inline
#else
#define FLOATARM_ALWAYS_INLINE inline
#endif

// sin and cos of the remainder r = x − quadrant·π/2, |r| <= π/4, and the
// quadrant mod 4: sin x and cos x up to the quadrant's swap and signs. For
// callers that can fold the quadrant into something else (a rotation they
// compose with); sincos() below applies it. `fallback` is set, and the result
// is (sin x, cos x) with quadrant 0, where the reduction does not apply.
struct ReducedSinCos {
  double sin, cos;
  int quadrant;  // 0..3
};

FLOATARM_ALWAYS_INLINE ReducedSinCos reduced_sincos(double x) {
  if (!(std::abs(x) <= 0x1p19)) return ReducedSinCos{std::sin(x), std::cos(x), 0};

  // n = round(x / (π/2)), by the 1.5·2^52 trick (round to nearest in the default mode).
  constexpr double kInvPio2 = 6.36619772367581382433e-01;
  constexpr double kRound = 0x1.8p52;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;   // first 33 bits of π/2
  constexpr double kPio2_1t = 6.07710050650619224932e-11;  // π/2 − kPio2_1
  constexpr double kPio2_2 = 6.07710050630396597660e-11;   // next 33 bits
  constexpr double kPio2_2t = 2.02226624879595063154e-21;  // π/2 − (kPio2_1 + kPio2_2)
  const double fn = (x * kInvPio2 + kRound) - kRound;
  const auto n = static_cast<std::int64_t>(fn);
  // x − n·π/2 as fdlibm's __ieee754_rem_pio2 does it for medium |x|: fn·kPio2_1
  // is exact for |n| < 2^20 and so is the difference (Sterbenz); one step is
  // good to 85 bits. Where that cancels more than 16 bits (x near a multiple of
  // π/2, rare: a predictable branch off the critical path), a second step with
  // the next 33 bits, good to 118. |y0| < |x| 2^-16 holds whenever fdlibm's
  // exponent test asks for the second step.
  double r = x - fn * kPio2_1;
  double w = fn * kPio2_1t;
  double y0 = r - w;
  if (std::abs(y0) < std::abs(x) * 0x1p-16) [[unlikely]] {
    const double t = r;
    w = fn * kPio2_2;
    r = t - w;
    w = fn * kPio2_2t - ((t - r) - w);
    y0 = r - w;
  }
  const double y1 = (r - y0) - w;  // the tail of the remainder y0, |y0| <= π/4 (+ a few ulp)

  // fdlibm __kernel_sin(y0, y1, 1) and __kernel_cos(y0, y1).
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = y0 * y0;
  const double zz = z * z;
  const double sr = S2 + z * (S3 + z * S4) + z * zz * (S5 + z * S6);
  const double v = z * y0;
  const double sin_r = y0 - ((z * (0.5 * y1 - v * sr) - y1) - v * S1);
  const double cr = z * (C1 + z * (C2 + z * C3)) + zz * zz * (C4 + z * (C5 + z * C6));
  const double hz = 0.5 * z;
  const double one_minus_hz = 1.0 - hz;
  const double cos_r = one_minus_hz + (((1.0 - one_minus_hz) - hz) + (z * cr - y0 * y1));
  return ReducedSinCos{sin_r, cos_r, static_cast<int>(n & 3)};
}

FLOATARM_ALWAYS_INLINE SinCos sincos(double x) {
  const ReducedSinCos r = reduced_sincos(x);
  // Quadrant n: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s). Branch-free:
  // the quadrant is data, and a mispredicted branch costs more than these bit operations.
  const auto n = static_cast<std::uint64_t>(r.quadrant);
  const std::uint64_t swap = 0 - (n & 1);
  const std::uint64_t s_bits = std::bit_cast<std::uint64_t>(r.sin);
  const std::uint64_t c_bits = std::bit_cast<std::uint64_t>(r.cos);
  const std::uint64_t sin_sign = (n & 2) << 62;
  const std::uint64_t cos_sign = ((n + 1) & 2) << 62;
  return SinCos{std::bit_cast<double>(((s_bits & ~swap) | (c_bits & swap)) ^ sin_sign),
                std::bit_cast<double>(((c_bits & ~swap) | (s_bits & swap)) ^ cos_sign)};
}

}  // namespace floatarm::core::detail
