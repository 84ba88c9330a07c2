// Leave-one-mass-ratio-out over a study's evaluations (cross_validation.hpp),
// on records written by hand: which evaluation each fold chooses, and the
// errors it reports.

#include "floatarm/study/cross_validation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "floatarm/study/metrics.hpp"

namespace floatarm::study {
namespace {

// Components with a mean first-movement error per mass ratio (R_M = 3, 25, 100).
ObjectiveComponents with_errors(double e3, double e25, double e100) {
  ObjectiveComponents c;
  for (const auto& [m, e] : {std::pair{3.0, e3}, std::pair{25.0, e25}, std::pair{100.0, e100}}) {
    MassRatioMetrics g;
    g.mass_ratio = m;
    g.points = 25;
    g.metrics.assign(kMetricTable.size(), 0.0);
    g.metrics[static_cast<std::size_t>(Metric::FirstErrorMean)] = e;
    c.by_mass_ratio.push_back(g);
  }
  return c;
}

EvaluationRecord record(std::uint64_t index, ObjectiveComponents c, bool feasible = true) {
  EvaluationRecord r;
  r.index = index;
  r.components = std::move(c);
  r.feasible = feasible;
  return r;
}

TEST(CrossValidation, EachFoldChoosesWithoutItsMassRatio) {
  const ObjectiveComponents paper = with_errors(0.10, 0.10, 0.10);
  // 1 is best overall only thanks to R_M = 3; 2 is best without R_M = 3.
  const std::vector<EvaluationRecord> records = {
      record(0, paper), record(1, with_errors(0.01, 0.09, 0.09)), record(2, with_errors(0.20, 0.06, 0.06)),
      record(3, with_errors(0.0, 0.0, 0.0), /*feasible=*/false)};  // never chosen
  const std::vector<HeldOutMassRatio> folds = leave_one_mass_ratio_out(records, paper, records[1]);
  ASSERT_EQ(folds.size(), 3u);
  EXPECT_EQ(folds[0].mass_ratio, 3.0);
  ASSERT_TRUE(folds[0].chosen_index.has_value());
  EXPECT_EQ(*folds[0].chosen_index, 2u);
  EXPECT_DOUBLE_EQ(folds[0].chosen_error_m, 0.20);  // worse than the paper's at the held-out mass ratio
  EXPECT_DOUBLE_EQ(folds[0].paper_error_m, 0.10);
  EXPECT_DOUBLE_EQ(folds[0].best_error_m, 0.01);
  // Without R_M = 25: (0.01 + 0.09)/2 = 0.05 for 1 against (0.20 + 0.06)/2 = 0.13 for 2.
  EXPECT_EQ(*folds[1].chosen_index, 1u);
  EXPECT_DOUBLE_EQ(folds[1].chosen_error_m, 0.09);
  EXPECT_EQ(folds[1].points, 25u);
}

TEST(CrossValidation, OneMassRatioHasNoFolds) {
  ObjectiveComponents one;
  EXPECT_TRUE(leave_one_mass_ratio_out({record(0, one)}, one, record(0, one)).empty());
}

}  // namespace
}  // namespace floatarm::study
