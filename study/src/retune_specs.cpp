// The studies the retune report runs beside the retune itself (issue 14 §7):
// the single-objective study its optimisers are compared on (§1), the Morris
// design over the same box (§5) and the schedule bound on a subset of the
// training grid (§6). Pure: specs in, specs out.

#include <algorithm>

#include "floatarm/study/retune_report.hpp"
#include "floatarm/study/sweep_grid.hpp"

namespace floatarm::study {
namespace {

// `keep` of `n` indices spread evenly from the first to the last.
std::vector<std::size_t> spread(std::size_t n, std::size_t keep) {
  std::vector<std::size_t> out;
  if (keep == 0 || keep >= n) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  for (std::size_t k = 0; k < keep; ++k) {
    out.push_back(keep == 1 ? n / 2 : (k * (n - 1) + (keep - 1) / 2) / (keep - 1));
  }
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

StudySpec comparison_study(const StudySpec& spec) {
  StudySpec out = spec;
  out.pareto.reset();
  out.sensitivity.reset();
  out.constraints.clear();
  out.optimizer.polish.reset();
  return out;
}

StudySpec morris_study(const StudySpec& spec, const RetuneBudgets& budgets) {
  StudySpec out = comparison_study(spec);
  SensitivitySpec s;
  s.method = SensitivityMethod::Morris;
  s.trajectories = budgets.morris_trajectories;
  s.levels = budgets.morris_levels;
  s.seed = spec.optimizer.seed;
  out.sensitivity = s;
  return out;
}

ScheduleBoundSpec bound_study(const StudySpec& spec, const RetuneBudgets& budgets,
                              std::vector<NamedCoefficients> compare) {
  ScheduleBoundSpec out;
  out.grid = spec.training;
  const std::size_t keep = budgets.bound_targets_per_mass_ratio;
  if (keep > 0) {
    if (out.grid.axes.random) {
      // Random points have no target list to thin: keep the first ones, as
      // many as the targets kept per mass ratio would give.
      const SweepGrid grid(spec.training);
      const std::size_t ratios = std::max<std::size_t>(1, grid.mass_ratios().size());
      out.grid.axes.random->count = std::min<std::uint64_t>(out.grid.axes.random->count, keep * ratios);
    } else if (out.grid.axes.targets) {
      const SweepGrid grid(spec.training);
      const std::vector<core::Vec3>& targets = grid.targets();
      TargetList kept;
      for (std::size_t i : spread(targets.size(), keep)) kept.push_back(targets[i]);
      out.grid.axes.targets = kept;
    }
  }
  out.num_updates = budgets.bound_num_updates;
  out.compare = std::move(compare);
  out.fit_family = true;
  out.maxeval = budgets.bound_maxeval;
  out.family_maxeval = budgets.bound_family_maxeval;
  return out;
}

}  // namespace floatarm::study
