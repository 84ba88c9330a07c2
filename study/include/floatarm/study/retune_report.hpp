#pragma once
// The retune report (issue 14 §7): one report on a multi-objective study (a
// StudySpec with `pareto`, examples/studies/retune.json) from real runs of
// sections 1–6 of issue 14, ending with the coefficients to recommend and the
// evidence for them. `floatarm study --report FILE` writes it for a study
// with `pareto` (docs/retune-report.md); a single-objective study gets the
// refit report (refit_report.hpp).
//
//   1. the optimisers compared on the study reduced to one objective
//      (compare_algorithms on comparison_study(spec));
//   2. the constraints: thresholds, infeasible evaluations, the paper's values;
//   3. the front: the non-dominated set, hypervolume run by run, the knee,
//      and a drawing (retune_front_svg);
//   4. honest generalisation: the study's bootstrap changes and
//      leave-one-mass-ratio-out folds;
//   5. sensitivity: a Morris study on the training grid (morris_study(spec));
//   6. how good can a schedule be: schedule_bound on a subset of the
//      training grid (bound_study(spec)), the paper's against the recommended;
//   7. the recommendation: the rule of recommend() over every front point's
//      changes against the paper (evaluate_front).
//
// The layers split as for the refit report: the functions here are pure or
// run grids through a cache the caller gives; the CLI runs the pieces (with
// progress) and supplies the provenance, which study/ cannot know.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "floatarm/study/algorithm_comparison.hpp"
#include "floatarm/study/refit_report.hpp"
#include "floatarm/study/schedule_bound.hpp"
#include "floatarm/study/study.hpp"

namespace floatarm::study {

// How much each extra run of the report may cost. The defaults keep the
// report on examples/studies/retune.json within about ten minutes on two cores.
struct RetuneBudgets {
  // §1: the optimisers run on the single-objective study, one after another.
  std::vector<Algorithm> algorithms = {Algorithm::Bobyqa, Algorithm::Cobyla, Algorithm::Sbplx, Algorithm::DirectL,
                                       Algorithm::Isres};
  // §5: Morris r and p; r (k + 1) grid evaluations for k coefficients.
  unsigned morris_trajectories = 6;
  unsigned morris_levels = 4;
  // §6: the training grid's targets kept per mass ratio (evenly spread over
  // its target list; 0 = all), the numbers of free instants searched, and
  // the searches' budgets (schedule_bound.hpp).
  std::size_t bound_targets_per_mass_ratio = 3;
  std::vector<int> bound_num_updates = {1, 2, 4, 8};
  int bound_maxeval = 40;
  int bound_family_maxeval = 60;
};

// §1: the study with one objective and no constraints (pareto and
// constraints dropped), so every algorithm can run it; training,
// validation, coefficients, objective and maxeval as written.
StudySpec comparison_study(const StudySpec& spec);

// §5: a Morris study over the same training grid and coefficients' box
// (pareto and constraints dropped), seeded by optimizer.seed.
StudySpec morris_study(const StudySpec& spec, const RetuneBudgets& budgets);

// §6: the schedule bound on the training grid's subset of `budgets`,
// comparing `compare` (the paper's and the recommended, by name).
ScheduleBoundSpec bound_study(const StudySpec& spec, const RetuneBudgets& budgets,
                              std::vector<NamedCoefficients> compare);

// One point of the front, evaluated against the paper's coefficients on
// both grids (through the cache: the training grid is a hit).
struct FrontCandidate {
  std::uint64_t index = 0;           // the evaluation
  std::vector<double> coefficients;  // the study's order
  bool feasible = true;              // on the training constraints
  bool knee = false;
  std::vector<ChangeEstimate> training_changes;    // against the paper's: the whole grid, then per group
  std::vector<ChangeEstimate> validation_changes;  // empty without a validation grid
  std::optional<ObjectiveComponents> validation;   // its metrics on the validation grid
  std::string message;  // why a grid could not be evaluated (then its changes are empty)
  // The first of the front's objectives in which it is worse than the paper's
  // coefficients on training (the metric's name), or "" when it is no worse in any.
  std::string worse_objective;
};

// Every front point of result.pareto, in the front's order, its changes
// computed with estimate_changes (change_estimate.hpp) from the per-scenario
// errors, seeded like the study's. `options.cache` should be the study's.
std::vector<FrontCandidate> evaluate_front(const StudySpec& spec, const StudyResult& result,
                                           const std::vector<EvaluationRecord>& records,
                                           const GridObjectiveOptions& options);

// The rule: a candidate qualifies when it is feasible, no worse than the
// paper's coefficients in any of the front's objectives on training (so it
// beats them as the multi-objective study measures, not by trading one
// objective for another), its change on the held-out grid (validation;
// training when there is none) is "better" (the 95 % interval's upper end
// below zero), and no group of either grid (a mass ratio, or whatever groups
// the changes have) is "worse". Among the qualifying ones, the lowest error
// statistic on the held-out grid wins (the earlier on a tie). None
// qualifying: the paper's coefficients.
struct Recommendation {
  std::optional<std::size_t> candidate;  // into the candidates; none = the paper's
  std::vector<std::string> verdicts;     // per candidate: "recommended", or why not
};
Recommendation recommend(const std::vector<FrontCandidate>& candidates);

// Everything the report shows beyond the study itself, run by the caller.
struct RetuneEvidence {
  RetuneBudgets budgets;
  std::vector<AlgorithmComparison> comparison;  // §1
  std::vector<FrontCandidate> candidates;       // §7
  Recommendation recommendation;
  StudyResult sensitivity;              // §5: the Morris study's result
  ScheduleBoundSpec bound_spec;         // §6
  ScheduleBoundResult bound;
};

// The coefficients recommended, all nine: the training sweep's own with the
// candidate's fitted names set, or the paper's.
core::HeuristicCoefficients recommended_coefficients(const StudySpec& spec, const StudyResult& result,
                                                     const RetuneEvidence& evidence);

// §6's compared sets: the paper's, then the recommended (or, when that is the
// paper's, the knee), all nine coefficients each.
std::vector<NamedCoefficients> bound_comparison(const StudySpec& spec, const StudyResult& result,
                                                const RetuneEvidence& evidence);

// The front drawing: the first two objectives, one marker (class "front")
// per front point, the paper's coefficients as a distinct marker (class
// "paper"), the knee ringed (class "knee"), axes labelled with units.
std::string retune_front_svg(const StudyResult& result);

// The report as markdown; `svg_link` is the drawing's path relative to the
// report ("retune-front.svg"), empty for none.
std::string retune_report_markdown(const StudySpec& spec, const StudyResult& result,
                                   const std::vector<EvaluationRecord>& records, const RetuneEvidence& evidence,
                                   const ReportProvenance& provenance, const std::string& svg_link);

}  // namespace floatarm::study
