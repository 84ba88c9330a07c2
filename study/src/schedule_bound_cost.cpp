// What a schedule bound may cost, checked before it runs (schedule_bound.hpp).
#include <set>
#include <string>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/schedule_bound.hpp"
#include "floatarm/study/sweep_spec.hpp"

namespace floatarm::study {
namespace {

using core::SpecError;

constexpr int kMostUpdates = 200;
constexpr std::size_t kMostCompared = 8;

}  // namespace

std::uint64_t schedule_bound_cost(const ScheduleBoundSpec& spec) {
  const std::uint64_t scenarios = point_count(spec.grid);
  if (spec.num_updates.empty()) throw SpecError("num_updates", "must list at least one number of updates");
  for (std::size_t i = 0; i < spec.num_updates.size(); ++i) {
    const int n = spec.num_updates[i];
    if (n < 1 || n > kMostUpdates) {
      throw SpecError("num_updates[" + std::to_string(i) + "]",
                      "must be in [1, " + std::to_string(kMostUpdates) + "] (got " + std::to_string(n) + ")");
    }
  }
  if (spec.compare.empty() || spec.compare.size() > kMostCompared) {
    throw SpecError("compare", "must hold 1 to " + std::to_string(kMostCompared) + " coefficient sets");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < spec.compare.size(); ++i) {
    const std::string path = "compare[" + std::to_string(i) + "]";
    if (spec.compare[i].name.empty()) throw SpecError(path + ".name", "must not be empty");
    if (!names.insert(spec.compare[i].name).second) {
      throw SpecError(path + ".name", "\"" + spec.compare[i].name + "\" is used twice");
    }
    core::validate(spec.compare[i].coefficients, path + ".coefficients");
  }
  if (min_dimension(spec.algorithm) > 1 || runs_local(spec.algorithm)) {
    throw SpecError("algorithm", std::string(to_string(spec.algorithm)) +
                                     " cannot search one instant; choose SBPLX, COBYLA, NELDERMEAD or a "
                                     "global one without a local search");
  }
  if (spec.maxeval < 1 || spec.maxeval > 100000) throw SpecError("maxeval", "must be in [1, 100000]");
  if (spec.family_maxeval < 1 || spec.family_maxeval > 100000) {
    throw SpecError("family_maxeval", "must be in [1, 100000]");
  }
  // Per scenario: no update, each set, the family fit, and at most
  // (asked + sets + 1) counts of instants, each searched from at most sets + 2 starts.
  const std::uint64_t sets = spec.compare.size();
  const std::uint64_t counts = spec.num_updates.size() + sets + (spec.fit_family ? 1 : 0);
  const std::uint64_t starts = 1 + sets + (spec.fit_family ? 1 : 0);
  const std::uint64_t per_scenario = 1 + sets + (spec.fit_family ? sets * static_cast<std::uint64_t>(spec.family_maxeval) : 0) +
                                     counts * starts * static_cast<std::uint64_t>(spec.maxeval);
  const std::uint64_t total = scenarios > UINT64_MAX / per_scenario ? UINT64_MAX : scenarios * per_scenario;
  if (total > spec.max_runs) {
    throw SpecError("grid", std::to_string(scenarios) + " scenarios take up to " + std::to_string(total) +
                                " runs, past the limit of " + std::to_string(spec.max_runs) +
                                " (max_runs); use fewer points, counts or evaluations",
                    SpecError::Kind::OverLimit);
  }
  return total;
}

}  // namespace floatarm::study
