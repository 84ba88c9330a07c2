#include "sensitivity_driver.hpp"

#include <cmath>
#include <exception>
#include <limits>

namespace floatarm::study::detail {
namespace {

// The indices of one output series, or why there are none.
MetricSensitivity indices_of(const SensitivitySpec& spec, const InputBox& box, Metric metric,
                             std::optional<double> mass_ratio, const std::vector<double>& outputs,
                             std::size_t design_size) {
  MetricSensitivity out;
  out.metric = metric;
  out.mass_ratio = mass_ratio;
  for (double v : outputs) {
    if (!std::isfinite(v)) ++out.failed;
  }
  if (outputs.size() < design_size) {
    out.message = "the design was not finished (" + std::to_string(outputs.size()) + " of " +
                  std::to_string(design_size) + " evaluations)";
    return out;
  }
  if (out.failed > 0) {
    out.message = std::to_string(out.failed) + " of " + std::to_string(outputs.size()) +
                  " design points have no value; the indices need every one";
    return out;
  }
  try {
    if (spec.method == SensitivityMethod::Morris) {
      out.morris = morris_indices(box, {spec.trajectories, spec.levels, spec.seed}, outputs);
    } else {
      out.sobol = sobol_indices(box.lower.size(), {spec.samples, spec.bootstrap, spec.seed}, outputs);
    }
    out.computed = true;
  } catch (const std::exception& e) {  // a constant output: V = 0
    out.message = e.what();
  }
  return out;
}

}  // namespace

SensitivityResult run_sensitivity(const SensitivitySpec& spec, const InputBox& box, EvaluationRecorder& recorder,
                                  EvaluationStore& store) {
  SensitivityResult result;
  result.method = spec.method;
  result.box = box;
  const DesignPoints design = spec.method == SensitivityMethod::Morris
                                  ? morris_design(box, {spec.trajectories, spec.levels, spec.seed})
                                  : saltelli_design(box, {spec.samples, spec.bootstrap, spec.seed});
  result.design_size = design.size();
  for (const std::vector<double>& x : design) {
    recorder.evaluate(x.data(), 0);
    if (recorder.cancelled()) break;
  }

  const std::vector<EvaluationRecord> records = store.load();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // The mass ratios of the grid, from the first record that has them.
  std::vector<double> mass_ratios;
  for (const EvaluationRecord& r : records) {
    if (r.components.by_mass_ratio.empty()) continue;
    for (const MassRatioMetrics& g : r.components.by_mass_ratio) mass_ratios.push_back(g.mass_ratio);
    break;
  }
  for (Metric metric : spec.metrics) {
    std::vector<double> outputs;
    for (const EvaluationRecord& r : records) outputs.push_back(r.failed ? kNaN : value_of(r.components, metric));
    result.indices.push_back(indices_of(spec, box, metric, std::nullopt, outputs, design.size()));
    for (std::size_t g = 0; g < mass_ratios.size(); ++g) {
      std::vector<double> group;
      for (const EvaluationRecord& r : records) {
        const auto& groups = r.components.by_mass_ratio;
        const bool has = !r.failed && g < groups.size() && groups[g].mass_ratio == mass_ratios[g];
        group.push_back(has ? groups[g].metrics[static_cast<std::size_t>(metric)] : kNaN);
      }
      result.indices.push_back(indices_of(spec, box, metric, mass_ratios[g], group, design.size()));
    }
  }
  return result;
}

}  // namespace floatarm::study::detail
