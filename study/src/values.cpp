#include "floatarm/study/values.hpp"

#include <cmath>

#include "floatarm/core/spec_error.hpp"

namespace floatarm::study {
namespace {

using core::SpecError;

void require_finite(double value, const std::string& path) {
  if (!std::isfinite(value)) throw SpecError(path, "must be finite");
}

// Steps of a StepRange after the first: ⌊(to − from) / step + tolerance⌋.
std::uint64_t step_count(const StepRange& r) {
  const double steps = std::floor((r.to - r.from) / r.step + kRangeEndTolerance);
  if (!(steps < 1.8e19)) return kUncountable;  // also catches an infinite quotient
  return static_cast<std::uint64_t>(steps);
}

std::uint64_t count_step_range(const StepRange& r, const std::string& path) {
  require_finite(r.from, path + ".from");
  require_finite(r.to, path + ".to");
  require_finite(r.step, path + ".step");
  if (!(r.step > 0.0)) throw SpecError(path + ".step", "must be > 0");
  if (r.to < r.from) throw SpecError(path + ".to", "must be >= from");
  const std::uint64_t steps = step_count(r);
  return steps == kUncountable ? kUncountable : steps + 1;
}

std::uint64_t count_count_range(const CountRange& r, const std::string& path) {
  require_finite(r.from, path + ".from");
  require_finite(r.to, path + ".to");
  if (r.count < 1) throw SpecError(path + ".count", "must be >= 1");
  if (r.log && !(r.from > 0.0)) throw SpecError(path + ".from", "must be > 0 for log spacing");
  if (r.log && !(r.to > 0.0)) throw SpecError(path + ".to", "must be > 0 for log spacing");
  return r.count;
}

}  // namespace

std::uint64_t value_count(const Values& values, const std::string& path) {
  if (const auto* list = std::get_if<ValueList>(&values)) {
    if (list->empty()) throw SpecError(path, "must not be empty");
    for (std::size_t i = 0; i < list->size(); ++i) {
      require_finite((*list)[i], path + "[" + std::to_string(i) + "]");
    }
    return list->size();
  }
  if (const auto* r = std::get_if<StepRange>(&values)) return count_step_range(*r, path);
  return count_count_range(std::get<CountRange>(values), path);
}

std::vector<double> expand_values(const Values& values, const std::string& path) {
  const std::uint64_t n = value_count(values, path);
  if (n > (std::uint64_t{1} << 32)) throw SpecError(path, "has too many values to expand");
  if (const auto* list = std::get_if<ValueList>(&values)) return *list;
  std::vector<double> out(n);
  if (const auto* r = std::get_if<StepRange>(&values)) {
    for (std::uint64_t i = 0; i < n; ++i) {
      // from + i·step, not a running sum, so round-off does not accumulate.
      out[i] = r->from + static_cast<double>(i) * r->step;
    }
    if (std::abs(out.back() - r->to) <= kRangeEndTolerance * r->step) out.back() = r->to;
    return out;
  }
  const auto& r = std::get<CountRange>(values);
  for (std::uint64_t i = 0; i < n; ++i) {
    const double t = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
    out[i] = r.log ? r.from * std::pow(r.to / r.from, t) : r.from + t * (r.to - r.from);
  }
  if (n > 1) out.back() = r.to;  // exact end, whatever the rounding
  return out;
}

}  // namespace floatarm::study
