// 30 s of simulated motion of the paper's planar system (R_M = 3, from the
// paper's initial configuration) at the default control rate and integrator:
// 0.01 s zero-order-hold periods, RK4 with 1 substep, i.e. 3000 steps and 12 000
// forward-dynamics calls per run, under sinusoidal joint torques. Timed three ways:
//   - Integrator::step in a loop (the cost a scenario runner pays per period);
//   - simulate_open_loop with one sample at each end (adds validation, the
//     torque schedule and the joint-work bookkeeping);
//   - MuJoCo mj_step with its RK4 at the same step, for reference.
// Target (docs/benchmarks.md): < 5 ms per 30 s run on one core.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "floatarm/core/integrator.hpp"
#include "floatarm/core/open_loop.hpp"
#include "floatarm/core/paper_system.hpp"
#include "support/summary_reporter.hpp"

#ifdef FLOATARM_WITH_MUJOCO
#include "../tests/mujoco/mujoco_reference.hpp"
#endif

namespace floatarm::bench {
namespace {

using core::VecX;

constexpr double kDuration_s = 30.0;
constexpr double kControlPeriod_s = 0.01;
constexpr int kPeriods = 3000;  // kDuration_s / kControlPeriod_s
constexpr double kTargetMs = 5.0;

VecX torque_at(double t) {
  return (VecX(2) << 60.0 * std::sin(2 * std::numbers::pi * t / 10.0),
          -30.0 * std::sin(2 * std::numbers::pi * t / 6.0 + 0.5))
      .finished();
}

const core::RobotModel& paper_model() {
  static const core::RobotModel model(core::paper_model_spec(core::kPaperMassRatio));
  return model;
}

// The torque held over each control period, computed once outside the timing.
const std::vector<VecX>& torque_schedule() {
  static const std::vector<VecX> schedule = [] {
    std::vector<VecX> s;
    for (int k = 0; k < kPeriods; ++k) s.push_back(torque_at(k * kControlPeriod_s));
    return s;
  }();
  return schedule;
}

void BM_Paper30s_IntegratorSteps(benchmark::State& bench) {
  const core::RobotModel& model = paper_model();
  const std::vector<VecX>& torques = torque_schedule();
  core::Integrator integrator(model);  // defaults: RK4, 1 substep
  const VecX q0 = core::paper_initial_configuration(model);
  VecX q = q0, v = VecX::Zero(model.nv());
  for (auto _ : bench) {
    q = q0;
    v.setZero();
    for (int k = 0; k < kPeriods; ++k) {
      if (!integrator.step(q, v, torques[static_cast<std::size_t>(k)], kControlPeriod_s)) {
        bench.SkipWithError("numerical failure");
        break;
      }
    }
    benchmark::DoNotOptimize(q.data());
    benchmark::DoNotOptimize(v.data());
    benchmark::ClobberMemory();
  }
  bench.counters["fd_calls"] = 4.0 * kPeriods;
}
BENCHMARK(BM_Paper30s_IntegratorSteps)->Unit(benchmark::kMillisecond);

void BM_Paper30s_SimulateOpenLoop(benchmark::State& bench) {
  const core::RobotModel& model = paper_model();
  core::OpenLoopSpec spec;
  spec.q0 = core::paper_initial_configuration(model);
  spec.duration_s = kDuration_s;
  spec.control_period_s = kControlPeriod_s;
  spec.sample_every = 1 << 30;  // only the first and last samples
  for (int k = 0; k < kPeriods; ++k) {
    spec.torque_profile.push_back(
        {k * kControlPeriod_s, torque_schedule()[static_cast<std::size_t>(k)]});
  }
  for (auto _ : bench) {
    const core::OpenLoopResult result = core::simulate_open_loop(model, spec);
    if (result.status != core::SimulationStatus::Completed) {
      bench.SkipWithError(result.message.c_str());
      break;
    }
    benchmark::DoNotOptimize(result.samples.back().q.data());
  }
}
BENCHMARK(BM_Paper30s_SimulateOpenLoop)->Unit(benchmark::kMillisecond);

#ifdef FLOATARM_WITH_MUJOCO
void BM_Paper30s_MujocoRk4(benchmark::State& bench) {
  const core::RobotModel& model = paper_model();
  const std::vector<VecX>& torques = torque_schedule();
  const testing::MujocoModel mj(model.spec(), kControlPeriod_s);  // RK4 at the control period
  const mjModel* m = mj.model();
  mjData* d = mj.data();
  const VecX q0 = core::paper_initial_configuration(model);
  for (auto _ : bench) {
    mj_resetData(m, d);
    mju_copy(d->qpos, q0.data(), m->nq);
    for (int k = 0; k < kPeriods; ++k) {
      mju_zero(d->qfrc_applied, model.base_dofs());
      mju_copy(d->qfrc_applied + model.base_dofs(), torques[static_cast<std::size_t>(k)].data(),
               model.num_links());
      mj_step(m, d);
    }
    benchmark::DoNotOptimize(d->qpos);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Paper30s_MujocoRk4)->Unit(benchmark::kMillisecond);
#endif

void print_summary(std::FILE* out, const TimeRecorder& times) {
  std::fprintf(
      out,
      "\nSummary (median CPU time per 30 s run of the paper system, RK4, 0.01 s, 3000 steps)\n");
  const double mujoco = times.nanoseconds("BM_Paper30s_MujocoRk4");
  const struct {
    const char* what;
    const char* name;
  } lines[] = {{"Integrator::step x 3000", "BM_Paper30s_IntegratorSteps"},
               {"simulate_open_loop", "BM_Paper30s_SimulateOpenLoop"}};
  for (const auto& line : lines) {
    const double ns = times.nanoseconds(line.name);
    if (ns <= 0.0) continue;
    const double ms = ns * 1e-6;
    std::fprintf(
        out, "  %-26s %7.3f ms  (%6.1f ns per FD call incl. integration)  target < %.0f ms: %s",
        line.what, ms, ns / (4.0 * kPeriods), kTargetMs, ms < kTargetMs ? "met" : "MISSED");
    if (mujoco > 0.0) std::fprintf(out, "  MuJoCo RK4 / this: %.2fx", mujoco / ns);
    std::fprintf(out, "\n");
  }
  if (mujoco > 0.0)
    std::fprintf(out, "  %-26s %7.3f ms\n", "MuJoCo mj_step (RK4) x 3000", mujoco * 1e-6);
}

}  // namespace
}  // namespace floatarm::bench

int main(int argc, char** argv) {
  floatarm::bench::TimeRecorder times;
  auto reporter = floatarm::bench::make_reporter(argc, argv, times);
  std::FILE* summary = floatarm::bench::summary_stream(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks(reporter.get());
  floatarm::bench::print_summary(summary, times);
  benchmark::Shutdown();
  return 0;
}
