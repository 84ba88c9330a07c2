#pragma once
// A Google Benchmark reporter that prints as usual (console, or JSON when
// --benchmark_format=json asks; the deprecated CSV format is not offered) and also remembers each
// benchmark's CPU time per iteration, so a benchmark program can print ratios and targets computed
// from the times it just measured. With --benchmark_repetitions the median is used.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace floatarm::bench {

class TimeRecorder {
 public:
  void record(const std::vector<benchmark::BenchmarkReporter::Run>& runs) {
    for (const auto& run : runs) {
      if (run.error_occurred) continue;
      const std::string name = run.run_name.function_name;
      const double ns = run.GetAdjustedCPUTime() * nanoseconds_per(run.time_unit);
      if (run.run_type == benchmark::BenchmarkReporter::Run::RT_Aggregate) {
        if (run.aggregate_name == "median") medians_[name] = ns;
      } else {
        iterations_[name].push_back(ns);
      }
    }
  }

  // CPU time per iteration in ns: the median over repetitions; negative if not run.
  double nanoseconds(const std::string& function_name) const {
    if (auto it = medians_.find(function_name); it != medians_.end()) return it->second;
    auto it = iterations_.find(function_name);
    if (it == iterations_.end() || it->second.empty()) return -1.0;
    std::vector<double> times = it->second;
    std::sort(times.begin(), times.end());
    return times[times.size() / 2];
  }

 private:
  static double nanoseconds_per(benchmark::TimeUnit unit) {
    switch (unit) {
      case benchmark::kNanosecond:
        return 1.0;
      case benchmark::kMicrosecond:
        return 1e3;
      case benchmark::kMillisecond:
        return 1e6;
      case benchmark::kSecond:
        return 1e9;
    }
    return 1.0;
  }

  std::map<std::string, double> medians_;
  std::map<std::string, std::vector<double>> iterations_;
};

template <class Base>
class Recording : public Base {
 public:
  template <class... Args>
  explicit Recording(TimeRecorder& recorder, Args... args) : Base(args...), recorder_(recorder) {}
  void ReportRuns(const std::vector<benchmark::BenchmarkReporter::Run>& runs) override {
    Base::ReportRuns(runs);
    recorder_.record(runs);
  }

 private:
  TimeRecorder& recorder_;
};

// The display reporter --benchmark_format asks for (read from argv before
// benchmark::Initialize consumes it), recording into `recorder`.
inline std::unique_ptr<benchmark::BenchmarkReporter> make_reporter(int argc, char** argv,
                                                                   TimeRecorder& recorder) {
  std::string format = "console";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const std::string prefix = "--benchmark_format=";
    if (arg.rfind(prefix, 0) == 0) format = arg.substr(prefix.size());
  }
  if (format == "json") return std::make_unique<Recording<benchmark::JSONReporter>>(recorder);
  const auto options = isatty(fileno(stdout)) ? benchmark::ConsoleReporter::OO_ColorTabular
                                              : benchmark::ConsoleReporter::OO_Tabular;
  return std::make_unique<Recording<benchmark::ConsoleReporter>>(recorder, options);
}

// Summary lines go to stderr when the main output is machine-readable.
inline std::FILE* summary_stream(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--benchmark_format=json") return stderr;
  }
  return stdout;
}

}  // namespace floatarm::bench
