#include "floatarm/study/sensitivity_study.hpp"

#include "floatarm/core/spec_error.hpp"

namespace floatarm::study {

const char* to_string(SensitivityMethod method) { return method == SensitivityMethod::Morris ? "morris" : "sobol"; }

std::uint64_t design_size(const SensitivitySpec& spec, std::size_t inputs) {
  return spec.method == SensitivityMethod::Morris ? static_cast<std::uint64_t>(spec.trajectories) * (inputs + 1)
                                                  : sobol_cost(spec.samples, inputs);
}

void validate(const SensitivitySpec& spec, std::size_t inputs, const std::string& path) {
  using core::SpecError;
  if (spec.method == SensitivityMethod::Morris) {
    if (spec.trajectories < 2) throw SpecError(path + ".trajectories", "must be >= 2");
    if (spec.levels < 2 || spec.levels % 2 != 0) throw SpecError(path + ".levels", "must be even and >= 2");
  } else if (spec.samples < 2) {
    throw SpecError(path + ".samples", "must be >= 2");
  }
  if (spec.metrics.empty()) throw SpecError(path + ".metrics", "needs at least one metric");
  if (spec.metrics.size() > kMetricTable.size()) {
    throw SpecError(path + ".metrics", "lists more metrics than there are");
  }
  const std::uint64_t size = design_size(spec, inputs);
  if (size > kMaxSensitivityEvaluations) {
    const std::string field = spec.method == SensitivityMethod::Morris ? ".trajectories" : ".samples";
    throw SpecError(path + field,
                    "the design is " + std::to_string(size) + " grid evaluations (" +
                        (spec.method == SensitivityMethod::Morris ? "r (k + 1)" : "N (k + 2)") + " with k = " +
                        std::to_string(inputs) + "), more than " + std::to_string(kMaxSensitivityEvaluations),
                    SpecError::Kind::OverLimit);
  }
}

}  // namespace floatarm::study
