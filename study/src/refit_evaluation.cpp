#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>
#include <variant>
#include <vector>

#include "floatarm/core/update_schedule.hpp"
#include "floatarm/study/refit_report.hpp"
#include "floatarm/study/sweep_grid.hpp"
#include "refit_report_internal.hpp"

namespace floatarm::study::detail {
namespace {

std::vector<double> paper_values(const std::vector<Coefficient>& names) {
  std::vector<double> out;
  for (Coefficient c : names) out.push_back(paper_value(c));
  return out;
}

struct GridRun {
  SweepAggregates aggregates;
  ObjectiveValue objective;
  double min_delta_e = kNaN;
  double max_delta_e = kNaN;
  SequenceRegimes sequences;
  std::vector<std::pair<double, SequenceRegimes>> by_mass_ratio;  // ascending
};

// The sequence the base schedule gives one first movement, and its edge cases.
void count_regime(SequenceRegimes& regimes, const core::HeuristicSequence& s) {
  ++regimes.first_movements;
  if (s.linear_fallback) ++regimes.linear_fallback;
  if (s.t_u_clamped) ++regimes.t_u_clamped;
  const std::vector<double>& t = s.times_percent;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] - t[i - 1] < 0.1) {
      ++regimes.bunched;
      break;
    }
  }
  if (!t.empty() && t.front() < s.t_u_percent - 1e-9) ++regimes.before_start;
}

GridRun run_grid(SweepSpec sweep, const CoefficientValues& values, const ObjectiveSpec& objective,
                 const SweepOptions& options) {
  apply_coefficients(sweep, values);
  const SweepGrid grid(std::move(sweep));
  SweepOptions o = options;
  o.indices.clear();
  o.keep_results = true;
  const SweepResult result = run_sweep(grid, o);
  GridRun run;
  run.aggregates = aggregate(grid, result.points);
  try {
    run.objective = grid_objective_value(objective, grid, result.points);
  } catch (const std::exception&) {
    run.objective.value = kNaN;
  }
  const bool heuristic = std::holds_alternative<core::HeuristicUpdates>(grid.spec().base.schedule) &&
                         !grid.spec().axes.schedules;
  const core::HeuristicCoefficients coefficients = base_coefficients(grid.spec());
  const core::NegativeShift shift = negative_shift_of(grid.spec());
  for (const PointResult& p : result.points) {
    if (p.failed || p.result.movements.empty()) continue;
    const double d = p.result.movements.front().delta_e_percent;
    if (!std::isfinite(d)) continue;
    run.min_delta_e = std::isnan(run.min_delta_e) ? d : std::min(run.min_delta_e, d);
    run.max_delta_e = std::isnan(run.max_delta_e) ? d : std::max(run.max_delta_e, d);
    if (heuristic) {
      const double estimate = grid.spec().base.mass_ratio_estimate;
      const double rm = estimate > 0.0 ? estimate : p.point.mass_ratio;
      const core::HeuristicSequence seq = core::heuristic_sequence(rm, std::clamp(d, 0.0, 200.0), coefficients, shift);
      count_regime(run.sequences, seq);
      auto it = std::find_if(run.by_mass_ratio.begin(), run.by_mass_ratio.end(),
                             [&p](const auto& e) { return e.first == p.point.mass_ratio; });
      if (it == run.by_mass_ratio.end()) {
        run.by_mass_ratio.push_back({p.point.mass_ratio, {}});
        it = run.by_mass_ratio.end() - 1;
      }
      count_regime(it->second, seq);
    }
  }
  std::sort(run.by_mass_ratio.begin(), run.by_mass_ratio.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  return run;
}

RefitGrid refit_grid(const SweepSpec& sweep, const StudySpec& spec, const StudyResult& result,
                     const SweepOptions& options) {
  GridRun paper = run_grid(sweep, values_of(result.names, paper_values(result.names)), spec.objective, options);
  GridRun fitted = run_grid(sweep, values_of(result.names, result.fitted), spec.objective, options);
  RefitGrid grid;
  grid.points = paper.aggregates.overall.points;
  grid.paper = std::move(paper.aggregates);
  grid.fitted = std::move(fitted.aggregates);
  grid.paper_objective = paper.objective;
  grid.fitted_objective = fitted.objective;
  grid.min_delta_e_percent = paper.min_delta_e;
  grid.max_delta_e_percent = paper.max_delta_e;
  grid.paper_sequences = paper.sequences;
  grid.fitted_sequences = fitted.sequences;
  for (std::size_t i = 0; i < paper.by_mass_ratio.size() && i < fitted.by_mass_ratio.size(); ++i) {
    grid.sequences_by_mass_ratio.push_back(
        {paper.by_mass_ratio[i].first, paper.by_mass_ratio[i].second, fitted.by_mass_ratio[i].second});
  }
  return grid;
}

}  // namespace

CoefficientValues values_of(const std::vector<Coefficient>& names, const std::vector<double>& values) {
  CoefficientValues out;
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) out.push_back({names[i], values[i]});
  return out;
}

core::NegativeShift negative_shift_of(const SweepSpec& sweep) {
  if (const auto* h = std::get_if<core::HeuristicUpdates>(&sweep.base.schedule)) return h->negative_shift;
  return core::NegativeShift::Stretch;
}

core::HeuristicCoefficients base_coefficients(const SweepSpec& sweep) {
  if (const auto* h = std::get_if<core::HeuristicUpdates>(&sweep.base.schedule)) return h->coefficients;
  return {};
}

}  // namespace floatarm::study::detail

namespace floatarm::study {

RefitEvaluation evaluate_refit(const StudySpec& spec, const StudyResult& result, const SweepOptions& options) {
  RefitEvaluation out;
  out.training = detail::refit_grid(spec.training, spec, result, options);
  if (spec.validation) out.validation = detail::refit_grid(*spec.validation, spec, result, options);
  return out;
}

}  // namespace floatarm::study
