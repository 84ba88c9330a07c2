#include "floatarm/core/quintic_segment.hpp"

#include <cassert>
#include <cmath>
#include <cstddef>
#include <utility>

#include "field_checks.hpp"
#include "floatarm/core/spec_error.hpp"

namespace floatarm::core {
namespace {

using detail::require_finite;

// Bisection for the root of a monotone f on [lo, hi] with f(lo)·f(hi) <= 0.
template <typename F>
double bisect(const F& f, double lo, double hi) {
  double f_lo = f(lo);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;  // the interval is one ulp wide
    const double f_mid = f(mid);
    if (f_mid == 0.0) return mid;
    if ((f_mid < 0.0) == (f_lo < 0.0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// Real roots of a s² + b s + c in the open interval (0, 1), numerically stable form.
int quadratic_roots_in_unit(double a, double b, double c, std::array<double, 2>& roots) {
  int n = 0;
  auto keep = [&](double r) {
    if (r > 0.0 && r < 1.0) roots[static_cast<std::size_t>(n++)] = r;
  };
  if (a == 0.0) {
    if (b != 0.0) keep(-c / b);
    return n;
  }
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return 0;  // a double root lost to round-off does not break monotonicity
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  keep(q / a);
  if (q != 0.0) keep(c / q);
  return n;
}

// Eqs 25–27 solved for eq 22 in the normalised time s = τ/T, s ∈ [0, 1]: derivatives
// with respect to s carry factors T and T². Returns b with q(s) = Σ b_i s^i.
std::array<double, 6> normalised_coefficients(const QuinticState& start, const QuinticState& end,
                                              double T) {
  const double delta = end.q - start.q;
  const double v0 = start.qd * T;
  const double vf = end.qd * T;
  const double a0 = start.qdd * T * T;
  const double af = end.qdd * T * T;
  return {start.q,
          v0,
          0.5 * a0,
          10.0 * delta - 6.0 * v0 - 4.0 * vf - 0.5 * (3.0 * a0 - af),
          -15.0 * delta + 8.0 * v0 + 7.0 * vf + 0.5 * (3.0 * a0 - 2.0 * af),
          6.0 * delta - 3.0 * (v0 + vf) + 0.5 * (af - a0)};
}

// q, dq/ds, d²q/ds² of Σ b_i s^i (Horner forms of eqs 22, 23, 24).
QuinticState horner(const std::array<double, 6>& b, double s) {
  const double q = b[0] + s * (b[1] + s * (b[2] + s * (b[3] + s * (b[4] + s * b[5]))));
  const double dq = b[1] + s * (2.0 * b[2] + s * (3.0 * b[3] + s * (4.0 * b[4] + s * 5.0 * b[5])));
  const double d2q = 2.0 * b[2] + s * (6.0 * b[3] + s * (12.0 * b[4] + s * 20.0 * b[5]));
  return QuinticState{q, dq, d2q};
}

}  // namespace

QuinticSegment::QuinticSegment(double t0_s, const QuinticState& start, double tf_s,
                               const QuinticState& end)
    : t0_s_(t0_s), tf_s_(tf_s), start_(start), end_(end) {
  require_finite(t0_s, "t0_s");
  require_finite(tf_s, "tf_s");
  require_finite(start.q, "start.q");
  require_finite(start.qd, "start.qd");
  require_finite(start.qdd, "start.qdd");
  require_finite(end.q, "end.q");
  require_finite(end.qd, "end.qd");
  require_finite(end.qdd, "end.qdd");
  if (!(tf_s > t0_s)) throw SpecError("tf_s", "must be > t0_s");
  fit();
}

QuinticSegment::QuinticSegment(Unchecked, double t0_s, const QuinticState& start, double tf_s,
                               const QuinticState& end)
    : t0_s_(t0_s), tf_s_(tf_s), start_(start), end_(end) {
  assert(std::isfinite(t0_s) && std::isfinite(tf_s) && tf_s > t0_s);
  assert(std::isfinite(start.q) && std::isfinite(start.qd) && std::isfinite(start.qdd));
  assert(std::isfinite(end.q) && std::isfinite(end.qd) && std::isfinite(end.qdd));
  fit();
}

void QuinticSegment::fit() {
  const double T = tf_s_ - t0_s_;
  b_ = normalised_coefficients(start_, end_, T);
  // The same polynomial run backwards from the end: q(s) = Σ r_i (1 − s)^i. Evaluating each
  // half from its nearer end keeps both boundary conditions exact to round-off.
  r_ = normalised_coefficients(QuinticState{end_.q, -end_.qd, end_.qdd},
                               QuinticState{start_.q, -start_.qd, start_.qdd}, T);
}

QuinticState QuinticSegment::evaluate(double t_s) const {
  if (t_s < t0_s_) return QuinticState{start_.q, 0.0, 0.0};
  if (t_s > tf_s_) return QuinticState{end_.q, 0.0, 0.0};
  const double T = tf_s_ - t0_s_;
  const double s = (t_s - t0_s_) / T;
  // d/dt = (1/T) d/ds; the backward expansion in u = 1 − s flips the sign of odd derivatives.
  if (s <= 0.5) {
    const QuinticState f = horner(b_, s);
    return QuinticState{f.q, f.qd / T, f.qdd / (T * T)};
  }
  const QuinticState g = horner(r_, 1.0 - s);
  return QuinticState{g.q, -g.qd / T, g.qdd / (T * T)};
}

std::array<double, 6> QuinticSegment::coefficients() const {
  const double T = tf_s_ - t0_s_;
  std::array<double, 6> a{};
  double T_pow = 1.0;
  for (std::size_t i = 0; i < 6; ++i) {
    a[i] = b_[i] / T_pow;
    T_pow *= T;
  }
  return a;
}

PeakSpeed QuinticSegment::peak_speed() const {
  const double T = tf_s_ - t0_s_;
  // dq/ds is a quartic and d²q/ds² a cubic (eq 24 times T²) in s; the jerk is quadratic.
  auto dq_ds = [this](double s) { return horner(b_, s).qd; };
  auto d2q_ds2 = [this](double s) { return horner(b_, s).qdd; };

  // The cubic is monotone between consecutive roots of the jerk; each such piece holds at
  // most one root of the cubic, which bisection finds to the last bit.
  std::array<double, 2> jerk_roots{};
  const int n_jerk = quadratic_roots_in_unit(60.0 * b_[5], 24.0 * b_[4], 6.0 * b_[3], jerk_roots);
  if (n_jerk == 2 && jerk_roots[1] < jerk_roots[0]) std::swap(jerk_roots[0], jerk_roots[1]);
  // 0 < breaks[1] < ... < 1, the pieces [breaks[i], breaks[i + 1]], i = 0..n_jerk.
  std::array<double, 4> breaks{0.0, 1.0, 1.0, 1.0};
  for (int i = 0; i < n_jerk; ++i) {
    breaks[static_cast<std::size_t>(i + 1)] = jerk_roots[static_cast<std::size_t>(i)];
  }
  breaks[static_cast<std::size_t>(n_jerk + 1)] = 1.0;

  double best_s = 0.0;
  double best = std::abs(dq_ds(0.0));
  auto consider = [&](double s) {
    const double v = std::abs(dq_ds(s));
    if (v > best) {
      best = v;
      best_s = s;
    }
  };
  consider(1.0);
  for (int i = 0; i <= n_jerk; ++i) {
    const double lo = breaks[static_cast<std::size_t>(i)];
    const double hi = breaks[static_cast<std::size_t>(i + 1)];
    const double f_lo = d2q_ds2(lo);
    const double f_hi = d2q_ds2(hi);
    if (f_lo == 0.0) consider(lo);
    if (hi > lo && f_lo * f_hi < 0.0) consider(bisect(d2q_ds2, lo, hi));
  }
  return PeakSpeed{best / T, t0_s_ + best_s * T};
}

}  // namespace floatarm::core
