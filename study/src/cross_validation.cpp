#include "floatarm/study/cross_validation.hpp"

#include <cmath>
#include <limits>

#include "floatarm/study/metrics.hpp"

namespace floatarm::study {
namespace {

constexpr auto kError = static_cast<std::size_t>(Metric::FirstErrorMean);

// The mean first-movement error over the points of every mass ratio but
// `skip`: the groups' means weighted by their points. NaN when a group is missing.
double error_without(const ObjectiveComponents& c, std::size_t skip) {
  double sum = 0.0, points = 0.0;
  for (std::size_t g = 0; g < c.by_mass_ratio.size(); ++g) {
    if (g == skip) continue;
    const MassRatioMetrics& m = c.by_mass_ratio[g];
    if (m.metrics.size() <= kError) return std::numeric_limits<double>::quiet_NaN();
    sum += m.metrics[kError] * static_cast<double>(m.points);
    points += static_cast<double>(m.points);
  }
  return points > 0.0 ? sum / points : std::numeric_limits<double>::quiet_NaN();
}

double error_at(const ObjectiveComponents& c, std::size_t g) {
  return g < c.by_mass_ratio.size() && c.by_mass_ratio[g].metrics.size() > kError
             ? c.by_mass_ratio[g].metrics[kError]
             : std::numeric_limits<double>::quiet_NaN();
}

bool same_groups(const ObjectiveComponents& a, const ObjectiveComponents& b) {
  if (a.by_mass_ratio.size() != b.by_mass_ratio.size()) return false;
  for (std::size_t g = 0; g < a.by_mass_ratio.size(); ++g) {
    if (a.by_mass_ratio[g].mass_ratio != b.by_mass_ratio[g].mass_ratio) return false;
  }
  return true;
}

}  // namespace

std::vector<HeldOutMassRatio> leave_one_mass_ratio_out(const std::vector<EvaluationRecord>& records,
                                                       const ObjectiveComponents& paper,
                                                       const EvaluationRecord& best) {
  std::vector<HeldOutMassRatio> folds;
  if (paper.by_mass_ratio.size() < 2) return folds;
  for (std::size_t g = 0; g < paper.by_mass_ratio.size(); ++g) {
    HeldOutMassRatio fold;
    fold.mass_ratio = paper.by_mass_ratio[g].mass_ratio;
    fold.mass_ratio_low = paper.by_mass_ratio[g].mass_ratio_low;
    fold.mass_ratio_high = paper.by_mass_ratio[g].mass_ratio_high;
    fold.points = paper.by_mass_ratio[g].points;
    fold.paper_error_m = error_at(paper, g);
    fold.best_error_m = error_at(best.components, g);
    double lowest = std::numeric_limits<double>::infinity();
    for (const EvaluationRecord& r : records) {
      if (r.failed || !r.feasible || !same_groups(r.components, paper)) continue;
      const double e = error_without(r.components, g);
      if (std::isfinite(e) && e < lowest) {  // strictly: the earlier on a tie
        lowest = e;
        fold.chosen_index = r.index;
        fold.chosen_error_m = error_at(r.components, g);
      }
    }
    if (!fold.chosen_index) fold.chosen_error_m = std::numeric_limits<double>::quiet_NaN();
    folds.push_back(fold);
  }
  return folds;
}

}  // namespace floatarm::study
