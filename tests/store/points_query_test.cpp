// Filters and pages of sweep points, against a brute-force filter of the same rows.
#include <gtest/gtest.h>

#include <cmath>

#include "store_contract.hpp"

namespace floatarm::server::store {
namespace {

using testing::grid_points;
using testing::TempFolder;

bool matches(const PointRow& row, const NewPoint& point, const PointFilter& filter) {
  if (filter.state && row.state != *filter.state) return false;
  if (filter.mass_ratio &&
      std::abs(point.mass_ratio - *filter.mass_ratio) > 1e-9 * std::abs(*filter.mass_ratio)) {
    return false;
  }
  if (filter.target_x_m && std::abs(point.target_x_m - *filter.target_x_m) > 1e-9) return false;
  if (filter.target_y_m && std::abs(point.target_y_m - *filter.target_y_m) > 1e-9) return false;
  if (filter.schedule_index && point.schedule_index != *filter.schedule_index) return false;
  return true;
}

class StorePointQueries : public testing::StoreContract {
 protected:
  static constexpr std::uint64_t kPoints = 360;

  void SetUp() override {
    testing::StoreContract::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    store_ = &store();
    points_ = grid_points(kPoints);
    sweep_ = store_->insert_sweep("{}", points_);
    // A mix of states: every 3rd point succeeded, every 7th failed, a few running.
    std::vector<PointOutcome> outcomes;
    for (std::uint64_t i = 0; i < 200; ++i) {
      ASSERT_TRUE(store_->claim_point(sweep_, "w"));
      if (i % 7 == 0)
        outcomes.push_back(testing::failed_outcome(i));
      else if (i % 3 != 2)
        outcomes.push_back(testing::succeeded_outcome(i, 0.01));
    }
    store_->finish_points(sweep_, "w", outcomes);
    all_ = store_->points(sweep_, PointFilter{}, Page{1000, 0}).items;
    ASSERT_EQ(all_.size(), kPoints);
  }

  // Checks every page of `filter` against the brute-force answer.
  void check(const PointFilter& filter, std::uint64_t page_size) {
    std::vector<std::uint64_t> expected;
    for (std::size_t i = 0; i < all_.size(); ++i) {
      if (matches(all_[i], points_[i], filter)) expected.push_back(all_[i].index);
    }
    std::vector<std::uint64_t> got;
    for (std::uint64_t offset = 0;; offset += page_size) {
      const auto page = store_->points(sweep_, filter, Page{page_size, offset});
      ASSERT_EQ(page.total, expected.size());
      ASSERT_LE(page.items.size(), page_size);
      for (const auto& row : page.items) got.push_back(row.index);
      if (page.items.size() < page_size) break;
    }
    EXPECT_EQ(got, expected);
  }

  Store* store_ = nullptr;
  std::vector<NewPoint> points_;
  std::vector<PointRow> all_;
  std::int64_t sweep_ = 0;
};

class StorePointQueriesOneMassRatio : public testing::StoreContract {};

TEST_P(StorePointQueries, EveryFilterCombinationMatchesBruteForce) {
  const std::optional<State> states[] = {std::nullopt, State::Succeeded, State::Failed,
                                         State::Queued, State::Running};
  const std::optional<double> mass_ratios[] = {std::nullopt, 1.5, 3.0, 7.0};
  const std::optional<double> xs[] = {std::nullopt, 0.2, 0.3 + 1e-12};
  const std::optional<double> ys[] = {std::nullopt, -0.1};
  const std::optional<int> schedules[] = {std::nullopt, -1, 1};
  int combinations = 0;
  for (const auto& state : states) {
    for (const auto& mass_ratio : mass_ratios) {
      for (const auto& x : xs) {
        for (const auto& y : ys) {
          for (const auto& schedule : schedules) {
            PointFilter filter{state, mass_ratio, x, y, schedule};
            SCOPED_TRACE(::testing::Message() << "combination " << combinations);
            check(filter, 17);
            ++combinations;
          }
        }
      }
    }
  }
  EXPECT_EQ(combinations, 5 * 4 * 3 * 2 * 3);
}

TEST_P(StorePointQueries, PagesPastTheEndAreEmptyWithTheTotal) {
  const auto page = store_->points(sweep_, PointFilter{}, Page{50, 1000});
  EXPECT_TRUE(page.items.empty());
  EXPECT_EQ(page.total, kPoints);
  const auto unknown = store_->points(sweep_ + 1, PointFilter{}, Page{50, 0});
  EXPECT_TRUE(unknown.items.empty());
  EXPECT_EQ(unknown.total, 0u);
}

TEST_P(StorePointQueries, RowsCarryTheirPointAndTarget) {
  const auto page = store_->points(sweep_, PointFilter{}, Page{kPoints, 0});
  for (std::size_t i = 0; i < points_.size(); ++i) {
    EXPECT_EQ(page.items[i].index, points_[i].index);
    EXPECT_EQ(page.items[i].sweep_id, sweep_);
    EXPECT_EQ(page.items[i].point.target_x_m, points_[i].target_x_m);
    EXPECT_EQ(page.items[i].point.target_y_m, points_[i].target_y_m);
    EXPECT_EQ(page.items[i].point.target_z_m, points_[i].target_z_m);
  }
}

TEST_P(StorePointQueriesOneMassRatio, AFilterMatchingEveryPointGivesTheStateAlone) {
  Store& store = this->store();
  auto points = grid_points(50);
  for (auto& point : points) point.mass_ratio = 3.0;
  const auto sweep = store.insert_sweep("{}", points);
  std::vector<PointOutcome> outcomes;
  for (std::uint64_t i = 0; i < 30; ++i) {
    ASSERT_TRUE(store.claim_point(sweep, "w"));
    outcomes.push_back(i % 4 == 0 ? testing::failed_outcome(i)
                                  : testing::succeeded_outcome(i, 0.1));
  }
  store.finish_points(sweep, "w", outcomes);
  PointFilter state_only;
  state_only.state = State::Succeeded;
  PointFilter with_ratio = state_only;
  with_ratio.mass_ratio = 3.0;
  const auto expected = store.points(sweep, state_only, Page{10, 5});
  const auto got = store.points(sweep, with_ratio, Page{10, 5});
  EXPECT_EQ(got.total, 22u);
  EXPECT_EQ(got.total, expected.total);
  ASSERT_EQ(got.items.size(), expected.items.size());
  for (std::size_t i = 0; i < got.items.size(); ++i)
    EXPECT_EQ(got.items[i].index, expected.items[i].index);
  with_ratio.mass_ratio = 4.0;
  const auto none = store.points(sweep, with_ratio, Page{10, 0});
  EXPECT_EQ(none.total, 0u);
  EXPECT_TRUE(none.items.empty());
}

FLOATARM_STORE_BACKENDS(StorePointQueries);
FLOATARM_STORE_BACKENDS(StorePointQueriesOneMassRatio);

}  // namespace
}  // namespace floatarm::server::store
