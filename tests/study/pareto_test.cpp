// Non-dominated sets and hypervolume (study/pareto.hpp) against fronts
// worked out by hand, and against a Monte Carlo estimate of the same volume.

#include "floatarm/study/pareto.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace floatarm::study {
namespace {

TEST(Pareto, DominanceNeedsNoWorseEverywhereAndBetterSomewhere) {
  EXPECT_TRUE(dominates({1, 2}, {1, 3}));
  EXPECT_TRUE(dominates({0, 0, 0}, {1, 1, 1}));
  EXPECT_FALSE(dominates({1, 2}, {1, 2})) << "equal points do not dominate each other";
  EXPECT_FALSE(dominates({1, 3}, {2, 2}));
  EXPECT_FALSE(dominates({2, 2}, {1, 3}));
}

TEST(Pareto, TheNonDominatedSetKeepsTheFrontInOrderAndOneOfEqualPoints) {
  const std::vector<ObjectiveVector> points = {
      {3, 1}, {2, 2}, {2.5, 2.5}, {1, 3}, {2, 2}, {NAN, 0}, {4, 4}, {0.5, 5}};
  // (2.5, 2.5) and (4, 4) are dominated by (2, 2); the second (2, 2) equals
  // the first; the NaN point is no evaluation's value.
  EXPECT_EQ(non_dominated(points), (std::vector<std::size_t>{0, 1, 3, 7}));
  EXPECT_TRUE(non_dominated({}).empty());
  EXPECT_THROW(non_dominated({{1, 2}, {1, 2, 3}}), std::invalid_argument);
}

TEST(Pareto, TwoObjectiveHypervolumeIsTheAreaWorkedOutByHand) {
  // Slabs in the second objective: [1,2) width 1, [2,3) width 2, [3,4) width 3.
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {2, 2}, {3, 1}}, {4, 4}), 6.0);
  // One point: its box.
  EXPECT_DOUBLE_EQ(hypervolume({{1, 2}}, {4, 4}), 6.0);
  EXPECT_DOUBLE_EQ(hypervolume({}, {4, 4}), 0.0);
}

TEST(Pareto, ThreeObjectiveHypervolumeIsTheVolumeWorkedOutByHand) {
  EXPECT_DOUBLE_EQ(hypervolume({{1, 1, 1}}, {2, 3, 4}), 6.0);
  // Two boxes of volume 2 overlapping in [0,1]x[1,2]x[1,2] (volume 1).
  EXPECT_DOUBLE_EQ(hypervolume({{0, 0, 1}, {0, 1, 0}}, {1, 2, 2}), 3.0);
  // Three unit corners of a 2-cube: 3 x 4 minus the pairwise overlaps (3 x 2) plus the triple (1).
  EXPECT_DOUBLE_EQ(hypervolume({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {2, 2, 2}), 12.0 - 6.0 + 1.0);
}

TEST(Pareto, DominatedAndOutsidePointsAddNothing) {
  const std::vector<ObjectiveVector> front = {{1, 3}, {2, 2}, {3, 1}};
  std::vector<ObjectiveVector> more = front;
  more.push_back({3, 3});    // dominated
  more.push_back({5, 0.5});  // beyond the reference in the first objective
  more.push_back({2, 2});    // again
  more.push_back({NAN, 0});
  EXPECT_DOUBLE_EQ(hypervolume(more, {4, 4}), hypervolume(front, {4, 4}));
  EXPECT_DOUBLE_EQ(hypervolume({{4, 1}}, {4, 4}), 0.0) << "on the reference's face: no volume";
}

TEST(Pareto, HypervolumeAgreesWithAMonteCarloEstimate) {
  // A random front in four objectives, and the fraction of uniform samples
  // of the reference box that some front point dominates.
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ObjectiveVector> points;
  for (int i = 0; i < 25; ++i) {
    ObjectiveVector p(4);
    double norm = 0.0;
    for (double& v : p) {
      v = unit(random);
      norm += v * v;
    }
    for (double& v : p) v /= std::sqrt(norm);  // on the unit sphere: mutually non-dominated, mostly
    points.push_back(p);
  }
  const ObjectiveVector reference = {1.1, 1.1, 1.1, 1.1};
  const double exact = hypervolume(points, reference);

  constexpr int kSamples = 400000;
  int dominated = 0;
  for (int s = 0; s < kSamples; ++s) {
    ObjectiveVector x(4);
    for (std::size_t k = 0; k < 4; ++k) x[k] = unit(random) * reference[k];
    for (const ObjectiveVector& p : points) {
      if (p[0] <= x[0] && p[1] <= x[1] && p[2] <= x[2] && p[3] <= x[3]) {
        ++dominated;
        break;
      }
    }
  }
  const double box = std::pow(1.1, 4);
  const double fraction = static_cast<double>(dominated) / kSamples;
  const double estimate = fraction * box;
  const double sigma = box * std::sqrt(fraction * (1.0 - fraction) / kSamples);
  EXPECT_GT(exact, 0.0);
  EXPECT_NEAR(exact, estimate, 4.0 * sigma) << "exact " << exact << ", Monte Carlo " << estimate;
}

TEST(Pareto, BadReferencesAndSizesAreRefused) {
  EXPECT_THROW(hypervolume({{1, 2}}, {}), std::invalid_argument);
  EXPECT_THROW(hypervolume({{1, 2}}, {INFINITY, 3}), std::invalid_argument);
  EXPECT_THROW(hypervolume({{1, 2, 3}}, {4, 4}), std::invalid_argument);
}

}  // namespace
}  // namespace floatarm::study
