// Running sweeps: bitwise-identical results for any thread count and order,
// failed points that do not stop the sweep, progress and sinks on the calling
// thread, cancellation within a point, and the evaluation cache.

#include "floatarm/study/sweep_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <numeric>
#include <random>
#include <stdexcept>
#include <thread>

#include "floatarm/core/scenario_runner.hpp"
#include "floatarm/core/spec_error.hpp"
#include "study_fixtures.hpp"

namespace floatarm::study {
namespace {

using testing::expect_same_result;

// 2 mass ratios × 2 targets × 2 schedules = 8 short points.
SweepSpec determinism_sweep() {
  SweepSpec spec = testing::tiny_sweep();
  spec.axes.mass_ratios = ValueList{3.0, 25.0};
  spec.axes.schedules = std::vector<core::UpdateSchedule>{core::HeuristicUpdates{},
                                                          core::FixedUpdates{70.0, 5.0, 95.0}};
  return spec;
}

struct Recorder final : PointSink, SweepProgressSink {
  std::vector<std::uint64_t> indices;
  std::vector<SweepProgress> progress;
  std::vector<std::thread::id> threads;
  void on_point(const PointResult& p) override {
    indices.push_back(p.point.index);
    threads.push_back(std::this_thread::get_id());
  }
  void on_progress(const SweepProgress& p) override {
    progress.push_back(p);
    threads.push_back(std::this_thread::get_id());
  }
};

TEST(SweepRunner, ResultsAreBitwiseIdenticalForAnyThreadCountAndOrder) {
  const SweepGrid grid(determinism_sweep());
  SweepOptions one;
  one.threads = 1;
  const SweepResult reference = run_sweep(grid, one);
  ASSERT_EQ(reference.points.size(), grid.size());
  ASSERT_EQ(reference.failed, 0u);

  for (unsigned threads : {2u, 4u}) {
    SweepOptions options;
    options.threads = threads;
    const SweepResult r = run_sweep(grid, options);
    ASSERT_EQ(r.points.size(), grid.size());
    for (std::size_t i = 0; i < r.points.size(); ++i) {
      SCOPED_TRACE("threads " + std::to_string(threads) + ", point " + std::to_string(i));
      EXPECT_EQ(r.points[i].point.index, i);
      expect_same_result(r.points[i].result, reference.points[i].result);
    }
  }

  SweepOptions shuffled;
  shuffled.threads = 2;
  shuffled.indices.resize(grid.size());
  std::iota(shuffled.indices.begin(), shuffled.indices.end(), std::uint64_t{0});
  std::shuffle(shuffled.indices.begin(), shuffled.indices.end(), std::mt19937(7));
  const SweepResult r = run_sweep(grid, shuffled);
  ASSERT_EQ(r.points.size(), grid.size());
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    SCOPED_TRACE("shuffled, point " + std::to_string(i));
    EXPECT_EQ(r.points[i].point.index, i);  // sorted back by index
    expect_same_result(r.points[i].result, reference.points[i].result);
  }
  // And each equals the scenario run alone, outside any sweep.
  expect_same_result(reference.points[5].result, core::run_scenario(grid.scenario(5)));
}

TEST(SweepRunner, AThrowingPointFailsAloneWithItsMessage) {
  SweepSpec spec = testing::tiny_sweep();
  spec.axes.fields.push_back({"controller.omega_n", ValueList{10.0, -1.0}});
  const SweepGrid grid(spec);
  SweepOptions options;
  options.threads = 2;
  const SweepResult r = run_sweep(grid, options);
  ASSERT_EQ(r.points.size(), 4u);
  EXPECT_EQ(r.failed, 2u);
  EXPECT_FALSE(r.cancelled);
  for (const PointResult& p : r.points) {
    const bool bad = p.point.field_values[0] < 0.0;
    EXPECT_EQ(p.failed, bad);
    if (bad) {
      EXPECT_EQ(p.error_field, "controller.omega_n");
      EXPECT_NE(p.error.find("controller.omega_n"), std::string::npos);
    } else {
      EXPECT_FALSE(p.result.movements.empty());
    }
  }
}

TEST(SweepRunner, SinksAndProgressRunOnTheCallingThread) {
  const SweepGrid grid(determinism_sweep());
  Recorder recorder;
  SweepOptions options;
  options.threads = 3;
  options.sink = &recorder;
  options.progress = &recorder;
  options.keep_results = false;
  const SweepResult r = run_sweep(grid, options);
  EXPECT_TRUE(r.points.empty());
  EXPECT_EQ(r.done, grid.size());
  ASSERT_EQ(recorder.indices.size(), grid.size());
  std::vector<std::uint64_t> sorted = recorder.indices;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint64_t i = 0; i < grid.size(); ++i) EXPECT_EQ(sorted[i], i);
  for (std::thread::id id : recorder.threads) EXPECT_EQ(id, std::this_thread::get_id());
  ASSERT_EQ(recorder.progress.size(), grid.size());
  for (std::size_t i = 0; i < recorder.progress.size(); ++i) {
    EXPECT_EQ(recorder.progress[i].done, i + 1);
    EXPECT_EQ(recorder.progress[i].total, grid.size());
  }
  EXPECT_EQ(recorder.progress.back().eta_s, 0.0);
  EXPECT_GT(recorder.progress.back().rate_per_s, 0.0);
}

TEST(SweepRunner, CancellingStopsTheRunningPointsAndDeliversOnlyFinishedOnes) {
  SweepSpec spec = determinism_sweep();
  spec.axes.fields.push_back({"eoc.gain", ValueList{1.0, 0.9, 0.8}});  // 24 points
  const SweepGrid grid(spec);
  // The cache is asked once per point a worker starts: cancel at the third start.
  struct CancelOnThirdStart final : EvaluationCache {
    CancellationToken token;
    std::atomic<int> starts{0};
    std::optional<core::ScenarioResult> find(const std::string&) override {
      if (++starts == 3) token.cancel();
      return std::nullopt;
    }
    void store(const std::string&, const core::ScenarioResult&) override {}
  } cache;
  SweepOptions options;
  options.threads = 2;
  options.cache = &cache;
  options.cancel = &cache.token;
  const SweepResult r = run_sweep(grid, options);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.total, 24u);
  // The third point starts cancelled and stops at once (core::RunLimits), the one the
  // other worker runs then stops too unless it finished first: one or two are done.
  EXPECT_GE(r.done, 1u);
  EXPECT_LE(r.done, 2u);
  EXPECT_EQ(r.points.size(), r.done);
  // The other worker may be taking its next point as the third start cancels
  // (both asked the cache before either saw the cancel): 3 or 4 starts.
  EXPECT_GE(cache.starts.load(), 3);
  EXPECT_LE(cache.starts.load(), 4);
  for (const PointResult& p : r.points) EXPECT_NE(p.result.termination, core::Termination::Stopped);

  CancellationToken before;
  before.cancel();
  SweepOptions cancelled;
  cancelled.cancel = &before;
  const SweepResult none = run_sweep(grid, cancelled);
  EXPECT_TRUE(none.cancelled);
  EXPECT_EQ(none.done, 0u);
}

TEST(SweepRunner, ACancelStopsLongRunningPointsWithinMilliseconds) {
  SweepSpec spec = testing::tiny_sweep();
  spec.base.movement_time_s = 50000.0;  // seconds of computation per point if it ran out
  spec.base.servoing.max_servos = 0;
  const SweepGrid grid(spec);
  CancellationToken token;
  SweepOptions options;
  options.threads = 2;
  options.cancel = &token;
  SweepResult r;
  std::chrono::steady_clock::time_point returned;
  std::thread run([&] {
    r = run_sweep(grid, options);
    returned = std::chrono::steady_clock::now();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto requested = std::chrono::steady_clock::now();
  token.cancel();
  run.join();
  EXPECT_LT(std::chrono::duration<double>(returned - requested).count(), 0.1);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.done, 0u);
}

TEST(SweepRunner, AThrowingSinkStopsTheSweepAndIsRethrown) {
  const SweepGrid grid(determinism_sweep());
  struct Throwing final : PointSink {
    void on_point(const PointResult&) override { throw std::runtime_error("disk full"); }
  } sink;
  SweepOptions options;
  options.threads = 2;
  options.sink = &sink;
  EXPECT_THROW(run_sweep(grid, options), std::runtime_error);
}

TEST(SweepRunner, IndicesOutsideTheGridAreRefused) {
  const SweepGrid grid(testing::tiny_sweep());
  SweepOptions options;
  options.indices = {0, 2};
  try {
    run_sweep(grid, options);
    FAIL();
  } catch (const core::SpecError& e) {
    EXPECT_EQ(e.field(), "indices[1]");
  }
}

TEST(EvaluationCache, ASecondSweepIsServedFromTheCacheWithTheSameBits) {
  const SweepGrid grid(testing::tiny_sweep());
  InMemoryEvaluationCache cache;
  SweepOptions options;
  options.threads = 2;
  options.cache = &cache;
  const SweepResult first = run_sweep(grid, options);
  EXPECT_EQ(first.cached, 0u);
  EXPECT_EQ(cache.misses(), 2u);
  EXPECT_EQ(cache.hits(), 0u);
  EXPECT_EQ(cache.size(), 2u);

  const SweepResult second = run_sweep(grid, options);
  EXPECT_EQ(second.cached, 2u);
  EXPECT_EQ(cache.hits(), 2u);
  EXPECT_EQ(cache.misses(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(second.points[i].cached);
    expect_same_result(second.points[i].result, first.points[i].result);
  }

  // One field changed: new keys, computed again.
  SweepSpec changed = testing::tiny_sweep();
  changed.base.servoing.tolerance_m = 0.02;
  const SweepResult third = run_sweep(SweepGrid(changed), options);
  EXPECT_EQ(third.cached, 0u);
  EXPECT_EQ(cache.misses(), 4u);
  EXPECT_EQ(cache.size(), 4u);
}

TEST(EvaluationCache, FailedPointsAreNotCached) {
  SweepSpec spec = testing::tiny_sweep();
  spec.axes.fields.push_back({"controller.zeta", ValueList{-1.0}});
  const SweepGrid grid(spec);
  InMemoryEvaluationCache cache;
  SweepOptions options;
  options.cache = &cache;
  EXPECT_EQ(run_sweep(grid, options).failed, 2u);
  EXPECT_EQ(cache.size(), 0u);
  const SweepResult again = run_sweep(grid, options);
  EXPECT_EQ(again.failed, 2u);
  EXPECT_EQ(again.cached, 0u);
}

}  // namespace
}  // namespace floatarm::study
