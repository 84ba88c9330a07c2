// §5 of the retune report: which coefficients matter, for which metric and at
// which mass ratios, from the Morris study of morris_study() (μ* and σ per
// coefficient, over the whole training grid and per mass ratio).

#include <algorithm>
#include <map>

#include "retune_report_internal.hpp"

namespace floatarm::study::detail {
namespace {

// A coefficient matters for a metric when its μ* is at least this share of the largest μ* there.
constexpr double kMatters = 0.1;

std::vector<std::size_t> by_mu_star(const MorrisIndices& m) {
  std::vector<std::size_t> order(m.mu_star.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return m.mu_star[a] > m.mu_star[b]; });
  return order;
}

double largest(const MorrisIndices& m) {
  return m.mu_star.empty() ? 0.0 : *std::max_element(m.mu_star.begin(), m.mu_star.end());
}

void metric_table(std::ostringstream& md, const std::vector<Coefficient>& names, const std::vector<const MetricSensitivity*>& rows) {
  const Metric metric = rows.front()->metric;
  md << "**" << to_string(metric) << "** (" << metric_unit(metric) << " per full range of each coefficient; μ* (σ)):\n\n| coefficient |";
  for (const MetricSensitivity* s : rows) md << " " << (s->mass_ratio ? "R_M = " + fmt(*s->mass_ratio, "%g") : std::string("all")) << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < rows.size(); ++i) md << "---|";
  md << "\n";
  for (std::size_t k = 0; k < names.size(); ++k) {
    md << "| " << name(names[k]) << " |";
    for (const MetricSensitivity* s : rows) {
      if (!s->computed || k >= s->morris.mu_star.size()) {
        md << " – |";
        continue;
      }
      md << " " << metric_number(metric, s->morris.mu_star[k]) << " (" << metric_number(metric, s->morris.sigma[k])
         << ") |";
    }
    md << "\n";
  }
  md << "\n";
  const MetricSensitivity& all = *rows.front();
  if (!all.computed) {
    md << "No indices over the whole grid: " << all.message << "\n\n";
    return;
  }
  const double top = largest(all.morris);
  std::string matter, little, curved;
  for (std::size_t k : by_mu_star(all.morris)) {
    const std::string entry = name(names[k]) + " " + metric_text(metric, all.morris.mu_star[k]);
    if (top > 0.0 && all.morris.mu_star[k] >= kMatters * top) {
      matter += (matter.empty() ? "" : ", ") + entry;
    } else {
      little += (little.empty() ? "" : ", ") + name(names[k]);
    }
    if (all.morris.mu_star[k] > 0.0 && all.morris.sigma[k] >= all.morris.mu_star[k]) {
      curved += (curved.empty() ? "" : ", ") + name(names[k]);
    }
  }
  md << "Over the whole grid, by μ*: " << (matter.empty() ? "none" : matter) << " matter (μ* at least "
     << fmt(100 * kMatters, "%.0f") << " % of the largest)";
  if (!little.empty()) md << "; " << little << " hardly";
  md << ".";
  if (!curved.empty()) md << " σ ≥ μ* (a non-linear effect, or one that depends on the others) for " << curved << ".";
  // Per coefficient, the mass ratios where it matters.
  if (rows.size() > 1) {
    std::string where;
    for (std::size_t k = 0; k < names.size(); ++k) {
      std::string ratios;
      for (std::size_t j = 1; j < rows.size(); ++j) {
        const MetricSensitivity& s = *rows[j];
        if (!s.computed || k >= s.morris.mu_star.size()) continue;
        const double t = largest(s.morris);
        if (t > 0.0 && s.morris.mu_star[k] >= kMatters * t) ratios += (ratios.empty() ? "" : ", ") + fmt(*s.mass_ratio, "%g");
      }
      where += std::string(where.empty() ? "" : "; ") + name(names[k]) + (ratios.empty() ? " at none" : " at R_M = " + ratios);
    }
    md << " Per mass ratio, where each matters: " << where << ".";
  }
  md << "\n\n";
}

}  // namespace

void sensitivity_section(std::ostringstream& md, const RetuneEvidence& e) {
  md << "## 5. Sensitivity\n\n";
  const StudyResult& r = e.sensitivity;
  if (!r.sensitivity) {
    md << "The Morris study did not run.\n\n";
    return;
  }
  const SensitivityResult& s = *r.sensitivity;
  md << "A Morris study over the retune's coefficients and box on its training grid (pareto and constraints "
        "dropped): r = "
     << e.budgets.morris_trajectories << " trajectories on a p = " << e.budgets.morris_levels
     << "-level grid, r (k + 1) = " << s.design_size << " grid evaluations (" << r.failed_evaluations << " failed) in "
     << fmt(r.wall_time_s, "%.1f") << " s. r is the report's budget (`--report-morris`), chosen so the design runs in "
        "about a minute on two cores; more trajectories narrow the estimates. μ* is the mean absolute elementary "
        "effect, the change of the metric from moving one coefficient across its whole box, averaged over the "
        "design: it ranks the coefficients. σ, the effects' spread, is large where a coefficient's effect is "
        "non-linear or depends on the others. Errors in cm.\n\n";
  // The metrics in the design's order, each with its whole-grid row first.
  std::map<Metric, std::vector<const MetricSensitivity*>> by_metric;
  std::vector<Metric> order;
  for (const MetricSensitivity& m : s.indices) {
    if (!by_metric.contains(m.metric)) order.push_back(m.metric);
    by_metric[m.metric].push_back(&m);
  }
  for (Metric m : order) {
    std::vector<const MetricSensitivity*>& rows = by_metric[m];
    std::stable_partition(rows.begin(), rows.end(), [](const MetricSensitivity* x) { return !x->mass_ratio; });
    metric_table(md, r.names, rows);
  }
}

}  // namespace floatarm::study::detail
