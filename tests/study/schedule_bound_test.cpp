// The bound on any schedule (issue 14 §6): free update instants per scenario,
// the regret of coefficient sets against them, and the family fitted to one
// scenario. Checked by invariants and by re-running what the bound reports
// through core::run_scenario directly, never by its own numbers.

#include "floatarm/study/schedule_bound.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/study/sweep_grid.hpp"
#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

using testing::field_of;

// Two mass ratios, two targets, 5 s first movements.
ScheduleBoundSpec small_spec() {
  ScheduleBoundSpec spec;
  spec.grid = testing::tiny_sweep();
  spec.grid.axes.mass_ratios = ValueList{3.0, 25.0};
  spec.num_updates = {1, 3};
  core::HeuristicCoefficients late;
  late.a0 = 80.0;
  late.a1 = 10.0;
  spec.compare = {{"paper", {}}, {"late", late}};
  spec.maxeval = 15;
  spec.family_maxeval = 20;
  return spec;
}

core::ScenarioResult first_movement(const core::ScenarioSpec& base, core::UpdateSchedule schedule) {
  core::ScenarioSpec spec = base;
  spec.servoing.max_servos = 0;
  spec.schedule = std::move(schedule);
  return core::run_scenario(spec);
}

// The heuristic's performed instants given back as an explicit schedule are
// the same run: the bound's searches start from the compared sets exactly.
TEST(ScheduleBound, TheHeuristicsOwnInstantsGivenExplicitlyAreTheSameRun) {
  const SweepGrid grid(small_spec().grid);
  for (std::uint64_t i = 0; i < grid.size(); ++i) {
    const core::ScenarioSpec scenario = grid.scenario(i);
    const core::ScenarioResult heuristic = first_movement(scenario, core::HeuristicUpdates{});
    const core::MovementResult& m = heuristic.movements.front();
    ASSERT_GT(m.update_times_s.size(), 1u);
    std::vector<double> percent;
    for (double t : m.update_times_s) percent.push_back(100.0 * (t - m.start_time_s) / m.duration_s);
    const core::ScenarioResult explicit_run = first_movement(scenario, core::ExplicitUpdates{percent});
    EXPECT_EQ(explicit_run.movements.front().update_times_s, m.update_times_s);
    EXPECT_EQ(explicit_run.movements.front().error_m, m.error_m) << "point " << i;
  }
}

TEST(ScheduleBound, BestsRegretsAndTheFamilyHoldTheirInvariantsAndReproduce) {
  const ScheduleBoundSpec spec = small_spec();
  std::vector<std::uint64_t> progress;
  ScheduleBoundOptions options;
  options.threads = 2;
  options.progress = [&](std::uint64_t done, std::uint64_t) { progress.push_back(done); };
  const ScheduleBoundResult result = schedule_bound(spec, options);
  ASSERT_FALSE(result.cancelled);
  ASSERT_EQ(result.scenarios.size(), 4u);
  EXPECT_EQ(progress.back(), 4u);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_LE(result.runs, schedule_bound_cost(spec)) << "the cost shown before is an upper bound";

  const SweepGrid grid(spec.grid);
  for (const ScenarioBound& s : result.scenarios) {
    SCOPED_TRACE("point " + std::to_string(s.index));
    ASSERT_TRUE(s.error.empty()) << s.error;
    const core::ScenarioSpec scenario = grid.scenario(s.index);
    EXPECT_EQ(s.no_update_error_m, first_movement(scenario, core::NoUpdates{}).movements.front().error_m);
    // Ascending n, non-increasing best (at most n updates), each best reproduced.
    ASSERT_GE(s.best.size(), 2u);
    double previous = s.no_update_error_m;
    int previous_n = 0;
    for (const InstantsBest& b : s.best) {
      EXPECT_GT(b.num_updates, previous_n);
      EXPECT_LE(b.error_m, previous);
      EXPECT_LE(b.performed_updates, b.num_updates);
      EXPECT_EQ(static_cast<int>(b.at_percent.size()), b.performed_updates);
      if (b.performed_updates > 0) {
        const core::ScenarioResult again = first_movement(scenario, core::ExplicitUpdates{b.at_percent});
        EXPECT_EQ(again.movements.front().error_m, b.error_m) << "n = " << b.num_updates;
      }
      previous = b.error_m;
      previous_n = b.num_updates;
    }
    // The free instants do better than no update and than the worse set.
    EXPECT_LT(s.best.back().error_m, s.no_update_error_m);
    ASSERT_EQ(s.compared.size(), 2u);
    for (std::size_t c = 0; c < s.compared.size(); ++c) {
      const ComparedAtScenario& at = s.compared[c];
      core::HeuristicUpdates h;
      h.coefficients = spec.compare[c].coefficients;
      const core::ScenarioResult own = first_movement(scenario, h);
      EXPECT_EQ(at.error_m, own.movements.front().error_m) << at.name;
      EXPECT_EQ(at.num_updates, static_cast<int>(own.movements.front().update_times_s.size()));
      EXPECT_GE(at.regret_m, 0.0);
      EXPECT_DOUBLE_EQ(at.regret_m, at.error_m - at.best_error_m);
      // Its NUM_u was searched: the best with at most that many is listed.
      const auto listed = std::find_if(s.best.begin(), s.best.end(), [&](const InstantsBest& b) {
        return b.num_updates == at.num_updates;
      });
      ASSERT_NE(listed, s.best.end()) << at.name << " NUM_u " << at.num_updates;
      EXPECT_TRUE(listed->searched_from_compared);
      EXPECT_LE(listed->error_m, at.error_m);
    }
    // The family fitted here starts from each compared set: never worse than any
    // of them that keeps to the update limit (here both do: the limit is their most).
    ASSERT_TRUE(s.family);
    EXPECT_LE(s.family->error_m, s.compared[0].error_m);
    EXPECT_LE(s.family->error_m, s.compared[1].error_m);
    core::HeuristicUpdates fitted;
    fitted.coefficients = s.family->coefficients;
    EXPECT_EQ(first_movement(scenario, fitted).movements.front().error_m, s.family->error_m);
    EXPECT_LE(s.family->best_error_m, s.family->error_m);
    EXPECT_LE(s.family->num_updates, std::max(s.compared[0].num_updates, s.compared[1].num_updates))
        << "no more updates than the compared sets use";
  }

  // The per-R_M means are the means of the scenarios.
  ASSERT_EQ(result.by_mass_ratio.size(), 2u);
  for (const MassRatioBound& m : result.by_mass_ratio) {
    double paper_regret = 0.0, late_error = 0.0, best_at_3 = 0.0;
    int count = 0;
    for (const ScenarioBound& s : result.scenarios) {
      if (s.mass_ratio != m.mass_ratio) continue;
      ++count;
      paper_regret += s.compared[0].regret_m;
      late_error += s.compared[1].error_m;
      for (const InstantsBest& b : s.best) {
        if (b.num_updates == 3) best_at_3 += b.error_m;
      }
    }
    ASSERT_EQ(count, 2);
    EXPECT_EQ(m.scenarios, 2u);
    EXPECT_EQ(m.num_updates, (std::vector<int>{1, 3}));
    EXPECT_DOUBLE_EQ(m.compared[0].mean_regret_m, paper_regret / 2);
    EXPECT_DOUBLE_EQ(m.compared[1].mean_error_m, late_error / 2);
    EXPECT_DOUBLE_EQ(m.mean_best_error_m[1], best_at_3 / 2);
    ASSERT_TRUE(m.mean_family_shape_gap_m);
    EXPECT_GE(*m.mean_family_shape_gap_m, 0.0);
  }
}

// A target outside the workspace ends every set's first movement early: the
// scenario is listed, but left out of the means, which a penalty would swamp.
TEST(ScheduleBound, AScenarioWhoseFirstMovementEndsEarlyIsLeftOutOfTheMeans) {
  ScheduleBoundSpec spec = small_spec();
  spec.grid.axes.mass_ratios = ValueList{3.0};
  spec.grid.axes.targets = TargetList{core::Vec3(0.0, 1.0, 0.0), core::Vec3(6.0, 0.0, 0.0)};
  spec.fit_family = false;
  const ScheduleBoundResult result = schedule_bound(spec);
  ASSERT_EQ(result.scenarios.size(), 2u);
  EXPECT_TRUE(result.scenarios[0].compared[0].completed);
  EXPECT_FALSE(result.scenarios[1].compared[0].completed);
  ASSERT_EQ(result.by_mass_ratio.size(), 1u);
  EXPECT_EQ(result.by_mass_ratio[0].scenarios, 1u);
  EXPECT_EQ(result.by_mass_ratio[0].excluded_scenarios, 1u);
  EXPECT_DOUBLE_EQ(result.by_mass_ratio[0].compared[0].mean_error_m, result.scenarios[0].compared[0].error_m);
}

TEST(ScheduleBound, BadSpecsNameTheirField) {
  const auto refused = [](const std::function<void(ScheduleBoundSpec&)>& change) {
    ScheduleBoundSpec spec = small_spec();
    change(spec);
    return field_of([&] { schedule_bound_cost(spec); });
  };
  EXPECT_EQ(refused([](ScheduleBoundSpec& s) { s.num_updates = {}; }), "num_updates");
  EXPECT_EQ(refused([](ScheduleBoundSpec& s) { s.num_updates = {2, 0}; }), "num_updates[1]");
  EXPECT_EQ(refused([](ScheduleBoundSpec& s) { s.num_updates = {201}; }), "num_updates[0]");
  EXPECT_EQ(refused([](ScheduleBoundSpec& s) { s.compare = {}; }), "compare");
  EXPECT_EQ(refused([](ScheduleBoundSpec& s) { s.compare[1].name = "paper"; }), "compare[1].name");
  EXPECT_EQ(refused([](ScheduleBoundSpec& s) { s.compare[0].coefficients.divisor = 0; }),
            "compare[0].coefficients.divisor");
  EXPECT_EQ(refused([](ScheduleBoundSpec& s) { s.algorithm = Algorithm::Bobyqa; }), "algorithm");
  EXPECT_EQ(refused([](ScheduleBoundSpec& s) { s.maxeval = 0; }), "maxeval");
  EXPECT_EQ(refused([](ScheduleBoundSpec& s) { s.max_runs = 100; }), "grid");
  EXPECT_EQ(refused([](ScheduleBoundSpec& s) { s.grid.base.movement_time_s = -1; }), "base.movement_time_s");
}

TEST(ScheduleBound, ACancelledBoundReportsNoScenario) {
  CancellationToken cancel;
  cancel.cancel();
  ScheduleBoundOptions options;
  options.cancel = &cancel;
  const ScheduleBoundResult result = schedule_bound(small_spec(), options);
  EXPECT_TRUE(result.cancelled);
  EXPECT_TRUE(result.scenarios.empty());
  EXPECT_TRUE(result.by_mass_ratio.empty());
}

}  // namespace
}  // namespace floatarm::study
