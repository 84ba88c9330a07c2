#include "floatarm/study/change_estimate.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>


namespace floatarm::study {

const char* to_string(ChangeVerdict verdict) {
  switch (verdict) {
    case ChangeVerdict::Better:
      return "better";
    case ChangeVerdict::Worse:
      return "worse";
    case ChangeVerdict::TooFewScenarios:
      return "too few scenarios";
    case ChangeVerdict::NoDifferenceShown:
      break;
  }
  return "no difference shown";
}

ChangeEstimate estimate_change(const std::vector<double>& paper, const std::vector<double>& fitted,
                               Statistic which, std::uint64_t seed, unsigned resamples) {
  if (paper.size() != fitted.size() || paper.empty()) {
    throw std::invalid_argument("a paired change needs the same scenarios for both sets");
  }
  ChangeEstimate out;
  out.scenarios = paper.size();
  out.paper = statistic(paper, which);
  out.fitted = statistic(fitted, which);
  out.difference = out.fitted - out.paper;
  out.low = out.high = out.difference;
  if (resamples == 0) return out;
  std::mt19937_64 generator(seed);
  std::uniform_int_distribution<std::size_t> pick(0, paper.size() - 1);
  std::vector<double> differences, a(paper.size()), b(paper.size());
  differences.reserve(resamples);
  for (unsigned r = 0; r < resamples; ++r) {
    for (std::size_t i = 0; i < paper.size(); ++i) {
      const std::size_t j = pick(generator);
      a[i] = paper[j];
      b[i] = fitted[j];
    }
    differences.push_back(statistic(b, which) - statistic(a, which));
  }
  std::sort(differences.begin(), differences.end());
  out.low = percentile_sorted(differences, 0.025);
  out.high = percentile_sorted(differences, 0.975);
  if (out.high < 0.0) out.verdict = ChangeVerdict::Better;
  if (out.low > 0.0) out.verdict = ChangeVerdict::Worse;
  if (paper.size() < kMinChangeScenarios) out.verdict = ChangeVerdict::TooFewScenarios;
  return out;
}

std::vector<ChangeEstimate> estimate_changes(const std::vector<double>& paper, const std::vector<double>& fitted,
                                             const std::vector<double>& mass_ratios,
                                             const std::vector<MassRatioGroup>& groups, Statistic which,
                                             std::uint64_t seed, unsigned resamples) {
  std::vector<ChangeEstimate> out = {estimate_change(paper, fitted, which, seed, resamples)};
  if (groups.size() < 2 || mass_ratios.size() != paper.size()) return out;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<double> a, b;
    for (std::size_t i = 0; i < paper.size(); ++i) {
      if (group_of(groups, mass_ratios[i]) == g) {
        a.push_back(paper[i]);
        b.push_back(fitted[i]);
      }
    }
    ChangeEstimate e = estimate_change(a, b, which, seed, resamples);
    e.mass_ratio = groups[g].mass_ratio;
    e.mass_ratio_low = groups[g].low;
    e.mass_ratio_high = groups[g].high;
    out.push_back(e);
  }
  return out;
}

std::vector<ChangeEstimate> estimate_changes(const ObjectiveValue& paper, const ObjectiveValue& fitted,
                                             Statistic which, std::uint64_t seed, unsigned resamples) {
  std::vector<MassRatioGroup> groups;
  for (const MassRatioMetrics& g : paper.components.by_mass_ratio) {
    groups.push_back({g.mass_ratio, g.mass_ratio_low, g.mass_ratio_high});
  }
  return estimate_changes(paper.point_errors, fitted.point_errors, paper.point_mass_ratios, groups, which, seed,
                          resamples);
}

}  // namespace floatarm::study
