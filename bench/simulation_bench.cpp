// 30 s of simulated motion of the paper's planar system (R_M = 3, from the
// paper's initial configuration) with the default integrator (RK4, 1 substep)
// under sinusoidal joint torques, at two control periods: the project default
// (OpenLoopSpec{}.control_period_s: 0.005 s since the scenario runner moved to
// 200 Hz, so 6000 steps and 24 000 forward-dynamics calls) and 0.01 s (100 Hz,
// the rate the < 5 ms target was set for: 3000 steps). Timed three ways:
//   - Integrator::step in a loop (the cost a scenario runner pays per period);
//   - simulate_open_loop with one sample at each end (adds validation, the
//     torque schedule and the joint-work bookkeeping);
//   - MuJoCo mj_step with its RK4 at the same step, for reference.
// Target (docs/benchmarks.md): < 5 ms per 30 s run on one core.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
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
constexpr double kTargetMs = 5.0;

int periods_in_run(double period_s) {
  return static_cast<int>(std::lround(kDuration_s / period_s));
}

VecX torque_at(double t) {
  return (VecX(2) << 60.0 * std::sin(2 * std::numbers::pi * t / 10.0),
          -30.0 * std::sin(2 * std::numbers::pi * t / 6.0 + 0.5))
      .finished();
}

const core::RobotModel& paper_model() {
  static const core::RobotModel model(core::paper_model_spec(core::kPaperMassRatio));
  return model;
}

// The torque held over each control period, computed outside the timing.
std::vector<VecX> torque_schedule(double period_s) {
  std::vector<VecX> schedule;
  for (int k = 0; k < periods_in_run(period_s); ++k) schedule.push_back(torque_at(k * period_s));
  return schedule;
}

void integrator_steps(benchmark::State& bench, double period_s) {
  const core::RobotModel& model = paper_model();
  const std::vector<VecX> torques = torque_schedule(period_s);
  const int periods = periods_in_run(period_s);
  core::Integrator integrator(model);  // defaults: RK4, 1 substep
  const VecX q0 = core::paper_initial_configuration(model);
  VecX q = q0, v = VecX::Zero(model.nv());
  for (auto _ : bench) {
    q = q0;
    v.setZero();
    for (int k = 0; k < periods; ++k) {
      if (!integrator.step(q, v, torques[static_cast<std::size_t>(k)], period_s)) {
        bench.SkipWithError("numerical failure");
        break;
      }
    }
    benchmark::DoNotOptimize(q.data());
    benchmark::DoNotOptimize(v.data());
    benchmark::ClobberMemory();
  }
  bench.counters["fd_calls"] = 4.0 * periods;
}

void open_loop_run(benchmark::State& bench, double period_s) {
  const core::RobotModel& model = paper_model();
  const std::vector<VecX> torques = torque_schedule(period_s);
  core::OpenLoopSpec spec;
  spec.q0 = core::paper_initial_configuration(model);
  spec.duration_s = kDuration_s;
  spec.control_period_s = period_s;
  spec.sample_every = 1 << 30;  // only the first and last samples
  for (int k = 0; k < periods_in_run(period_s); ++k) {
    spec.torque_profile.push_back({k * period_s, torques[static_cast<std::size_t>(k)]});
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

#ifdef FLOATARM_WITH_MUJOCO
void mujoco_rk4(benchmark::State& bench, double period_s) {
  const core::RobotModel& model = paper_model();
  const std::vector<VecX> torques = torque_schedule(period_s);
  const int periods = periods_in_run(period_s);
  const testing::MujocoModel mj(model.spec(), period_s);  // RK4 at the control period
  const mjModel* m = mj.model();
  mjData* d = mj.data();
  const VecX q0 = core::paper_initial_configuration(model);
  for (auto _ : bench) {
    mj_resetData(m, d);
    mju_copy(d->qpos, q0.data(), m->nq);
    for (int k = 0; k < periods; ++k) {
      mju_zero(d->qfrc_applied, model.base_dofs());
      mju_copy(d->qfrc_applied + model.base_dofs(), torques[static_cast<std::size_t>(k)].data(),
               model.num_links());
      mj_step(m, d);
    }
    benchmark::DoNotOptimize(d->qpos);
    benchmark::ClobberMemory();
  }
}
#endif

// The control periods timed: the project default first, then 100 Hz if different.
std::vector<double> control_periods() {
  const double default_period = core::OpenLoopSpec{}.control_period_s;
  std::vector<double> periods{default_period};
  if (std::abs(default_period - 0.01) > 1e-12) periods.push_back(0.01);
  return periods;
}

std::string rate_name(double period_s) {
  return std::to_string(std::lround(1.0 / period_s)) + "Hz";
}

void register_benchmarks() {
  for (double period : control_periods()) {
    const std::string rate = rate_name(period);
    benchmark::RegisterBenchmark(("BM_Paper30s_IntegratorSteps_" + rate).c_str(), integrator_steps,
                                 period)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Paper30s_SimulateOpenLoop_" + rate).c_str(), open_loop_run,
                                 period)
        ->Unit(benchmark::kMillisecond);
#ifdef FLOATARM_WITH_MUJOCO
    benchmark::RegisterBenchmark(("BM_Paper30s_MujocoRk4_" + rate).c_str(), mujoco_rk4, period)
        ->Unit(benchmark::kMillisecond);
#endif
  }
}

void print_summary(std::FILE* out, const TimeRecorder& times) {
  std::fprintf(
      out, "\nSummary (median CPU time per 30 s run of the paper system, RK4 with 1 substep)\n");
  const double default_period = core::OpenLoopSpec{}.control_period_s;
  for (double period : control_periods()) {
    const std::string rate = rate_name(period);
    const int periods = periods_in_run(period);
    std::fprintf(out, "  control period %.3f s (%s%s), %d steps:\n", period, rate.c_str(),
                 period == default_period ? ", the project default" : "", periods);
    const double mujoco = times.nanoseconds("BM_Paper30s_MujocoRk4_" + rate);
    const struct {
      const char* what;
      std::string name;
    } lines[] = {{"Integrator::step loop", "BM_Paper30s_IntegratorSteps_" + rate},
                 {"simulate_open_loop", "BM_Paper30s_SimulateOpenLoop_" + rate}};
    for (const auto& line : lines) {
      const double ns = times.nanoseconds(line.name);
      if (ns <= 0.0) continue;
      const double ms = ns * 1e-6;
      std::fprintf(
          out, "    %-22s %7.3f ms  (%5.1f ns per FD call incl. integration)  target < %.0f ms: %s",
          line.what, ms, ns / (4.0 * periods), kTargetMs, ms < kTargetMs ? "met" : "MISSED");
      if (mujoco > 0.0) std::fprintf(out, "  MuJoCo RK4 / this: %.2fx", mujoco / ns);
      std::fprintf(out, "\n");
    }
    if (mujoco > 0.0)
      std::fprintf(out, "    %-22s %7.3f ms\n", "MuJoCo mj_step (RK4)", mujoco * 1e-6);
  }
}

}  // namespace
}  // namespace floatarm::bench

int main(int argc, char** argv) {
  floatarm::bench::TimeRecorder times;
  auto reporter = floatarm::bench::make_reporter(argc, argv, times);
  std::FILE* summary = floatarm::bench::summary_stream(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  floatarm::bench::register_benchmarks();
  benchmark::RunSpecifiedBenchmarks(reporter.get());
  floatarm::bench::print_summary(summary, times);
  benchmark::Shutdown();
  return 0;
}
