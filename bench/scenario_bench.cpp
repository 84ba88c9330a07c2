// The paper's method end to end (issue 3 §5): one default scenario (first
// movement and all servos), and the 25 scenarios of Table II (R_M = 3, the
// 5 x 5 target grid), on one core. Target: Table II in under 1 s.
//
//   cmake --build build --target scenario_bench
//   ./build/bench/scenario_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "floatarm/core/scenario_runner.hpp"

namespace {

using floatarm::core::ScenarioSpec;
using floatarm::core::Vec3;

ScenarioSpec paper_scenario(double mass_ratio, double x_m, double y_m) {
  ScenarioSpec spec;
  spec.model = floatarm::core::paper_model_spec(mass_ratio);
  spec.target_m = Vec3(x_m, y_m, 0.0);
  return spec;
}

void BM_DefaultScenario(benchmark::State& state) {
  const ScenarioSpec spec;  // R_M = 3, target (0, 100) cm, heuristic updates, servoing
  for (auto _ : state) {
    benchmark::DoNotOptimize(floatarm::core::run_scenario(spec).final_error_m);
  }
}
BENCHMARK(BM_DefaultScenario)->Unit(benchmark::kMillisecond);

void BM_TableII_25Scenarios(benchmark::State& state) {
  std::vector<ScenarioSpec> grid;
  for (int i = -2; i <= 2; ++i) {
    for (int j = -2; j <= 2; ++j) grid.push_back(paper_scenario(3.0, i, j));
  }
  long movements = 0;
  for (auto _ : state) {
    for (const ScenarioSpec& spec : grid) {
      const auto result = floatarm::core::run_scenario(spec);
      movements += static_cast<long>(result.movements.size());
      benchmark::DoNotOptimize(result.final_error_m);
    }
  }
  state.counters["movements_per_grid"] =
      benchmark::Counter(static_cast<double>(movements) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_TableII_25Scenarios)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
