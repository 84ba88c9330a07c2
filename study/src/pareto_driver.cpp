#include "pareto_driver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "floatarm/study/pareto.hpp"
#include "optimizer_runs.hpp"

namespace floatarm::study::detail {
namespace {

std::vector<double> metrics_of(const ParetoSpec& spec, const ObjectiveComponents& components) {
  std::vector<double> f;
  for (Metric m : spec.objectives) f.push_back(value_of(components, m));
  return f;
}

std::vector<double> divided(const std::vector<double>& f, const std::vector<double>& scales) {
  std::vector<double> z;
  for (std::size_t i = 0; i < f.size(); ++i) z.push_back(f[i] / scales[i]);
  return z;
}

bool usable(const EvaluationRecord& r) { return !r.failed && r.feasible; }

}  // namespace

std::vector<double> ScalarisedObjective::normalised(const ObjectiveComponents& components) const {
  return divided(metrics_of(spec_, components), scales_);
}

ObjectiveValue ScalarisedObjective::evaluate(const CoefficientValues& coefficients, const CancellationToken& cancel) {
  ObjectiveValue v = inner_.evaluate(coefficients, cancel);
  // A metric that is not a number makes the value NaN: a failed evaluation.
  v.value = scalarise(normalised(v.components), weights_, spec_.method, spec_.augmentation);
  return v;
}

std::vector<double> pareto_scales(const ParetoSpec& spec, const ObjectiveComponents& paper) {
  std::vector<double> scales;
  for (double f : metrics_of(spec, paper)) scales.push_back(std::isfinite(f) && f > 0.0 ? f : 1.0);
  return scales;
}

ParetoResult run_pareto_scan(const ParetoSpec& spec, const OptimizerSpec& optimizer, const OptimizerBox& box,
                             const std::vector<double>& start, const ConstraintSet& constraints,
                             const ObjectiveComponents& paper, ScalarisedObjective& objective,
                             EvaluationRecorder& recorder, EvaluationStore& store) {
  ParetoResult out;
  out.objectives = spec.objectives;
  out.method = spec.method;
  out.scales = pareto_scales(spec, paper);
  out.paper_point = metrics_of(spec, paper);
  if (spec.reference) {
    out.reference = *spec.reference;
  } else {
    for (double s : out.scales) out.reference.push_back(2.0 * s);
  }
  const std::vector<double> z_reference = divided(out.reference, out.scales);

  std::vector<double> x = start;
  int phase = 0;
  for (const std::vector<double>& weights : weight_vectors(spec.objectives.size(), spec.divisions)) {
    if (recorder.cancelled()) break;
    objective.set_weights(weights);
    recorder.begin_phase();
    const std::uint64_t before = recorder.evaluations();
    ParetoRun run;
    run.weights = weights;
    run.start = x;
    const OptimizerRun r = run_optimizer(optimizer.algorithm, optimizer.stopping, optimizer, box, x, constraints,
                                         recorder, phase++);
    run.result = r.result;
    run.message = r.message;
    run.evaluations = recorder.evaluations() - before;
    if (recorder.best()) {
      run.best_index = recorder.best()->index;
      x = recorder.best()->coefficients;  // the next weight's warm start
    }
    out.runs.push_back(std::move(run));
  }

  // The front over every run's evaluations, and its growth run by run.
  const std::vector<EvaluationRecord> records = store.load();
  std::vector<ObjectiveVector> points;  // NaN for what cannot be on the front
  for (const EvaluationRecord& r : records) {
    points.push_back(usable(r) ? metrics_of(spec, r.components)
                               : ObjectiveVector(spec.objectives.size(), std::numeric_limits<double>::quiet_NaN()));
  }
  const auto normalised_front = [&](std::size_t count) {
    const std::vector<ObjectiveVector> first(points.begin(), points.begin() + static_cast<std::ptrdiff_t>(count));
    std::vector<ObjectiveVector> z;
    for (std::size_t i : non_dominated(first)) z.push_back(divided(first[i], out.scales));
    return z;
  };
  std::uint64_t seen = 0;
  for (const ParetoRun& run : out.runs) {
    seen += run.evaluations;
    out.hypervolume_history.push_back(
        {seen, hypervolume(normalised_front(std::min<std::size_t>(seen, points.size())), z_reference)});
  }
  for (std::size_t i : non_dominated(points)) {
    out.front.push_back({records[i].index, points[i], records[i].coefficients});
  }
  std::sort(out.front.begin(), out.front.end(),
            [](const ParetoPoint& a, const ParetoPoint& b) { return a.objectives[0] < b.objectives[0]; });
  out.hypervolume = hypervolume(normalised_front(points.size()), z_reference);
  out.paper_hypervolume = hypervolume({divided(out.paper_point, out.scales)}, z_reference);

  // The knee: the augmented Chebyshev optimum with equal weights.
  const std::vector<double> equal(spec.objectives.size(), 1.0 / static_cast<double>(spec.objectives.size()));
  double knee = INFINITY;
  for (const ParetoPoint& p : out.front) {
    const double v = scalarise(divided(p.objectives, out.scales), equal, Scalarisation::Chebyshev,
                               std::max(spec.augmentation, 1e-6));
    if (v < knee) {
      knee = v;
      out.knee_index = p.index;
    }
  }
  return out;
}

}  // namespace floatarm::study::detail
