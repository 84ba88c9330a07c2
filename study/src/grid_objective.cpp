#include "floatarm/study/grid_objective.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <variant>

#include "floatarm/core/spec_error.hpp"
#include "floatarm/core/update_schedule.hpp"
#include "floatarm/study/mass_ratio_groups.hpp"
#include "floatarm/study/metrics.hpp"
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

namespace {

// c_f (eq 47) of a point's first movement when its schedule is the heuristic;
// NaN otherwise. The controller's own R_M: the scenario's estimate, else the model's.
double first_movement_c_f(const SweepGrid& grid, const PointResult& p) {
  if (p.failed || p.result.movements.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double delta_e = p.result.movements.front().delta_e_percent;
  const core::ScenarioSpec scenario = grid.scenario(p.point);
  const auto* heuristic = std::get_if<core::HeuristicUpdates>(&scenario.schedule);
  if (heuristic == nullptr || !std::isfinite(delta_e)) return std::numeric_limits<double>::quiet_NaN();
  const double mass_ratio =
      scenario.mass_ratio_estimate > 0.0 ? scenario.mass_ratio_estimate : p.point.mass_ratio;
  return core::heuristic_sequence(mass_ratio, std::clamp(delta_e, 0.0, 200.0),
                                  heuristic->coefficients, heuristic->negative_shift)
      .c_f_percent;
}

// Each point's first-movement c_f, computed once (it builds the point's scenario).
using CfOfPoint = std::unordered_map<const PointResult*, double>;

// J and the evaluation vector over `points` (any subset of the grid's).
ObjectiveValue value_of_points(const ObjectiveSpec& spec, const CfOfPoint& c_f_of,
                               const std::vector<const PointResult*>& points) {
  ObjectiveValue out;
  ObjectiveComponents& c = out.components;
  std::vector<double> first_errors, final_errors, updates, energy, servos, displacement, rotation;
  std::vector<double> c_f;
  std::string first_failure;
  for (const PointResult* point : points) {
    const PointResult& p = *point;
    ++c.points;
    out.point_mass_ratios.push_back(p.point.mass_ratio);
    if (p.failed) {
      ++c.failed_points;
      first_errors.push_back(spec.failed_point_error_m);
      final_errors.push_back(spec.failed_point_error_m);
      if (first_failure.empty()) first_failure = p.error;
      continue;
    }
    const core::ScenarioResult& r = p.result;
    if (r.termination == core::Termination::Reached) ++c.reached_points;
    const bool first_done = !r.movements.empty() && r.movements.front().completed &&
                            std::isfinite(r.movements.front().error_m);
    if (!first_done) ++c.unfinished_points;
    // e_i: ACC_e after movement 1, or where the run stopped when movement 1 ended early.
    const auto finite_or_penalty = [&](double e) { return std::isfinite(e) ? e : spec.failed_point_error_m; };
    first_errors.push_back(finite_or_penalty(first_done ? r.movements.front().error_m : r.final_error_m));
    final_errors.push_back(finite_or_penalty(r.final_error_m));
    updates.push_back(r.num_updates);
    energy.push_back(r.energy_J);
    servos.push_back(r.servos());
    displacement.push_back(r.base.final_displacement_m);
    rotation.push_back(r.base.final_rotation_rad);
    if (const double cf = c_f_of.at(point); std::isfinite(cf)) c_f.push_back(cf);
  }
  if (c.points == 0) throw std::runtime_error("the grid has no points");
  if (c.failed_points == c.points) {
    throw std::runtime_error("every point of the grid failed; the first: " + first_failure);
  }
  const std::vector<double>& errors = spec.error == ErrorMeasure::FirstMovement ? first_errors : final_errors;
  c.error_m = statistic(errors, spec.statistic);
  out.point_errors = errors;
  c.first_error_mean_m = statistic(first_errors, Statistic::Mean);
  c.first_error_p90_m = statistic(first_errors, Statistic::P90);
  c.first_error_max_m = statistic(first_errors, Statistic::Max);
  c.final_error_mean_m = statistic(final_errors, Statistic::Mean);
  c.mean_num_updates = mean(updates);
  c.max_num_updates = *std::max_element(updates.begin(), updates.end());
  c.mean_energy_J = mean(energy);
  c.mean_servos = mean(servos);
  c.mean_base_displacement_m = mean(displacement);
  c.mean_base_rotation_rad = mean(rotation);
  if (!c_f.empty()) {
    c.min_c_f_percent = *std::min_element(c_f.begin(), c_f.end());
    c.linear_fallback_share =
        static_cast<double>(std::count_if(c_f.begin(), c_f.end(), [](double v) { return v <= 0.0; })) /
        static_cast<double>(c_f.size());
  }
  out.value = c.error_m + spec.num_updates_weight_m * c.mean_num_updates +
              spec.energy_weight_m_per_J * c.mean_energy_J + spec.servos_weight_m * c.mean_servos;
  return out;
}

}  // namespace

ObjectiveValue grid_objective_value(const ObjectiveSpec& spec, const SweepGrid& grid,
                                    const std::vector<PointResult>& points) {
  std::vector<const PointResult*> all;
  for (const PointResult& p : points) all.push_back(&p);
  std::sort(all.begin(), all.end(),
            [](const PointResult* a, const PointResult* b) { return a->point.index < b->point.index; });
  CfOfPoint c_f_of;
  for (const PointResult* p : all) c_f_of.emplace(p, first_movement_c_f(grid, *p));
  ObjectiveValue out = value_of_points(spec, c_f_of, all);
  // The same metrics per mass-ratio group, when the grid has several (ascending).
  std::vector<double> mass_ratios;
  for (const PointResult& p : points) mass_ratios.push_back(p.point.mass_ratio);
  const auto& random = grid.spec().axes.random;
  const std::vector<MassRatioGroup> groups = mass_ratio_groups(mass_ratios, random && random->mass_ratios);
  if (groups.size() < 2) return out;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<const PointResult*> group;
    for (const PointResult& p : points) {
      if (group_of(groups, p.point.mass_ratio) == g) group.push_back(&p);
    }
    MassRatioMetrics m;
    m.mass_ratio = groups[g].mass_ratio;
    m.mass_ratio_low = groups[g].low;
    m.mass_ratio_high = groups[g].high;
    m.points = group.size();
    try {
      const ObjectiveComponents c = value_of_points(spec, c_f_of, group).components;
      for (const MetricInfo& info : kMetricTable) m.metrics.push_back(c.*info.member);
    } catch (const std::runtime_error&) {  // every point of the group failed
      m.metrics.assign(kMetricTable.size(), std::numeric_limits<double>::quiet_NaN());
    }
    out.components.by_mass_ratio.push_back(std::move(m));
  }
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
    return grid_objective_value(spec_, grid, result.points);
  }
  SweepOptions options;
  options.threads = options_.threads;
  options.cache = options_.cache;
  options.progress = options_.progress;
  options.cancel = &cancel;
  SweepResult result = run_sweep(grid, options);
  if (result.cancelled) throw std::runtime_error("cancelled");
  return grid_objective_value(spec_, grid, result.points);
}

}  // namespace floatarm::study
