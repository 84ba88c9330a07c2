// Unrelated scenarios on the sweep runner: each result is run_scenario's, bit
// for bit, in the order asked, whatever groups the batch splits them into;
// progress counts across the groups; a failing scenario stops the batch.

#include "floatarm/study/scenario_batch.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>
#include <vector>

#include "floatarm/core/paper_system.hpp"
#include "floatarm/core/scenario_runner.hpp"
#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

using testing::expect_same_result;
using testing::short_scenario;

// Six scenarios in four groups: two mass ratios (models), EOC off, and within
// the R_M = 3 group different targets, schedules and fields.
std::vector<core::ScenarioSpec> mixed_scenarios() {
  std::vector<core::ScenarioSpec> out;
  core::ScenarioSpec a = short_scenario();
  out.push_back(a);
  a.target_m = core::Vec3(-1.0, -1.0, 0.0);
  a.schedule = core::FixedUpdates{70.0, 5.0, 95.0};
  out.push_back(a);
  core::ScenarioSpec heavy = short_scenario();
  heavy.model = core::paper_model_spec(25.0);
  out.push_back(heavy);
  core::ScenarioSpec b = short_scenario();
  b.servoing.max_servos = 0;
  b.eoc.threshold_fraction = 0.0;
  out.push_back(b);
  core::ScenarioSpec off = short_scenario();
  off.eoc.mode = core::EocMode::Off;
  out.push_back(off);
  core::ScenarioSpec none = short_scenario();
  none.schedule = core::NoUpdates{};
  none.controller.omega_n = 8.0;
  out.push_back(none);
  return out;
}

TEST(ScenarioBatch, EachResultIsRunScenariosBitForBitInTheOrderAsked) {
  const std::vector<core::ScenarioSpec> scenarios = mixed_scenarios();
  for (unsigned threads : {1u, 3u}) {
    ScenarioBatchOptions options;
    options.threads = threads;
    const std::vector<core::ScenarioResult> results = run_scenarios(scenarios, options);
    ASSERT_EQ(results.size(), scenarios.size());
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      SCOPED_TRACE(i);
      expect_same_result(results[i], core::run_scenario(scenarios[i]));
    }
  }
}

TEST(ScenarioBatch, ProgressCountsEveryScenarioOnceAcrossTheGroupsOnTheCallingThread) {
  const std::vector<core::ScenarioSpec> scenarios = mixed_scenarios();
  std::vector<std::uint64_t> done;
  std::vector<std::thread::id> threads;
  ScenarioBatchOptions options;
  options.threads = 2;
  options.progress = [&](std::uint64_t d, std::uint64_t total) {
    EXPECT_EQ(total, scenarios.size());
    done.push_back(d);
    threads.push_back(std::this_thread::get_id());
  };
  run_scenarios(scenarios, options);
  ASSERT_EQ(done.size(), scenarios.size());
  for (std::size_t i = 0; i < done.size(); ++i) EXPECT_EQ(done[i], i + 1);
  for (const std::thread::id& id : threads) EXPECT_EQ(id, std::this_thread::get_id());
}

TEST(ScenarioBatch, AnEmptyBatchRunsNothing) { EXPECT_TRUE(run_scenarios({}).empty()); }

TEST(ScenarioBatch, AFailingScenarioStopsTheBatchNamingItsIndex) {
  std::vector<core::ScenarioSpec> scenarios = mixed_scenarios();
  scenarios[1].controller.omega_n = -1.0;  // invalid: the run throws a SpecError
  try {
    run_scenarios(scenarios);
    FAIL() << "expected the batch to stop";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("scenario 1: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("omega_n"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace floatarm::study
