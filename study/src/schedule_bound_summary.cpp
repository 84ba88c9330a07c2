// The schedule bound's means per mass-ratio group (schedule_bound.hpp).
#include "schedule_bound_summary.hpp"

#include <algorithm>

#include "floatarm/study/mass_ratio_groups.hpp"

namespace floatarm::study::detail {
namespace {

double mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

}  // namespace

std::vector<MassRatioBound> summarise(const ScheduleBoundSpec& spec, const std::vector<ScenarioBound>& scenarios) {
  std::vector<const ScenarioBound*> ran, excluded;
  std::vector<double> mass_ratios;
  for (const ScenarioBound& s : scenarios) {
    if (!s.error.empty() || s.compared.size() != spec.compare.size()) continue;
    mass_ratios.push_back(s.mass_ratio);
    // Only where every set's first movement ran to its end: a penalty (the
    // target left the workspace) would swamp the means.
    if (!std::all_of(s.compared.begin(), s.compared.end(), [](const ComparedAtScenario& c) { return c.completed; })) {
      excluded.push_back(&s);
      continue;
    }
    ran.push_back(&s);
  }
  const auto& random = spec.grid.axes.random;
  const std::vector<MassRatioGroup> bands = mass_ratio_groups(mass_ratios, random && random->mass_ratios);
  std::vector<std::vector<const ScenarioBound*>> groups(bands.size());
  for (const ScenarioBound* s : ran) groups[group_of(bands, s->mass_ratio)].push_back(s);
  std::vector<std::uint64_t> left_out(bands.size(), 0);
  for (const ScenarioBound* s : excluded) {
    const std::size_t g = group_of(bands, s->mass_ratio);
    if (g < bands.size()) ++left_out[g];
  }
  std::vector<int> asked(spec.num_updates.begin(), spec.num_updates.end());
  std::sort(asked.begin(), asked.end());
  asked.erase(std::unique(asked.begin(), asked.end()), asked.end());
  std::vector<MassRatioBound> out;
  for (std::size_t g = 0; g < bands.size(); ++g) {
    const std::vector<const ScenarioBound*>& group = groups[g];
    MassRatioBound m;
    m.mass_ratio = bands[g].mass_ratio;
    m.mass_ratio_low = bands[g].low;
    m.mass_ratio_high = bands[g].high;
    m.scenarios = group.size();
    m.excluded_scenarios = left_out[g];
    m.num_updates = asked;
    for (int n : asked) {
      std::vector<double> errors;
      for (const ScenarioBound* s : group) {
        for (const InstantsBest& b : s->best) {
          if (b.num_updates == n) errors.push_back(b.error_m);
        }
      }
      m.mean_best_error_m.push_back(mean(errors));
    }
    std::vector<double> none;
    for (const ScenarioBound* s : group) none.push_back(s->no_update_error_m);
    m.mean_no_update_error_m = mean(none);
    for (std::size_t c = 0; c < spec.compare.size(); ++c) {
      ComparedSummary summary;
      summary.name = spec.compare[c].name;
      std::vector<double> errors, updates, regrets, relative;
      for (const ScenarioBound* s : group) {
        const ComparedAtScenario& at = s->compared[c];
        errors.push_back(at.error_m);
        updates.push_back(at.num_updates);
        regrets.push_back(at.regret_m);
        relative.push_back(at.error_m > 0.0 ? at.regret_m / at.error_m : 0.0);
        summary.max_regret_m = std::max(summary.max_regret_m, at.regret_m);
      }
      summary.mean_error_m = mean(errors);
      summary.mean_num_updates = mean(updates);
      summary.mean_regret_m = mean(regrets);
      summary.mean_relative_regret = mean(relative);
      m.compared.push_back(summary);
    }
    if (spec.fit_family) {
      std::vector<double> errors, updates, gaps;
      for (const ScenarioBound* s : group) {
        if (!s->family) continue;
        errors.push_back(s->family->error_m);
        updates.push_back(s->family->num_updates);
        gaps.push_back(s->family->error_m - s->family->best_error_m);
      }
      if (!errors.empty()) {
        m.mean_family_error_m = mean(errors);
        m.mean_family_num_updates = mean(updates);
        m.mean_family_shape_gap_m = mean(gaps);
      }
    }
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace floatarm::study::detail
