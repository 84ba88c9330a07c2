// Changes with paired bootstrap intervals (change_estimate.hpp): exact cases,
// the verdict's rule, grouping by mass ratio, and the interval's coverage of
// a known true difference over repeated synthetic experiments.

#include "floatarm/study/change_estimate.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

namespace floatarm::study {
namespace {

TEST(ChangeEstimate, TheSameErrorsShowNoDifference) {
  const std::vector<double> e = {0.1, 0.2, 0.05, 0.3, 0.1, 0.2, 0.05, 0.3, 0.1, 0.2};
  const ChangeEstimate c = estimate_change(e, e, Statistic::Mean, 1);
  EXPECT_EQ(c.difference, 0.0);
  EXPECT_EQ(c.low, 0.0);
  EXPECT_EQ(c.high, 0.0);
  EXPECT_EQ(c.verdict, ChangeVerdict::NoDifferenceShown);
  EXPECT_EQ(c.scenarios, 10u);
}

// Under ten scenarios no verdict is given, however certain the interval looks.
TEST(ChangeEstimate, TooFewScenariosGetNoVerdict) {
  const ChangeEstimate c = estimate_change({0.3}, {0.1}, Statistic::Mean, 1);
  EXPECT_NEAR(c.difference, -0.2, 1e-15);
  EXPECT_EQ(c.verdict, ChangeVerdict::TooFewScenarios);
  EXPECT_STREQ(to_string(c.verdict), "too few scenarios");
}

// A shift shared by every scenario is all the paired bootstrap sees: its
// interval is that shift, whatever the spread between scenarios.
TEST(ChangeEstimate, AUniformShiftIsCertain) {
  const std::vector<double> paper = {0.1, 0.5, 0.05, 0.3, 0.9, 0.2, 0.4, 0.6, 0.7, 0.8};
  std::vector<double> better = paper, worse = paper;
  for (double& v : better) v -= 0.01;
  for (double& v : worse) v += 0.02;
  const ChangeEstimate b = estimate_change(paper, better, Statistic::Mean, 3);
  EXPECT_NEAR(b.difference, -0.01, 1e-15);
  EXPECT_NEAR(b.low, -0.01, 1e-15);
  EXPECT_NEAR(b.high, -0.01, 1e-15);
  EXPECT_EQ(b.verdict, ChangeVerdict::Better);
  const ChangeEstimate w = estimate_change(paper, worse, Statistic::Max, 3);
  EXPECT_NEAR(w.difference, 0.02, 1e-15);
  EXPECT_EQ(w.verdict, ChangeVerdict::Worse);
}

// n = 40 scenarios, per-scenario differences N(δ, 0.01²) around a true mean
// δ = −0.002: the 95 % interval covers δ in about 95 % of 200 experiments.
TEST(ChangeEstimate, TheIntervalCoversTheTrueDifference) {
  std::mt19937_64 generator(11);
  std::normal_distribution<double> spread(0.0, 0.05), noise(-0.002, 0.01);
  int covered = 0, better = 0;
  const int experiments = 200;
  for (int k = 0; k < experiments; ++k) {
    std::vector<double> paper, fitted;
    for (int i = 0; i < 40; ++i) {
      paper.push_back(0.2 + spread(generator));
      fitted.push_back(paper.back() + noise(generator));
    }
    const ChangeEstimate c = estimate_change(paper, fitted, Statistic::Mean, static_cast<std::uint64_t>(k), 500);
    if (c.low <= -0.002 && -0.002 <= c.high) ++covered;
    if (c.verdict == ChangeVerdict::Better) ++better;
  }
  const double coverage = static_cast<double>(covered) / experiments;
  EXPECT_GT(coverage, 0.90);
  EXPECT_LT(coverage, 0.99);
  // δ is 1.26 standard errors (0.01/√40) from zero: "better" is claimed only sometimes.
  EXPECT_GT(better, 0);
  EXPECT_LT(better, experiments / 2);
}

TEST(ChangeEstimate, EachMassRatioGetsItsOwnInterval) {
  // Better by 5 cm at R_M = 3, worse by 5 cm at R_M = 25, ten scenarios each.
  std::vector<double> paper, fitted, mass_ratios;
  for (int i = 0; i < 20; ++i) {
    paper.push_back(0.1 + 0.01 * i);
    fitted.push_back(paper.back() + (i < 10 ? -0.05 : 0.05));
    mass_ratios.push_back(i < 10 ? 3.0 : 25.0);
  }
  const std::vector<ChangeEstimate> c = estimate_changes(
      paper, fitted, mass_ratios, mass_ratio_groups(mass_ratios, false), Statistic::Mean, 1);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_FALSE(c[0].mass_ratio.has_value());
  EXPECT_NEAR(c[0].difference, 0.0, 1e-15);
  EXPECT_EQ(c[1].mass_ratio, 3.0);
  EXPECT_EQ(c[1].verdict, ChangeVerdict::Better);
  EXPECT_EQ(c[2].mass_ratio, 25.0);
  EXPECT_EQ(c[2].verdict, ChangeVerdict::Worse);
  const std::vector<double> one(20, 3.0);
  EXPECT_EQ(estimate_changes(paper, fitted, one, mass_ratio_groups(one, false), Statistic::Mean, 1).size(), 1u);
}

TEST(ChangeEstimate, UnpairedErrorsAreRefused) {
  EXPECT_THROW(estimate_change({0.1}, {0.1, 0.2}, Statistic::Mean, 1), std::invalid_argument);
  EXPECT_THROW(estimate_change({}, {}, Statistic::Mean, 1), std::invalid_argument);
}

}  // namespace
}  // namespace floatarm::study
