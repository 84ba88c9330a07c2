// Mass-ratio groups: one per R_M of a grid's axis, bands of random ones.

#include "floatarm/study/mass_ratio_groups.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "floatarm/study/change_estimate.hpp"

namespace floatarm::study {
namespace {

TEST(MassRatioGroups, AGridsValuesAreOneGroupEach) {
  const std::vector<MassRatioGroup> groups = mass_ratio_groups({25, 3, 3, 100, 25, 3}, false);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].mass_ratio, 3);
  EXPECT_EQ(groups[1].mass_ratio, 25);
  EXPECT_EQ(groups[2].mass_ratio, 100);
  for (const MassRatioGroup& g : groups) {
    EXPECT_EQ(g.low, g.mass_ratio);
    EXPECT_EQ(g.high, g.mass_ratio);
  }
  EXPECT_EQ(group_of(groups, 25), 1u);
  EXPECT_EQ(group_of(groups, 24), 3u) << "no group";
  EXPECT_TRUE(mass_ratio_groups({}, false).empty());
  // Drawn at random but as few as the bands: one group each still.
  EXPECT_EQ(mass_ratio_groups({3, 4, 5}, true).size(), 3u);
}

// 203 mass ratios drawn at random: five bands that cover every value once, in
// order, of nearly equal counts, each labelled by its median. The same values
// from a grid's axis are a group each.
TEST(MassRatioGroups, RandomMassRatiosFallIntoBandsOfEqualCount) {
  std::vector<double> values;
  for (int i = 0; i < 203; ++i) values.push_back(1.0 + std::fmod(i * 37.77, 99.0));
  const std::vector<MassRatioGroup> bands = mass_ratio_groups(values, true);
  ASSERT_EQ(bands.size(), kMassRatioBands);
  std::vector<std::size_t> counts(bands.size(), 0);
  for (double v : values) {
    const std::size_t g = group_of(bands, v);
    ASSERT_LT(g, bands.size()) << v;
    ++counts[g];
  }
  for (std::size_t g = 0; g < bands.size(); ++g) {
    EXPECT_GE(counts[g], 40u);
    EXPECT_LE(counts[g], 41u);
    EXPECT_LE(bands[g].low, bands[g].mass_ratio);
    EXPECT_LE(bands[g].mass_ratio, bands[g].high);
    if (g > 0) {
      EXPECT_LT(bands[g - 1].high, bands[g].low);
    }
  }
  EXPECT_EQ(bands.front().low, *std::min_element(values.begin(), values.end()));
  EXPECT_EQ(bands.back().high, *std::max_element(values.begin(), values.end()));
  EXPECT_EQ(mass_ratio_groups(values, false).size(), 203u);
}

TEST(MassRatioGroups, EqualValuesAreNeverSplitAcrossBands) {
  std::vector<double> values;
  for (int i = 0; i < 20; ++i) values.push_back(i);  // 20 distinct
  for (int i = 0; i < 60; ++i) values.push_back(5.0);  // and many repeats of one
  const std::vector<MassRatioGroup> bands = mass_ratio_groups(values, true);
  std::size_t holding = 0;
  for (const MassRatioGroup& b : bands) holding += b.low <= 5.0 && 5.0 <= b.high ? 1 : 0;
  EXPECT_EQ(holding, 1u);
}

// The changes of a random validation: the whole grid and five bands, each
// with enough scenarios for a verdict, not 200 groups of one.
TEST(MassRatioGroups, ChangesOverRandomMassRatiosAreGivenPerBand) {
  std::vector<double> paper, fitted, mass_ratios;
  for (int i = 0; i < 200; ++i) {
    mass_ratios.push_back(3.0 * std::pow(100.0 / 3.0, (i * 0.618034) - std::floor(i * 0.618034)));
    paper.push_back(0.10 + 0.001 * (i % 7));
    fitted.push_back(paper.back() - 0.02);
  }
  const std::vector<ChangeEstimate> changes =
      estimate_changes(paper, fitted, mass_ratios, mass_ratio_groups(mass_ratios, true), Statistic::Mean, 1);
  ASSERT_EQ(changes.size(), 1 + kMassRatioBands);
  EXPECT_FALSE(changes[0].mass_ratio);
  for (std::size_t i = 1; i < changes.size(); ++i) {
    ASSERT_TRUE(changes[i].mass_ratio);
    EXPECT_LT(changes[i].mass_ratio_low, changes[i].mass_ratio_high);
    EXPECT_EQ(changes[i].scenarios, 40u);
    EXPECT_EQ(changes[i].verdict, ChangeVerdict::Better);
  }
}

}  // namespace
}  // namespace floatarm::study
