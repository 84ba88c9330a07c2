// §1 of the retune report: the optimisers compared on the retune reduced to
// one objective (comparison_study), and whether the retune's own algorithm
// (COBYLA in examples/studies/retune.json: it takes constraints) is justified.

#include <cmath>
#include <optional>

#include "retune_report_internal.hpp"

namespace floatarm::study::detail {
namespace {

// Within this share of the best training objective, two algorithms did as well.
constexpr double kAsGood = 0.01;

// The row with the lowest training (or validation) objective, among those
// that take constraints when `constrained_only`, leaving out `except`.
const AlgorithmComparison* lowest(const std::vector<AlgorithmComparison>& rows, bool validation,
                                  bool constrained_only = false, std::optional<Algorithm> except = std::nullopt) {
  const auto value = [&](const AlgorithmComparison& r) { return validation ? r.validation_objective : r.best_objective; };
  const AlgorithmComparison* best = nullptr;
  for (const AlgorithmComparison& r : rows) {
    const std::optional<double> v = value(r);
    if (!v || (constrained_only && !handles_constraints(r.algorithm)) || (except && r.algorithm == *except)) continue;
    if (best == nullptr || *v < *value(*best)) best = &r;
  }
  return best;
}

// How far `value` is above `best`, as a share of it.
double behind(double value, double best) { return best != 0.0 ? (value - best) / std::fabs(best) : 0.0; }

std::string percent(double share) { return fmt(100.0 * share, "%.1f") + " %"; }

std::string verdict(const StudySpec& spec, const std::vector<AlgorithmComparison>& rows) {
  const Algorithm chosen = spec.optimizer.algorithm;
  const std::string name(to_string(chosen));
  const AlgorithmComparison* own = nullptr;
  for (const AlgorithmComparison& r : rows) {
    if (r.algorithm == chosen) own = &r;
  }
  const AlgorithmComparison* best = lowest(rows, false);
  std::ostringstream out;
  if (own == nullptr) {
    out << "The retune's " << name << " was not among the algorithms compared, so this comparison says nothing of it.";
    return out.str();
  }
  if (!own->best_objective || best == nullptr) {
    out << "**Not justified**: " << name << " found no successful evaluation here.";
    return out.str();
  }
  const double gap = behind(*own->best_objective, *best->best_objective);
  const std::string why = handles_constraints(chosen)
                              ? " It also takes constraints, which the retune needs and most of the others do not."
                              : " It does not take constraints, though, so it cannot run the retune as written.";
  if (gap <= kAsGood) {
    out << "**Justified**: " << name << " is within " << percent(kAsGood) << " of the best training objective ("
        << (own == best ? "it is the best" : percent(gap) + " behind " + std::string(to_string(best->algorithm)))
        << ")." << why;
    return out.str();
  }
  const AlgorithmComparison* rival = lowest(rows, false, true, chosen);
  if (handles_constraints(chosen) && rival != nullptr && rival->best_objective &&
      behind(*own->best_objective, *rival->best_objective) > kAsGood) {
    out << "**Not justified**: " << to_string(rival->algorithm) << " also takes constraints and reached a training "
        << "objective " << percent(behind(*own->best_objective, *rival->best_objective)) << " lower than " << name
        << "'s with the same budget.";
    return out.str();
  }
  out << "**Justified by the constraints, at a cost**: " << name << " is " << percent(gap) << " behind "
      << to_string(best->algorithm) << " on training";
  if (handles_constraints(chosen)) {
    out << ", but " << to_string(best->algorithm) << " takes no constraints, and no algorithm compared that takes them "
        << "did better than " << name << ".";
  } else {
    out << "." << why;
  }
  return out.str();
}

}  // namespace

void optimisers_section(std::ostringstream& md, const StudySpec& spec, const RetuneEvidence& e) {
  const StudySpec single = comparison_study(spec);
  md << "## 1. Optimisers compared\n\n"
     << "The retune reduced to one objective (its `pareto` and its constraints dropped, so every algorithm can run "
        "it): the "
     << to_string(single.objective.statistic) << " of the "
     << (single.objective.error == ErrorMeasure::FirstMovement ? "first-movement error" : "final error")
     << " (m) on the training grid, the same coefficients, start, training and validation grids, maxeval "
     << single.optimizer.stopping.max_evaluations << " and seed " << single.optimizer.seed
     << ". `study::compare_algorithms` ran it once per algorithm, one after another, each on a cache of its own so "
        "the wall times compare. J is that objective; \"validation J\" is the best point's on the validation "
        "grid.\n\n"
     << "| algorithm | kind | takes constraints | result | best J, training | validation J | evaluations (failed) | "
        "wall time (s) |\n|---|---|---|---|---|---|---|---|\n";
  for (const AlgorithmComparison& r : e.comparison) {
    md << "| " << to_string(r.algorithm) << " | " << (is_global(r.algorithm) ? "global" : "local")
       << (is_stochastic(r.algorithm) ? ", stochastic" : "") << " | " << (handles_constraints(r.algorithm) ? "yes" : "no")
       << " | `" << to_string(r.result) << "` | " << fmt(r.best_objective.value_or(kNaN), "%.5f") << " | "
       << fmt(r.validation_objective.value_or(kNaN), "%.5f") << " | " << r.evaluations << " (" << r.failed_evaluations
       << ") | " << fmt(r.wall_time_s, "%.1f") << " |\n";
  }
  md << "\n";
  const AlgorithmComparison* best = lowest(e.comparison, false);
  const AlgorithmComparison* best_v = lowest(e.comparison, true);
  if (best == nullptr) {
    md << "No algorithm found a successful evaluation.\n\n";
    return;
  }
  md << "Best on training: **" << to_string(best->algorithm) << "** (J = " << fmt(*best->best_objective, "%.5f")
     << ")";
  if (best_v != nullptr) {
    md << "; best on validation: **" << to_string(best_v->algorithm)
       << "** (J = " << fmt(*best_v->validation_objective, "%.5f") << ")";
  }
  md << ". " << verdict(spec, e.comparison) << "\n\n";
}

}  // namespace floatarm::study::detail
