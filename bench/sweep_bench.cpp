// Sweep throughput: the paper's R_M = 3 grid (the 5 × 5 targets, 25 default
// scenarios: 30 s first movement, up to 5 servos of 6 s) run through
// floatarm::study::run_sweep on 1 and 2 worker threads, without a cache, so
// every iteration simulates all 25 scenarios. Timed by wall clock (the work is
// on the worker threads, so the benchmark thread's CPU time means nothing):
// each iteration's run_sweep is timed and reported with SetIterationTime.
// The process CPU time per sweep is kept beside it: on an idle machine the
// speed-up is about N × CPU(1) / CPU(N), and on a loaded one the CPU ratio
// still shows whether the parallel sweep does more work than the serial one.
// Target (issue 4 §5): at least 1.8× the throughput on 2 threads as on 1.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "floatarm/study/sweep_runner.hpp"
#include "support/summary_reporter.hpp"

namespace floatarm::bench {
namespace {

constexpr double kTargetSpeedup = 1.8;

const study::SweepGrid& paper_grid() {
  static const study::SweepGrid grid = [] {
    study::SweepSpec spec;  // base: the paper's system at R_M = 3, every scenario default
    spec.axes.mass_ratios = study::ValueList{3.0};
    spec.axes.targets = study::TargetGrid{};  // x, y ∈ {−2, −1, 0, 1, 2} m
    return study::SweepGrid(spec);
  }();
  return grid;
}

std::map<unsigned, std::vector<double>>& wall_times() {  // seconds per sweep, by thread count
  static std::map<unsigned, std::vector<double>> times;
  return times;
}

std::map<unsigned, std::vector<double>>& cpu_times() {  // process CPU seconds per sweep
  static std::map<unsigned, std::vector<double>> times;
  return times;
}

double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void sweep(benchmark::State& state, unsigned threads) {
  const study::SweepGrid& grid = paper_grid();
  study::SweepOptions options;
  options.threads = threads;
  options.keep_results = false;
  for (auto _ : state) {
    const double cpu_start = process_cpu_s();
    const auto start = std::chrono::steady_clock::now();
    const study::SweepResult result = study::run_sweep(grid, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (result.failed != 0) {
      state.SkipWithError("a scenario failed");
      break;
    }
    state.SetIterationTime(seconds);
    wall_times()[threads].push_back(seconds);
    cpu_times()[threads].push_back(process_cpu_s() - cpu_start);
  }
  state.counters["scenarios_per_s"] =
      benchmark::Counter(static_cast<double>(grid.size()) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}

double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void print_summary(std::FILE* out) {
  const double n = static_cast<double>(paper_grid().size());
  std::fprintf(out, "\nSummary (median per sweep of the paper's R_M = 3 grid, %d scenarios)\n",
               static_cast<int>(n));
  for (unsigned threads : {1u, 2u}) {
    const double wall = median(wall_times()[threads]);
    if (wall <= 0.0) continue;
    std::fprintf(out, "  %u thread%s: %8.1f ms wall  %6.1f scenarios/s  %8.1f ms CPU\n", threads,
                 threads == 1 ? " " : "s", wall * 1e3, n / wall,
                 median(cpu_times()[threads]) * 1e3);
  }
  const double one = median(wall_times()[1]), two = median(wall_times()[2]);
  if (one > 0.0 && two > 0.0) {
    std::fprintf(out, "  speed-up 2 / 1 threads: %.2fx  target >= %.1fx: %s\n", one / two,
                 kTargetSpeedup, one / two >= kTargetSpeedup ? "met" : "MISSED");
    std::fprintf(out, "  CPU per sweep, 2 / 1 threads: %.2f (1.00: no extra work in parallel)\n",
                 median(cpu_times()[2]) / median(cpu_times()[1]));
  }
}

}  // namespace
}  // namespace floatarm::bench

int main(int argc, char** argv) {
  floatarm::bench::TimeRecorder times;  // unused: these benchmarks are timed by wall clock
  auto reporter = floatarm::bench::make_reporter(argc, argv, times);
  std::FILE* summary = floatarm::bench::summary_stream(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  for (unsigned threads : {1u, 2u}) {
    benchmark::RegisterBenchmark(("BM_SweepPaperGrid_Threads" + std::to_string(threads)).c_str(),
                                 floatarm::bench::sweep, threads)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks(reporter.get());
  floatarm::bench::print_summary(summary);
  benchmark::Shutdown();
  return 0;
}
