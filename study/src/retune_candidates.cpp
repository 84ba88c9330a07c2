// The retune report's recommendation (issue 14 §7): every front point's
// change against the paper's coefficients on both grids, with the paired
// bootstrap of change_estimate.hpp, and the rule that picks one of them or
// keeps the paper's.

#include <exception>
#include <limits>

#include "floatarm/study/retune_report.hpp"
#include "refit_report_internal.hpp"

namespace floatarm::study {
namespace {

// "R_M = 15", or "all" for the whole grid.
std::string group_name(const ChangeEstimate& c) {
  return c.mass_ratio ? "R_M = " + detail::fmt(*c.mass_ratio, "%g") : std::string("all");
}

// The first group of `changes` (after the whole grid) that is worse, or "".
std::string worse_group(const std::vector<ChangeEstimate>& changes, const char* grid) {
  for (std::size_t i = 1; i < changes.size(); ++i) {
    if (changes[i].verdict == ChangeVerdict::Worse) return "worse at " + group_name(changes[i]) + " (" + grid + ")";
  }
  return "";
}

// The training sweep's own coefficients with `names` set to `values` (the
// paper's where `values` is short): the study's "paper" is the paper's value
// for each fitted name and the sweep's own for the rest (study.hpp), and a
// fitted point replaces the same names.
core::HeuristicCoefficients coefficients_with(const StudySpec& spec, const std::vector<Coefficient>& names,
                                              const std::vector<double>& values) {
  core::HeuristicCoefficients out = detail::base_coefficients(spec.training);
  for (std::size_t i = 0; i < names.size(); ++i) set(out, names[i], i < values.size() ? values[i] : paper_value(names[i]));
  return out;
}

}  // namespace

std::vector<FrontCandidate> evaluate_front(const StudySpec& spec, const StudyResult& result,
                                           const std::vector<EvaluationRecord>& records,
                                           const GridObjectiveOptions& options) {
  std::vector<FrontCandidate> out;
  if (!result.pareto) return out;
  const CancellationToken never;
  GridObjective training(spec.training, spec.objective, options);
  std::optional<GridObjective> validation;
  if (spec.validation) validation.emplace(*spec.validation, spec.objective, options);
  CoefficientValues paper;
  for (Coefficient c : result.names) paper.push_back({c, paper_value(c)});
  const ObjectiveValue paper_training = training.evaluate(paper, never);
  std::optional<ObjectiveValue> paper_validation;
  if (validation) paper_validation = validation->evaluate(paper, never);

  const auto changes = [&](const ObjectiveValue& from, const ObjectiveValue& to) {
    return estimate_changes(from, to, spec.objective.statistic, spec.optimizer.seed);
  };
  for (const ParetoPoint& p : result.pareto->front) {
    FrontCandidate c;
    c.index = p.index;
    c.coefficients = p.coefficients;
    c.knee = result.pareto->knee_index && *result.pareto->knee_index == p.index;
    if (p.index < records.size()) c.feasible = records[p.index].feasible;
    for (std::size_t i = 0; i < p.objectives.size() && i < result.pareto->paper_point.size(); ++i) {
      if (p.objectives[i] > result.pareto->paper_point[i]) {
        c.worse_objective = std::string(to_string(result.pareto->objectives[i]));
        break;
      }
    }
    const CoefficientValues values = detail::values_of(result.names, p.coefficients);
    try {
      c.training_changes = changes(paper_training, training.evaluate(values, never));
      if (validation) {
        const ObjectiveValue v = validation->evaluate(values, never);
        c.validation = v.components;
        c.validation_changes = changes(*paper_validation, v);
      }
    } catch (const std::exception& e) {
      c.message = e.what();
    }
    out.push_back(std::move(c));
  }
  return out;
}

Recommendation recommend(const std::vector<FrontCandidate>& candidates) {
  Recommendation out;
  double best = std::numeric_limits<double>::infinity();
  std::vector<bool> qualifies(candidates.size(), false);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const FrontCandidate& c = candidates[i];
    const bool has_validation = !c.validation_changes.empty();
    const std::vector<ChangeEstimate>& held = has_validation ? c.validation_changes : c.training_changes;
    std::string why;
    if (!c.feasible) {
      why = "infeasible";
    } else if (!c.worse_objective.empty()) {
      why = "worse than the paper's in " + c.worse_objective + " (training)";
    } else if (held.empty()) {
      why = c.message.empty() ? "no change estimate" : "not evaluated: " + c.message;
    } else if (held.front().verdict != ChangeVerdict::Better) {
      why = std::string(has_validation ? "validation" : "training") + ": " + to_string(held.front().verdict);
    } else if (const std::string w = worse_group(c.validation_changes, "validation"); !w.empty()) {
      why = w;
    } else if (const std::string t = worse_group(c.training_changes, "training"); !t.empty()) {
      why = t;
    }
    out.verdicts.push_back(why);
    if (!why.empty()) continue;
    qualifies[i] = true;
    if (held.front().fitted < best) {  // strict: the earlier on a tie
      best = held.front().fitted;
      out.candidate = i;
    }
  }
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!qualifies[i]) continue;
    out.verdicts[i] = out.candidate && *out.candidate == i ? "recommended" : "qualifies; a lower error qualifies too";
  }
  return out;
}

core::HeuristicCoefficients recommended_coefficients(const StudySpec& spec, const StudyResult& result,
                                                     const RetuneEvidence& evidence) {
  const std::optional<std::size_t> chosen = evidence.recommendation.candidate;
  if (chosen && *chosen < evidence.candidates.size()) {
    return coefficients_with(spec, result.names, evidence.candidates[*chosen].coefficients);
  }
  return coefficients_with(spec, result.names, {});
}

std::vector<NamedCoefficients> bound_comparison(const StudySpec& spec, const StudyResult& result,
                                                const RetuneEvidence& evidence) {
  std::vector<NamedCoefficients> out = {{"paper", coefficients_with(spec, result.names, {})}};
  if (evidence.recommendation.candidate) {
    out.push_back({"recommended", recommended_coefficients(spec, result, evidence)});
  } else if (result.best) {
    out.push_back({"knee", coefficients_with(spec, result.names, result.fitted)});
  }
  return out;
}

}  // namespace floatarm::study
