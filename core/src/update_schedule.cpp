#include "floatarm/core/update_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::core {
namespace {

constexpr double kMaxFixedUpdates = 1e6;

std::string join(const std::string& path, const char* field) {
  if (*field == '\0') return path;
  return path.empty() ? std::string(field) : path + "." + field;
}

void require_finite(double value, const std::string& path, const char* field) {
  if (!std::isfinite(value)) throw SpecError(join(path, field), "must be finite");
}

void require_percent(double value, const std::string& path, const char* field) {
  require_finite(value, path, field);
  if (value < 0.0 || value > 100.0) throw SpecError(join(path, field), "must be in [0, 100] %");
}

void validate_inputs(double mass_ratio, double delta_e_percent) {
  if (std::isnan(mass_ratio) || mass_ratio < 0.0) {
    throw SpecError("mass_ratio", "must be >= 0 (+inf for a fixed base)");
  }
  if (!std::isfinite(delta_e_percent) || delta_e_percent < 0.0 || delta_e_percent > 200.0) {
    throw SpecError("delta_e_percent", "must be in [0, 200] % of the total arm length");
  }
}

// Sorts, clamps to [0, 100] and merges instants closer than the tolerance.
void normalise(std::vector<double>& times, bool* clipped_below_zero) {
  for (double& t : times) {
    if (t < 0.0) {
      t = 0.0;
      if (clipped_below_zero != nullptr) *clipped_below_zero = true;
    }
    t = std::min(t, 100.0);
  }
  std::sort(times.begin(), times.end());
  auto last = std::unique(times.begin(), times.end(),
                          [](double a, double b) { return b - a <= kScheduleTolerancePercent; });
  times.erase(last, times.end());
}

std::vector<double> fixed_times(const FixedUpdates& f) {
  std::vector<double> times;
  for (int i = 0;; ++i) {
    // start + i·every, not a running sum, so round-off does not accumulate.
    const double t = f.start_percent + i * f.every_percent;
    if (t > f.until_percent + kScheduleTolerancePercent) break;
    times.push_back(std::min(t, f.until_percent));
  }
  return times;
}

}  // namespace

void validate(const HeuristicCoefficients& c, const std::string& path) {
  require_finite(c.a0, path, "a0");
  require_finite(c.a1, path, "a1");
  require_finite(c.a2, path, "a2");
  require_finite(c.k0, path, "k0");
  require_finite(c.k1, path, "k1");
  require_finite(c.c0, path, "c0");
  require_finite(c.c1, path, "c1");
  require_finite(c.divisor, path, "divisor");
  require_finite(c.t_last, path, "t_last");
  // T_u must stay positive: eq 46 scales the whole sequence by T_u and eq 48 divides by it.
  if (!(c.a0 > 0.0 && c.a0 <= 100.0)) throw SpecError(join(path, "a0"), "must be in (0, 100] %");
  if (!(c.a0 + c.a1 > 0.0 && c.a0 + c.a1 <= 100.0)) {
    throw SpecError(join(path, "a1"), "a0 + a1 (T_u for R_M -> inf) must be in (0, 100] %");
  }
  if (!(c.a2 > 0.0)) throw SpecError(join(path, "a2"), "must be > 0");
  if (!(c.k0 > 0.0)) throw SpecError(join(path, "k0"), "must be > 0");
  if (!(c.k0 - 200.0 * c.k1 > 0.0)) {
    throw SpecError(join(path, "k1"), "k0 - 200*k1 must be > 0 (k_T > 0 for delta_e up to 200 %)");
  }
  if (!(c.divisor > 0.0)) throw SpecError(join(path, "divisor"), "must be > 0");
  if (!(c.t_last > 0.0 && c.t_last <= 100.0)) {
    throw SpecError(join(path, "t_last"), "must be in (0, 100] %");
  }
}

void validate(const UpdateSchedule& schedule, const std::string& path) {
  if (const auto* s = std::get_if<SingleUpdate>(&schedule)) {
    require_percent(s->at_percent, path, "at_percent");
  } else if (const auto* f = std::get_if<FixedUpdates>(&schedule)) {
    require_percent(f->start_percent, path, "start_percent");
    require_percent(f->until_percent, path, "until_percent");
    require_finite(f->every_percent, path, "every_percent");
    if (!(f->every_percent > 0.0)) throw SpecError(join(path, "every_percent"), "must be > 0");
    if (f->until_percent < f->start_percent) {
      throw SpecError(join(path, "until_percent"), "must be >= start_percent");
    }
    if ((f->until_percent - f->start_percent) / f->every_percent > kMaxFixedUpdates) {
      throw SpecError(join(path, "every_percent"), "gives more than 1000000 updates");
    }
  } else if (const auto* h = std::get_if<HeuristicUpdates>(&schedule)) {
    validate(h->coefficients, join(path, "coefficients"));
  } else if (const auto* e = std::get_if<ExplicitUpdates>(&schedule)) {
    if (e->at_percent.size() > kMaxExplicitUpdates) {
      throw SpecError(join(path, "at_percent"),
                      "has " + std::to_string(e->at_percent.size()) + " instants; at most " +
                          std::to_string(kMaxExplicitUpdates));
    }
    for (std::size_t i = 0; i < e->at_percent.size(); ++i) {
      const std::string element = join(path, "at_percent") + "[" + std::to_string(i) + "]";
      require_percent(e->at_percent[i], element, "");
    }
  }
}

double update_start_percent(double mass_ratio, const HeuristicCoefficients& c) {
  validate(c);
  validate_inputs(mass_ratio, 0.0);
  return c.a0 + c.a1 * (1.0 - std::exp2(-mass_ratio / c.a2));  // eq 43
}

double distance_factor(double delta_e_percent, const HeuristicCoefficients& c) {
  validate(c);
  validate_inputs(0.0, delta_e_percent);
  return c.k0 - c.k1 * delta_e_percent;  // eq 44 as corrected, docs/paper-reading.md §8
}

HeuristicSequence heuristic_sequence(double mass_ratio, double delta_e_percent,
                                     const HeuristicCoefficients& c, NegativeShift negative_shift) {
  validate(c);
  validate_inputs(mass_ratio, delta_e_percent);
  HeuristicSequence h;
  h.t_u_base_percent = c.a0 + c.a1 * (1.0 - std::exp2(-mass_ratio / c.a2));  // eq 43
  h.k_t = c.k0 - c.k1 * delta_e_percent;                                     // eq 44
  double t_u = h.k_t * h.t_u_base_percent;                                   // eq 45
  if (t_u > c.t_last) {
    t_u = c.t_last;  // an update start after the last update: only the last one is left
    h.t_u_clamped = true;
  }
  h.t_u_percent = t_u;
  h.c_f_percent = c.c0 + (t_u - c.c1);  // eq 47
  h.delta_k_percent = t_u / c.divisor;  // eq 48

  // Eq 49, rounded up; a ratio within 1e-9 of an integer is that integer.
  const double steps = (c.t_last - t_u) / h.delta_k_percent;
  double n_k = std::max(0.0, std::ceil(steps - 1e-9));
  if (n_k > kMaxHeuristicSteps) {
    n_k = kMaxHeuristicSteps;
    h.steps_capped = true;
  }
  h.n_k = static_cast<int>(n_k);

  h.linear_fallback = !(h.c_f_percent > 0.0);
  const auto n = static_cast<std::size_t>(h.n_k) + 1;
  h.reference_k_percent.resize(n);
  h.unshifted_percent.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double k_minus_t_u = static_cast<double>(i) * h.delta_k_percent;
    h.reference_k_percent[i] = t_u + k_minus_t_u;
    // Eq 46; with c_f <= 0 it would divide by zero or run backwards, so S_u(k) = k.
    h.unshifted_percent[i] = h.linear_fallback
                                 ? t_u + k_minus_t_u
                                 : t_u * (2.0 - std::exp2(-k_minus_t_u / h.c_f_percent));
  }

  const double s_last = h.unshifted_percent.back();
  h.shift_percent = s_last - c.t_last;  // eq 50
  h.times_percent.resize(n);
  if (h.n_k == 0) {
    h.times_percent[0] = c.t_last;
  } else if (h.shift_percent < 0.0 && negative_shift == NegativeShift::Stretch && s_last > t_u) {
    // Keep the first update at T_u and the last at T_last; the spacing keeps its shape.
    h.stretched = true;
    const double scale = (c.t_last - t_u) / (s_last - t_u);
    for (std::size_t i = 0; i < n; ++i) {
      h.times_percent[i] = t_u + (h.unshifted_percent[i] - t_u) * scale;
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      h.times_percent[i] = h.unshifted_percent[i] - h.shift_percent;  // eq 50
    }
  }
  h.times_percent.back() = c.t_last;  // exactly, not up to round-off
  normalise(h.times_percent, &h.clipped_below_zero);
  return h;
}

std::vector<double> update_times_percent(const UpdateSchedule& schedule, double mass_ratio,
                                         double delta_e_percent) {
  validate(schedule, "schedule");
  std::vector<double> times;
  if (const auto* s = std::get_if<SingleUpdate>(&schedule)) {
    times.push_back(s->at_percent);
  } else if (const auto* f = std::get_if<FixedUpdates>(&schedule)) {
    times = fixed_times(*f);
  } else if (const auto* h = std::get_if<HeuristicUpdates>(&schedule)) {
    times = heuristic_sequence(mass_ratio, delta_e_percent, h->coefficients, h->negative_shift)
                .times_percent;
  } else if (const auto* e = std::get_if<ExplicitUpdates>(&schedule)) {
    times = e->at_percent;
  }
  normalise(times, nullptr);
  return times;
}

}  // namespace floatarm::core
