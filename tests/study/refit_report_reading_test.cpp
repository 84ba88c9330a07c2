// The refit report's reading on made-up grids: the findings come numbered in
// their order, each says what the numbers show (a gain or none, whether it
// generalises, which mass ratio got worse or gained most, what it cost, which
// coefficients moved), and a finding with nothing to say is left out.

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "floatarm/study/refit_report.hpp"
#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

// A group of 10 points with these first-movement errors (cm) and EN_j.
GroupAggregate group(double mean_cm, double max_cm, double energy_J = 1000.0,
                     double num_updates = 8.0) {
  GroupAggregate g;
  g.points = 10;
  g.reached = 8;
  g.share_reached = 0.8;
  g.first_error_m.count = 10;
  g.first_error_m.mean = mean_cm / 100.0;
  g.first_error_m.max = max_cm / 100.0;
  g.mean_energy_J = energy_J;
  g.mean_num_updates = num_updates;
  g.mean_servos = 1.0;
  return g;
}

struct PerMassRatio {
  double mass_ratio;
  GroupAggregate paper, fitted;
};

// A grid with these objectives and per-mass-ratio groups (overall = the first's).
RefitGrid grid(double paper_objective, double fitted_objective,
               const std::vector<PerMassRatio>& rows) {
  RefitGrid g;
  g.points = 10 * rows.size();
  g.paper_objective.value = paper_objective;
  g.fitted_objective.value = fitted_objective;
  g.paper.overall = rows.front().paper;
  g.fitted.overall = rows.front().fitted;
  AxisAggregate paper_axis, fitted_axis;
  paper_axis.kind = fitted_axis.kind = AxisKind::MassRatio;
  paper_axis.axis = fitted_axis.axis = "mass_ratios";
  for (const PerMassRatio& row : rows) {
    paper_axis.values.push_back({0, "", row.mass_ratio, row.paper});
    fitted_axis.values.push_back({0, "", row.mass_ratio, row.fitted});
  }
  g.paper.axes.push_back(paper_axis);
  g.fitted.axes.push_back(fitted_axis);
  g.min_delta_e_percent = 50.0;
  g.max_delta_e_percent = 150.0;
  return g;
}

struct Case {
  StudySpec spec;
  StudyResult result;
  RefitEvaluation grids;

  Case() {
    spec.training = testing::tiny_sweep();
    spec.validation = testing::tiny_sweep();
    spec.coefficients = {{Coefficient::A0, {}, {}, {}}, {Coefficient::K0, {}, {}, {}}};
    spec.optimizer.algorithm = Algorithm::Bobyqa;
    result.names = {Coefficient::A0, Coefficient::K0};
    result.fitted = {50.0, 1.2};  // a0 moved from 55, k0 stayed
    result.result = OptimizerResult::MaxevalReached;
    result.evaluations = 40;
    // Training: a 20 % gain, most of it at R_M = 3.
    grids.training = grid(
        0.10, 0.08,
        {{3.0, group(20.0, 40.0), group(15.0, 40.0)}, {25.0, group(2.0, 5.0), group(1.9, 5.0)}});
    // Validation: a 15 % gain, but R_M = 25 gets worse.
    grids.validation = grid(
        0.10, 0.085,
        {{3.0, group(22.0, 44.0), group(18.0, 44.0)}, {25.0, group(2.0, 5.0), group(2.4, 5.0)}});
  }

  std::string reading() const {
    ReportProvenance p;
    const std::string md = refit_report_markdown(spec, result, {}, grids, p);
    const std::size_t at = md.find("## Reading\n\n");
    return at == std::string::npos ? "" : md.substr(at);
  }
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The findings' titles ("Training", "Where", ...) in the order they are numbered 1, 2, ...
std::vector<std::string> titles(const std::string& reading) {
  std::vector<std::string> out;
  for (int n = 1;; ++n) {
    std::string start = "\n";  // appended, not concatenated: GCC 12 warns falsely (-Wrestrict)
    start.append(std::to_string(n)).append(". **");
    const std::size_t at = reading.find(start);
    if (at == std::string::npos) return out;
    const std::size_t from = at + start.size();
    out.push_back(reading.substr(from, reading.find_first_of(".*", from) - from));
  }
}

TEST(RefitReportReading, TheFindingsComeNumberedInTheirOrder) {
  const Case c;
  const std::vector<std::string> expected = {"Training",     "Validation", "Where", "Cost",
                                             "Coefficients", "Physics",    "Limits"};
  EXPECT_EQ(titles(c.reading()), expected);
}

TEST(RefitReportReading, AFindingWithNothingToSayIsLeftOutAndTheRestRenumbered) {
  Case c;
  c.spec.validation.reset();
  c.grids.validation.reset();
  const std::vector<std::string> without_validation = {"Training",     "Where",   "Cost",
                                                       "Coefficients", "Physics", "Limits"};
  EXPECT_EQ(titles(c.reading()), without_validation);

  // The fitted sequences fall back to evenly spaced updates: a Regime finding appears.
  c.grids.training.paper_sequences.first_movements = 20;
  c.grids.training.fitted_sequences.first_movements = 20;
  c.grids.training.fitted_sequences.linear_fallback = 10;
  const std::vector<std::string> with_regime = {"Training", "Where",   "Cost",  "Coefficients",
                                                "Regime",   "Physics", "Limits"};
  const std::string reading = c.reading();
  EXPECT_EQ(titles(reading), with_regime);
  EXPECT_TRUE(contains(reading, "for 10 of 20 first movements (the paper's: 0)"));
  EXPECT_TRUE(contains(reading, "does not so much tune eq 46 as leave it"));
}

TEST(RefitReportReading, ItNamesTheMassRatioThatGotWorseAndTheOneThatGainedMost) {
  const std::string reading = Case().reading();
  EXPECT_TRUE(contains(reading, "Worse by more than 1 % at R_M = 25 (validation, +20.0 %)"));
  EXPECT_TRUE(contains(reading,
                       "on validation the mean first-movement error gets worse at "
                       "R_M = 25 (+20.0 %)"));
  EXPECT_TRUE(contains(reading,
                       "The largest gain in mean first-movement error is at R_M = 3 "
                       "(training: 20.00 → 15.00 cm)"));
  EXPECT_FALSE(contains(reading, "No mass ratio gets worse"));
}

TEST(RefitReportReading, WhenNoMassRatioGotWorseItSaysSo) {
  Case c;
  c.grids.validation = grid(0.10, 0.085, {{3.0, group(22.0, 44.0), group(18.0, 44.0)}});
  const std::string reading = c.reading();
  EXPECT_TRUE(contains(reading, "No mass ratio gets worse by more than 1 %."));
  EXPECT_FALSE(contains(reading, "Not uniformly"));
  EXPECT_TRUE(contains(reading,
                       "The worst first-movement error over each whole grid does not grow"
                       ", nor does any mass ratio's worst by more than 10 %."));
}

TEST(RefitReportReading, ItSaysWhetherTheTrainingGainGeneralises) {
  Case c;
  EXPECT_TRUE(contains(c.reading(),
                       "**It generalises**: 15.0 % on validation against 20.0 % on "
                       "training"));
  c.grids.validation->fitted_objective.value = 0.095;  // 5 %: less than half of 20 %
  EXPECT_TRUE(contains(c.reading(), "**It generalises only in part**: 5.0 % on validation"));
  c.grids.validation->fitted_objective.value = 0.11;  // worse than the paper's
  EXPECT_TRUE(contains(c.reading(), "**The refit does not generalise**"));
  c.grids.training.fitted_objective.value = 0.0999;  // 0.1 %: no real gain
  const std::string none = c.reading();
  EXPECT_TRUE(contains(none, "That is no real gain"));
  EXPECT_TRUE(contains(none, "With no gain on training there is nothing to generalise."));
}

TEST(RefitReportReading, ItFlagsAWorstCaseThatGrewAndEnergyThatDoubled) {
  Case c;
  c.grids.training = grid(0.10, 0.08,
                          {{3.0, group(20.0, 40.0), group(15.0, 40.0)},
                           {25.0, group(2.0, 5.0), group(1.9, 8.0, 3000.0)}});
  const std::string reading = c.reading();
  EXPECT_TRUE(contains(reading, "but per mass ratio it does at R_M = 25 (training, 5.0 → 8.0 cm)"));
  EXPECT_TRUE(contains(reading,
                       "The mean EN_j more than doubles at R_M = 25 (training, 1000 → "
                       "3000 J)"));
}

TEST(RefitReportReading, ItSaysWhatTheFitCostAndWhichCoefficientsMoved) {
  Case c;
  c.grids.training.fitted.overall.mean_num_updates = 12.0;  // +50 % with no weight on NUM_u
  const std::string reading = c.reading();
  EXPECT_TRUE(contains(reading,
                       "**Cost.** On training NUM_u goes from 8.00 to 12.00 updates per "
                       "scenario (+50.0 %)"));
  EXPECT_TRUE(contains(reading, "The objective puts no weight on NUM_u"));
  EXPECT_TRUE(contains(reading, "Moved by more than 2 % of their box: a0 55 → 50."));
  EXPECT_TRUE(contains(reading, "Stayed near the paper's value: k0 1.2 → 1.2."));
  EXPECT_FALSE(contains(reading, "At a bound of the search box"));
  EXPECT_TRUE(contains(reading, "Updating starts earlier at every mass ratio."));
  EXPECT_TRUE(contains(reading, "is a local method started from the paper's values"));
  EXPECT_TRUE(contains(reading, "ended with `maxeval_reached` after 40 evaluations.\n\n"));
}

}  // namespace
}  // namespace floatarm::study
