#include "floatarm/study/grid_objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/study/statistics.hpp"

namespace floatarm::study {
namespace {

void non_negative(double value, const std::string& path) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    throw core::SpecError(path, "must be a finite number >= 0");
  }
}

}  // namespace

void validate(const ObjectiveSpec& spec, const std::string& path) {
  non_negative(spec.num_updates_weight_m, path + ".num_updates_weight_m");
  non_negative(spec.energy_weight_m_per_J, path + ".energy_weight_m_per_J");
  non_negative(spec.servos_weight_m, path + ".servos_weight_m");
  non_negative(spec.failed_point_error_m, path + ".failed_point_error_m");
}

const char* to_string(ErrorMeasure measure) {
  return measure == ErrorMeasure::FirstMovement ? "first_movement" : "final";
}

ObjectiveValue grid_objective_value(const ObjectiveSpec& spec,
                                    const std::vector<PointResult>& points) {
  ObjectiveValue out;
  ObjectiveComponents& c = out.components;
  std::vector<double> errors, updates, energy, servos;
  std::string first_failure;
  for (const PointResult& p : points) {
    ++c.points;
    if (p.failed) {
      ++c.failed_points;
      errors.push_back(spec.failed_point_error_m);
      if (first_failure.empty()) first_failure = p.error;
      continue;
    }
    const core::ScenarioResult& r = p.result;
    if (r.termination == core::Termination::Reached) ++c.reached_points;
    const bool first_done = !r.movements.empty() && r.movements.front().completed &&
                            std::isfinite(r.movements.front().error_m);
    if (!first_done) ++c.unfinished_points;
    // e_i: ACC_e after movement 1, or where the run stopped when movement 1 ended early.
    double e = spec.error == ErrorMeasure::FirstMovement && first_done ? r.movements.front().error_m
                                                                       : r.final_error_m;
    if (!std::isfinite(e)) e = spec.failed_point_error_m;
    errors.push_back(e);
    updates.push_back(r.num_updates);
    energy.push_back(r.energy_J);
    servos.push_back(r.servos());
  }
  if (c.points == 0) throw std::runtime_error("the grid has no points");
  if (c.failed_points == c.points) {
    throw std::runtime_error("every point of the grid failed; the first: " + first_failure);
  }
  c.error_m = statistic(errors, spec.statistic);
  c.mean_num_updates = mean(updates);
  c.mean_energy_J = mean(energy);
  c.mean_servos = mean(servos);
  out.value = c.error_m + spec.num_updates_weight_m * c.mean_num_updates +
              spec.energy_weight_m_per_J * c.mean_energy_J + spec.servos_weight_m * c.mean_servos;
  return out;
}

GridObjective::GridObjective(SweepSpec sweep, ObjectiveSpec spec, GridObjectiveOptions options)
    : sweep_(std::move(sweep)), spec_(spec), options_(options) {
  point_count(sweep_);
  validate(spec_);
}

ObjectiveValue GridObjective::evaluate(const CoefficientValues& coefficients,
                                       const CancellationToken& cancel) {
  SweepSpec sweep = sweep_;
  apply_coefficients(sweep, coefficients);
  const SweepGrid grid(std::move(sweep));  // SpecError when the coefficients are invalid
  if (options_.runner) {
    const SweepResult result = options_.runner->run(grid, cancel);
    if (result.cancelled) throw std::runtime_error("cancelled");
    return grid_objective_value(spec_, result.points);
  }
  SweepOptions options;
  options.threads = options_.threads;
  options.cache = options_.cache;
  options.progress = options_.progress;
  options.cancel = &cancel;
  SweepResult result = run_sweep(grid, options);
  if (result.cancelled) throw std::runtime_error("cancelled");
  return grid_objective_value(spec_, result.points);
}

}  // namespace floatarm::study
