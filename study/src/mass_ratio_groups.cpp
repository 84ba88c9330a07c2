#include "floatarm/study/mass_ratio_groups.hpp"

#include <algorithm>

namespace floatarm::study {

std::vector<MassRatioGroup> mass_ratio_groups(std::vector<double> mass_ratios, bool drawn_at_random) {
  std::sort(mass_ratios.begin(), mass_ratios.end());
  std::vector<double> distinct = mass_ratios;
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  std::vector<MassRatioGroup> groups;
  if (!drawn_at_random || distinct.size() <= kMassRatioBands) {
    for (double m : distinct) groups.push_back({m, m, m});
    return groups;
  }
  // Bands by count: band b ends near (b + 1) n / B, moved on past equal values.
  const std::size_t n = mass_ratios.size();
  std::size_t start = 0;
  for (std::size_t b = 0; b < kMassRatioBands && start < n; ++b) {
    std::size_t end = b + 1 == kMassRatioBands ? n : std::max(start + 1, (b + 1) * n / kMassRatioBands);
    while (end < n && mass_ratios[end] == mass_ratios[end - 1]) ++end;
    groups.push_back({mass_ratios[start + (end - 1 - start) / 2], mass_ratios[start], mass_ratios[end - 1]});
    start = end;
  }
  return groups;
}

std::size_t group_of(const std::vector<MassRatioGroup>& groups, double mass_ratio) {
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].low <= mass_ratio && mass_ratio <= groups[g].high) return g;
  }
  return groups.size();
}

}  // namespace floatarm::study
