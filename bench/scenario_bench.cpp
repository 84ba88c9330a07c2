// The paper's method end to end (issue 3 §5): one default scenario (first
// movement and all servos), and the 25 scenarios of Table II (R_M = 3, the
// 5 x 5 target grid), on one core. Target: Table II in under 1 s.
//
//   cmake --build build --target scenario_bench
//   ./build/bench/scenario_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>

#include "floatarm/core/integrator.hpp"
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

// The reference in the same run: the bare dynamics of the same simulated time
// (30 s + one 6 s servo at the default control rate, constant torques), so
// scenario / reference is the cost of the controller, IK and bookkeeping.
void BM_Reference_BareDynamics36s(benchmark::State& state) {
  const floatarm::core::RobotModel model(floatarm::core::paper_model_spec(3.0));
  floatarm::core::Integrator integrator(model);
  const ScenarioSpec defaults;
  const long steps = std::lround(36.0 / defaults.control_period_s);
  floatarm::core::VecX torque(2);
  torque << 20.0, -10.0;
  for (auto _ : state) {
    floatarm::core::VecX q = floatarm::core::paper_initial_configuration(model);
    floatarm::core::VecX v = floatarm::core::VecX::Zero(model.nv());
    for (long k = 0; k < steps; ++k) integrator.step(q, v, torque, defaults.control_period_s);
    benchmark::DoNotOptimize(q.data());
  }
}
BENCHMARK(BM_Reference_BareDynamics36s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
