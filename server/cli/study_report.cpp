#include "study_report.hpp"

#include <sys/resource.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <thread>

#include "floatarm/study/sweep_runner.hpp"
#include "input_output.hpp"

namespace floatarm::server::cli {
namespace {

double process_cpu_s() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return -1.0;
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// The three load averages from /proc/loadavg ("2.10 1.85 1.40"), or "".
std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  if (!(in >> one >> five >> fifteen)) return "";
  return one + ", " + five + ", " + fifteen;
}

// First line of a shell command's output, or "" (the command's stderr is discarded).
std::string first_line_of(const char* command) {
  FILE* pipe = popen(command, "r");
  if (pipe == nullptr) return "";
  std::array<char, 256> buffer{};
  std::string line;
  if (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) line = buffer.data();
  pclose(pipe);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return line;
}

// The repository's HEAD (the report is generated from the repository root), and
// whether the code the report depends on has uncommitted changes.
std::string commit_description() {
  std::string commit = first_line_of("git rev-parse --short HEAD 2>/dev/null");
  if (commit.empty()) return "unknown (not run inside a git checkout)";
  if (!first_line_of("git status --porcelain --untracked-files=no -- core study server/cli examples/studies "
                     "2>/dev/null")
           .empty()) {
    commit += " (with uncommitted changes to core/, study/, server/cli/ or examples/studies/)";
  }
  return commit;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M UTC", &tm);
  return text;
}

}  // namespace

StudyRunClock::StudyRunClock()
    : start_(std::chrono::steady_clock::now()), cpu_start_s_(process_cpu_s()), load_at_start_(load_average()) {}

double StudyRunClock::wall_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double StudyRunClock::cpu_s() const {
  const double now = process_cpu_s();
  return now < 0.0 || cpu_start_s_ < 0.0 ? -1.0 : now - cpu_start_s_;
}

study::ReportProvenance report_provenance(const std::string& path, const std::string& spec_path, unsigned threads,
                                          const StudyRunClock& clock, std::uint64_t scenarios_requested,
                                          std::uint64_t scenarios_computed) {
  study::ReportProvenance provenance;
  provenance.command = "floatarm study --report " + path + " " + spec_path;
  provenance.date_utc = utc_now();
  provenance.commit = commit_description();
  provenance.threads = study::resolve_threads(threads);
  const std::string load_end = load_average();
  provenance.machine = std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
  if (!clock.load_at_start().empty()) {
    provenance.machine += "; load average (1, 5, 15 min) " + clock.load_at_start() + " at the start, " + load_end +
                          " at the end";
  }
  provenance.wall_time_s = clock.wall_s();
  provenance.cpu_time_s = clock.cpu_s();
  provenance.scenarios_requested = scenarios_requested;
  provenance.scenarios_computed = scenarios_computed;
  return provenance;
}

void write_study_report(const std::string& path, const std::string& spec_path, const study::StudySpec& spec,
                        const study::StudyResult& result, const std::vector<study::EvaluationRecord>& records,
                        study::InMemoryEvaluationCache& cache, unsigned threads, const StudyRunClock& clock) {
  // Counted before the report's own sweeps, which are all cache hits.
  const std::uint64_t requested = cache.hits() + cache.misses();
  const std::uint64_t computed = cache.misses();

  study::SweepOptions options;
  options.threads = threads;
  options.cache = &cache;
  const study::RefitEvaluation grids = study::evaluate_refit(spec, result, options);

  const study::ReportProvenance provenance = report_provenance(path, spec_path, threads, clock, requested, computed);
  write_text(path == "-" ? std::nullopt : std::optional<std::string>(path),
             study::refit_report_markdown(spec, result, records, grids, provenance));
  std::cerr << "wrote " << (path == "-" ? "standard output" : path) << " (" << computed << " scenarios simulated in "
            << provenance.wall_time_s << " s)\n";
}

}  // namespace floatarm::server::cli
