// The retune report (issue 14 §7) on a tiny multi-objective study: every
// section in order, the front's drawing, the front's points evaluated through
// the study's cache, the derived studies of §1, §5 and §6, and the rule that
// recommends a front point or the paper's coefficients, checked on
// synthetic change estimates.

#include "floatarm/study/retune_report.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++n;
  return n;
}

// Two coefficients, R_M = 3 and 25 × two targets (4 scenarios of 5 s), a
// 3-weight front of two objectives under one constraint, 4 evaluations a run.
StudySpec tiny_retune() {
  StudySpec spec;
  spec.training = testing::tiny_sweep();
  spec.training.axes.mass_ratios = ValueList{3.0, 25.0};
  spec.validation = testing::tiny_sweep();
  spec.validation->axes.targets = TargetList{core::Vec3(0.5, 0.5, 0.0)};
  spec.coefficients = {{Coefficient::A0, {}, {}, {}}, {Coefficient::K0, {}, {}, {}}};
  spec.optimizer.algorithm = Algorithm::Cobyla;
  spec.optimizer.stopping.max_evaluations = 4;
  spec.constraints = {{Metric::MinCf, ConstraintSense::AtLeast, 1.0, ConstraintReference::Absolute}};
  ParetoSpec pareto;
  pareto.objectives = {Metric::FirstErrorMean, Metric::MeanEnergy};
  pareto.divisions = 2;
  spec.pareto = pareto;
  return spec;
}

RetuneBudgets tiny_budgets() {
  RetuneBudgets b;
  b.algorithms = {Algorithm::Cobyla, Algorithm::Sbplx};
  b.morris_trajectories = 2;
  b.bound_targets_per_mass_ratio = 1;
  b.bound_num_updates = {1, 2};
  b.bound_maxeval = 3;
  b.bound_family_maxeval = 3;
  return b;
}

ReportProvenance provenance() {
  ReportProvenance p;
  p.command = "floatarm study --report tiny-report.md tiny-retune.json";
  p.date_utc = "2026-12-15 03:00 UTC";
  p.commit = "abc1234";
  p.machine = "2 hardware threads";
  p.wall_time_s = 9.5;
  p.cpu_time_s = 12.5;
  p.threads = 2;
  p.scenarios_requested = 40;
  p.scenarios_computed = 30;
  return p;
}

// The study and every piece of the report, run as the CLI runs them.
struct TinyRetune {
  StudySpec spec = tiny_retune();
  InMemoryEvaluationCache cache;
  InMemoryEvaluationStore store;
  StudyResult result;
  std::vector<EvaluationRecord> records;
  std::uint64_t misses_after_study = 0;
  std::uint64_t misses_after_front = 0;
  RetuneEvidence evidence;

  TinyRetune() {
    StudyOptions options;
    options.threads = 2;
    options.cache = &cache;
    options.store = &store;
    result = run_study(spec, options);
    records = store.load();
    misses_after_study = cache.misses();
    evidence.budgets = tiny_budgets();
    StudyOptions compare_options;
    compare_options.threads = 2;
    evidence.comparison = compare_algorithms(comparison_study(spec), evidence.budgets.algorithms, compare_options);
    GridObjectiveOptions grid;
    grid.threads = 2;
    grid.cache = &cache;
    evidence.candidates = evaluate_front(spec, result, records, grid);
    misses_after_front = cache.misses();
    evidence.recommendation = recommend(evidence.candidates);
    StudyOptions morris_options = options;
    morris_options.store = nullptr;
    evidence.sensitivity = run_study(morris_study(spec, evidence.budgets), morris_options);
    evidence.bound_spec = bound_study(spec, evidence.budgets, bound_comparison(spec, result, evidence));
    ScheduleBoundOptions bound_options;
    bound_options.threads = 2;
    evidence.bound = schedule_bound(evidence.bound_spec, bound_options);
  }
};

// Synthetic per-scenario errors: `n` scenarios at each of two mass ratios.
struct Errors {
  std::vector<double> paper, fitted, mass_ratios;
};

// The fitted errors are the paper's plus `shift_light` at R_M = 3 and
// `shift_heavy` at R_M = 25 (m), give or take 1 mm, so the bootstrap has a spread.
Errors shifted(double shift_light, double shift_heavy, std::size_t n = 20) {
  Errors e;
  for (std::size_t i = 0; i < 2 * n; ++i) {
    const bool light = i < n;
    const double base = 0.05 + 0.01 * static_cast<double>(i % 7);
    e.paper.push_back(base);
    e.fitted.push_back(base + (light ? shift_light : shift_heavy) + 0.001 * (static_cast<double>(i % 3) - 1.0));
    e.mass_ratios.push_back(light ? 3.0 : 25.0);
  }
  return e;
}

FrontCandidate candidate(std::uint64_t index, const Errors& validation, const Errors& training) {
  FrontCandidate c;
  c.index = index;
  c.coefficients = {50.0 + static_cast<double>(index), 1.0};
  c.validation_changes =
      estimate_changes(validation.paper, validation.fitted, validation.mass_ratios,
                       mass_ratio_groups(validation.mass_ratios, false), Statistic::Mean, 1);
  c.training_changes = estimate_changes(training.paper, training.fitted, training.mass_ratios,
                                       mass_ratio_groups(training.mass_ratios, false), Statistic::Mean, 1);
  return c;
}

TEST(RetuneReport, TheRuleKeepsThePaperWhenNoPointIsBetterWithConfidence) {
  // No shift at all, and a point better on average but worse at one mass ratio.
  const std::vector<FrontCandidate> candidates = {candidate(3, shifted(0.0, 0.0), shifted(-0.01, -0.01)),
                                                  candidate(7, shifted(-0.03, 0.01), shifted(-0.01, -0.01))};
  ASSERT_EQ(candidates[0].validation_changes.front().verdict, ChangeVerdict::NoDifferenceShown);
  ASSERT_EQ(candidates[1].validation_changes.front().verdict, ChangeVerdict::Better);
  const Recommendation r = recommend(candidates);
  EXPECT_FALSE(r.candidate.has_value());
  ASSERT_EQ(r.verdicts.size(), 2u);
  EXPECT_EQ(r.verdicts[0], "validation: no difference shown");
  EXPECT_EQ(r.verdicts[1], "worse at R_M = 25 (validation)");
}

TEST(RetuneReport, TheRuleRecommendsTheLowestQualifyingFeasiblePoint) {
  std::vector<FrontCandidate> candidates = {
      candidate(1, shifted(-0.01, -0.01), shifted(-0.01, -0.01)),   // qualifies
      candidate(2, shifted(-0.03, -0.03), shifted(-0.01, -0.01)),   // qualifies, lower: the one
      candidate(3, shifted(-0.05, -0.05), shifted(-0.01, -0.01)),   // lowest, but infeasible
      candidate(4, shifted(-0.04, -0.04), shifted(-0.01, 0.02)),    // worse at R_M = 25 on training
      candidate(5, shifted(-0.06, -0.06), shifted(-0.01, -0.01)),   // lowest, but trades the energy for it
  };
  candidates[2].feasible = false;
  candidates[4].worse_objective = "mean_energy_J";
  const Recommendation r = recommend(candidates);
  ASSERT_TRUE(r.candidate.has_value());
  EXPECT_EQ(*r.candidate, 1u);
  EXPECT_EQ(r.verdicts[0], "qualifies; a lower error qualifies too");
  EXPECT_EQ(r.verdicts[1], "recommended");
  EXPECT_EQ(r.verdicts[2], "infeasible");
  EXPECT_EQ(r.verdicts[3], "worse at R_M = 25 (training)");
  EXPECT_EQ(r.verdicts[4], "worse than the paper's in mean_energy_J (training)");

  // Without a validation grid the rule reads training.
  std::vector<FrontCandidate> training_only = candidates;
  for (FrontCandidate& c : training_only) c.validation_changes.clear();
  training_only[2].feasible = true;
  training_only.pop_back();
  training_only[3] = candidate(4, shifted(0.0, 0.0), shifted(-0.02, -0.02));
  training_only[3].validation_changes.clear();
  const Recommendation t = recommend(training_only);
  ASSERT_TRUE(t.candidate.has_value());
  EXPECT_EQ(*t.candidate, 3u);  // the only training change of 2 cm
}

TEST(RetuneReport, TheDerivedStudiesDropWhatTheirMethodCannotRun) {
  StudySpec spec = tiny_retune();
  spec.training.axes.targets =
      TargetGrid{StepRange{-2.0, 2.0, 1.0}, StepRange{-2.0, 2.0, 1.0}, 0.0};  // 25 targets
  const StudySpec single = comparison_study(spec);
  EXPECT_FALSE(single.pareto.has_value());
  EXPECT_TRUE(single.constraints.empty());
  EXPECT_EQ(single.optimizer.stopping.max_evaluations, 4);
  EXPECT_NO_THROW(validate(single));

  const StudySpec morris = morris_study(spec, tiny_budgets());
  ASSERT_TRUE(morris.sensitivity.has_value());
  EXPECT_EQ(morris.sensitivity->method, SensitivityMethod::Morris);
  EXPECT_EQ(morris.sensitivity->trajectories, 2u);
  EXPECT_EQ(max_evaluations(morris), 6u);  // r (k + 1), k = 2
  EXPECT_NO_THROW(validate(morris));

  RetuneBudgets budgets = tiny_budgets();
  budgets.bound_targets_per_mass_ratio = 3;
  const ScheduleBoundSpec bound = bound_study(spec, budgets, {{"paper", {}}});
  const auto* targets = std::get_if<TargetList>(&*bound.grid.axes.targets);
  ASSERT_NE(targets, nullptr);
  ASSERT_EQ(targets->size(), 3u);  // the first, the middle and the last of the 25
  EXPECT_EQ(targets->front(), core::Vec3(-2.0, -2.0, 0.0));
  EXPECT_EQ((*targets)[1], core::Vec3(0.0, 0.0, 0.0));
  EXPECT_EQ(targets->back(), core::Vec3(2.0, 2.0, 0.0));
  EXPECT_EQ(point_count(bound.grid), 6u);  // both mass ratios kept
  budgets.bound_targets_per_mass_ratio = 0;
  EXPECT_EQ(point_count(bound_study(spec, budgets, {{"paper", {}}}).grid), 50u);
}

TEST(RetuneReport, TheFrontIsEvaluatedThroughTheStudysCacheAndTheKneeAgreesWithTheStudy) {
  TinyRetune run;
  ASSERT_TRUE(run.result.pareto.has_value());
  ASSERT_FALSE(run.result.pareto->front.empty());
  ASSERT_EQ(run.evidence.candidates.size(), run.result.pareto->front.size());
  // The training grid is a hit for every front point; validation runs once per point at most.
  EXPECT_LE(run.misses_after_front - run.misses_after_study, run.evidence.candidates.size());
  bool knee_seen = false;
  for (const FrontCandidate& c : run.evidence.candidates) {
    ASSERT_FALSE(c.training_changes.empty());
    EXPECT_EQ(c.training_changes.front().scenarios, 4u);
    // Its training change's statistic is the mean first-movement error its evaluation recorded.
    EXPECT_DOUBLE_EQ(c.training_changes.front().fitted, run.records[c.index].components.first_error_mean_m);
    // Worse than the paper's in an objective exactly when its error or its energy is above the paper's.
    const ParetoResult& p = *run.result.pareto;
    const bool worse_error = run.records[c.index].components.first_error_mean_m > p.paper_point[0];
    const bool worse_energy = run.records[c.index].components.mean_energy_J > p.paper_point[1];
    EXPECT_EQ(c.worse_objective, worse_error ? "first_error_mean_m" : worse_energy ? "mean_energy_J" : "");
    if (!c.knee) continue;
    knee_seen = true;
    // The knee is the study's fitted point: the study's own changes, number for number.
    ASSERT_EQ(c.training_changes.size(), run.result.training_changes.size());
    for (std::size_t i = 0; i < c.training_changes.size(); ++i) {
      EXPECT_EQ(c.training_changes[i].difference, run.result.training_changes[i].difference);
      EXPECT_EQ(c.training_changes[i].low, run.result.training_changes[i].low);
      EXPECT_EQ(c.training_changes[i].high, run.result.training_changes[i].high);
    }
  }
  EXPECT_TRUE(knee_seen);
}

// A small XML well-formedness check: every start tag closed in order.
bool balanced_tags(const std::string& xml) {
  std::vector<std::string> open;
  for (std::size_t at = xml.find('<'); at != std::string::npos; at = xml.find('<', at + 1)) {
    const std::size_t end = xml.find('>', at);
    if (end == std::string::npos) return false;
    const std::string tag = xml.substr(at + 1, end - at - 1);
    if (tag.empty()) return false;
    if (tag.back() == '/') continue;
    const std::size_t name_end = tag.find_first_of(" \n");
    if (tag[0] == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return false;
      open.pop_back();
    } else {
      open.push_back(tag.substr(0, name_end));
    }
  }
  return open.empty();
}

TEST(RetuneReport, TheDrawingHasOneMarkerPerFrontPointThePapersAndTheKnee) {
  TinyRetune run;
  const std::string svg = retune_front_svg(run.result);
  EXPECT_TRUE(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_TRUE(svg.ends_with("</svg>\n"));
  EXPECT_TRUE(balanced_tags(svg)) << svg;
  EXPECT_EQ(count(svg, "class=\"front\""), run.result.pareto->front.size());
  EXPECT_EQ(count(svg, "class=\"paper\""), 1u);
  EXPECT_EQ(count(svg, "class=\"knee\""), run.result.pareto->knee_index ? 1u : 0u);
  EXPECT_TRUE(contains(svg, ">first_error_mean_m (cm)</text>"));
  EXPECT_TRUE(contains(svg, ">mean_energy_J (J)</text>"));

  StudyResult none;
  EXPECT_TRUE(balanced_tags(retune_front_svg(none)));
  EXPECT_EQ(count(retune_front_svg(none), "class=\"front\""), 0u);
}

TEST(RetuneReport, TheMarkdownHasEverySectionInOrderAndRecommendsThePaperOnTooFewScenarios) {
  TinyRetune run;
  // One validation scenario gives no verdict, so nothing beats the paper with confidence.
  ASSERT_FALSE(run.evidence.recommendation.candidate.has_value());
  const std::string md = retune_report_markdown(run.spec, run.result, run.records, run.evidence, provenance(),
                                                "tiny-front.svg");
  EXPECT_TRUE(md.starts_with("# The heuristic retuned\n"));
  EXPECT_TRUE(contains(md, "Generated by `floatarm study --report tiny-report.md tiny-retune.json`"));
  EXPECT_TRUE(contains(md, "commit abc1234"));
  EXPECT_TRUE(contains(md, "Wall time of the command: 9.5 s"));
  const char* sections[] = {"## The study", "## 1. Optimisers compared", "## 2. Constraints", "## 3. The front",
                            "## 4. Honest generalisation", "## 5. Sensitivity", "## 6. How good can a schedule be",
                            "## 7. Recommendation"};
  std::size_t at = 0;
  for (const char* section : sections) {
    const std::size_t found = md.find(std::string("\n") + section + "\n", at);
    ASSERT_NE(found, std::string::npos) << section << "\n" << md;
    at = found + 1;
  }
  // §1: one row per algorithm compared.
  EXPECT_TRUE(contains(md, "\n| COBYLA | local | yes | `"));
  EXPECT_TRUE(contains(md, "\n| SBPLX | local | no | `"));
  // §2: the constraint with its threshold.
  EXPECT_TRUE(contains(md, "| min_c_f_percent ≥ 1 | 1.00 % |"));
  // §3: the drawing linked, a row per front point, and the paper's row.
  EXPECT_TRUE(contains(md, "](tiny-front.svg)"));
  EXPECT_TRUE(contains(md, "\n| the paper's |"));
  // A row per front point in §3 and again in §7.
  EXPECT_EQ(count(md, "\n| evaluation "), run.result.pareto->front.size() + run.evidence.candidates.size());
  // §5: the two coefficients' rows for each metric of the design.
  EXPECT_EQ(count(md, "\n| a0 | "), 3u);
  // §6: a sentence per mass ratio.
  EXPECT_TRUE(contains(md, "\n- R_M = 3: the paper's error "));
  EXPECT_TRUE(contains(md, "\n- R_M = 25: the paper's error "));
  // §7: the paper's coefficients, all nine, as JSON.
  EXPECT_TRUE(contains(md, "**Recommended: the paper's coefficients.**"));
  EXPECT_TRUE(contains(md, "{\"a0\": 55, \"a1\": 35, \"a2\": 15, \"k0\": 1.2, \"k1\": 0.002, \"c0\": 25, \"c1\": 60, "
                           "\"divisor\": 20, \"t_last\": 96}"));
}

TEST(RetuneReport, AQualifyingFrontPointIsRecommendedWithItsCoefficients) {
  TinyRetune run;
  RetuneEvidence evidence = run.evidence;
  ASSERT_FALSE(evidence.candidates.empty());
  // Give the last front point changes that qualify, and recompute the rule.
  FrontCandidate& c = evidence.candidates.back();
  const Errors better = shifted(-0.02, -0.02);
  c.validation_changes = estimate_changes(better.paper, better.fitted, better.mass_ratios,
                                         mass_ratio_groups(better.mass_ratios, false), Statistic::Mean, 1);
  c.training_changes = c.validation_changes;
  c.feasible = true;
  c.worse_objective.clear();
  evidence.recommendation = recommend(evidence.candidates);
  ASSERT_TRUE(evidence.recommendation.candidate.has_value());
  EXPECT_EQ(*evidence.recommendation.candidate, evidence.candidates.size() - 1);
  const std::string md = retune_report_markdown(run.spec, run.result, run.records, evidence, provenance(), "");
  EXPECT_TRUE(contains(md, "**Recommended: evaluation " + std::to_string(c.index + 1)));
  const core::HeuristicCoefficients k = recommended_coefficients(run.spec, run.result, evidence);
  EXPECT_EQ(k.a0, c.coefficients[0]);
  EXPECT_EQ(k.k0, c.coefficients[1]);
  EXPECT_EQ(k.c0, 25.0);  // not fitted: the paper's
  char a0[64];
  std::snprintf(a0, sizeof a0, "{\"a0\": %.6g, ", c.coefficients[0]);
  EXPECT_TRUE(contains(md, a0)) << md;
  EXPECT_FALSE(contains(md, "](")) << md;  // no drawing linked without a path
}

}  // namespace
}  // namespace floatarm::study
