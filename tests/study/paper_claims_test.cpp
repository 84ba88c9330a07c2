// The reproduction's verdicts on made-up results: each claim of the paper that
// the results bear out is reported as holding ("**agrees**"), and one they
// contradict as failing ("**does not agree**"), in the judge and in the report.

#include "floatarm/study/paper_claims.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "floatarm/study/paper_reproduction.hpp"

namespace floatarm::study {
namespace {

using core::ScenarioResult;
using core::Termination;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A run that ended `how` with these errors (cm) after its movements.
ScenarioResult run(Termination how, const std::vector<double>& errors_cm) {
  ScenarioResult r;
  r.termination = how;
  for (std::size_t i = 0; i < errors_cm.size(); ++i) {
    core::MovementResult m;
    m.index = static_cast<int>(i);
    m.error_m = errors_cm[i] / 100.0;
    r.movements.push_back(m);
  }
  r.termination_movement = static_cast<int>(errors_cm.size()) - 1;
  r.final_error_m = errors_cm.empty() ? 0.0 : errors_cm.back() / 100.0;
  return r;
}

ScenarioResult reached(const std::vector<double>& errors_cm) {
  return run(Termination::Reached, errors_cm);
}

// Left the workspace in its first movement, which did not complete.
ScenarioResult unreachable_at_once() {
  ScenarioResult r = run(Termination::Unreachable, {kNaN});
  r.movements[0].completed = false;
  return r;
}

TargetGridResults grid_of(const ScenarioResult& cell) {
  TargetGridResults grid;
  for (auto& row : grid) row.fill(cell);
  return grid;
}

// A series flat at 10–11 cm up to a 60 % start, 40 cm at 90 %.
Fig13Series fig13_shape() {
  Fig13Series s{};
  for (int k = 0; k < kFig13Starts; ++k)
    s[k] = k <= 8 ? 10.0 + k / 8.0 : 10.0 + 30.0 * (k - 8) / 6.0;
  return s;
}

// Results that bear out every claim.
ReproductionResults agreeing_results() {
  ReproductionResults r;
  r.table_i = grid_of(reached({0.5}));
  r.table_ii = grid_of(reached({2.0}));
  r.table_ii[0][0] = unreachable_at_once();
  r.table_ii_no_update = grid_of(run(Termination::MaxServos, {20.0, 10.0}));
  r.mean_first_error_cm = {20.0, 10.0, 5.0, 2.0, 1.0, 0.5};
  for (auto& target : r.table_iii) {
    target[kEocOff] = reached({47.0, 4.0, 0.3});
    target[kEocPaperRule] = target[kEocOff];
    target[kEocEveryServo] = reached({47.0, 0.3});
  }
  r.timing[kNoUpdate] = run(Termination::MaxServos, {190.0});
  r.timing[kOneAt80] = run(Termination::MaxServos, {100.0});
  r.timing[kEveryFrom80] = run(Termination::MaxServos, {40.0});
  r.timing[kEveryFrom60] = run(Termination::MaxServos, {20.0});
  for (auto& target : r.fig13_cm) target.fill(fig13_shape());
  return r;
}

// The report's line for claim n ("3. *The error falls ...").
std::string claim_line(const std::string& md, int n) {
  std::string start = "\n";  // appended, not concatenated: GCC 12 warns falsely (-Wrestrict)
  start.append(std::to_string(n)).append(". *");
  const std::size_t at = md.find(start);
  if (at == std::string::npos) return "";
  return md.substr(at + 1, md.find('\n', at + 1) - at - 1);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(PaperClaims, FirstErrorIsTheFirstMovementsInCmAndNaNWhenItDidNotComplete) {
  EXPECT_DOUBLE_EQ(first_error_cm(reached({2.5, 0.5})), 2.5);
  EXPECT_TRUE(std::isnan(first_error_cm(unreachable_at_once())));
  EXPECT_TRUE(std::isnan(first_error_cm(ScenarioResult{})));
}

TEST(PaperClaims, UpdatingHoldsBelowAFifthOfTheErrorWithoutUpdatesAndFailsAbove) {
  const TargetGridResults without = grid_of(reached({20.0}));
  TargetGridResults with = grid_of(reached({2.0}));
  // A cell that did not complete its first movement counts on neither side.
  with[2][2] = unreachable_at_once();
  TargetGridResults without_odd = without;
  without_odd[2][2] = reached({1000.0});
  const UpdatingClaim holds = judge_updating(with, without_odd);
  EXPECT_TRUE(holds.holds);
  EXPECT_DOUBLE_EQ(holds.mean_with_cm, 2.0);
  EXPECT_DOUBLE_EQ(holds.mean_without_cm, 20.0);
  EXPECT_DOUBLE_EQ(holds.ratio, 0.1);

  const UpdatingClaim fails = judge_updating(grid_of(reached({5.0})), without);
  EXPECT_FALSE(fails.holds);
  EXPECT_DOUBLE_EQ(fails.ratio, 0.25);
}

TEST(PaperClaims, TimingHoldsOnlyWhenTheEarlyUpdatesBeatBothLateSchedules) {
  std::array<ScenarioResult, kTimingCases> timing;
  timing[kOneAt80] = reached({100.0});
  timing[kEveryFrom80] = reached({40.0});
  timing[kEveryFrom60] = reached({20.0});
  const TimingClaim holds = judge_timing(timing);
  EXPECT_TRUE(holds.holds);
  EXPECT_DOUBLE_EQ(holds.single_cm, 100.0);
  EXPECT_DOUBLE_EQ(holds.from_80_cm, 40.0);
  EXPECT_DOUBLE_EQ(holds.from_60_cm, 20.0);

  timing[kEveryFrom60] = reached({50.0});  // worse than every 2.5 % from 80 %
  EXPECT_FALSE(judge_timing(timing).holds);
  timing[kEveryFrom60] = reached({120.0});  // worse than one update
  EXPECT_FALSE(judge_timing(timing).holds);
}

TEST(PaperClaims, TheErrorMustFallStrictlyWithEveryHeavierBase) {
  EXPECT_TRUE(error_falls_with_mass_ratio({20.0, 10.0, 5.0, 2.0, 1.0, 0.5}));
  EXPECT_FALSE(error_falls_with_mass_ratio({20.0, 10.0, 12.0, 2.0, 1.0, 0.5}));
  EXPECT_FALSE(error_falls_with_mass_ratio({20.0, 10.0, 5.0, 5.0, 1.0, 0.5}));
}

TEST(PaperClaims, ServoingHoldsWhenEveryReachableRunReachedAndFailsOtherwise) {
  TargetGridResults one = grid_of(reached({3.0, 0.5}));
  TargetGridResults two = grid_of(reached({30.0, 2.0, 0.5}));
  two[0][0] = unreachable_at_once();                      // not reachable: not counted
  two[0][1] = run(Termination::JointLimit, {30.0, 2.0});  // nor this
  const ServoingClaim holds = judge_servoing(one, two);
  EXPECT_TRUE(holds.holds);
  EXPECT_EQ(holds.reachable, 48);
  EXPECT_EQ(holds.reached, 48);
  EXPECT_EQ(holds.numerical, 0);

  two[4][4] = run(Termination::MaxServos, {30.0, 20.0, 10.0, 5.0, 3.0, 2.0});
  one[2][2] = run(Termination::NumericalFailure, {3.0, kNaN});
  const ServoingClaim fails = judge_servoing(one, two);
  EXPECT_FALSE(fails.holds);
  EXPECT_EQ(fails.reachable, 48);
  EXPECT_EQ(fails.reached, 46);
  EXPECT_EQ(fails.numerical, 1);
}

TEST(PaperClaims, EocDoesBetterByReachingByFewerServosOrByEndingCloser) {
  // Reaches where off does not.
  EXPECT_TRUE(eoc_does_better(run(Termination::MaxServos, {47.0, 4.0}), reached({47.0, 0.3})));
  // Ends the same way with fewer servos.
  EXPECT_TRUE(eoc_does_better(reached({47.0, 4.0, 0.3}), reached({47.0, 0.3})));
  // Ends closer with as many servos.
  EXPECT_TRUE(eoc_does_better(run(Termination::MaxServos, {47.0, 4.0}),
                              run(Termination::MaxServos, {47.0, 2.0})));
  // Worse: more servos, or the same run.
  EXPECT_FALSE(eoc_does_better(reached({47.0, 0.3}), reached({47.0, 4.0, 0.3})));
  EXPECT_FALSE(eoc_does_better(reached({47.0, 0.3}), reached({47.0, 0.3})));

  std::array<std::array<ScenarioResult, kEocCases>, 2> table;
  for (auto& target : table) {
    target[kEocOff] = reached({47.0, 4.0, 0.3});
    target[kEocEveryServo] = reached({47.0, 0.3});
  }
  const EocClaim holds = judge_eoc(table);
  EXPECT_TRUE(holds.holds);
  EXPECT_EQ(holds.better, 2);
  table[1][kEocEveryServo] = table[1][kEocOff];
  const EocClaim fails = judge_eoc(table);
  EXPECT_FALSE(fails.holds);
  EXPECT_EQ(fails.better, 1);
}

TEST(PaperClaims, UnreachableHoldsWhenEveryUnreachableRunEndedAtItsLastMovement) {
  const TargetGridResults one = grid_of(reached({0.5}));
  TargetGridResults two = grid_of(reached({0.5}));
  two[0][0] = unreachable_at_once();
  two[0][1] = run(Termination::Unreachable, {52.0, kNaN});  // found in the first servo
  const UnreachableClaim holds = judge_unreachable(one, two);
  EXPECT_TRUE(holds.holds);
  EXPECT_EQ(holds.unreachable, 2);
  EXPECT_EQ(holds.stopped, 2);

  two[0][1].termination_movement = 0;  // ended in movement 0, yet a servo followed
  const UnreachableClaim fails = judge_unreachable(one, two);
  EXPECT_FALSE(fails.holds);
  EXPECT_EQ(fails.unreachable, 2);
  EXPECT_EQ(fails.stopped, 1);
}

TEST(PaperClaims, Fig13HoldsOnAFlatThenRisingSeriesAndFailsWhenEitherIsMissing) {
  const Fig13Claim holds = judge_fig13(fig13_shape());
  EXPECT_TRUE(holds.flat);
  EXPECT_TRUE(holds.rising);
  EXPECT_TRUE(holds.holds);
  EXPECT_DOUBLE_EQ(holds.low_cm, 10.0);
  EXPECT_DOUBLE_EQ(holds.high_cm, 11.0);
  EXPECT_DOUBLE_EQ(holds.at_90_cm, 40.0);
  EXPECT_EQ(holds.best_start_percent, 20);

  Fig13Series steep = fig13_shape();
  steep[8] = 16.0;  // 60 %: 1.6 times the 20 % error, not flat
  const Fig13Claim not_flat = judge_fig13(steep);
  EXPECT_FALSE(not_flat.flat);
  EXPECT_FALSE(not_flat.holds);

  Fig13Series level = fig13_shape();
  level[14] = 20.0;  // 90 %: less than twice the 60 % error
  const Fig13Claim not_rising = judge_fig13(level);
  EXPECT_TRUE(not_rising.flat);
  EXPECT_FALSE(not_rising.rising);
  EXPECT_FALSE(not_rising.holds);
}

TEST(PaperClaims, TheBestStartIsTheLowestFiniteError) {
  Fig13Series s = fig13_shape();
  s[0] = kNaN;
  s[5] = 9.0;
  EXPECT_EQ(best_start_percent(s), fig13_start_percent(5));
  s.fill(kNaN);
  EXPECT_EQ(best_start_percent(s), 20);
}

TEST(PaperClaims, TheReportSaysAgreesForEveryClaimTheResultsBearOut) {
  const std::string md = reproduction_markdown(agreeing_results(), 327);
  EXPECT_TRUE(contains(md, " 327 scenarios.\n"));
  for (int n = 1; n <= 7; ++n) {
    SCOPED_TRACE(n);
    const std::string line = claim_line(md, n);
    ASSERT_FALSE(line.empty());
    EXPECT_TRUE(contains(line, "**agrees**")) << line;
  }
  EXPECT_TRUE(contains(claim_line(md, 1), "ratio 0.10"));
  EXPECT_TRUE(contains(claim_line(md, 4), "49 of the 49 runs"));
  EXPECT_TRUE(contains(claim_line(md, 6), "1 runs left the workspace"));
}

TEST(PaperClaims, TheReportSaysDoesNotAgreeForAClaimTheResultsContradict) {
  // Claim by claim: break one, and that line alone turns.
  const auto breaks = std::vector<void (*)(ReproductionResults&)>{
      [](ReproductionResults& r) { r.table_ii = grid_of(reached({10.0})); },
      [](ReproductionResults& r) { r.timing[kEveryFrom60] = reached({150.0}); },
      [](ReproductionResults& r) { r.mean_first_error_cm[4] = 3.0; },
      [](ReproductionResults& r) {
        r.table_i[1][1] = run(Termination::MaxServos, {5.0, 4.0, 3.0, 2.0, 2.0, 2.0});
      },
      [](ReproductionResults& r) { r.table_iii[0][kEocEveryServo] = r.table_iii[0][kEocOff]; },
      [](ReproductionResults& r) { r.table_ii[0][0].termination_movement = -1; },
      [](ReproductionResults& r) { r.fig13_cm[1][0][14] = 10.0; },
  };
  for (std::size_t broken = 0; broken < breaks.size(); ++broken) {
    SCOPED_TRACE(broken + 1);
    ReproductionResults results = agreeing_results();
    breaks[broken](results);
    const std::string md = reproduction_markdown(results, 327);
    for (int n = 1; n <= 7; ++n) {
      const std::string line = claim_line(md, n);
      const bool should_agree = n != static_cast<int>(broken) + 1;
      EXPECT_TRUE(contains(line, should_agree ? "**agrees**" : "**does not agree**"))
          << "claim " << n << ": " << line;
    }
  }
}

}  // namespace
}  // namespace floatarm::study
