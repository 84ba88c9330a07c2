#include "floatarm/core/quintic.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::core {
namespace {

// "field[i]", built by appending (GCC 12 misreports "[" + std::to_string(i) at -O3).
std::string indexed(const char* field, Eigen::Index i) {
  std::string name(field);
  name.append("[").append(std::to_string(i)).append("]");
  return name;
}

void require_finite(double value, const char* field) {
  if (!std::isfinite(value)) throw SpecError(field, "must be finite");
}

void require_positive(double value, const char* field) {
  // NaN fails `value > 0`; +inf passes (an absent limit).
  if (!(value > 0.0)) throw SpecError(field, "must be > 0");
}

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

std::string format_seconds(double t_s) {
  std::ostringstream out;
  out << t_s << " s";
  return out.str();
}

}  // namespace

// ---------------------------------------------------------------------------------------
// QuinticSegment

QuinticSegment::QuinticSegment() = default;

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

  const double T = tf_s - t0_s;
  b_ = normalised_coefficients(start, end, T);
  // The same polynomial run backwards from the end: q(s) = Σ r_i (1 − s)^i. Evaluating each
  // half from its nearer end keeps both boundary conditions exact to round-off.
  r_ = normalised_coefficients(QuinticState{end.q, -end.qd, end.qdd},
                               QuinticState{start.q, -start.qd, start.qdd}, T);
}

QuinticSegment QuinticSegment::rest_to_rest(double t0_s, double q0, double tf_s, double qf) {
  return QuinticSegment(t0_s, QuinticState{q0, 0.0, 0.0}, tf_s, QuinticState{qf, 0.0, 0.0});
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

// ---------------------------------------------------------------------------------------
// Time scaling

double rest_to_rest_duration_for_peak_speed_s(double delta, double peak_speed) {
  require_finite(delta, "delta");
  require_positive(peak_speed, "peak_speed");
  // Rest-to-rest: q̇(s) = 30 Δ s²(1 − s)²/T, largest at s = 1/2: 15 Δ / (8 T).
  return 15.0 * std::abs(delta) / (8.0 * peak_speed);
}

namespace {

void validate_durations(double nominal_duration_s, double max_duration_s) {
  require_finite(nominal_duration_s, "nominal_duration_s");
  require_positive(nominal_duration_s, "nominal_duration_s");
  require_positive(max_duration_s, "max_duration_s");
}

// Combines the speed-limited duration with the nominal and required completion times.
TimeScalingResult combine(double t_speed_s, double nominal_duration_s, double max_duration_s) {
  TimeScalingResult result;
  const double lower = std::min(nominal_duration_s, max_duration_s);
  if (t_speed_s > max_duration_s) {
    result.status = TimeScalingStatus::CompletionTimeExceeded;
    result.duration_s = t_speed_s;
    result.message = "the speed limit needs " + format_seconds(t_speed_s) +
                     ", longer than the required completion time " + format_seconds(max_duration_s);
  } else if (t_speed_s > lower) {
    result.status = TimeScalingStatus::Stretched;
    result.duration_s = t_speed_s;
    result.message = "stretched from " + format_seconds(nominal_duration_s) + " to " +
                     format_seconds(t_speed_s) + " by the speed limit";
  } else if (lower < nominal_duration_s) {
    result.status = TimeScalingStatus::Shortened;
    result.duration_s = lower;
    result.message = "shortened to the required completion time " + format_seconds(lower);
  } else {
    result.status = TimeScalingStatus::Nominal;
    result.duration_s = nominal_duration_s;
    result.message = "nominal duration";
  }
  return result;
}

}  // namespace

TimeScalingResult scale_rest_to_rest(double delta, double nominal_duration_s, double max_speed,
                                     double max_duration_s) {
  require_finite(delta, "delta");
  require_positive(max_speed, "max_speed");
  validate_durations(nominal_duration_s, max_duration_s);
  const double t_speed =
      std::isinf(max_speed) ? 0.0 : rest_to_rest_duration_for_peak_speed_s(delta, max_speed);
  TimeScalingResult result = combine(t_speed, nominal_duration_s, max_duration_s);
  result.peak_speed = 15.0 * std::abs(delta) / (8.0 * result.duration_s);
  result.limiting_joint = t_speed > 0.0 ? 0 : -1;
  return result;
}

TimeScalingResult scale_rest_to_rest(const Eigen::Ref<const VecX>& delta, double nominal_duration_s,
                                     const Eigen::Ref<const VecX>& max_speed,
                                     double max_duration_s) {
  if (max_speed.size() != delta.size()) {
    throw SpecError("max_speed",
                    "must have one entry per joint (" + std::to_string(delta.size()) + ")");
  }
  validate_durations(nominal_duration_s, max_duration_s);
  double t_speed = 0.0;
  int limiting = -1;
  for (Eigen::Index j = 0; j < delta.size(); ++j) {
    if (!std::isfinite(delta[j])) throw SpecError(indexed("delta", j), "must be finite");
    if (!(max_speed[j] > 0.0)) throw SpecError(indexed("max_speed", j), "must be > 0");
    if (std::isinf(max_speed[j])) continue;
    const double t_j = 15.0 * std::abs(delta[j]) / (8.0 * max_speed[j]);
    if (t_j > t_speed) {
      t_speed = t_j;
      limiting = static_cast<int>(j);
    }
  }
  TimeScalingResult result = combine(t_speed, nominal_duration_s, max_duration_s);
  result.limiting_joint = limiting;
  if (limiting >= 0) {
    result.peak_speed = 15.0 * std::abs(delta[limiting]) / (8.0 * result.duration_s);
  }
  return result;
}

TimeScalingResult scale_segment(const QuinticState& start, const QuinticState& end,
                                double nominal_duration_s, double max_speed,
                                double max_duration_s) {
  require_positive(max_speed, "max_speed");
  validate_durations(nominal_duration_s, max_duration_s);
  auto peak_at = [&](double T) { return QuinticSegment(0.0, start, T, end).peak_speed().speed; };
  const double lower = std::min(nominal_duration_s, max_duration_s);

  if (std::abs(start.qd) > max_speed || std::abs(end.qd) > max_speed) {
    TimeScalingResult result;
    result.status = TimeScalingStatus::SpeedLimitInfeasible;
    result.duration_s = lower;
    result.peak_speed = peak_at(lower);
    result.limiting_joint = 0;
    result.message = "a boundary speed exceeds the speed limit; no duration satisfies it";
    return result;
  }

  double t_speed = 0.0;
  if (peak_at(lower) > max_speed) {
    // Geometric search for the first feasible duration, then bisection on the crossing.
    double infeasible = lower;
    double feasible = -1.0;
    for (double T = lower * 1.05; T <= lower * 1e6; T *= 1.05) {
      if (peak_at(T) <= max_speed) {
        feasible = T;
        break;
      }
      infeasible = T;
    }
    if (feasible < 0.0) {
      TimeScalingResult result;
      result.status = TimeScalingStatus::SpeedLimitInfeasible;
      result.duration_s = lower;
      result.peak_speed = peak_at(lower);
      result.limiting_joint = 0;
      result.message = "no duration up to 1e6 times the nominal one satisfies the speed limit";
      return result;
    }
    while (feasible - infeasible > 1e-12 * feasible) {
      const double mid = 0.5 * (feasible + infeasible);
      if (mid <= infeasible || mid >= feasible) break;
      (peak_at(mid) <= max_speed ? feasible : infeasible) = mid;
    }
    t_speed = feasible;
  }
  TimeScalingResult result = combine(t_speed, nominal_duration_s, max_duration_s);
  result.peak_speed = peak_at(result.duration_s);
  result.limiting_joint = t_speed > 0.0 ? 0 : -1;
  return result;
}

// ---------------------------------------------------------------------------------------
// JointTrajectory

JointTrajectory::JointTrajectory(std::vector<QuinticSegment> segments)
    : segments_(std::move(segments)) {
  if (segments_.empty()) throw SpecError("segments", "must not be empty");
  for (std::size_t j = 1; j < segments_.size(); ++j) {
    if (segments_[j].t0_s() != segments_[0].t0_s() || segments_[j].tf_s() != segments_[0].tf_s()) {
      throw SpecError(indexed("segments", static_cast<Eigen::Index>(j)),
                      "must share t0_s and tf_s with segments[0]");
    }
  }
}

JointTrajectory JointTrajectory::rest_to_rest(double t0_s, double tf_s,
                                              const Eigen::Ref<const VecX>& q0,
                                              const Eigen::Ref<const VecX>& qf) {
  if (qf.size() != q0.size()) {
    throw SpecError("qf", "must have one entry per joint (" + std::to_string(q0.size()) + ")");
  }
  std::vector<QuinticSegment> segments;
  segments.reserve(static_cast<std::size_t>(q0.size()));
  for (Eigen::Index j = 0; j < q0.size(); ++j) {
    segments.push_back(QuinticSegment::rest_to_rest(t0_s, q0[j], tf_s, qf[j]));
  }
  return JointTrajectory(std::move(segments));
}

double JointTrajectory::t0_s() const { return segments_.empty() ? 0.0 : segments_[0].t0_s(); }

double JointTrajectory::tf_s() const { return segments_.empty() ? 0.0 : segments_[0].tf_s(); }

void JointTrajectory::evaluate(double t_s, Eigen::Ref<VecX> q, Eigen::Ref<VecX> qd,
                               Eigen::Ref<VecX> qdd) const {
  const auto n = static_cast<Eigen::Index>(segments_.size());
  if (q.size() != n || qd.size() != n || qdd.size() != n) {
    throw SpecError("q", "q, qd and qdd must have one entry per joint (" + std::to_string(n) + ")");
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const QuinticState s = segments_[static_cast<std::size_t>(j)].evaluate(t_s);
    q[j] = s.q;
    qd[j] = s.qd;
    qdd[j] = s.qdd;
  }
}

ReplanStatus JointTrajectory::replan_at(double t_s, const Eigen::Ref<const VecX>& q_start,
                                        const Eigen::Ref<const VecX>& qd_start,
                                        const Eigen::Ref<const VecX>& qdd_start,
                                        const Eigen::Ref<const VecX>& qf_new) {
  const auto n = static_cast<Eigen::Index>(segments_.size());
  auto check = [n](const Eigen::Ref<const VecX>& v, const char* field) {
    if (v.size() != n) {
      throw SpecError(field, "must have one entry per joint (" + std::to_string(n) + ")");
    }
    if (!v.allFinite()) throw SpecError(field, "must be finite");
  };
  check(q_start, "q_start");
  check(qd_start, "qd_start");
  check(qdd_start, "qdd_start");
  check(qf_new, "qf_new");
  require_finite(t_s, "t_s");
  if (t_s < t0_s()) throw SpecError("t_s", "must not be before the current segments' start");
  if (t_s >= tf_s()) return ReplanStatus::TooLate;

  const double tf = tf_s();
  for (Eigen::Index j = 0; j < n; ++j) {
    // docs/paper-reading.md §5: start from the given state, end at rest at the unchanged
    // final time.
    segments_[static_cast<std::size_t>(j)] =
        QuinticSegment(t_s, QuinticState{q_start[j], qd_start[j], qdd_start[j]}, tf,
                       QuinticState{qf_new[j], 0.0, 0.0});
  }
  ++num_replans_;
  return ReplanStatus::Replanned;
}

ReplanStatus JointTrajectory::replan_from_desired_at(double t_s,
                                                     const Eigen::Ref<const VecX>& qf_new) {
  const auto n = static_cast<Eigen::Index>(segments_.size());
  if (qf_new.size() != n) {
    throw SpecError("qf_new", "must have one entry per joint (" + std::to_string(n) + ")");
  }
  if (!qf_new.allFinite()) throw SpecError("qf_new", "must be finite");
  require_finite(t_s, "t_s");
  if (t_s < t0_s()) throw SpecError("t_s", "must not be before the current segments' start");
  if (t_s >= tf_s()) return ReplanStatus::TooLate;

  const double tf = tf_s();
  for (Eigen::Index j = 0; j < n; ++j) {
    auto& segment = segments_[static_cast<std::size_t>(j)];
    segment = QuinticSegment(t_s, segment.evaluate(t_s), tf, QuinticState{qf_new[j], 0.0, 0.0});
  }
  ++num_replans_;
  return ReplanStatus::Replanned;
}

}  // namespace floatarm::core
